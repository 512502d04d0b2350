// gait.ripple: two legs on opposite sides in the air, overlapping, duty factor 2/3: the
// chapter's fast gait (MODEL.md's offsets).
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class RippleGait : public gaitlab::PeriodicGait {
 public:
  explicit RippleGait(const gaitlab::Params& p)
      : PeriodicGait(p,
                     {{"L3", 0.0},
                      {"L2", 1.0 / 3},
                      {"L1", 2.0 / 3},
                      {"R3", 1.0 / 2},
                      {"R2", 5.0 / 6},
                      {"R1", 1.0 / 6}},
                     true) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("1.2", "0.6666666666666666", "0.03", "0.06")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, RippleGait, "gait.ripple", "1.0.0",
               "ripple gait: two legs on opposite sides in the air, overlapping (duty 2/3)",
               kParams)
