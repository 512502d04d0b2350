// gait.trot: diagonal pairs of a quadruped (left fore with right hind, right fore with left
// hind) alternate. Duty 0.6 by default, so all four feet share the ground at each change of
// pair: a trot at walking pace. Not statically stable: two feet hold the body on a line.
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class TrotGait : public gaitlab::PeriodicGait {
 public:
  explicit TrotGait(const gaitlab::Params& p) : PeriodicGait(p, gaitlab::trot_pattern) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("0.8", "0.6", "0.05", "0.12")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, TrotGait, "gait.trot", "1.0.0",
               "trot: diagonal pairs alternate (duty 0.6)", kParams)
