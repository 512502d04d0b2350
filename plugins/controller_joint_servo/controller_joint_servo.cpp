// controller.joint_servo: the chapter's "forward dynamics mode": the joints follow the
// motion profile (angle and rate) through the physics backend's position servo, and the
// joint sensors record the torque it took. Counts the joint targets that lie outside their
// joint's limits (the backend's servo holds the limit instead): `outside_limits`.
//
// The torque the plan expects a joint to carry (its leg's weight, and a foot down's share of
// the robot's) is fed forward to the servo where gaitlab derived the servo's gains (`feed_load:
// auto`): gains held to what the step integrates and to the peak torque at 0.1 rad cannot hold
// a stance by stiffness alone (it gives by load / kp). Gains a robot file gives, the chapter's,
// hold it by stiffness as the chapter has them. `on` feeds every joint, `off` none
// (docs/walking.md, "Planned loads").
#include "gaitlab/plugin/export.hpp"

namespace {

class JointServo : public gaitlab::Controller {
 public:
  explicit JointServo(const gaitlab::Params& p)
      : feed_rate_(p.boolean("feed_rate")), feed_load_(p.text("feed_load")) {}

  void prepare(const gaitlab::RobotModel& robot) override {
    robot_ = &robot;
    fed_.assign(robot.joint_count(), false);
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      fed_[j] = feed_load_ == "on" || (feed_load_ == "auto" && robot.joint(j).servo.kp_derived);
    }
  }
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::PositionServo;

  void compute(const gaitlab::RobotState&, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    out.mode = gaitlab::JointCommand::Mode::PositionServo;
    out.target_position = desired.q;
    out.feed_forward.setZero(desired.q.size());
    for (Eigen::Index j = 0; j < desired.q.size(); ++j) {
      const gaitlab::JointModel& joint = robot_->joint(static_cast<std::size_t>(j));
      if (desired.q[j] < joint.lower || desired.q[j] > joint.upper) ++outside_limits_;
      if (fed_[static_cast<std::size_t>(j)] && desired.tau.size() > j)
        out.feed_forward[j] = desired.tau[j];
    }
    if (feed_rate_) {
      out.target_velocity = desired.qd;
    } else {
      out.target_velocity.setZero(desired.q.size());
    }
    ++commands_;
  }

  gaitlab::SummarySection summary() const override {
    std::int64_t fed = 0;
    for (bool f : fed_) fed += f ? 1 : 0;
    return {{"commands", commands_},
            {"feed_rate", feed_rate_},
            {"load_fed_joints", fed},
            {"outside_limits", outside_limits_}};
  }

 private:
  bool feed_rate_;
  std::string feed_load_;  // auto, on or off
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<bool> fed_;  // per joint: its planned torque is fed forward
  std::int64_t commands_ = 0;
  std::int64_t outside_limits_ = 0;  // joint targets beyond their limits, over all commands
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::bool_param("feed_rate", "true",
                        "send the planned joint rate with the angle (the servo's D term)"),
    gaitlab::choice_param("feed_load", "auto", "auto|on|off",
                          "add the torque the plan expects each joint to carry (its leg's weight "
                          "and its foot's share of the robot's) to the servo's; auto: on the "
                          "joints whose servo gains are derived, not those the robot file gives"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, JointServo, "controller.joint_servo", "1.0.0",
               "joint servo: the joints follow the motion profile through the backend's servo",
               kParams)
