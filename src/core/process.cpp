// Running another program through the shell: see process.hpp.
#include "core/process.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace modelseg {

CommandResult run_command(const std::string& command, bool merge_stderr) {
  CommandResult r;
  FILE* p = ::popen((command + (merge_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!p) return r;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) r.output += buf.data();
  const int status = ::pclose(p);
  r.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string shell_quote(const std::string& text) {
  std::string s = "'";
  for (char c : text) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

}  // namespace modelseg
