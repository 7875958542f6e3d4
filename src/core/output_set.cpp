#include "core/output_set.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/io.hpp"

namespace modelseg {
namespace fs = std::filesystem;

void check_output_file(const fs::path& file) {
  if (file.empty()) throw InputError("output file name is empty");
  if (fs::is_directory(file)) throw InputError(file, "is a folder; expected the name of a file to write");
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(file, "cannot be written: its folder cannot be created (" + ec.message() + ")");
  if (!fs::is_directory(folder))
    throw InputError(file, "cannot be written: " + folder.string() + " is not a folder");
  const fs::path probe = folder / (".modelseg-write-test." + std::to_string(::getpid()));
  {
    std::ofstream out(probe);
    if (!out) throw InputError(file, "cannot be written: its folder " + folder.string() + " is not writable");
  }
  fs::remove(probe, ec);
}

void begin_output_set(const fs::path& dir) {
  write_text_atomic(dir / kIncompleteMarker,
                    "modelseg is writing this folder's outputs; if this file stays, the run was "
                    "interrupted and the outputs are incomplete\n");
}

void end_output_set(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / kIncompleteMarker, ec);
  if (ec) throw InputError(dir / kIncompleteMarker, "cannot be removed: " + ec.message());
}

void require_complete_output_set(const fs::path& dir) {
  if (fs::exists(dir / kIncompleteMarker))
    throw InputError(dir, std::string("holds an incomplete run (") + kIncompleteMarker +
                              " present: the run was interrupted while writing its outputs); "
                              "run it again, e.g. with --resume");
}

}  // namespace modelseg
