#include "gaitlab/plugin/backend_support.hpp"

#include <algorithm>
#include <cmath>

namespace gaitlab {

ServoGains servo_gains(const JointModel& joint, const Params& backend_params, double timestep) {
  const double kp = backend_params.real("servo_kp");
  if (kp > 0) return {kp, backend_params.real("servo_kd")};
  ServoGains gains{joint.servo_kp, joint.servo_kd};
  // Derived gains are derived for this step by the rule robot_model.cpp's
  // derive_servo_gains applies at kServoReferenceStep (there, the same values): a longer
  // step lowers them, a shorter one lets the servo be stiffer.
  const ServoDerivation& d = joint.servo;
  const double omega = kServoStepBandwidth / timestep;
  if (d.kp_derived) {
    gains.kp = std::min(joint.max_torque / kServoSaturationBand, d.swing_inertia * omega * omega);
  }
  if (d.kd_derived) {
    gains.kd =
        std::min(2 * std::sqrt(gains.kp * d.stance_inertia),
                 std::max(0.0, kServoStepDamping * d.swing_inertia / timestep - joint.damping));
  }
  return gains;
}

bool servo_solved_with_step(const JointModel& joint, const Params& backend_params) {
  const std::string& mode = backend_params.text("servo");
  return mode == "implicit" ||
         (mode == "auto" && joint.servo.kp_derived && backend_params.real("servo_kp") <= 0);
}

ServoGains implicit_servo_gains(const JointModel& joint, const Params& backend_params,
                                double timestep) {
  ServoGains gains = servo_gains(joint, backend_params, timestep);
  if (backend_params.real("servo_kp") > 0) return gains;
  const ServoDerivation& d = joint.servo;
  if (d.kp_derived) {
    gains.kp =
        std::min(joint.max_torque / kServoSaturationBand, d.swing_inertia / (timestep * timestep));
  }
  if (d.kd_derived)
    gains.kd = 2 * std::sqrt(gains.kp * std::sqrt(d.swing_inertia * d.stance_inertia));
  return gains;
}

void FiniteDifferences::start(const BodyState& body, const Eigen::VectorXd& qd) {
  previous_ = body;
  previous_qd_ = qd;
  linear_.setZero();
  angular_.setZero();
  qdd_ = Eigen::VectorXd::Zero(qd.size());
}

void FiniteDifferences::update(const BodyState& body, const Eigen::VectorXd& qd, double dt) {
  linear_ = (body.linear_velocity - previous_.linear_velocity) / dt;
  angular_ = (body.angular_velocity - previous_.angular_velocity) / dt;
  qdd_ = (qd - previous_qd_) / dt;
  previous_ = body;
  previous_qd_ = qd;
}

void FiniteDifferences::fill(RobotState& state) const {
  state.body.linear_acceleration = linear_;
  state.body.angular_acceleration = angular_;
  state.qdd = qdd_;
}

void FootContactSum::add(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                         const Eigen::Vector3d& force) {
  const double pressing = force.dot(normal);
  const Eigen::Vector3d friction = force - pressing * normal;
  normal_force_ += pressing * normal;
  friction_force_ += friction;
  // One plane: normals within about 0.1 degree (a mesh's points on one triangle share theirs).
  auto plane = std::find_if(planes_.begin(), planes_.end(),
                            [&](const Plane& p) { return p.normal.dot(normal) > 1 - 1e-6; });
  if (plane == planes_.end()) plane = planes_.insert(planes_.end(), Plane{normal});
  plane->normal_load += pressing;
  plane->friction += friction;
  const double w = std::max(pressing, 1e-12);
  weighted_point_ += w * point;
  weighted_normal_ += w * normal;
  weight_ += w;
  ++count_;
}

void FootContactSum::clear() {
  count_ = 0;
  normal_force_.setZero();
  friction_force_.setZero();
  planes_.clear();
  weighted_point_.setZero();
  weighted_normal_.setZero();
  weight_ = 0;
}

Eigen::Vector3d FootContactSum::point() const {
  return weighted_point_ / weight_;
}

FootContact FootContactSum::finish(const Eigen::Vector3d& velocity_at_point) const {
  FootContact c;
  if (empty()) return c;
  c.in_contact = true;
  c.point = point();
  c.normal = weighted_normal_.normalized();
  c.normal_force = normal_force_;
  c.friction_force = friction_force_;
  for (const Plane& p : planes_) {
    c.normal_load += p.normal_load;
    c.friction_load += p.friction.norm();
  }
  c.slip_velocity = velocity_at_point - velocity_at_point.dot(c.normal) * c.normal;
  return c;
}

}  // namespace gaitlab
