// The open-loop motion plan: the body walks the waypoint polyline at the gait's speed, the
// stance feet stay where they touched down, the swing feet move on a smooth lift profile,
// and each leg's joint targets come from inverse kinematics. Without a gait the robot
// stands in its nominal stance. (Closed-loop heading control and terrain-aware footholds
// arrive with the walking issue.)
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct MotionPlan {
  Eigen::Vector3d body_position{0, 0, 0};  // m, world; the body stays level with yaw 0
  std::vector<LegPhase> phases;            // per leg (all stance without a gait)
  std::vector<Eigen::Vector3d> feet;       // m, world, foot centres
  std::vector<IkResult> ik;                // per leg
  JointTargets targets;                    // q, qd, qdd of every joint
  double travelled = 0;                    // m along the path
  bool arrived = false;
};

class OpenLoopPlanner {
 public:
  // `gait` may be null (stand still); `terrain` may be null (flat ground at z = 0).
  OpenLoopPlanner(const RobotModel& robot, Gait* gait, std::vector<Eigen::Vector2d> waypoints,
                  const Heightfield* terrain);

  // The plan at time t (s). Joint rates and accelerations are central differences of the
  // planned (noise-free) joint trajectory, so they do not amplify noise.
  void plan(double t, MotionPlan& out);
  double speed() const { return speed_; }  // m/s
  double path_length() const { return path_length_; }
  // Height of the body frame above the ground in the nominal stance, m.
  double nominal_body_height() const { return body_height_; }

 private:
  // Position of everything at t, joint targets q only.
  void pose_at(double t, MotionPlan& out) const;
  const RobotModel& robot_;
  Gait* gait_;
  std::vector<Eigen::Vector2d> waypoints_;
  const Heightfield* terrain_;
  double speed_ = 0;
  double path_length_ = 0;
  double body_height_ = 0;
  MotionPlan before_, after_;  // scratch for the differences
};

}  // namespace gaitlab
