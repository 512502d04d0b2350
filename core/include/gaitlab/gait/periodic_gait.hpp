// A cyclic, periodic gait with a phase offset per leg and one duty factor: the shape the
// chapter's wave and ripple gaits (and the tripod) share. Plugins give the default pattern.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/params.hpp"

namespace gaitlab {

class PeriodicGait : public Gait {
 public:
  // `default_offsets`: leg name -> offset in cycles, [0, 1). Params used: cycle_time,
  // duty_factor, step_height, stride_length, offsets (a list in the robot's leg order that
  // replaces the defaults when non-empty).
  PeriodicGait(const Params& params, std::map<std::string, double> default_offsets,
               bool statically_stable);

  void prepare(const RobotModel& robot) override;
  double cycle_time() const override { return cycle_time_; }
  double duty_factor() const override { return duty_factor_; }
  StepShape step_shape() const override { return shape_; }
  bool statically_stable() const override { return statically_stable_; }
  void phases(double t, const RobotState* state, std::span<LegPhase> out) override;

  const std::vector<double>& offsets() const { return offsets_; }  // after prepare()

 private:
  double cycle_time_;
  double duty_factor_;
  StepShape shape_;
  bool statically_stable_;
  std::map<std::string, double> default_offsets_;
  std::vector<double> override_offsets_;
  std::vector<double> offsets_;
};

// The four parameters every periodic gait plugin declares, with a pattern's defaults, and
// the offsets override. Use inside a plugin's ParamSpec array.
#define GAITLAB_PERIODIC_GAIT_PARAMS(CYCLE, DUTY, HEIGHT, STRIDE)                             \
  ::gaitlab::real_param("cycle_time", CYCLE, 0.05, 100.0, "s", "duration of one gait cycle"), \
      ::gaitlab::real_param("duty_factor", DUTY, 0.05, 0.999, "",                             \
                            "share of the cycle each leg is on the ground"),                  \
      ::gaitlab::real_param("step_height", HEIGHT, 0.0, 1.0, "m", "swing foot clearance"),    \
      ::gaitlab::real_param("stride_length", STRIDE, 0.0, 2.0, "m",                           \
                            "foot travel relative to the body per cycle"),                    \
      ::gaitlab::real_list_param("offsets", "[]", 0.0, 0.999999, "cycles",                    \
                                 "per-leg phase offsets in the robot file's leg order; "      \
                                 "empty for the pattern's own")

}  // namespace gaitlab
