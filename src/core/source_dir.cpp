#include "core/source_dir.hpp"

namespace modelseg {

const std::string& source_dir() {
  static const std::string dir = MODELSEG_SOURCE_DIR;
  return dir;
}

}  // namespace modelseg
