// `modelseg info`: the build's version and the libraries it was built with.
#include <iostream>

#include <pcl/pcl_config.h>

#include "apps/command.hpp"

namespace {
const bool registered = modelseg::register_command(
    {"info", "Print the version and the libraries modelseg was built with", [](CLI::App& sub) {
       sub.callback(
           [] { std::cout << "modelseg " << MODELSEG_VERSION << "\nPCL " << PCL_VERSION_PRETTY << "\n"; });
     }});
}  // namespace
