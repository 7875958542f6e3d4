#include "report/run_info.hpp"
#include "dataset/dataset.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <thread>
#include <vector>

#include "core/io.hpp"
#include "core/process.hpp"

namespace modelseg {
namespace fs = std::filesystem;

namespace {
/// Output of a shell command without its trailing newline (stderr discarded), "" when it fails.
std::string command_output(const std::string& command) {
  CommandResult r = run_command(command);
  if (r.exit_code != 0) return "";
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == '\r')) r.output.pop_back();
  return r.output;
}
}  // namespace

std::string git_commit(const fs::path& source_dir) {
  if (const char* env = std::getenv("MODELSEG_GIT_COMMIT"); env && *env) return env;
  const std::string git = "git -C " + shell_quote(source_dir.string()) + " ";
  const std::string head = command_output(git + "rev-parse HEAD");
  if (head.empty()) return "unknown";
  const std::string dirty = command_output(git + "status --porcelain --untracked-files=no");
  return dirty.empty() ? head : head + "-dirty";
}

std::string hostname() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

int cpu_cores() { return int(std::max(1u, std::thread::hardware_concurrency())); }

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(colon + 1);
    const std::size_t first = name.find_first_not_of(" \t");
    return first == std::string::npos ? "" : name.substr(first);
  }
  return "";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string dataset_checksum(const fs::path& root) {
  std::vector<std::string> problems;
  const std::vector<std::string> files = dataset_files(root, problems);
  throw_dataset_problems(root, problems);
  std::string lines;
  for (const auto& f : files) lines += f + " " + sha256_file(root / f) + "\n";
  return sha256_text(lines);
}

}  // namespace modelseg
