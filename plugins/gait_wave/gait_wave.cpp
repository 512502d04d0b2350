// gait.wave: one leg in the air at a time, lifted rear to front, left side then right
// (L3 L2 L1 R3 R2 R1), duty factor 5/6: the chapter's slow, stable gait.
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class WaveGait : public gaitlab::PeriodicGait {
 public:
  explicit WaveGait(const gaitlab::Params& p)
      : PeriodicGait(p,
                     {{"L3", 0.0 / 6},
                      {"L2", 1.0 / 6},
                      {"L1", 2.0 / 6},
                      {"R3", 3.0 / 6},
                      {"R2", 4.0 / 6},
                      {"R1", 5.0 / 6}},
                     true) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("2.4", "0.8333333333333334", "0.03", "0.06")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, WaveGait, "gait.wave", "1.0.0",
               "wave gait: one leg in the air at a time, rear to front (duty 5/6)", kParams)
