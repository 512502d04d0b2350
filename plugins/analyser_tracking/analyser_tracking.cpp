// analyser.tracking: desired vs actual joint angle and rate (the chapter's Fig. 8A-C):
// the angle error of every joint as a channel, and the RMS and peak angle error and RMS rate
// error per joint in the summary.
#include <cmath>

#include "gaitlab/plugin/export.hpp"

namespace {

class TrackingAnalyser : public gaitlab::Analyser {
 public:
  explicit TrackingAnalyser(const gaitlab::Params& p) : skip_(p.real("skip")) {}

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    const std::size_t n = robot_->joint_count();
    angle2_.assign(n, 0.0);
    rate2_.assign(n, 0.0);
    peak_.assign(n, 0.0);
    channels_ = gaitlab::declare_channels(sink, channels(gaitlab::Params{}, *robot_));
  }

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel& robot) {
    std::vector<gaitlab::ChannelSpec> out;
    for (std::size_t j = 0; j < robot.joint_count(); ++j)
      out.push_back({robot.joint(j).name + "_q_error", "rad"});
    return out;
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    for (std::size_t j = 0; j < channels_.size(); ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      const double e = s.q[i] - step.desired.q[i];
      sink.set(channels_[j], e);
      if (s.time < skip_) continue;
      const double r = s.qd[i] - step.desired.qd[i];
      angle2_[j] += e * e;
      rate2_[j] += r * r;
      peak_[j] = std::max(peak_[j], std::abs(e));
    }
    if (s.time >= skip_) ++samples_;
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    gaitlab::SummarySection out;
    double worst = 0, all2 = 0;
    for (std::size_t j = 0; j < channels_.size(); ++j) {
      const double rms = samples_ ? std::sqrt(angle2_[j] / samples_) : 0.0;
      out["rms_angle_error." + name(j)] = rms;
      out["peak_angle_error." + name(j)] = peak_[j];
      out["rms_rate_error." + name(j)] = samples_ ? std::sqrt(rate2_[j] / samples_) : 0.0;
      worst = std::max(worst, peak_[j]);
      all2 += angle2_[j];
    }
    out["rms_angle_error_all"] =
        samples_ ? std::sqrt(all2 / (samples_ * static_cast<double>(channels_.size()))) : 0.0;
    out["peak_angle_error_all"] = worst;
    return out;
  }

 private:
  const std::string& name(std::size_t j) const { return robot_->joint(j).name; }
  double skip_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<int> channels_;
  std::vector<double> angle2_, rate2_, peak_;
  std::size_t samples_ = 0;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("skip", "0.5", 0.0, 1e6, "s",
                        "the statistics leave out this first settling time"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, TrackingAnalyser, "analyser.tracking", "1.0.0",
               "desired vs actual joint angle and rate: RMS and peak error per joint", kParams)
