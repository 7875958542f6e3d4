// figure6.png through scripts/plot_figure6.py: see figure6_plot.hpp.
#include "report/figure6_plot.hpp"

#include <stdexcept>

#include "core/io.hpp"
#include "core/process.hpp"
#include "core/source_dir.hpp"

namespace modelseg {
namespace fs = std::filesystem;

std::string plot_figure6(const fs::path& csv, const fs::path& png) {
  const fs::path script = fs::path(source_dir()) / "scripts" / "plot_figure6.py";
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (!fs::exists(script)) return script.string() + " not found";
  std::string error;
  try {
    write_file_atomic(png, [&](const fs::path& tmp) {
      const CommandResult r = run_command(python + " " + shell_quote(script.string()) + " " +
                                              shell_quote(csv.string()) + " " + shell_quote(tmp.string()),
                                          true);
      if (r.exit_code != 0 || !fs::exists(tmp))
        throw std::runtime_error(python + " " + script.filename().string() +
                                 " failed (is python3-matplotlib installed?): " + r.output);
    });
  } catch (const std::exception& e) {
    error = e.what();
  }
  return error;
}

}  // namespace modelseg
