// gait.ripple: each side a wave of its legs, the right side half a cycle behind, duty factor
// 2/3: the chapter's fast gait (on the hexapod, two legs on opposite sides in the air,
// overlapping).
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class RippleGait : public gaitlab::PeriodicGait {
 public:
  explicit RippleGait(const gaitlab::Params& p) : PeriodicGait(p, gaitlab::ripple_pattern) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("1.2", "0.6666666666666666", "0.03", "0.06")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, RippleGait, "gait.ripple", "1.1.0",
               "ripple gait: a wave on each side, the sides half a cycle apart (duty 2/3)", kParams)
