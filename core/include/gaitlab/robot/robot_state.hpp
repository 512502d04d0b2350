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
  // Joint vectors, 3 per leg in leg order: coxa, femur, tibia.
  Eigen::VectorXd q;       // rad
  Eigen::VectorXd qd;      // rad/s
  Eigen::VectorXd qdd;     // rad/s^2
  Eigen::VectorXd torque;  // N m, the torque each joint transmits (sensed)
  std::vector<FootContact> feet;

  Eigen::Vector3d leg_q(std::size_t leg) const { return q.segment<3>(3 * leg); }
  Eigen::Vector3d leg_qd(std::size_t leg) const { return qd.segment<3>(3 * leg); }
};

}  // namespace gaitlab
