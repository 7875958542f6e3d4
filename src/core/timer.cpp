#include "core/timer.hpp"

#include <cstdio>

#include <chrono>
#include <ctime>

namespace modelseg {

double wall_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

StageTimer::StageTimer() : wall0_(wall_seconds()), cpu0_(process_cpu_seconds()) {}

StageTiming StageTimer::lap(const std::string& stage) {
  const double w = wall_seconds(), c = process_cpu_seconds();
  StageTiming t{stage, w - wall0_, c - cpu0_};
  wall0_ = w;
  cpu0_ = c;
  return t;
}

std::string clock_text(double seconds) {
  const long s = seconds < 0 ? 0 : long(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace modelseg
