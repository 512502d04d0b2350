// The URDF importer's model of a robot file: bodies merged over fixed joints, legs found as
// chains of revolute joints out of the root body, and the overlay applied (urdf_import.hpp is
// its face; urdf_importer.cpp builds the robot and its legs, urdf_bodies.cpp the bodies).
#pragma once

#include <urdf_model/model.h>

#include <Eigen/Geometry>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "urdf_overlay.hpp"
#include "urdf_xml_checks.hpp"

namespace gaitlab::urdf_detail {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// A URDF pose as a transform.
Isometry3d to_isometry(const urdf::Pose& p);

// A link's inertial in its own frame.
Inertial link_inertial(const urdf::Link& link);

// Adds `part` (in a frame placed at `where` in the sum's frame) to `sum`: masses add, the
// centre of mass is their mean, the inertias move to it by the parallel-axis theorem.
void lump(Inertial& sum, const Inertial& part, const Isometry3d& where);

// A body of links joined by fixed joints: its frame is its first link's.
struct MergedBody {
  std::string root;                                       // the link whose frame is the body's
  std::vector<std::pair<std::string, Isometry3d>> links;  // each link's frame in the body's
  std::vector<urdf::JointConstSharedPtr> movable;         // joints out of the body
  Inertial inertial;
};

class Importer {
 public:
  Importer(const std::string& path, const urdf::ModelInterface& model, ElementLines lines,
           Overlay overlay)
      : path_(path), model_(model), lines_(std::move(lines)), overlay_(std::move(overlay)) {}

  RobotModel build();

 private:
  // Messages: the URDF's line of a link or joint, an error (all reported at once at the end
  // of a stage), an error that stops the import, a warning the robot carries.
  SourceLocation link_line(const std::string& link) const;
  SourceLocation joint_line(const std::string& joint) const;
  void error(SourceLocation where, std::string element, std::string message);
  [[noreturn]] void fail_at(int line, const std::string& element, const std::string& message);
  void warn(const std::string& text) { warnings_.push_back(text); }

  // Turns the body frame about z so that its x is the overlay's forward axis: the body's
  // inertial, shapes and visuals and the legs' mounts are expressed in the turned frame, and
  // everything downstream (gaits ordering legs front to back, the planner heading along x)
  // sees a robot facing +x.
  void face_forward(BodyModel& body, std::vector<LegModel>& legs) const;

  // ---- the bodies (urdf_bodies.cpp)

  bool is_fixed(const urdf::Joint& j) const;

  // The link and everything fixed to it, in its frame. The merged inertial is lumped by
  // merge_inertials, which every merged body goes through.
  MergedBody merge(const urdf::LinkConstSharedPtr& root) const;

  // A body's inertial: its links lumped first (fixed children merged, whatever each
  // carries: a massless end cap, a sensor's placeholder tensor only count once merged, as in
  // MuJoCo and Pinocchio), then the sum checked as one rigid body (check_inertia). A negative
  // mass is an error wherever it is.
  void merge_inertials(MergedBody& body);

  // The box (in the body's frame, centred on its centre of mass) that holds what a body's
  // links say of their size: their frames' origins, the joints out of it and their collision
  // shapes; each side at least a tenth of the longest. Zero when the body says nothing.
  Vector3d body_extent(const MergedBody& body, const Vector3d& com) const;

  // A body's merged inertia must be a rigid body's: positive definite, its principal moments
  // obeying the triangle inequality, and not far smaller than any solid of its size could
  // have (largest moment below its mass times (size / 100)^2: a placeholder such as 1e-6 on
  // a 5 kg body). By default a bad one is repaired, as MuJoCo's compiler does, with a
  // warning naming the link and the values: moments that break the triangle inequality
  // become their mean (MuJoCo's balanceinertia); a tensor that is not positive definite or is
  // tiny becomes that of a uniform box of the body's mass over its extent (body_extent; as
  // MuJoCo's inertiafromgeom). `inertia: check` refuses it instead.
  void check_inertia(const MergedBody& body, Inertial& in);

