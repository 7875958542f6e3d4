#include "report/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "core/timer.hpp"

namespace modelseg {

Progress::Progress(std::ostream& out, int scenes, bool terminal)
    : out_(out), scenes_(scenes), terminal_(terminal), start_(wall_seconds()) {}

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string Progress::clock(double seconds) { return clock_text(seconds); }

std::string Progress::bar(int done, int total, double elapsed, const std::string& what, int width) {
  const int filled = total > 0 ? int((long long)width * done / total) : width;
  std::string s = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
                  std::to_string(done) + "/" + std::to_string(total) + " scenes  " + clock(elapsed) +
                  " elapsed";
  if (!what.empty()) s += "  " + what;
  return s;
}

void Progress::start(int index, const std::string& scene, const std::string& step) {
  done_scenes_ = index;
  if (terminal_) {
    out_ << "\r" << bar(done_scenes_, scenes_, wall_seconds() - start_, scene + " " + step, 30) << "\x1b[K"
         << std::flush;
  }
}

void Progress::done(int index, const std::string& scene, const std::string& step, const std::string& status,
                    double seconds) {
  if (terminal_) {
    if (status != "ok" && status != "resumed")  // keep failures visible above the bar
      out_ << "\r\x1b[K" << scene << " " << step << ": " << status << "\n";
    out_ << "\r" << bar(done_scenes_, scenes_, wall_seconds() - start_, scene + " " + step, 30) << "\x1b[K"
         << std::flush;
    return;
  }
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.2f s", seconds);
  out_ << "bench: [" << index + 1 << "/" << scenes_ << "] " << scene << " " << step << " " << status << " "
       << secs << " (elapsed " << clock(wall_seconds() - start_) << ")\n"
       << std::flush;
}

void Progress::scene_finished(int index) {
  done_scenes_ = index + 1;
  if (terminal_)
    out_ << "\r" << bar(done_scenes_, scenes_, wall_seconds() - start_, "", 30) << "\x1b[K" << std::flush;
}

void Progress::finish() {
  if (terminal_)
    out_ << "\r" << bar(scenes_, scenes_, wall_seconds() - start_, "", 30) << "\x1b[K\n" << std::flush;
}

}  // namespace modelseg
