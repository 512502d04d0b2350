// A physics backend that can only take torques, for the capability check of the validator.
// It never simulates anything: the config validation refuses it before a run starts.
#include "gaitlab/plugin/export.hpp"

namespace {

class LimitedPhysics : public gaitlab::PhysicsBackend {
 public:
  explicit LimitedPhysics(const gaitlab::Params&) {}
  static constexpr std::uint32_t kCapabilities = gaitlab::kCapHeightfield | gaitlab::kCapTorqueMode;
  void build(const gaitlab::RobotModel&, const gaitlab::Heightfield&,
             const gaitlab::WorldSetup&) override {
    throw std::logic_error("physics.limited is a validation fixture");
  }
  double timestep() const override { return 0.001; }
  void apply(const gaitlab::JointCommand&) override {}
  void step() override {}
  void read(gaitlab::RobotState&) const override {}
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, LimitedPhysics, "physics.limited", "0.0.1",
               "validation fixture: torque mode only", std::span<const gaitlab::ParamSpec>{})
