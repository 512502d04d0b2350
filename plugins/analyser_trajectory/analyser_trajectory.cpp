// analyser.trajectory: the centre of gravity's track and speed (the chapter's Fig. 14-15),
// its deviation from the straight line between the waypoints, and how close it came to the
// goal. Records cog_x/y/z, cog_speed (horizontal, over `speed_window`) and
// lateral_deviation at every observed step; summarises distance travelled, mean speed,
// max and RMS lateral deviation, the centre of gravity's distance to the goal at the end,
// and the run's arrival (StepView::arrived: the planner's, so summary.json has one) and its
// time.
#include <algorithm>
#include <cmath>
#include <deque>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

class TrajectoryAnalyser : public gaitlab::Analyser {
 public:
  explicit TrajectoryAnalyser(const gaitlab::Params& p) : window_(p.real("speed_window")) {}

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"cog_x", "m"},
            {"cog_y", "m"},
            {"cog_z", "m"},
            {"cog_speed", "m/s"},
            {"lateral_deviation", "m"}};
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    waypoints_ = context.waypoints;
    channels_ = gaitlab::declare_channels(sink, channels(gaitlab::Params{}, *robot_));
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    const Eigen::Vector3d& cog = step.centre_of_mass;
    const Eigen::Vector2d xy = cog.head<2>();
    if (samples_ > 0) distance_ += (xy - last_).norm();
    if (samples_ == 0) start_time_ = s.time;
    last_ = xy;
    end_time_ = s.time;
    ++samples_;
    // Speed over a trailing window: the body sways within a step, the window averages it.
    history_.push_back({s.time, xy});
    while (history_.size() > 2 && history_.front().first < s.time - window_) history_.pop_front();
    const double span = history_.back().first - history_.front().first;
    const double speed =
        span > 0 ? (history_.back().second - history_.front().second).norm() / span : 0.0;
    const double lateral = deviation(xy);
    max_lateral_ = std::max(max_lateral_, std::abs(lateral));
    sum_lateral2_ += lateral * lateral;
    goal_distance_ = waypoints_.empty() ? 0.0 : (waypoints_.back() - xy).norm();
    // The run's arrival (the planner's definition and tolerance), not one of its own.
    if (step.arrived && !arrived_) {
      arrived_ = true;
      arrival_time_ = s.time;
      arrival_distance_ = distance_;
    }
    for (int i = 0; i < 3; ++i) sink.set(channels_[i], cog[i]);
    sink.set(channels_[3], speed);
    sink.set(channels_[4], lateral);
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    const double duration = (arrived_ ? arrival_time_ : end_time_) - start_time_;
    gaitlab::SummarySection s;
    s["distance_travelled"] = distance_;
    // Up to arrival only: afterwards the robot stands.
    const double distance = arrived_ ? arrival_distance_ : distance_;
    s["mean_speed"] = duration > 0 ? distance / duration : 0.0;
    s["max_lateral_deviation"] = max_lateral_;
    s["rms_lateral_deviation"] = samples_ > 0 ? std::sqrt(sum_lateral2_ / samples_) : 0.0;
    s["distance_to_goal"] = goal_distance_;
    s["arrived"] = arrived_;
    s["arrival_time"] = arrived_ ? arrival_time_ : -1.0;
    return s;
  }

 private:
  // Signed distance from the nearest segment of the waypoint polyline (left positive).
  double deviation(const Eigen::Vector2d& p) const {
    double best = 0;
    bool first = true;
    for (std::size_t i = 0; i + 1 < waypoints_.size(); ++i) {
      const Eigen::Vector2d a = waypoints_[i], d = waypoints_[i + 1] - a;
      if (d.squaredNorm() == 0) continue;
      const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector2d r = p - (a + u * d);
      const double side = d.x() * (p - a).y() - d.y() * (p - a).x() >= 0 ? 1.0 : -1.0;
      if (first || r.norm() < std::abs(best)) best = side * r.norm();
      first = false;
    }
    return best;
  }

  double window_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<Eigen::Vector2d> waypoints_;
  std::vector<int> channels_;
  std::deque<std::pair<double, Eigen::Vector2d>> history_;
  Eigen::Vector2d last_{0, 0};
  double distance_ = 0, max_lateral_ = 0, sum_lateral2_ = 0, goal_distance_ = 0;
  double start_time_ = 0, end_time_ = 0, arrival_time_ = 0, arrival_distance_ = 0;
  std::size_t samples_ = 0;
  bool arrived_ = false;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("speed_window", "1.0", 0.001, 100.0, "s",
                        "the speed channel averages over this trailing window"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, TrajectoryAnalyser, "analyser.trajectory", "1.0.0",
               "centre-of-gravity track and speed, lateral deviation, arrival", kParams)
