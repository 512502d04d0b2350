// The mutable state of a robot at one instant, sized from its RobotModel: what a physics
// backend senses, and what planners, controllers and analysers read.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

struct FootContact {
  bool in_contact = false;
  Eigen::Vector3d point{0, 0, 0};           // m, world
  Eigen::Vector3d normal{0, 0, 1};          // unit, world, pointing out of the ground
  Eigen::Vector3d normal_force{0, 0, 0};    // N, world, ground on foot, along the normal
  Eigen::Vector3d friction_force{0, 0, 0};  // N, world, ground on foot, tangential
  Eigen::Vector3d slip_velocity{0, 0, 0};   // m/s, world, foot's tangential velocity
  // Where a foot touches at several points (a sphere on two triangles of a mesh), their
  // normals lie other ways; these sum the force on each contact plane in its own frame, so
  // friction_load <= mu normal_load holds as it does at each point (sqrt(2) mu for a
  // friction pyramid; backend_support.hpp's FootContactSum). The vectors above sum to the
  // net force.
  double normal_load = 0;    // N, the points' normal forces summed
  double friction_load = 0;  // N, the magnitudes of the points' friction forces summed
};

struct BodyState {
  Eigen::Vector3d position{0, 0, 0};                                // m, world, body frame origin
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
  Eigen::Vector3d linear_velocity{0, 0, 0};                         // m/s, world
  Eigen::Vector3d angular_velocity{0, 0, 0};                        // rad/s, world
  Eigen::Vector3d linear_acceleration{0, 0, 0};                     // m/s^2, world (IMU)
  Eigen::Vector3d angular_acceleration{0, 0, 0};                    // rad/s^2, world
};

struct RobotState {
  explicit RobotState(const RobotModel& model);

  double time = 0;  // s
  BodyState body;
  // Joint vectors, leg by leg, each leg's joints proximal to distal (RobotModel::joint).
  Eigen::VectorXd q;       // rad
  Eigen::VectorXd qd;      // rad/s
  Eigen::VectorXd qdd;     // rad/s^2
  Eigen::VectorXd torque;  // N m, the torque each joint transmits (sensed)
  std::vector<FootContact> feet;

  // One leg's entries of q, qd, qdd, torque.
  LegVector leg_q(std::size_t leg) const { return leg_part(q, leg); }
  LegVector leg_qd(std::size_t leg) const { return leg_part(qd, leg); }
  LegVector leg_qdd(std::size_t leg) const { return leg_part(qdd, leg); }
  LegVector leg_torque(std::size_t leg) const { return leg_part(torque, leg); }

 private:
  LegVector leg_part(const Eigen::VectorXd& v, std::size_t leg) const {
    const auto& [first, count] = leg_ranges_.at(leg);
    return v.segment(first, count);
  }
  std::vector<std::pair<Eigen::Index, Eigen::Index>> leg_ranges_;  // (first joint, count)
};

}  // namespace gaitlab
