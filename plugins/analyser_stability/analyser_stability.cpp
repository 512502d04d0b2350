// analyser.stability: the static stability margin over time: the distance from the centre
// of mass's ground projection to the nearest edge of the support polygon (the feet in
// contact), negative outside it. Raises an "unstable" event each time it goes negative;
// summarises its minimum and mean and the time spent below zero.
#include <cstdio>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/stability.hpp"

namespace {

class StabilityAnalyser : public gaitlab::Analyser {
 public:
  explicit StabilityAnalyser(const gaitlab::Params& p) : skip_(p.real("skip")) {}

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    margin_channel_ = sink.declare_channel("stability_margin", "m");
    support_channel_ = sink.declare_channel("support_feet", "count");
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    support_.clear();
    for (const auto& f : s.feet)
      if (f.in_contact) support_.push_back(f.point.head<2>());
    const Eigen::Vector3d com = gaitlab::robot_centre_of_mass(
        *robot_, s.body.position, s.body.orientation.toRotationMatrix(), s.q);
    // With no foot down the robot is not standing: no margin to speak of, count it as 0.
    const double margin =
        support_.empty() ? 0.0 : gaitlab::static_stability_margin(support_, com.head<2>());
    sink.set(margin_channel_, margin);
    sink.set(support_channel_, static_cast<double>(support_.size()));
    const double dt = samples_ > 0 ? s.time - last_time_ : 0.0;
    last_time_ = s.time;
    ++samples_;
    // While the robot settles onto its feet at the start the margin says nothing: it lands
    // on one side first (-0.18 m at 0.02 s on the default walk).
    if (s.time < skip_) return;
    min_margin_ = std::min(min_margin_, margin);
    sum_ += margin;
    ++counted_;
    const bool unstable = margin < 0;
    if (unstable) negative_time_ += dt;
    if (unstable && !unstable_) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "margin %.4f m, %zu feet down", margin, support_.size());
      sink.raise({s.time, "unstable", "", detail});
      ++events_;
    }
    unstable_ = unstable;
  }

  gaitlab::SummarySection finish() override {
    return {{"min_margin", counted_ ? min_margin_ : 0.0},
            {"mean_margin", counted_ ? sum_ / static_cast<double>(counted_) : 0.0},
            {"time_unstable", negative_time_},
            {"unstable_events", events_}};
  }

 private:
  double skip_;
  const gaitlab::RobotModel* robot_ = nullptr;
  int margin_channel_ = -1, support_channel_ = -1;
  std::vector<Eigen::Vector2d> support_;
  double min_margin_ = 1e9, sum_ = 0, negative_time_ = 0, last_time_ = 0;
  std::size_t samples_ = 0, counted_ = 0;
  std::int64_t events_ = 0;
  bool unstable_ = false;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("skip", "0.5", 0.0, 1e6, "s",
                        "the statistics leave out this first settling time"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, StabilityAnalyser, "analyser.stability", "1.0.0",
               "static stability margin over time, its minimum, events when negative", kParams)
