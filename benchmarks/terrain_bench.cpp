// Terrain building speed, each beside the library baseline measured in the same run:
//  - a point cloud in memory to a heightfield: gaitlab's rasteriser (max, and the 90th
//    percentile) beside pcl::VoxelGrid down-sampling the same cloud at the same cell size,
//    in points per second;
//  - the sample OctoMap (terrains/steps_room.bt) to a heightfield through terrain.octomap
//    (read, check, OctoMap's reader, extraction) beside OctoMap's own readBinary of the file.
//   build/release/bin/gaitlab_terrain_bench   (run from a Release build; single-threaded)
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/terrain/rasterise.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"

namespace {

namespace kit = gaitlab::testing;

constexpr double kCell = 0.02;            // m
constexpr std::size_t kPoints = 4000000;  // over 10 x 10 m: ~16 points per cell

// A deterministic rough cloud: uniform x, y over 10 x 10 m, z a few centimetres of relief
// plus noise (a 64-bit LCG; no std distributions, so every machine gets the same cloud).
const std::vector<gaitlab::CloudPoint>& cloud() {
  static const std::vector<gaitlab::CloudPoint> points = [] {
    std::vector<gaitlab::CloudPoint> p(kPoints);
    std::uint64_t s = 20261214;
    const auto next = [&s] {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<float>((s >> 40) * (1.0 / 16777216.0));
    };
    for (auto& q : p) {
      q.x = 10 * next() - 5;
      q.y = 10 * next() - 5;
      q.z = 0.05f * (q.x * q.x + q.y * q.y) / 50 + 0.01f * next();
    }
    return p;
  }();
  return points;
}

void rasterise_with(benchmark::State& state, gaitlab::CellStatistic statistic) {
  const auto& points = cloud();
  gaitlab::RasteriseOptions o;
  o.resolution = kCell;
  o.statistic = statistic;
  for (auto _ : state) benchmark::DoNotOptimize(gaitlab::rasterise(points, o));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
void BM_RasteriseMax(benchmark::State& s) {
  rasterise_with(s, gaitlab::CellStatistic::Max);
}
void BM_RasterisePercentile(benchmark::State& s) {
  rasterise_with(s, gaitlab::CellStatistic::Percentile);
}

void BM_PclVoxelGrid(benchmark::State& state) {
  auto pcl_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl_cloud->reserve(kPoints);
  for (const auto& p : cloud()) pcl_cloud->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(pcl_cloud);
  grid.setLeafSize(kCell, kCell, kCell);
  pcl::PointCloud<pcl::PointXYZ> out;
  for (auto _ : state) {
    grid.filter(out);
    benchmark::DoNotOptimize(out.size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(kPoints));
}

const std::string kRoom = std::string(GAITLAB_SOURCE_DIR) + "/terrains/steps_room.bt";

void BM_OctomapReadBinary(benchmark::State& state) {
  for (auto _ : state) {
    octomap::OcTree tree(0.1);
    std::streambuf* saved = std::cerr.rdbuf(nullptr);  // OctoMap's progress messages
    const bool ok = tree.readBinary(kRoom);
    std::cerr.rdbuf(saved);
    if (!ok) state.SkipWithError("OctoMap could not read the sample");
    benchmark::DoNotOptimize(tree.size());
  }
}

void BM_TerrainOctomap(benchmark::State& state) {
  auto module =
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-terrain-octomap.so");
  auto source = kit::create<gaitlab::TerrainSource>(module, "{file: " + kRoom + "}");
  for (auto _ : state) benchmark::DoNotOptimize(source->produce({0}));
}

BENCHMARK(BM_PclVoxelGrid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RasteriseMax)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RasterisePercentile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapReadBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TerrainOctomap)->Unit(benchmark::kMillisecond);

// The usual table, then each case against its baseline from this same run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0)
        seconds_[r.benchmark_name()] = r.GetAdjustedRealTime() * 1e-3;  // reported in ms
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto s = [this](const char* name) {
      const auto it = seconds_.find(name);
      return it == seconds_.end() ? 0.0 : it->second;
    };
    const double voxel = s("BM_PclVoxelGrid"), octomap = s("BM_OctomapReadBinary");
    std::printf("\ncloud to heightfield, %zu points, %.0f mm cells (one core):\n", kPoints,
                kCell * 1000);
    for (const char* name : {"BM_PclVoxelGrid", "BM_RasteriseMax", "BM_RasterisePercentile"}) {
      if (s(name) > 0)
        std::printf("  %-24s %8.1f M points/s   %5.2f x pcl::VoxelGrid\n", name + 3,
                    kPoints / s(name) * 1e-6, voxel / s(name));
    }
    if (octomap > 0 && s("BM_TerrainOctomap") > 0)
      std::printf(
          "steps_room.bt: terrain.octomap (read + check + extract) %.1f ms = %.2f x "
          "OctoMap's readBinary alone (%.1f ms)\n",
          s("BM_TerrainOctomap") * 1e3, s("BM_TerrainOctomap") / octomap, octomap * 1e3);
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
