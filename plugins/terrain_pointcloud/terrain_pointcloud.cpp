// terrain.pointcloud: a terrain from a point cloud (.pcd ascii/binary/binary_compressed, or
// .ply), read and filtered with PCL, rasterised by the core.
//
// Order of work: header check (cloud_header.cpp), PCL reads the raw fields, coordinates are
// recentred in double before anything is stored as float (survey clouds sit at x ~ 5e5,
// y ~ 5e6 m, where a float's step is 0.03-0.5 m), scaled, cropped, then optionally voxel
// down-sampled (pcl::VoxelGrid) and cleaned of outliers (pcl::StatisticalOutlierRemoval);
// then optionally keeps only ground returns; then one statistic of height per cell, and cells
// without points filled from their nearest measured neighbours (their mask kept). Non-finite points
// (an organised cloud's gaps) are dropped.
#include <pcl/PCLPointCloud2.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/approximate_progressive_morphological_filter.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cloud_header.hpp"
#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/terrain_support.hpp"
#include "gaitlab/terrain/rasterise.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// One coordinate of point i from PCL's raw blob, as double.
double coordinate(const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& f, std::size_t i) {
  const std::uint8_t* p = blob.data.data() + i * blob.point_step + f.offset;
  if (f.datatype == pcl::PCLPointField::FLOAT64) {
    double v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  float v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

class PointCloudTerrain : public gaitlab::TerrainSource {
 public:
  explicit PointCloudTerrain(const gaitlab::Params& p) : params_(p) {
    statistic_ = gaitlab::parse_cell_statistic(p.text("statistic"));
    const auto& crop = p.reals("crop_box");
    if (!crop.empty() && crop.size() != 6)
      throw std::invalid_argument("crop_box must be [xmin, ymin, zmin, xmax, ymax, zmax]");
    if (p.reals("origin").size() != 2) throw std::invalid_argument("origin must be [x, y]");
  }

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest&) override {
    const std::string& file = params_.text("file");
    gaitlab::cloud::check_cloud_header(gaitlab::read_terrain_file(file), file);
    pcl::PCLPointCloud2 blob;
    int status = -1;
    try {
      const bool ply = std::filesystem::path(file).extension() == ".ply" ||
                       std::filesystem::path(file).extension() == ".PLY";
      status = ply ? pcl::PLYReader().read(file, blob) : pcl::PCDReader().read(file, blob);
    } catch (const std::exception& e) {
      throw gaitlab::InputError({file, 0, 0}, "",
                                std::string("PCL could not read it: ") + e.what());
    }
    if (status < 0)
      throw gaitlab::InputError({file, 0, 0}, "",
                                "PCL could not read it (status " + std::to_string(status) + ")");
    Cloud cloud = recentred(blob, file);
    cloud = filtered(std::move(cloud));
    gaitlab::RasteriseOptions options;
    options.resolution = params_.real("resolution");
    options.statistic = statistic_;
    options.percentile = params_.real("percentile");
    options.friction = params_.real("friction");
    std::vector<gaitlab::CloudPoint> points;
    points.reserve(cloud.size());
    for (const auto& p : cloud.points) points.push_back({p.x, p.y, p.z});
    try {
      gaitlab::Heightfield grid = gaitlab::rasterise(points, options);
      // Centre the grid on `origin`, keeping its cells.
      const auto& origin = params_.reals("origin");
      const Eigen::Vector2d shift =
          Eigen::Vector2d(origin[0], origin[1]) - 0.5 * (grid.extent_min() + grid.extent_max());
      gaitlab::Heightfield terrain(grid.nx(), grid.ny(), grid.resolution(), grid.origin() + shift,
                                   grid.heights(), options.friction, {}, mask_of(grid));
      gaitlab::apply_outside_policy(terrain, params_);
      return terrain;
    } catch (const std::invalid_argument& e) {
      throw gaitlab::InputError({file, 0, 0}, "", e.what());
    }
  }

 private:
  static std::vector<std::uint8_t> mask_of(const gaitlab::Heightfield& g) {
    std::vector<std::uint8_t> m(static_cast<std::size_t>(g.nx()) * g.ny(), 1);
    bool any = false;
    for (int iy = 0; iy < g.ny(); ++iy)
      for (int ix = 0; ix < g.nx(); ++ix)
        if (!g.measured_at(ix, iy)) {
          m[static_cast<std::size_t>(iy) * g.nx() + ix] = 0;
          any = true;
        }
    return any ? m : std::vector<std::uint8_t>{};
  }

  // Recentres in double: x, y about the bounding box's centre, z above its lowest point;
  // then scales. Only the small recentred values are stored as float.
  Cloud recentred(const pcl::PCLPointCloud2& blob, const std::string& file) const {
    const pcl::PCLPointField* axes[3] = {nullptr, nullptr, nullptr};
    for (const auto& f : blob.fields) {
      if (f.name == "x") axes[0] = &f;
      if (f.name == "y") axes[1] = &f;
      if (f.name == "z") axes[2] = &f;
    }
    for (const auto* a : axes) {
      if (a == nullptr || (a->datatype != pcl::PCLPointField::FLOAT32 &&
                           a->datatype != pcl::PCLPointField::FLOAT64)) {
        throw gaitlab::InputError({file, 0, 0}, "",
                                  "the cloud's x, y, z are not floating-point fields");
      }
    }
    const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
    if (blob.data.size() < n * blob.point_step)
      throw gaitlab::InputError({file, 0, 0}, "", "PCL read fewer bytes than the points need");
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::size_t finite = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double v[3];
      for (int a = 0; a < 3; ++a) v[a] = coordinate(blob, *axes[a], i);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
      ++finite;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], v[a]);
        hi[a] = std::max(hi[a], v[a]);
      }
    }
    if (finite == 0) throw gaitlab::InputError({file, 0, 0}, "", "the cloud holds no finite point");
    const bool recentre = params_.boolean("recentre");
    const double centre[3] = {recentre ? 0.5 * (lo[0] + hi[0]) : 0.0,
                              recentre ? 0.5 * (lo[1] + hi[1]) : 0.0, recentre ? lo[2] : 0.0};
    const double scale = params_.real("scale");
    Cloud cloud;
    cloud.reserve(finite);
    for (std::size_t i = 0; i < n; ++i) {
      double v[3];
      for (int a = 0; a < 3; ++a) v[a] = coordinate(blob, *axes[a], i);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
      cloud.push_back(pcl::PointXYZ(static_cast<float>((v[0] - centre[0]) * scale),
                                    static_cast<float>((v[1] - centre[1]) * scale),
                                    static_cast<float>((v[2] - centre[2]) * scale)));
    }
    return cloud;
  }

  Cloud filtered(Cloud cloud) const {
    const auto& crop = params_.reals("crop_box");
    if (!crop.empty()) {
      Cloud kept;
      for (const auto& p : cloud.points) {
        if (p.x >= crop[0] && p.y >= crop[1] && p.z >= crop[2] && p.x <= crop[3] &&
            p.y <= crop[4] && p.z <= crop[5]) {
          kept.push_back(p);
        }
      }
      cloud.swap(kept);
    }
    auto shared = std::make_shared<Cloud>(std::move(cloud));
    if (const double leaf = params_.real("voxel_size"); leaf > 0 && !shared->empty()) {
      pcl::VoxelGrid<pcl::PointXYZ> grid;
      grid.setInputCloud(shared);
      grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf),
                       static_cast<float>(leaf));
      auto out = std::make_shared<Cloud>();
      grid.filter(*out);
      shared = out;
    }
    if (const auto k = params_.integer("outlier_neighbours");
        k > 0 && shared->size() > static_cast<std::size_t>(k)) {
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
      sor.setInputCloud(shared);
      sor.setMeanK(static_cast<int>(k));
      sor.setStddevMulThresh(params_.real("outlier_stddev"));
      auto out = std::make_shared<Cloud>();
      sor.filter(*out);
      shared = out;
    }
    if (params_.text("ground") == "morphological" && shared->size() > 2) shared = ground_of(shared);
    return *shared;
  }

  // Keeps the ground returns: PCL's approximate progressive morphological filter (Zhang et
  // al. 2003 on a grid of cells): openings with growing windows, points that stand above
  // the opened surface by more than a threshold growing with the window (capped at
  // ground_max_distance) are vegetation or buildings. The approximate filter works on the
  // grid; the exact pcl::ProgressiveMorphologicalFilter took minutes on the 45,000-point
  // sample.
  std::shared_ptr<Cloud> ground_of(const std::shared_ptr<Cloud>& cloud) const {
    pcl::ApproximateProgressiveMorphologicalFilter<pcl::PointXYZ> filter;
    filter.setInputCloud(cloud);
    const double cell = params_.real("ground_cell");
    filter.setCellSize(static_cast<float>(cell));
    filter.setMaxWindowSize(static_cast<int>(std::ceil(params_.real("ground_window") / cell)));
    filter.setSlope(static_cast<float>(params_.real("ground_slope")));
    filter.setInitialDistance(static_cast<float>(params_.real("ground_initial_distance")));
    filter.setMaxDistance(static_cast<float>(params_.real("ground_max_distance")));
    filter.setNumberOfThreads(1);  // the same result on every machine
    pcl::Indices ground;
    filter.extract(ground);
    auto out = std::make_shared<Cloud>();
    out->reserve(ground.size());
    for (const auto i : ground) out->push_back((*cloud)[static_cast<std::size_t>(i)]);
    return out;
  }

  gaitlab::Params params_;
  gaitlab::CellStatistic statistic_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::path_param("file", nullptr,
                        "the point cloud: .pcd (ascii, binary, binary_compressed) or .ply"),
    gaitlab::real_param("resolution", "0.02", 0.001, 100.0, "m", "cell size of the terrain grid"),
    gaitlab::choice_param("statistic", "percentile", "max|min|mean|median|percentile",
                          "height of a cell from its points' heights"),
    gaitlab::real_param("percentile", "90", 0.0, 100.0, "%", "for statistic: percentile"),
    gaitlab::bool_param(
        "recentre", "true",
        "x, y about the bounding box's centre and z above the lowest point, in double"),
    gaitlab::real_param("scale", "1.0", 1e-6, 1e6, "",
                        "applied after recentring: study a scene at robot scale"),
    gaitlab::real_list_param(
        "crop_box", "[]", -1e9, 1e9, "m",
        "[xmin, ymin, zmin, xmax, ymax, zmax] after recentring and scaling; [] keeps all"),
    gaitlab::real_param("voxel_size", "0", 0.0, 100.0, "m", "pcl::VoxelGrid leaf size; 0 skips it"),
    gaitlab::integer_param("outlier_neighbours", "0", 0, 1000,
                           "pcl::StatisticalOutlierRemoval mean K; 0 skips it"),
    gaitlab::real_param("outlier_stddev", "1.0", 0.0, 100.0, "",
                        "outlier threshold, standard deviations"),
    gaitlab::choice_param("ground", "all", "all|morphological",
                          "keep all points, or only ground returns (PCL's approximate "
                          "progressive morphological filter, after the other filters)"),
    gaitlab::real_param("ground_cell", "0.05", 0.001, 100.0, "m", "ground: the filter's cell"),
    gaitlab::real_param("ground_window", "1.0", 0.001, 1000.0, "m",
                        "ground: the largest opening window (wider than any building)"),
    gaitlab::real_param("ground_slope", "0.5", 0.0, 100.0, "",
                        "ground: terrain slope the threshold allows for"),
    gaitlab::real_param("ground_initial_distance", "0.03", 0.0, 100.0, "m",
                        "ground: height above the opened surface still ground, first window"),
    gaitlab::real_param("ground_max_distance", "0.1", 0.0, 100.0, "m",
                        "ground: the cap on that height (rubble lower than this stays)"),
    gaitlab::kTerrainOriginParam,
    gaitlab::kTerrainFrictionParam,
    GAITLAB_TERRAIN_OUTSIDE_PARAMS("clamp"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, PointCloudTerrain, "terrain.pointcloud", "1.0.0",
               "point cloud (.pcd, .ply) through PCL, rasterised to a heightfield", kParams)
