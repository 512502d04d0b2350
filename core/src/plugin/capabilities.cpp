#include "gaitlab/plugin/physics_backend.hpp"

namespace gaitlab {

std::vector<std::string> capability_names(std::uint32_t capabilities) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kCapHeightfield, "heightfield"},
      {kCapTorqueMode, "torque_mode"},
      {kCapPositionServo, "position_servo"},
      {kCapContactForceSplit, "contact_force_split"},
      {kCapJointTorqueSensing, "joint_torque_sensing"},
      {kCapFixedBase, "fixed_base"},
      {kCapFrictionBound, "friction_bound"},
      {kCapSpeedLimit, "speed_limit"},
  };
  std::vector<std::string> names;
  for (const auto& [bit, name] : kNames) {
    if ((capabilities & bit) != 0) names.emplace_back(name);
  }
  return names;
}

}  // namespace gaitlab
