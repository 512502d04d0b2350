#include "gaitlab/plugin/terrain_support.hpp"

#include <string>

namespace gaitlab {

void apply_outside_policy(Heightfield& terrain, const Params& params) {
  const std::string& policy = params.text("outside");
  const OutsidePolicy p = policy == "flat"    ? OutsidePolicy::Flat
                          : policy == "error" ? OutsidePolicy::Error
                                              : OutsidePolicy::Clamp;
  terrain.set_outside(p, params.real("outside_height"));
}

}  // namespace gaitlab
