#include "gaitlab/pipeline/recorded_channels.hpp"

#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab {

CoreChannelRecorder::CoreChannelRecorder(const RobotModel& robot, bool sensed, TimeSeries& series)
    : sensed_(sensed) {
  for (const LegModel& leg : robot.legs()) leg_joints_.push_back(leg.joint_count());
  const std::vector<ChannelSpec> specs = core_channels(robot, sensed);
  first_ = series.declare(specs.front().name, specs.front().unit);
  for (std::size_t i = 1; i < specs.size(); ++i) series.declare(specs[i].name, specs[i].unit);
}

// The order of core_channels, value by value.
void CoreChannelRecorder::record(TimeSeries& s, const RobotState& state,
                                 const MotionPlan& plan) const {
  int c = first_;
  const auto put = [&](double value) { s.set(c++, value); };
  put(state.time);
  for (int i = 0; i < 3; ++i) put(state.body.position[i]);
  if (sensed_) {
    const Eigen::Vector3d rpy = matrix_to_rpy(state.body.orientation.toRotationMatrix());
    // Rates about the body's own axes, as a gyro measures them.
    const Eigen::Vector3d rates = state.body.orientation.conjugate() * state.body.angular_velocity;
    for (int i = 0; i < 3; ++i) put(rpy[i]);
    for (int i = 0; i < 3; ++i) put(state.body.linear_velocity[i]);
    for (int i = 0; i < 3; ++i) put(rates[i]);
  }
  Eigen::Index joint = 0;
  for (std::size_t leg = 0; leg < plan.phases.size(); ++leg) {
    put(plan.phases[leg].swing ? 1.0 : 0.0);
    for (int k = 0; k < leg_joints_[leg]; ++k, ++joint) {
      put(plan.targets.q[joint]);
      if (sensed_) {
        put(state.q[joint]);
        put(state.qd[joint]);
        put(state.torque[joint]);
      }
    }
    if (sensed_) {
      const FootContact& f = state.feet[leg];
      put(f.in_contact ? 1.0 : 0.0);
      put(f.normal_load);
      put(f.friction_load);
      put(f.slip_velocity.norm());
      for (int i = 0; i < 3; ++i) put(f.friction_force[i]);
    }
  }
  s.commit_row();
}

}  // namespace gaitlab
