// controller.computed_torque: the chapter's "inverse dynamics mode" (eq. 49-51):
//   tau = M(q) (qdd_d - Kd e' - Kp e) + H(q, qd) + G(q)  [- J^T F_measured],  e = q - q_d,
// per leg with the robot's leg model (body held fixed), gravity taken along the measured
// body attitude. Torques are clamped to each actuator's limit and every clamping is counted.
//
// Defaults: Kp = 40000 1/s^2 and Kd = 400 1/s (omega_n = 200 rad/s, critically damped),
// which needs the controller at 1 kHz (task.control_rate); at 200 Hz the loop is unstable.
// The gains are accelerations per radian, so they carry over between robots: M scales them
// into each robot's torques.
// The measured-force term (contact_forces) is off by default: the torque it adds changes
// the very force it feeds back, a loop of gain near one. Measured on configs/default.yaml
// with ODE: 3787 clampings and 0.045 rad of yaw excursion with it, 3 and 0.002 rad without.
#include <Eigen/Geometry>
#include <cmath>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

class ComputedTorque : public gaitlab::Controller {
 public:
  explicit ComputedTorque(const gaitlab::Params& p)
      : kp_(p.real("kp")), kd_(p.real("kd")), contact_forces_(p.boolean("contact_forces")) {}

  void prepare(const gaitlab::RobotModel& robot) override {
    robot_ = &robot;
    clamped_.assign(robot.joint_count(), 0);
  }
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::Torque;

  void compute(const gaitlab::RobotState& measured, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    out.mode = gaitlab::JointCommand::Mode::Torque;
    out.torque.resize(static_cast<Eigen::Index>(robot_->joint_count()));
    const Eigen::Matrix3d body_to_world = measured.body.orientation.toRotationMatrix();
    ++commands_;
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      const gaitlab::LegModel& model = robot_->leg(leg);
      const Eigen::Index first = model.first_joint;
      const int n = model.joint_count();
      const gaitlab::LegVector q = measured.q.segment(first, n), qd = measured.qd.segment(first, n);
      const gaitlab::LegVector e = q - desired.q.segment(first, n);
      const gaitlab::LegVector e_rate = qd - desired.qd.segment(first, n);
      const gaitlab::LegVector acceleration =
          desired.qdd.segment(first, n) - kd_ * e_rate - kp_ * e;
      const Eigen::Vector3d gravity =
          gaitlab::gravity_in_leg_frame(model, body_to_world, {0, 0, -gaitlab::kStandardGravity});
      // The ground's force on the foot, in the leg frame.
      Eigen::Vector3d force = Eigen::Vector3d::Zero();
      const gaitlab::FootContact& foot = measured.feet[leg];
      if (contact_forces_ && foot.in_contact) {
        force = (body_to_world * gaitlab::leg_rotation(model)).transpose() *
                (foot.normal_force + foot.friction_force);
      }
      const gaitlab::LegVector tau =
          gaitlab::inverse_dynamics(model, q, qd, acceleration, gravity, force);
      for (int j = 0; j < n; ++j) {
        const double limit = model.joints[static_cast<std::size_t>(j)].max_torque;
        double t = tau[j];
        if (limit > 0 && std::abs(t) > limit) {
          t = std::copysign(limit, t);
          ++clamped_[static_cast<std::size_t>(first + j)];
        }
        out.torque[first + j] = t;
      }
    }
  }

  gaitlab::SummarySection summary() const override {
    gaitlab::SummarySection s;
    std::int64_t total = 0;
    for (std::size_t i = 0; i < clamped_.size(); ++i) {
      s["clamped." + robot_->joint(i).name] = clamped_[i];
      total += clamped_[i];
    }
    s["clamped_total"] = total;
    s["commands"] = commands_;
    s["clamped_share"] =
        commands_ > 0 ? static_cast<double>(total) /
                            (static_cast<double>(commands_) * static_cast<double>(clamped_.size()))
                      : 0.0;
    return s;
  }

 private:
  double kp_, kd_;
  bool contact_forces_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<std::int64_t> clamped_;
  std::int64_t commands_ = 0;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("kp", "40000", 0.0, 1e8, "1/s^2",
                        "position gain Kp (an acceleration per radian of error)"),
    gaitlab::real_param("kd", "400", 0.0, 1e6, "1/s", "rate gain Kd"),
    gaitlab::bool_param("contact_forces", "false",
                        "subtract J^T F with the measured contact force on each foot"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, ComputedTorque, "controller.computed_torque",
               "1.0.0", "computed torque: M (qdd_d - Kd e' - Kp e) + H + G - J^T F (eq. 49-51)",
               kParams)
