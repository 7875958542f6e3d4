#pragma once
// Helpers shared by the models tests.

#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace modelseg_test {

/// A fresh, empty folder under the system's temporary directory.
inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("modelseg_test_models_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The message of the InputError that f() throws, or "" if it throws none.
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const modelseg::InputError& e) {
    return e.what();
  }
  return "";
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace modelseg_test
