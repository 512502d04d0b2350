// Writes terrains/steps_room.bt: a synthetic indoor scan, deterministically (no randomness).
//
// A 3 x 3 m room at 2 cm voxels: a floor at 0 with a ramp (rising 0.12 m over 0.8 m) and three
// 4 cm steps, a pillar standing from floor to ceiling, and the ceiling at 1.0 m. The "scan" is
// one vertical ray per 2 cm column, cast by OctoMap from just under the ceiling down to the
// floor (free space along it, the floor voxel occupied), plus the ceiling's voxels marked
// occupied: the case terrain.octomap must get right (floor, not ceiling).
// Built as gaitlab_make_sample_octomap; run: build/release/bin/gaitlab_make_sample_octomap [OUT]
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

constexpr double kResolution = 0.02;
constexpr double kCeiling = 1.0;

// Height of the floor at (x, y); NAN inside the pillar.
double floor_height(double x, double y) {
  if (std::abs(x - 0.9) < 0.1 && std::abs(y + 0.9) < 0.1) return NAN;            // pillar
  if (x > 0.4 && x < 1.2) return 0.12 * (x - 0.4) / 0.8;                         // ramp, east
  if (x >= 1.2) return 0.12;                                                     // landing
  if (x < -0.5) return 0.04 * std::min(3.0, std::floor((-0.5 - x) / 0.25) + 1);  // steps, west
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "terrains/steps_room.bt";
  octomap::OcTree tree(kResolution);
  const int half = 75;  // 150 columns of 2 cm a side
  for (int iy = -half; iy < half; ++iy) {
    for (int ix = -half; ix < half; ++ix) {
      const double x = (ix + 0.5) * kResolution, y = (iy + 0.5) * kResolution;
      const double h = floor_height(x, y);
      tree.updateNode(octomap::point3d(x, y, kCeiling + 0.5 * kResolution), true);
      if (std::isnan(h)) {
        for (double z = 0.5 * kResolution; z < kCeiling; z += kResolution)
          tree.updateNode(octomap::point3d(x, y, z), true);
        continue;
      }
      // The floor voxel's top is at h: its centre half a voxel lower.
      tree.insertRay(octomap::point3d(x, y, kCeiling - 0.5 * kResolution),
                     octomap::point3d(x, y, h - 0.5 * kResolution));
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
  if (!tree.writeBinary(out)) {
    std::fprintf(stderr, "could not write %s\n", out.c_str());
    return 1;
  }
  std::printf("%s: %zu nodes, %zu leaves\n", out.c_str(), tree.size(), tree.getNumLeafNodes());
  return 0;
}
