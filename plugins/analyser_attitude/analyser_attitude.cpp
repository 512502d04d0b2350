// analyser.attitude: the body's roll, pitch and yaw and their rates about the body's own
// axes, as a gyro measures them (the chapter's Fig. 16C-D). Summarises RMS and peak roll and
// pitch, and the RMS of each rate; raises a "tilt" event each time roll or pitch goes past
// `tilt_event`.
#include <cmath>
#include <cstdio>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

class AttitudeAnalyser : public gaitlab::Analyser {
 public:
  explicit AttitudeAnalyser(const gaitlab::Params& p) : tilt_event_(p.real("tilt_event")) {}

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"attitude_roll", "rad"},         {"attitude_pitch", "rad"},
            {"attitude_yaw", "rad"},          {"attitude_roll_rate", "rad/s"},
            {"attitude_pitch_rate", "rad/s"}, {"attitude_yaw_rate", "rad/s"}};
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    channels_ = gaitlab::declare_channels(sink, channels(gaitlab::Params{}, context.robot));
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const auto& body = step.state.body;
    const Eigen::Vector3d rpy = gaitlab::matrix_to_rpy(body.orientation.toRotationMatrix());
    const Eigen::Vector3d rates = body.orientation.conjugate() * body.angular_velocity;
    for (int i = 0; i < 3; ++i) {
      sink.set(channels_[i], rpy[i]);
      sink.set(channels_[3 + i], rates[i]);
      sum2_[i] += rpy[i] * rpy[i];
      rate_sum2_[i] += rates[i] * rates[i];
      peak_[i] = std::max(peak_[i], std::abs(rpy[i]));
    }
    ++samples_;
    const bool tilted = std::max(std::abs(rpy[0]), std::abs(rpy[1])) > tilt_event_;
    if (tilted && !tilted_) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "roll %.3f rad, pitch %.3f rad", rpy[0], rpy[1]);
      sink.raise({step.state.time,
                  "tilt",
                  "",
                  detail,
                  {{"roll", "rad", rpy[0]}, {"pitch", "rad", rpy[1]}}});
      ++tilts_;
    }
    tilted_ = tilted;
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    const auto rms = [this](double s) { return samples_ ? std::sqrt(s / samples_) : 0.0; };
    return {{"roll_rms", rms(sum2_[0])},
            {"pitch_rms", rms(sum2_[1])},
            {"roll_peak", peak_[0]},
            {"pitch_peak", peak_[1]},
            {"roll_rate_rms", rms(rate_sum2_[0])},
            {"pitch_rate_rms", rms(rate_sum2_[1])},
            {"yaw_rate_rms", rms(rate_sum2_[2])},
            {"tilt_events", tilts_}};
  }

 private:
  std::vector<int> channels_;
  double sum2_[3] = {0, 0, 0}, rate_sum2_[3] = {0, 0, 0}, peak_[3] = {0, 0, 0};
  std::size_t samples_ = 0;
  double tilt_event_;
  bool tilted_ = false;
  std::int64_t tilts_ = 0;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("tilt_event", "0.35", 0.0, 3.2, "rad",
                        "a roll or pitch beyond this raises a tilt event"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, AttitudeAnalyser, "analyser.attitude", "1.0.0",
               "body roll, pitch, yaw and rates; RMS and peak roll and pitch", kParams)
