#include "gaitlab/gait/periodic_gait.hpp"

#include <cmath>
#include <stdexcept>

namespace gaitlab {

PeriodicGait::PeriodicGait(const Params& params, std::map<std::string, double> default_offsets,
                           bool statically_stable)
    : cycle_time_(params.real("cycle_time")),
      duty_factor_(params.real("duty_factor")),
      shape_{params.real("step_height"), params.real("stride_length")},
      statically_stable_(statically_stable),
      default_offsets_(std::move(default_offsets)),
      override_offsets_(params.reals("offsets")) {}

void PeriodicGait::prepare(const RobotModel& robot) {
  offsets_.clear();
  if (!override_offsets_.empty()) {
    if (override_offsets_.size() != robot.leg_count()) {
      throw std::invalid_argument("offsets lists " + std::to_string(override_offsets_.size()) +
                                  " legs, the robot has " + std::to_string(robot.leg_count()));
    }
    offsets_ = override_offsets_;
    return;
  }
  for (const LegModel& leg : robot.legs()) {
    auto it = default_offsets_.find(leg.name);
    if (it == default_offsets_.end()) {
      throw std::invalid_argument("the pattern has no offset for leg '" + leg.name +
                                  "'; give params.offsets");
    }
    offsets_.push_back(it->second);
  }
}

void PeriodicGait::phases(double t, const RobotState* /*state*/, std::span<LegPhase> out) {
  const double swing_share = 1.0 - duty_factor_;
  for (std::size_t i = 0; i < out.size() && i < offsets_.size(); ++i) {
    double cycle = t / cycle_time_ - offsets_[i];
    cycle -= std::floor(cycle);
    if (cycle >= 1.0) cycle = 0.0;  // floor of a value just below an integer
    LegPhase& p = out[i];
    p.cycle = cycle;
    p.swing = cycle < swing_share;
    p.progress = p.swing ? cycle / swing_share : (cycle - swing_share) / duty_factor_;
    if (p.progress >= 1.0) p.progress = std::nextafter(1.0, 0.0);
  }
}

}  // namespace gaitlab
