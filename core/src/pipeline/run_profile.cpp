#include "gaitlab/pipeline/run_profile.hpp"

#include <cstdio>

namespace gaitlab {

const StageTiming* RunProfile::find(std::string_view stage) const {
  for (const StageTiming& s : stages) {
    if (s.stage == stage) return &s;
  }
  return nullptr;
}

double RunProfile::loop_seconds_of(std::string_view prefix) const {
  double total = 0;
  for (const StageTiming& s : stages) {
    if (s.in_loop && s.stage.starts_with(prefix)) total += s.seconds;
  }
  return total;
}

std::string RunProfile::table() const {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-40s %9s %10s %12s %8s\n", "stage", "calls", "total s",
                "us per step", "of loop");
  out += line;
  const double per_step = steps > 0 ? 1e6 / static_cast<double>(steps) : 0.0;
  for (const StageTiming& s : stages) {
    if (s.in_loop) {
      std::snprintf(line, sizeof line, "%-40s %9zu %10.4f %12.3f %7.1f%%\n", s.stage.c_str(),
                    s.calls, s.seconds, s.seconds * per_step,
                    loop_seconds > 0 ? 100 * s.seconds / loop_seconds : 0.0);
    } else {
      std::snprintf(line, sizeof line, "%-40s %9zu %10.4f %12s %8s\n", s.stage.c_str(), s.calls,
                    s.seconds, "", "");
    }
    out += line;
  }
  const double untimed = loop_untimed_seconds();
  std::snprintf(line, sizeof line, "%-40s %9s %10.4f %12.3f %7.1f%%\n", "loop, untimed", "",
                untimed, untimed * per_step, loop_seconds > 0 ? 100 * untimed / loop_seconds : 0.0);
  out += line;
  std::snprintf(line, sizeof line, "%-40s %9zu %10.4f %12.3f\n", "step loop", steps, loop_seconds,
                loop_seconds * per_step);
  out += line;
  return out;
}

}  // namespace gaitlab
