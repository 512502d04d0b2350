// gait.tetrapod: a third-party gait. Three pairs of legs on opposite sides swing in turn,
// {L3 R2}, {L2 R1}, {L1 R3}, so four feet are always on the ground (duty factor 2/3).
// It implements gaitlab::Gait directly, to show the whole interface.
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "gaitlab/plugin/export.hpp"

namespace {

class TetrapodGait : public gaitlab::Gait {
 public:
  explicit TetrapodGait(const gaitlab::Params& p)
      : cycle_time_(p.real("cycle_time")), shape_{p.real("step_height"), p.real("stride_length")} {}

  void prepare(const gaitlab::RobotModel& robot) override {
    static const std::map<std::string, double> kOffsets = {{"L3", 0.0},     {"R2", 0.0},
                                                           {"L2", 1.0 / 3}, {"R1", 1.0 / 3},
                                                           {"L1", 2.0 / 3}, {"R3", 2.0 / 3}};
    offsets_.clear();
    for (const auto& leg : robot.legs()) {
      const auto it = kOffsets.find(leg.name);
      if (it == kOffsets.end())
        throw std::invalid_argument("no tetrapod phase for leg " + leg.name);
      offsets_.push_back(it->second);
    }
  }
  double cycle_time() const override { return cycle_time_; }
  double duty_factor() const override { return 2.0 / 3.0; }
  gaitlab::StepShape step_shape() const override { return shape_; }
  bool statically_stable() const override { return true; }

  void phases(double t, gaitlab::OptionalRef<const gaitlab::RobotState>,
              std::span<gaitlab::LegPhase> out) override {
    const double swing_share = 1.0 - duty_factor();
    for (std::size_t i = 0; i < out.size() && i < offsets_.size(); ++i) {
      double c = t / cycle_time_ - offsets_[i];
      c -= std::floor(c);
      if (c >= 1.0) c = 0.0;
      const bool swing = c < swing_share;
      double progress = swing ? c / swing_share : (c - swing_share) / duty_factor();
      if (progress >= 1.0) progress = std::nextafter(1.0, 0.0);
      out[i] = {swing, c, progress};
    }
  }

 private:
  double cycle_time_;
  gaitlab::StepShape shape_;
  std::vector<double> offsets_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("cycle_time", "1.5", 0.1, 100.0, "s", "duration of one gait cycle"),
    gaitlab::real_param("step_height", "0.03", 0.0, 0.5, "m", "swing foot clearance"),
    gaitlab::real_param("stride_length", "0.06", 0.0, 1.0, "m", "foot travel per cycle"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, TetrapodGait, "gait.tetrapod", "0.1.0",
               "tetrapod gait: three pairs of opposite legs in turn (duty 2/3)", kParams)
