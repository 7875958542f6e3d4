#pragma once
// Wall and CPU time of a stage. CPU time is the process's (all threads), so with OpenMP
// cpu_s can exceed wall_s.

#include <string>
#include <vector>

namespace modelseg {

struct StageTiming {
  std::string stage;
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

class StageTimer {
 public:
  StageTimer();
  /// Seconds since construction or the last lap.
  StageTiming lap(const std::string& stage);

 private:
  double wall0_, cpu0_;
};

double wall_seconds();
double process_cpu_seconds();

/// A duration as a clock reads it: "m:ss", or "h:mm:ss" from an hour on (rounded to seconds).
std::string clock_text(double seconds);

}  // namespace modelseg
