// controller.joint_servo: the chapter's "forward dynamics mode": the joints follow the
// motion profile (angle and rate) through the physics backend's position servo, and the
// joint sensors record the torque it took. Counts the joint targets that lie outside their
// joint's limits (the backend's servo holds the limit instead): `outside_limits`.
#include "gaitlab/plugin/export.hpp"

namespace {

class JointServo : public gaitlab::Controller {
 public:
  explicit JointServo(const gaitlab::Params& p) : feed_rate_(p.boolean("feed_rate")) {}

  void prepare(const gaitlab::RobotModel& robot) override { robot_ = &robot; }
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::PositionServo;

  void compute(const gaitlab::RobotState&, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    out.mode = gaitlab::JointCommand::Mode::PositionServo;
    out.target_position = desired.q;
    for (Eigen::Index j = 0; j < desired.q.size(); ++j) {
      const gaitlab::JointModel& joint = robot_->joint(static_cast<std::size_t>(j));
      if (desired.q[j] < joint.lower || desired.q[j] > joint.upper) ++outside_limits_;
    }
    if (feed_rate_) {
      out.target_velocity = desired.qd;
    } else {
      out.target_velocity.setZero(desired.q.size());
    }
    ++commands_;
  }

  gaitlab::SummarySection summary() const override {
    return {
        {"commands", commands_}, {"feed_rate", feed_rate_}, {"outside_limits", outside_limits_}};
  }

 private:
  bool feed_rate_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::int64_t commands_ = 0;
  std::int64_t outside_limits_ = 0;  // joint targets beyond their limits, over all commands
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::bool_param("feed_rate", "true",
                        "send the planned joint rate with the angle (the servo's D term)"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, JointServo, "controller.joint_servo", "1.0.0",
               "joint servo: the joints follow the motion profile through the backend's servo",
               kParams)
