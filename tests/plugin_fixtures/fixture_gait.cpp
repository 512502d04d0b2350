// A valid gait plugin for loader tests: every leg in stance, except leg 0 in the first
// half of the cycle. FIXTURE_TYPE names its type.
#include "gaitlab/plugin/export.hpp"

#ifndef FIXTURE_TYPE
#define FIXTURE_TYPE "gait.fixture"
#endif

namespace {

class FixtureGait : public gaitlab::Gait {
 public:
  explicit FixtureGait(const gaitlab::Params& p)
      : cycle_(p.has("cycle_time") ? p.real("cycle_time") : 1.0) {
    if (p.has("fail") && p.boolean("fail")) throw std::invalid_argument("asked to fail");
  }
  void prepare(const gaitlab::RobotModel&) override {}
  double cycle_time() const override { return cycle_; }
  double duty_factor() const override { return 0.5; }
  gaitlab::StepShape step_shape() const override { return {0.02, 0.04}; }
  bool statically_stable() const override { return false; }
  void phases(double t, gaitlab::OptionalRef<const gaitlab::RobotState>,
              std::span<gaitlab::LegPhase> out) override {
    for (auto& p : out) p = {};
    if (!out.empty()) {
      const double c = t / cycle_ - static_cast<long>(t / cycle_);
      out[0] = {c < 0.5, c, c < 0.5 ? c / 0.5 : (c - 0.5) / 0.5};
    }
  }

 private:
  double cycle_;
};

#ifndef FIXTURE_NO_PARAMS
constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("cycle_time", "1.0", 0.1, 10.0, "s", "cycle"),
    gaitlab::bool_param("fail", "false", "throw from the constructor"),
};
#endif

}  // namespace

#ifdef FIXTURE_NO_PARAMS
// The plain form of an empty schema.
GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, FixtureGait, FIXTURE_TYPE, "0.0.1", "loader fixture",
               gaitlab::kNoParams)
#else
GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, FixtureGait, FIXTURE_TYPE, "0.0.1", "loader fixture",
               kParams)
#endif
