#pragma once
// The checkout this build was configured from (its models/, scenes/, scripts/ are the defaults).
// Only source_dir.cpp sees the path as a compile definition, so every other object file is the
// same in any checkout and ccache shares them between work trees (CCACHE_BASEDIR).

#include <string>

namespace modelseg {

/// Absolute path of the source tree (CMAKE_SOURCE_DIR at configure time).
const std::string& source_dir();

}  // namespace modelseg
