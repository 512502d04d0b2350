// gait.tripod: {L1 R2 L3} and {R1 L2 R3} alternate, duty factor 1/2 (not in the chapter,
// the gait users expect first). Three legs a side.
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/plugin/export.hpp"

namespace {

class TripodGait : public gaitlab::PeriodicGait {
 public:
  explicit TripodGait(const gaitlab::Params& p) : PeriodicGait(p, gaitlab::tripod_pattern) {}
};

constexpr gaitlab::ParamSpec kParams[] = {
    GAITLAB_PERIODIC_GAIT_PARAMS("1.0", "0.5", "0.03", "0.06")};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, TripodGait, "gait.tripod", "1.1.0",
               "tripod gait: two alternating tripods (duty 1/2)", kParams)
