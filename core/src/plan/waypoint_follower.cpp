#include "gaitlab/plan/waypoint_follower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitlab {

double wrap_angle(double a) {
  a = std::fmod(a + std::numbers::pi, 2 * std::numbers::pi);
  if (a <= 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

WaypointFollower::WaypointFollower(const std::vector<Eigen::Vector2d>& waypoints,
                                   const FollowerSettings& settings)
    : settings_(settings) {
  for (const Eigen::Vector2d& p : waypoints)
    if (waypoints_.empty() || (p - waypoints_.back()).norm() > 1e-9) waypoints_.push_back(p);
  if (waypoints_.size() < 2) arrived_ = true;
}

double WaypointFollower::segment_heading() const {
  if (waypoints_.size() < 2) return 0;
  const Eigen::Vector2d d = waypoints_[segment_ + 1] - waypoints_[segment_];
  return std::atan2(d.y(), d.x());
}

double WaypointFollower::lateral_error(const Eigen::Vector2d& position) const {
  if (waypoints_.size() < 2) return 0;
  const Eigen::Vector2d a = waypoints_[segment_];
  const Eigen::Vector2d dir = (waypoints_[segment_ + 1] - a).normalized();
  const Eigen::Vector2d r = position - a;
  return dir.x() * r.y() - dir.y() * r.x();
}

double WaypointFollower::distance_to_goal(const Eigen::Vector2d& position) const {
  return waypoints_.empty() ? 0 : (waypoints_.back() - position).norm();
}

VelocityCommand WaypointFollower::update(const Eigen::Vector2d& position, double yaw) {
  VelocityCommand out;
  if (arrived_) {
    out.arrived = true;
    return out;
  }
  // Past the end of an inner segment (by projection): on to the next one.
  while (segment_ + 2 < waypoints_.size()) {
    const Eigen::Vector2d a = waypoints_[segment_], b = waypoints_[segment_ + 1];
    if ((position - a).dot(b - a) < (b - a).squaredNorm()) break;
    ++segment_;
  }
  // Arrival is at the last waypoint after the others, in order: a closed path, back at its
  // start, is not arrived at its first step.
  const bool last = segment_ + 2 == waypoints_.size();
  if (last && distance_to_goal(position) < settings_.arrival_tolerance) {
    arrived_ = true;
    out.arrived = true;
    return out;
  }
  const Eigen::Vector2d a = waypoints_[segment_], b = waypoints_[segment_ + 1];
  const Eigen::Vector2d dir = (b - a).normalized();
  const Eigen::Vector2d left(-dir.y(), dir.x());
  const double remaining = (b - position).dot(dir);  // along the line
  const double off_line = lateral_error(position);
  Eigen::Vector2d v;
  if (last && remaining < 0) {
    v = settings_.lateral_gain * (b - position);  // past the goal: straight back to it
  } else {
    // Full speed, slowing over the last stretch (to a fifth, so it still gets there).
    double along = settings_.speed;
    if (last) {
      along *= std::clamp(remaining / std::max(settings_.slow_down_distance, 1e-6), 0.2, 1.0);
    }
    v = along * dir - settings_.lateral_gain * off_line * left;
  }
  if (v.norm() > settings_.speed) v *= settings_.speed / v.norm();
  double heading_error = wrap_angle(segment_heading() - yaw);
  if (settings_.moves_only_along && v.norm() > 0) {
    // The body's line is turned to face the way back onto the path, toward a point of it a
    // lookahead L ahead (L = speed / lateral_gain, how far the body walks in the correction's
    // time, but no nearer than the arrival tolerance: nearer, an error well within what
    // arrival allows would turn the body by large angles; at a crawl's 1.3 cm/s, 2 mm off the
    // path by atan(2 / 13) = 0.15 rad), or past the goal the way back to it; or the opposite
    // way, whichever is the turn of less than a right angle. It moves along its line by the
    // velocity's share on it.
    Eigen::Vector2d steer = v;
    if (!(last && remaining < 0)) {
      const double lookahead = std::max(settings_.speed / std::max(settings_.lateral_gain, 1e-9),
                                        settings_.arrival_tolerance);
      steer = dir - off_line / lookahead * left;
    }
    const double line = yaw + *settings_.moves_only_along;
    const Eigen::Vector2d along_line(std::cos(line), std::sin(line));
    heading_error = wrap_angle(std::atan2(steer.y(), steer.x()) - line);
    if (heading_error > std::numbers::pi / 2) heading_error -= std::numbers::pi;
    if (heading_error <= -std::numbers::pi / 2) heading_error += std::numbers::pi;
    v = v.dot(along_line) * along_line;
  }
  out.velocity = v;
  out.yaw_rate = std::clamp(settings_.heading_gain * heading_error, -settings_.max_yaw_rate,
                            settings_.max_yaw_rate);
  return out;
}

}  // namespace gaitlab
