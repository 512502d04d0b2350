#include "gaitlab/plan/open_loop_planner.hpp"

#include <algorithm>
#include <cmath>

namespace gaitlab {
namespace {

// Swing height profile: zero height, rate and acceleration at lift-off and touchdown, peak 1.
double lift_profile(double p) {
  return 64.0 * p * p * p * (1 - p) * (1 - p) * (1 - p);
}
// Smooth 0 -> 1 with zero rate and acceleration at both ends (quintic).
double smooth_step(double p) {
  return p * p * p * (10 + p * (-15 + 6 * p));
}

// Time step of the central differences, s: small against a swing (>= 0.1 s) so the
// truncation error is ~1e-6 relative, large enough that rounding stays ~1e-10 rad/s.
constexpr double kDifferenceStep = 1e-3;

}  // namespace

OpenLoopPlanner::OpenLoopPlanner(const RobotModel& robot, Gait* gait,
                                 std::vector<Eigen::Vector2d> waypoints, const Heightfield* terrain)
    : robot_(robot), gait_(gait), waypoints_(std::move(waypoints)), terrain_(terrain) {
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    path_length_ += (waypoints_[i] - waypoints_[i - 1]).norm();
  }
  if (gait_ != nullptr) {
    speed_ = gait_->step_shape().stride_length / (gait_->duty_factor() * gait_->cycle_time());
  }
  const Eigen::Vector3d foot = leg_forward_kinematics(robot_.leg(0), robot_.nominal_stance());
  body_height_ = -foot.z() + robot_.leg(0).foot_radius;
  for (MotionPlan* p : {&before_, &after_}) {
    p->phases.resize(robot_.leg_count());
    p->feet.resize(robot_.leg_count());
    p->ik.resize(robot_.leg_count());
    p->targets.q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot_.joint_count()));
  }
}

void OpenLoopPlanner::pose_at(double t, MotionPlan& out) const {
  out.travelled = std::min(speed_ * std::max(t, 0.0), path_length_);
  Eigen::Vector2d xy = waypoints_.empty() ? Eigen::Vector2d::Zero() : waypoints_.front();
  Eigen::Vector2d dir(1, 0);
  double s = out.travelled;
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    const Eigen::Vector2d seg = waypoints_[i] - waypoints_[i - 1];
    const double l = seg.norm();
    if (l <= 0) continue;
    dir = seg / l;
    xy = waypoints_[i - 1] + std::min(s, l) * dir;
    if (s <= l) break;
    s -= l;
  }
  out.arrived = path_length_ > 0 && out.travelled >= path_length_;
  const auto ground = [&](double x, double y) { return terrain_ ? terrain_->height(x, y) : 0.0; };
  const double body_z = ground(xy.x(), xy.y()) + body_height_;
  out.body_position = {xy.x(), xy.y(), body_z};
  if (gait_ != nullptr) {
    gait_->phases(t, nullptr, out.phases);
  } else {
    std::fill(out.phases.begin(), out.phases.end(), LegPhase{false, 0.5, 0.5});
  }
  const StepShape shape = gait_ != nullptr ? gait_->step_shape() : StepShape{};
  // A robot that has arrived, or stands, keeps its feet where they are: no stride.
  const double stride = out.arrived ? 0.0 : shape.stride_length;
  for (std::size_t leg = 0; leg < robot_.leg_count(); ++leg) {
    const LegModel& model = robot_.leg(leg);
    const LegPhase& ph = out.phases[leg];
    const double along = ph.swing ? -0.5 + smooth_step(ph.progress) : 0.5 - ph.progress;
    Eigen::Vector3d foot_body =
        leg_to_body(model, leg_forward_kinematics(model, robot_.nominal_stance()));
    foot_body.head<2>() += stride * along * dir;
    Eigen::Vector3d foot_world = out.body_position + foot_body;
    const double lift =
        ph.swing && stride > 0 ? shape.step_height * lift_profile(ph.progress) : 0.0;
    foot_world.z() = ground(foot_world.x(), foot_world.y()) + model.foot_radius + lift;
    out.feet[leg] = foot_world;
    out.ik[leg] = leg_inverse_kinematics(model, body_to_leg(model, foot_world - out.body_position));
    out.targets.q.segment<3>(static_cast<Eigen::Index>(3 * leg)) = out.ik[leg].q;
  }
}

void OpenLoopPlanner::plan(double t, MotionPlan& out) {
  if (out.phases.size() != robot_.leg_count()) {
    out.phases.resize(robot_.leg_count());
    out.feet.resize(robot_.leg_count());
    out.ik.resize(robot_.leg_count());
    out.targets.q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot_.joint_count()));
  }
  pose_at(t, out);
  pose_at(t - kDifferenceStep, before_);
  pose_at(t + kDifferenceStep, after_);
  const double h = kDifferenceStep;
  out.targets.qd = (after_.targets.q - before_.targets.q) / (2 * h);
  out.targets.qdd = (after_.targets.q - 2 * out.targets.q + before_.targets.q) / (h * h);
}

}  // namespace gaitlab