  // A body without mass whose links have collisions (a link the URDF gives no <inertial>):
  // as MuJoCo's inertiafromgeom, the mass of water (1000 kg/m^3) filling its collision
  // shapes (a mesh's enclosed volume), at their centroid, with a warning naming the link; its
  // inertia is then check_inertia's repair. Nothing when it has no collision to measure, or
  // with `inertia: check`.
  void mass_from_collisions(const MergedBody& body, Inertial& in);

  std::vector<BodyShape> body_shapes(const MergedBody& body);

  struct Box {
    Vector3d centre, size;  // in the collision's frame
  };

  static constexpr const char* kMeshNotUsed =
      "not used; the body collides through its other collisions";

  // A mesh collision on the body is taken as its bounding box (scaled as the URDF says),
  // with a warning that says so; one that cannot be read is left out, with a warning.
  std::optional<Box> mesh_box(const std::string& link, const urdf::Mesh& mesh);

  // The <visual> elements of a body's links in the body's frame, for the replay page; a mesh
  // that cannot be found is left out (check_visual_meshes warns of it).
  std::vector<Visual> visuals_of(const MergedBody& body) const;

  // A visual mesh is only ever for a later replay: a missing one is worth a warning.
  void check_visual_meshes(const urdf::Link& link);

  // A leg's far end, where a foot without a sphere is put: of the points the leaf body's
  // shapes reach (box corners, cylinder rims, sphere surfaces, mesh vertices), the one
  // farthest from the body's frame (the leg's last joint); collisions first, visuals when no
  // collision gives a point. Only `only_link`'s shapes when it is not empty. None when no
  // shape does (or only meshes that cannot be read, each a warning unless `quiet`).
  struct FarEnd {
    std::string link;   // whose shape it is
    std::string shape;  // for messages: "mesh collision 'tibia.stl'", "box visual", ...
    Vector3d point;     // in the leaf body's frame
    double thinnest;    // the shape's smallest extent (0 for a flat mesh), m
  };
  std::optional<FarEnd> far_end(const MergedBody& tip, const std::string& only_link, bool quiet);

  // The points a shape at `at` (in the body's frame) reaches farthest from the body's origin
  // could be at: a box's corners, each end's farthest rim point of a cylinder, a sphere's
  // far point, a mesh's vertices; with its smallest extent and what to call it. None for a
  // mesh that cannot be read (a warning unless `quiet`).
  struct ShapePoints {
    std::vector<Vector3d> points;
    double thinnest = 0;
    std::string shape;
  };
  std::optional<ShapePoints> shape_points(const std::string& link, const urdf::Geometry& g,
                                          const Isometry3d& at, const std::string& element,
                                          bool quiet);

  // Why a mesh at `resolved` (resolve_resource's answer) cannot be found; "" when it can.
  static std::string why_missing(const std::string& resolved);

  std::string resolve_resource(const std::string& uri) const;

  // ---- the legs (urdf_importer.cpp)

  // The leg whose first joint is `first` out of the body `base`: its chain of revolute
  // joints to a leaf body, the overlay's settings applied; none (and errors) where it is no
  // leg gaitlab can drive.
  std::optional<LegModel> build_leg(const MergedBody& base, const urdf::JointConstSharedPtr& first);

  static void apply(const JointSettings& s, JointModel& j);

  static Isometry3d frame_in(const MergedBody& body, const std::string& link);

  // The leaf link farthest from the last joint: where a foot without a sphere is put.
  static std::pair<std::string, Isometry3d> deepest_link(const MergedBody& tip);

  // Sets the leg's foot from the leaf body `tip`; returns the link it is on.
  std::string find_foot(LegModel& leg, const MergedBody& tip, const LegSettings& settings);

  void set_stances(std::vector<LegModel>& legs, const Vector3d& centre, double body_mass);

  std::string path_;
  const urdf::ModelInterface& model_;
  ElementLines lines_;
  Overlay overlay_;
  Diagnostics diagnostics_;
  std::vector<std::string> warnings_;
  std::set<std::string> seen_first_joints_, seen_joints_;
  double step_room_ = 0;  // m, set by set_stances
};

}  // namespace gaitlab::urdf_detail
