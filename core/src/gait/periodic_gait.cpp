#include "gaitlab/gait/periodic_gait.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitlab {
namespace {

std::string legs_a_side(const LegLayout& layout) {
  return std::to_string(layout.left.size()) + " left and " + std::to_string(layout.right.size()) +
         " right";
}

void require_sides(const LegLayout& layout, const char* gait) {
  if (!layout.centre.empty()) {
    throw std::invalid_argument(std::string(gait) +
                                " needs every leg on a side; a leg is mounted on the body's "
                                "centre line: give params.offsets");
  }
  if (layout.left.size() != layout.right.size()) {
    throw std::invalid_argument(std::string(gait) +
                                " needs as many legs on each side; this robot has " +
                                legs_a_side(layout) + ": give params.offsets");
  }
}

// Legs alternating along each side (front 0, next 1/2, ...), the right side in antiphase.
GaitPattern alternating(const RobotModel& robot, const LegLayout& layout) {
  GaitPattern p;
  p.offsets.assign(robot.leg_count(), 0.0);
  for (std::size_t k = 0; k < layout.left.size(); ++k) {
    p.offsets[layout.left[k]] = (k % 2) * 0.5;
    p.offsets[layout.right[k]] = ((k + 1) % 2) * 0.5;
  }
  return p;
}

}  // namespace

LegLayout leg_layout(const RobotModel& robot) {
  LegLayout layout;
  for (std::size_t i = 0; i < robot.leg_count(); ++i) {
    const double y = robot.leg(i).mount.y();
    (y > 1e-9 ? layout.left : y < -1e-9 ? layout.right : layout.centre).push_back(i);
  }
  const auto front_to_back = [&](std::size_t a, std::size_t b) {
    return robot.leg(a).mount.x() > robot.leg(b).mount.x();
  };
  std::stable_sort(layout.left.begin(), layout.left.end(), front_to_back);
  std::stable_sort(layout.right.begin(), layout.right.end(), front_to_back);
  return layout;
}

GaitPattern wave_pattern(const RobotModel& robot, const LegLayout& layout) {
  const std::size_t n = robot.leg_count();
  if (n < 4) {
    throw std::invalid_argument("gait.wave needs 4 or more legs; this robot has " +
                                std::to_string(n));
  }
  if (!layout.centre.empty()) {
    throw std::invalid_argument(
        "gait.wave needs every leg on a side; a leg is mounted on the body's centre line: give "
        "params.offsets");
  }
  GaitPattern p;
  p.offsets.assign(n, 0.0);
  std::size_t k = 0;
  for (const auto* side : {&layout.left, &layout.right}) {
    for (auto it = side->rbegin(); it != side->rend(); ++it) {
      p.offsets[*it] = static_cast<double>(k++) / static_cast<double>(n);
    }
  }
  p.statically_stable = n >= 6;
  return p;
}

GaitPattern ripple_pattern(const RobotModel& robot, const LegLayout& layout) {
  require_sides(layout, "gait.ripple");
  const std::size_t side = layout.left.size();
  if (side < 3) {
    throw std::invalid_argument("gait.ripple needs 3 or more legs a side; this robot has " +
                                legs_a_side(layout) + ": try gait.wave or gait.trot");
  }
  GaitPattern p;
  p.offsets.assign(robot.leg_count(), 0.0);
  // In sixths on the hexapod (2 side): whole numerators keep the offsets exact.
  const std::size_t whole = 2 * side;
  for (std::size_t k = 0; k < side; ++k) {
    const std::size_t left = 2 * (side - 1 - k);  // rear first
    const std::size_t right = (left + side) % whole;
    p.offsets[layout.left[k]] = static_cast<double>(left) / static_cast<double>(whole);
    p.offsets[layout.right[k]] = static_cast<double>(right) / static_cast<double>(whole);
  }
  p.statically_stable = true;
  return p;
}

GaitPattern tripod_pattern(const RobotModel& robot, const LegLayout& layout) {
  require_sides(layout, "gait.tripod");
  if (layout.left.size() != 3) {
    throw std::invalid_argument("gait.tripod needs three legs a side; this robot has " +
                                legs_a_side(layout) + ": try gait.trot");
  }
  GaitPattern p = alternating(robot, layout);
  p.statically_stable = true;
  return p;
}

GaitPattern trot_pattern(const RobotModel& robot, const LegLayout& layout) {
  require_sides(layout, "gait.trot");
  if (layout.left.size() < 2) {
    throw std::invalid_argument("gait.trot needs 2 or more legs a side; this robot has " +
                                legs_a_side(layout));
  }
  return alternating(robot, layout);  // two feet on a line: not statically stable
}

PeriodicGait::PeriodicGait(const Params& params, PatternRule pattern)
    : cycle_time_(params.real("cycle_time")),
      duty_factor_(params.real("duty_factor")),
      shape_{params.real("step_height"), params.real("stride_length")},
      pattern_(std::move(pattern)),
      override_offsets_(params.reals("offsets")) {}

void PeriodicGait::prepare(const RobotModel& robot) {
  offsets_.clear();
  if (!override_offsets_.empty()) {
    if (override_offsets_.size() != robot.leg_count()) {
      throw std::invalid_argument("offsets lists " + std::to_string(override_offsets_.size()) +
                                  " legs, the robot has " + std::to_string(robot.leg_count()));
    }
    offsets_ = override_offsets_;
    // The plugin's claim stands with offsets of the user's choosing (where its pattern fits
    // the robot at all): plugin_test_kit's contract check is what tells a false claim.
    try {
      statically_stable_ = pattern_(robot, leg_layout(robot)).statically_stable;
    } catch (const std::invalid_argument&) {
      statically_stable_ = false;
    }
    return;
  }
  const GaitPattern p = pattern_(robot, leg_layout(robot));
  offsets_ = p.offsets;
  statically_stable_ = p.statically_stable;
}

void PeriodicGait::phases(double t, OptionalRef<const RobotState> /*measured*/,
                          std::span<LegPhase> out) {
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
