// modelseg: benchmark harness for model-based segmentation of 3D point clouds.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include <pcl/console/print.h>
#include <unistd.h>

#include "apps/command.hpp"
#include "core/config.hpp"
#include "core/error.hpp"

namespace modelseg {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

bool register_command(Command command) {
  registry().push_back(std::move(command));
  return true;
}

namespace {
/// An error message with every line cut to a readable length (a 50 MB path stays short).
std::string cut_lines(const std::string& message) {
  std::istringstream in(message);
  std::string line, out;
  while (std::getline(in, line)) out += (out.empty() ? "" : "\n") + quote_cut(line, 1000);
  return out;
}

/// OpenMP threads that wait passively. GNU OpenMP's default lets a waiting thread spin for a
/// while after every parallel region; the harness runs thousands of short regions per scene,
/// so on two cores the spinning took a third of the process's CPU time and, beside other work
/// (another shard, a build), slowed it down: a bench run of two scenes took 1.4-2x the wall
/// time of passive waiting (docs/performance.md). libgomp reads OMP_WAIT_POLICY once, when it
/// is loaded, before main, and has no call to change it; so unless the user chose a policy,
/// the program sets it and runs itself again (once: the variable is then set). A wrapper that
/// runs the program inside another (valgrind) sets the variable itself (scripts/memcheck.sh), or
/// the second process would run outside it.
void wait_passively(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::execv("/proc/self/exe", argv);  // returns only when it fails: then run as we are
}
}  // namespace
}  // namespace modelseg

int main(int argc, char** argv) {
  using namespace modelseg;
  wait_passively(argv);
  // PCL prints warnings of its own (SHOT's NaN normals, PCD readers) between the progress lines;
  // the project reports what matters in its own words, so PCL's console stays at errors.
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  CLI::App app{
      "modelseg: benchmark harness for model-based segmentation of point clouds\n"
      "(Explaining Point Cloud Segments in Terms of Object Models)"};
  app.set_version_flag("--version", std::string(MODELSEG_VERSION));
  app.require_subcommand(1);
  auto commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  for (auto& c : commands) c.setup(*app.add_subcommand(c.name, c.help));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ExitCode& e) {
    if (*e.what()) std::cerr << "modelseg: " << cut_lines(e.what()) << "\n";
    return e.code;
  } catch (const InputError& e) {
    std::cerr << "modelseg: error: " << cut_lines(e.what()) << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (missing, too long, no permission): bad input, named by path1.
    std::cerr << "modelseg: error: " << cut_lines(e.what()) << "\n";
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "modelseg: config error: " << cut_lines(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "modelseg: error: " << cut_lines(e.what()) << "\n";
    return 1;
  }
  return 0;
}
