// The waypoint follower: the "GPS and compass" loop of the chapter's experiment 3. From the
// measured body position and yaw it commands a body velocity (world) and a turn rate that
// bring the robot back onto the straight line between the current pair of waypoints, facing
// along it, and stop it at the last one.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace gaitlab {

struct FollowerSettings {
  double speed = 0.05;              // m/s, at most
  double arrival_tolerance = 0.05;  // m: this close to the last waypoint, on the last segment
  double lateral_gain = 1.0;        // 1/s: sideways speed per metre off the line
  double heading_gain = 1.5;        // 1/s: turn rate per radian of heading error
  double max_yaw_rate = 0.3;        // rad/s
  double slow_down_distance = 0.1;  // m: the speed falls over the last this before the goal
  // Where the body moves along one line of its own frame only (legs without hip abduction
  // step only in their planes), that line's angle from the body's x, rad; none: any way.
  // Such a body cannot step sideways back onto the line: it is steered to face along the
  // velocity it is commanded (or against it, whichever is the nearer turn), which it is
  // then given along its line (a unicycle's steering).
  std::optional<double> moves_only_along;
};

struct VelocityCommand {
  Eigen::Vector2d velocity{0, 0};  // m/s, world
  double yaw_rate = 0;             // rad/s
  bool arrived = false;
};

class WaypointFollower {
 public:
  // Repeated waypoints are dropped; with fewer than two left the robot has arrived.
  WaypointFollower(const std::vector<Eigen::Vector2d>& waypoints, const FollowerSettings& settings);

  VelocityCommand update(const Eigen::Vector2d& position, double yaw);

  // Signed distance from the current segment's line, m (left of its direction positive).
  double lateral_error(const Eigen::Vector2d& position) const;
  double distance_to_goal(const Eigen::Vector2d& position) const;
  double segment_heading() const;  // rad
  std::size_t segment() const { return segment_; }
  bool arrived() const { return arrived_; }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  FollowerSettings settings_;
  std::size_t segment_ = 0;  // from waypoints_[segment_] to waypoints_[segment_ + 1]
  bool arrived_ = false;
};

// Wraps an angle into (-pi, pi].
double wrap_angle(double a);

}  // namespace gaitlab
