#pragma once
// Progress of a benchmark run on stderr. On a terminal: one line redrawn in place, a bar with
// the scene count, the elapsed time and what runs now. Otherwise (a log, CI): one plain line
// per finished step, "bench: [3/24] dense_02 point-based ok 1.42 s (elapsed 0:35)".

#include <ostream>
#include <string>

namespace modelseg {

class Progress {
 public:
  /// `scenes` to go through; `terminal` chooses the redrawn bar.
  Progress(std::ostream& out, int scenes, bool terminal);
  /// A step of scene number `index` (0-based) starts.
  void start(int index, const std::string& scene, const std::string& step);
  /// The step finished (status "ok", "failed: ...", "resumed").
  void done(int index, const std::string& scene, const std::string& step, const std::string& status,
            double seconds);
  /// Every step of scene `index` is done.
  void scene_finished(int index);
  /// Ends the bar (a newline on a terminal).
  void finish();

  /// "m:ss" or "h:mm:ss".
  static std::string clock(double seconds);
  /// The bar line for a terminal, without control characters, `width` characters of bar.
  static std::string bar(int done, int total, double elapsed, const std::string& what, int width);

  /// Whether stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  std::ostream& out_;
  int scenes_;
  bool terminal_;
  double start_;
  int done_scenes_ = 0;
};

}  // namespace modelseg
