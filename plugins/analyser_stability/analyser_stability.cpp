// analyser.stability: the static stability margin over time: the distance from the centre
// of mass's ground projection to the nearest edge of the support polygon (the feet in
// contact), negative outside it. Raises an "unstable" event for each spell below zero that
// lasts at least `min_duration` (a foot touching down a step late makes one-step spells that
// say nothing of the gait); summarises the minimum, the 5th percentile and the mean margin
// and the time spent below zero (every spell).
#include <algorithm>
#include <cstdio>
#include <vector>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/stability.hpp"

namespace {

class StabilityAnalyser : public gaitlab::Analyser {
 public:
  explicit StabilityAnalyser(const gaitlab::Params& p)
      : skip_(p.real("skip")), min_duration_(p.real("min_duration")) {}

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"stability_margin", "m"}, {"support_feet", "count"}};
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    const std::vector<int> ids =
        gaitlab::declare_channels(sink, channels(gaitlab::Params{}, *robot_));
    margin_channel_ = ids[0];
    support_channel_ = ids[1];
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    support_.clear();
    for (const auto& f : s.feet)
      if (f.in_contact) support_.push_back(f.point.head<2>());
    const Eigen::Vector3d& com = step.centre_of_mass;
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
    margins_.push_back(margin);
    const bool unstable = margin < 0;
    if (unstable) {
      negative_time_ += dt;
      if (!unstable_) {
        spell_start_ = s.time;
        spell_min_ = margin;
        spell_feet_ = support_.size();
      }
      if (margin < spell_min_) {
        spell_min_ = margin;
        spell_feet_ = support_.size();
      }
    } else if (unstable_) {
      end_spell(s.time, sink);
    }
    unstable_ = unstable;
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& sink) override {
    if (margins_.empty()) {
      return {{"min_margin", 0.0},
              {"margin_p05", 0.0},
              {"mean_margin", 0.0},
              {"time_unstable", 0.0},
              {"unstable_events", std::int64_t{0}}};
    }
    // A spell still running at the end counts if it has lasted long enough.
    if (unstable_) end_spell(last_time_, sink);
    unstable_ = false;
    std::vector<double> sorted = margins_;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0;
    for (const double m : sorted) sum += m;
    return {{"min_margin", sorted.front()},
            {"margin_p05",
             sorted[static_cast<std::size_t>(0.05 * static_cast<double>(sorted.size() - 1))]},
            {"mean_margin", sum / static_cast<double>(sorted.size())},
            {"time_unstable", negative_time_},
            {"unstable_events", events_}};
  }

 private:
  void end_spell(double now, gaitlab::AnalysisSink& sink) {
    if (now - spell_start_ < min_duration_) return;
    char detail[96];
    std::snprintf(detail, sizeof detail,
                  "from %.3f s for %.3f s, margin down to %.4f m, %zu feet down", spell_start_,
                  now - spell_start_, spell_min_, spell_feet_);
    sink.raise({now,
                "unstable",
                "",
                detail,
                {{"start", "s", spell_start_},
                 {"duration", "s", now - spell_start_},
                 {"min_margin", "m", spell_min_},
                 {"feet_down", "count", static_cast<double>(spell_feet_)}}});
    ++events_;
  }

  double skip_, min_duration_;
  const gaitlab::RobotModel* robot_ = nullptr;
  int margin_channel_ = -1, support_channel_ = -1;
  std::vector<Eigen::Vector2d> support_;
  std::vector<double> margins_;  // after the settling time
  double negative_time_ = 0, last_time_ = 0, spell_start_ = 0, spell_min_ = 0;
  std::size_t samples_ = 0, spell_feet_ = 0;
  std::int64_t events_ = 0;
  bool unstable_ = false;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("skip", "0.5", 0.0, 1e6, "s",
                        "the statistics leave out this first settling time"),
    gaitlab::real_param("min_duration", "0.02", 0.0, 1e6, "s",
                        "a spell below zero this short raises no event (its time still counts)"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, StabilityAnalyser, "analyser.stability", "1.1.0",
               "static stability margin over time, its minimum, events when negative", kParams)
