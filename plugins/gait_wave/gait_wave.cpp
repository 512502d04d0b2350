// gait.wave: one leg in the air at a time, each side rear to front, the left side first
// (L3 L2 L1 R3 R2 R1 on the hexapod), duty factor 5/6: the chapter's slow, stable gait. On
// four legs it is the crawl (left hind, left fore, right hind, right fore).
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class WaveGait : public gaitlab::PeriodicGait {
 public:
  explicit WaveGait(const gaitlab::Params& p) : PeriodicGait(p, gaitlab::wave_pattern) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("2.4", "0.8333333333333334", "0.03", "0.06")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, WaveGait, "gait.wave", "1.1.0",
               "wave gait: one leg in the air at a time, rear to front (duty 5/6)", kParams)
