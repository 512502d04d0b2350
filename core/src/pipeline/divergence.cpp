#include "gaitlab/pipeline/divergence.hpp"

#include <cmath>
#include <string_view>

#include "gaitlab/common/format.hpp"

namespace gaitlab {
namespace {

bool bad(double v, double limit) {
  return !std::isfinite(v) || std::abs(v) > limit;
}

// `name` and `what` together name the vector ("L1" " foot normal force"), joined only when
// it fails: this runs at every step.
std::optional<std::string> check(std::string_view name, std::string_view what,
                                 const Eigen::Vector3d& v, double limit) {
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (bad(v[i], limit)) {
      return std::string(name).append(what) + "." + kAxes[i] + " = " + format_number(v[i]);
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> find_divergence(const RobotModel& robot, const RobotState& state,
                                           const DivergenceLimits& limits) {
  if (auto d = check("body position", "", state.body.position, limits.position)) return d;
  if (!state.body.orientation.coeffs().allFinite()) return std::string("body orientation = nan");
  if (auto d = check("body velocity", "", state.body.linear_velocity, limits.linear_velocity)) {
    return d;
  }
  if (auto d = check("body angular velocity", "", state.body.angular_velocity,
                     limits.angular_velocity)) {
    return d;
  }
  for (Eigen::Index j = 0; j < state.q.size(); ++j) {
    const auto joint = [&] { return "joint " + robot.joint(static_cast<std::size_t>(j)).name; };
    if (bad(state.q[j], 1e6)) return joint() + " angle = " + format_number(state.q[j]);
    if (bad(state.qd[j], limits.joint_rate)) {
      return joint() + " rate = " + format_number(state.qd[j]);
    }
    if (bad(state.torque[j], limits.torque)) {
      return joint() + " torque = " + format_number(state.torque[j]);
    }
  }
  for (std::size_t f = 0; f < state.feet.size(); ++f) {
    const std::string& leg = robot.leg(f).name;
    if (auto d = check(leg, " foot normal force", state.feet[f].normal_force, limits.force)) {
      return d;
    }
    if (auto d = check(leg, " foot friction force", state.feet[f].friction_force, limits.force)) {
      return d;
    }
  }
  return std::nullopt;
}

}  // namespace gaitlab
