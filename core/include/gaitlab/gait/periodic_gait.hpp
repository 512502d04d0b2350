// A cyclic, periodic gait with a phase offset per leg and one duty factor: the shape the
// chapter's wave and ripple gaits (and the tripod and trot) share. Patterns are defined on
// where the legs are, never on their names, so one pattern drives any robot it fits.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/params.hpp"

namespace gaitlab {

// The legs by where they are mounted: the left side (mount y > 0) and the right (y < 0),
// each front to back (by the mount's x). Indices into RobotModel::legs().
struct LegLayout {
  std::vector<std::size_t> left, right;
  std::vector<std::size_t> centre;  // mounts on the body's centre line: no side
};
LegLayout leg_layout(const RobotModel& robot);

// A pattern's offsets (cycles, [0, 1), in the robot's leg order) and whether it keeps the
// robot statically stable. Throws std::invalid_argument saying why it cannot drive a robot.
struct GaitPattern {
  std::vector<double> offsets;
  bool statically_stable = false;
};
using PatternRule = std::function<GaitPattern(const RobotModel&, const LegLayout&)>;

// The built-in patterns.
//  wave:   one leg at a time, each side rear to front, the left side first (N >= 4: the
//          crawl of a quadruped); statically stable from six legs on (a crawl that does not
//          sway its body has its centre of mass on the support triangle's edge).
//  ripple: each side a wave of its legs, the right side half a cycle behind (>= 3 a side).
//  tripod: legs alternate along each side, the sides in antiphase (exactly 3 a side).
//  trot:   the same alternation for any robot with equal sides (diagonal pairs on four legs).
GaitPattern wave_pattern(const RobotModel& robot, const LegLayout& layout);
GaitPattern ripple_pattern(const RobotModel& robot, const LegLayout& layout);
GaitPattern tripod_pattern(const RobotModel& robot, const LegLayout& layout);
GaitPattern trot_pattern(const RobotModel& robot, const LegLayout& layout);

class PeriodicGait : public Gait {
 public:
  // Params used: cycle_time, duty_factor, step_height, stride_length, offsets (a list in the
  // robot's leg order that replaces the pattern's when non-empty).
  PeriodicGait(const Params& params, PatternRule pattern);

  void prepare(const RobotModel& robot) override;
  double cycle_time() const override { return cycle_time_; }
  double duty_factor() const override { return duty_factor_; }
  StepShape step_shape() const override { return shape_; }
  bool statically_stable() const override { return statically_stable_; }
  void phases(double t, OptionalRef<const RobotState> measured, std::span<LegPhase> out) override;

  const std::vector<double>& offsets() const { return offsets_; }  // after prepare()

 private:
  double cycle_time_;
  double duty_factor_;
  StepShape shape_;
  PatternRule pattern_;
  bool statically_stable_ = false;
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
