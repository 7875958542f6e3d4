#pragma once
// Shared by the libFuzzer targets: the input goes to a file (the readers under test take paths,
// as the program gives them), and the errors a reader is meant to give for bad input (InputError,
// ConfigError: a clear message naming the file) are caught. Anything else escaping, a crash or a
// sanitizer report is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"

namespace modelseg::fuzz {

/// A folder of this process's own (in /dev/shm when it exists: no disk writes per input), or
/// $MODELSEG_FUZZ_SCRATCH when set (scripts/fuzz_valgrind.sh: the input a valgrind error stopped
/// at is the file left there).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    if (const char* env = std::getenv("MODELSEG_FUZZ_SCRATCH"); env && *env) {
      std::filesystem::create_directories(env);
      return std::filesystem::path(env);
    }
    const std::filesystem::path base =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    const auto d = base / ("modelseg-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes the fuzzer's bytes to scratch_dir()/name and returns that path. With
/// $MODELSEG_FUZZ_KEEP_LAST=N the last N inputs are also kept, in scratch_dir()/recent/<k> with
/// k = input number modulo N (newest by modification time): a corrupted heap that ASan reports
/// only later (a write by an uninstrumented library) came from one of them, which valgrind can
/// then replay (README "Reliability").
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto write = [&](const std::filesystem::path& p) {
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  };
  const auto path = scratch_dir() / name;
  write(path);
  static const long keep = [] {
    const char* env = std::getenv("MODELSEG_FUZZ_KEEP_LAST");
    return env ? std::strtol(env, nullptr, 10) : 0L;
  }();
  if (keep > 0) {
    static long count = 0;
    static const std::filesystem::path recent = [] {
      const auto d = scratch_dir() / "recent";
      std::filesystem::create_directories(d);
      return d;
    }();
    write(recent / std::to_string(count++ % keep));
  }
  return path;
}

/// Runs `read`; the project's input errors are the expected outcome for bad bytes. With
/// $MODELSEG_FUZZ_VERBOSE set they are printed, to see how far a seed gets (`fuzz_x seed`).
template <class F>
int expect_clean_errors(F&& read) {
  static const bool verbose = std::getenv("MODELSEG_FUZZ_VERBOSE") != nullptr;
  try {
    read();
  } catch (const InputError& e) {
    if (verbose) std::fprintf(stderr, "input error: %s\n", e.what());
  } catch (const ConfigError& e) {
    if (verbose) std::fprintf(stderr, "config error: %s\n", e.what());
  }
  return 0;
}

}  // namespace modelseg::fuzz
