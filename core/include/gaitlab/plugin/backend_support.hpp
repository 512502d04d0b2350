// What every physics backend does the same way, so that "the same servo law and the same
// sensing in every engine" holds by construction: the step's and the servo's parameters,
// each joint's servo gains, accelerations by finite difference, and a foot's contact points
// summed into one FootContact. (The servo law and the actuator's limits, commanded_torque and
// speed_limited_torque, are in physics_backend.hpp.)
#pragma once

#include <Eigen/Core>
#include <vector>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"

namespace gaitlab {

inline constexpr ParamSpec kTimestepParam =
    real_param("timestep", "0.001", 1e-5, 0.05, "s", "physics step");
inline constexpr ParamSpec kServoKpParam =
    real_param("servo_kp", "0", 0.0, 1e5, "N m/rad",
               "position servo stiffness for every joint; 0: each joint's own "
               "(the robot file's, or derived from its actuator, see robot info)");
inline constexpr ParamSpec kServoKdParam =
    real_param("servo_kd", "0", 0.0, 1e4, "N m s/rad",
               "position servo damping for every joint (with servo_kp > 0)");
inline constexpr ParamSpec kServoModeParam =
    choice_param("servo", "auto", "auto|explicit|implicit",
                 "the position servo as a torque each step (explicit), or solved with the step "
                 "(implicit: stable at any stiffness, its derived gains bounded by accuracy); "
                 "auto: implicit where the gains are derived, explicit where they are given");

struct ServoGains {
  double kp = 0;  // N m/rad
  double kd = 0;  // N m s/rad
};
// The joint's servo gains at a physics step of `timestep` s: the backend's servo_kp and
// servo_kd when servo_kp > 0, else the joint's own: as the robot file gives them, or derived
// for this step (docs/robots.md, "Servo gains").
ServoGains servo_gains(const JointModel& joint, const Params& backend_params, double timestep);

// Whether a backend solves this joint's servo with the step (its `servo` param: implicit,
// or auto and the gains derived).
bool servo_solved_with_step(const JointModel& joint, const Params& backend_params);
// The gains of a servo solved with the step: servo_gains, but derived ones bounded by
// accuracy on the swing inertia (sqrt(kp / I_swing) h <= 1) instead of stability, and damped
// as far from critical in swing as in stance: kd = 2 sqrt(kp sqrt(I_swing I_stance))
// (docs/robots.md, "The implicit servo").
ServoGains implicit_servo_gains(const JointModel& joint, const Params& backend_params,
                                double timestep);

// Body and joint accelerations as the change of the velocities over the last step (what an
// IMU and a differentiated encoder rate would give).
class FiniteDifferences {
 public:
  // At build: the velocities the world starts with (accelerations zero).
  void start(const BodyState& body, const Eigen::VectorXd& qd);
  // After each step.
  void update(const BodyState& body, const Eigen::VectorXd& qd, double dt);
  // Writes the accelerations into the state's body and qdd.
  void fill(RobotState& state) const;
  // The joints' accelerations over the last step (rad/s^2), as fill writes them.
  const Eigen::VectorXd& joint_accelerations() const { return qdd_; }

 private:
  BodyState previous_;
  Eigen::VectorXd previous_qd_;
  Eigen::Vector3d linear_{0, 0, 0}, angular_{0, 0, 0};
  Eigen::VectorXd qdd_;
};

// One joint as a backend senses it: its angle and the torque it transmits.
struct JointReading {
  double q = 0;       // rad
  double torque = 0;  // N m
};
// What every backend's read() reports, filled alike: the time, the body with its
// accelerations by difference, each joint's angle and transmitted torque (`joint(j)`, a
// JointReading), and the feet as summed at the last step. The joint rates, which each
// engine keeps its own way, the backend writes into state.qd itself.
template <class ReadJoint>
void fill_sensed_state(RobotState& state, double time, const BodyState& body,
                       const FiniteDifferences& differences, const std::vector<FootContact>& feet,
                       ReadJoint joint) {
  state.time = time;
  state.body = body;
  differences.fill(state);
  for (Eigen::Index i = 0; i < state.q.size(); ++i) {
    const JointReading reading = joint(static_cast<std::size_t>(i));
    state.q[i] = reading.q;
    state.torque[i] = reading.torque;
  }
  for (std::size_t leg = 0; leg < feet.size(); ++leg) state.feet[leg] = feet[leg];
}

// A foot's contact points summed into one contact: each point's force split in its own
// frame into a normal and a friction part, the parts summed as vectors (their total is the
// net force of the ground on the foot) and as loads (FootContact::normal_load and
// friction_load), at the load-weighted point and normal. For the loads, points on one plane
// (one normal) are summed as vectors first: how a solver shares a foot's load among its
// points on one face is arbitrary (statically indeterminate), and friction pushing one point
// forward and another back is no friction of the foot. Planes of different normals (a sphere
// on two triangles of a mesh) are then summed as magnitudes, each in its own frame, which
// keeps the friction ratio a Coulomb ratio: split in one mean frame instead, a part of the
// steeper face's normal force counts as friction (a ratio of 3.6 was seen on the rough
// ripple walk in ODE); as vector sums, normal parts of different directions partly cancel.
class FootContactSum {
 public:
  // force: ground on foot, world; normal: unit, out of the ground.
  void add(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
           const Eigen::Vector3d& force);
  bool empty() const { return count_ == 0; }
  void clear();                   // for the next step (keeps its storage)
  Eigen::Vector3d point() const;  // where the foot touches; only when not empty
  // The summed contact, its slip velocity from the foot's velocity at point(); no contact
  // (normal +z) when empty.
  FootContact finish(const Eigen::Vector3d& velocity_at_point) const;

 private:
  struct Plane {
    Eigen::Vector3d normal;
    double normal_load = 0;
    Eigen::Vector3d friction{0, 0, 0};
  };
  int count_ = 0;
  Eigen::Vector3d normal_force_{0, 0, 0}, friction_force_{0, 0, 0};
  std::vector<Plane> planes_;
  Eigen::Vector3d weighted_point_{0, 0, 0};
  Eigen::Vector3d weighted_normal_{0, 0, 0};
  double weight_ = 0;
};

}  // namespace gaitlab
