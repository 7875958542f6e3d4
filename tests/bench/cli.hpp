#pragma once
// Runs the modelseg CLI that ctest names in $MODELSEG_BINARY, for the end-to-end tests.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace modelseg::test {

struct CliResult {
  int code = -1;       ///< exit code (-1: did not exit normally)
  std::string output;  ///< stdout and stderr
};

/// Whether the CLI is there (a test binary run by hand has no MODELSEG_BINARY).
inline bool have_cli() {
  const char* bin = std::getenv("MODELSEG_BINARY");
  return bin && *bin;
}

/// Runs `modelseg ARGS` (ARGS as a shell would split them) and collects its output.
inline CliResult run_cli(const std::string& args) {
  CliResult r;
  FILE* p = ::popen((std::string(std::getenv("MODELSEG_BINARY")) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace modelseg::test
