// The importer's bodies: links merged over fixed joints, their inertia checked as one rigid
// body (and repaired), their collision shapes, visuals and meshes.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "gaitlab/robot/triangle_mesh.hpp"
#include "mesh_bounds.hpp"
#include "urdf_importer.hpp"

namespace gaitlab::urdf_detail {
namespace {

namespace fs = std::filesystem;

}  // namespace

Isometry3d to_isometry(const urdf::Pose& p) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// A link's inertial in its own frame.
Inertial link_inertial(const urdf::Link& link) {
  Inertial in;
  if (!link.inertial) return in;
  const urdf::Inertial& u = *link.inertial;
  const Isometry3d frame = to_isometry(u.origin);
  Matrix3d i;
  i << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
  in.mass = u.mass;
  in.com = frame.translation();
  in.inertia = frame.linear() * i * frame.linear().transpose();
  return in;
}

// Adds `part` (in a frame placed at `where` in the sum's frame) to `sum`: masses add, the
// centre of mass is their mean, the inertias move to it by the parallel-axis theorem.
void lump(Inertial& sum, const Inertial& part, const Isometry3d& where) {
  const double mass = sum.mass + part.mass;
  if (mass <= 0) return;
  const Vector3d com_part = where * part.com;
  const Vector3d com = (sum.mass * sum.com + part.mass * com_part) / mass;
  const auto shift = [](double m, const Vector3d& d) {
    return Matrix3d(m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  sum.inertia = sum.inertia + shift(sum.mass, sum.com - com) +
                where.linear() * part.inertia * where.linear().transpose() +
                shift(part.mass, com_part - com);
  sum.mass = mass;
  sum.com = com;
}

bool Importer::is_fixed(const urdf::Joint& j) const {
  return j.type == urdf::Joint::FIXED || overlay_.fixed_joints.count(j.name) > 0;
}

MergedBody Importer::merge(const urdf::LinkConstSharedPtr& root) const {
  MergedBody body;
  body.root = root->name;
  std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> todo{{root, Isometry3d::Identity()}};
  while (!todo.empty()) {
    auto [link, frame] = todo.back();
    todo.pop_back();
    body.links.emplace_back(link->name, frame);
    // Sorted by name, so the legs come in one order whatever the file's.
    std::vector<urdf::JointConstSharedPtr> children(link->child_joints.begin(),
                                                    link->child_joints.end());
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointConstSharedPtr& j : children) {
      if (is_fixed(*j)) {
        todo.emplace_back(model_.getLink(j->child_link_name),
                          frame * to_isometry(j->parent_to_joint_origin_transform));
      } else {
        body.movable.push_back(j);
      }
    }
  }
  std::sort(body.movable.begin(), body.movable.end(),
            [](const auto& a, const auto& b) { return a->name < b->name; });
  return body;
}

void Importer::merge_inertials(MergedBody& body) {
  Inertial merged;
  for (const auto& [name, frame] : body.links) {
    const urdf::LinkConstSharedPtr link = model_.getLink(name);
    const Inertial in = link_inertial(*link);
    if (link->inertial && in.mass < 0) {
      error(link_line(name), "link '" + name + "' <inertial>",
            "mass " + std::to_string(in.mass) + " is negative");
      continue;
    }
    lump(merged, in, frame);
  }
  if (!(merged.mass > 0) && overlay_.repair_inertia) mass_from_collisions(body, merged);
  if (merged.mass > 0) check_inertia(body, merged);
  body.inertial = merged;
}

void Importer::mass_from_collisions(const MergedBody& body, Inertial& in) {
  constexpr double kDensity = 1000;  // kg/m^3: water's, MuJoCo's default geom density
  // Up to a mesh of a few million triangles: past that the volume is not worth the time.
  constexpr std::size_t kMaxTriangles = std::size_t{1} << 22;
  double volume = 0;
  Vector3d moment = Vector3d::Zero();  // volume times centroid
  std::string shapes;
  const auto add = [&](double v, const Vector3d& centroid, const std::string& what) {
    if (!(v > 0) || !centroid.allFinite()) return;
    volume += v;
    moment += v * centroid;
    shapes += (shapes.empty() ? "" : ", ") + what;
  };
  for (const auto& [name, frame] : body.links) {
    for (const urdf::CollisionSharedPtr& c : model_.getLink(name)->collision_array) {
      if (!c || !c->geometry) continue;
      const Isometry3d at = frame * to_isometry(c->origin);
      const urdf::Geometry& g = *c->geometry;
      if (g.type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(g);
        add(std::abs(b.dim.x * b.dim.y * b.dim.z), at.translation(), "a box");
      } else if (g.type == urdf::Geometry::SPHERE) {
        const double r = static_cast<const urdf::Sphere&>(g).radius;
        add(4.0 / 3.0 * M_PI * r * r * r, at.translation(), "a sphere");
      } else if (g.type == urdf::Geometry::CYLINDER) {
        const auto& cy = static_cast<const urdf::Cylinder&>(g);
        add(M_PI * cy.radius * cy.radius * cy.length, at.translation(), "a cylinder");
      } else if (g.type == urdf::Geometry::MESH) {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        const std::string resolved = resolve_resource(m.filename);
        if (!why_missing(resolved).empty()) continue;
        const auto mesh = read_triangle_mesh(resolved, kMaxTriangles);
        const auto* tri = std::get_if<TriangleMesh>(&mesh);
        if (tri == nullptr) continue;
        // The enclosed volume by the divergence theorem: tetrahedra from the origin to each
        // triangle, signed by its winding (a mesh wound inside out counts the same).
        const Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
        const auto vertex = [&](std::uint32_t index) {
          const std::size_t i = 3 * static_cast<std::size_t>(index);
          return Vector3d(scale.cwiseProduct(
              Vector3d(tri->positions[i], tri->positions[i + 1], tri->positions[i + 2])));
        };
        double v = 0;
        Vector3d vc = Vector3d::Zero();
        for (std::size_t k = 0; k + 2 < tri->indices.size(); k += 3) {
          const Vector3d a = vertex(tri->indices[k]), b = vertex(tri->indices[k + 1]),
                         d = vertex(tri->indices[k + 2]);
          const double t = a.dot(b.cross(d)) / 6;
          v += t;
          vc += t * (a + b + d) / 4;
        }
        if (v == 0) continue;
        add(std::abs(v), at * Vector3d(vc / v), "mesh '" + m.filename + "'");
      }
    }
  }
  if (!(volume > 0)) return;
  in.mass = kDensity * volume;
  in.com = moment / volume;
  in.inertia.setZero();
  std::ostringstream text;
  text.precision(4);
  text << "link '" << body.root << "' has no mass: given " << in.mass << " kg, water filling its "
       << "collision (" << shapes << ", " << volume << " m^3), as MuJoCo's inertiafromgeom does; "
       << "give its <inertial> the real mass, or `inertia: check` refuses it";
  warn(text.str());
}

Vector3d Importer::body_extent(const MergedBody& body, const Vector3d& com) const {
  Eigen::AlignedBox3d box;
  box.extend(com);
  for (const auto& [name, frame] : body.links) {
    box.extend(frame.translation());
    for (const urdf::CollisionSharedPtr& c : model_.getLink(name)->collision_array) {
      if (!c || !c->geometry) continue;
      const Isometry3d at = frame * to_isometry(c->origin);
      Vector3d half = Vector3d::Zero();
      if (c->geometry->type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        half = Vector3d(b.dim.x, b.dim.y, b.dim.z) / 2;
      } else if (c->geometry->type == urdf::Geometry::SPHERE) {
        half.setConstant(static_cast<const urdf::Sphere&>(*c->geometry).radius);
      } else if (c->geometry->type == urdf::Geometry::CYLINDER) {
        const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
        half.setConstant(std::max(cy.radius, cy.length / 2));
      }
      for (int corner = 0; corner < 8; ++corner) {
        const Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
        box.extend(at * Vector3d(half.cwiseProduct(sign)));
      }
    }
  }
  for (const urdf::JointConstSharedPtr& j : body.movable) {
    box.extend(frame_in(body, j->parent_link_name) *
               to_isometry(j->parent_to_joint_origin_transform).translation());
  }
  // Centred on the centre of mass: the box reaches as far as the farthest point each way.
  const Vector3d half = (box.max() - com).cwiseMax(com - box.min());
  Vector3d size = 2 * half;
  const double longest = size.maxCoeff();
  return size.cwiseMax(Vector3d::Constant(0.1 * longest));
}

void Importer::check_inertia(const MergedBody& body, Inertial& in) {
  const Eigen::SelfAdjointEigenSolver<Matrix3d> solver(in.inertia);
  const Vector3d& m = solver.eigenvalues();  // ascending
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  const Vector3d extent = body_extent(body, in.com);
  const double size = extent.maxCoeff();
  const bool positive = m[0] > 1e-12 * scale;
  const bool triangle = m[2] <= m[0] + m[1] + 1e-9 * scale;
  const bool tiny = m[2] < in.mass * (size / 100) * (size / 100);
  if (positive && triangle && !tiny) return;
  std::string link = "link '" + body.root + "'";
  if (body.links.size() > 1) {
    link += " (with";
    for (std::size_t i = 1; i < body.links.size(); ++i)
      link += (i > 1 ? ", '" : " '") + body.links[i].first + "'";
    link += " fixed to it)";
  }
  std::ostringstream values;
  values.precision(6);
  values << "mass " << in.mass << " kg, ixx " << in.inertia(0, 0) << ", iyy " << in.inertia(1, 1)
         << ", izz " << in.inertia(2, 2) << ", ixy " << in.inertia(0, 1) << ", ixz "
         << in.inertia(0, 2) << ", iyz " << in.inertia(1, 2) << " (principal moments " << m[0]
         << ", " << m[1] << ", " << m[2] << ")";
  const std::string what = !positive   ? "is not positive definite"
                           : !triangle ? "breaks the triangle inequality (no rigid body has it)"
                                       : "is far smaller than a solid of its size (" +
                                             std::to_string(size) + " m) could have";
  if (!overlay_.repair_inertia) {
    error(link_line(body.root), link + " <inertia>",
          "the inertia " + what + ": " + values.str() +
              "; fix the URDF, or leave out `inertia: check` to have it repaired");
    return;
  }
  std::ostringstream repaired;
  repaired.precision(6);
  if (positive && !tiny) {
    const double mean = m.sum() / 3;
    in.inertia = mean * Matrix3d::Identity();
    repaired << mean << " kg m^2 about every axis (the moments' mean)";
  } else if (size > 0) {
    const Vector3d sq = extent.cwiseProduct(extent);
    const Vector3d moments =
        in.mass / 12 * Vector3d(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y());
    in.inertia = moments.asDiagonal();
    repaired << "a uniform box's of " << extent.x() << " x " << extent.y() << " x " << extent.z()
             << " m (ixx " << moments.x() << ", iyy " << moments.y() << ", izz " << moments.z()
             << ")";
  } else {
    const double mean = std::max(m.sum() / 3, 1e-9 * in.mass);
    in.inertia = mean * Matrix3d::Identity();
    repaired << mean << " kg m^2 about every axis";
  }
  warn(link + ": the inertia " + what + " (" + values.str() + "); repaired to " + repaired.str() +
       "; `inertia: check` in the overlay refuses it instead");
}

std::vector<BodyShape> Importer::body_shapes(const MergedBody& body) {
  std::vector<BodyShape> shapes;
  for (const auto& [name, frame] : body.links) {
    const urdf::LinkConstSharedPtr link = model_.getLink(name);
    check_visual_meshes(*link);
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      const Isometry3d at = frame * to_isometry(c->origin);
      BodyShape s;
      s.position = at.translation();
      s.rotation = at.linear();
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          s.kind = BodyShape::Kind::Box;
          s.size = Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::SPHERE:
          s.kind = BodyShape::Kind::Sphere;
          s.size = Vector3d(static_cast<const urdf::Sphere&>(*c->geometry).radius, 0, 0);
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.kind = BodyShape::Kind::Cylinder;
          s.size = Vector3d(cy.radius, cy.length, 0);
          break;
        }
        case urdf::Geometry::MESH: {
          const auto bounds = mesh_box(name, static_cast<const urdf::Mesh&>(*c->geometry));
          if (!bounds) continue;
          s.kind = BodyShape::Kind::Box;
          s.size = bounds->size;
          s.position = at * bounds->centre;
          break;
        }
      }
      shapes.push_back(s);
    }
  }
  if (shapes.empty()) {
    warn(
        "the body has no box, cylinder or sphere collision: it cannot touch the ground, and "
        "a fall is seen only by its tilt");
  }
  return shapes;
}

std::optional<Importer::Box> Importer::mesh_box(const std::string& link, const urdf::Mesh& mesh) {
  const std::string what = "link '" + link + "': mesh collision '" + mesh.filename + "'";
  const std::string resolved = resolve_resource(mesh.filename);
  if (const std::string missing = why_missing(resolved); !missing.empty()) {
    warn(what + " " + missing + ": " + kMeshNotUsed);
    return std::nullopt;
  }
  const auto bounds = read_mesh_bounds(resolved);
  if (const auto* why = std::get_if<std::string>(&bounds)) {
    warn(what + " could not be read (" + *why + "): " + kMeshNotUsed);
    return std::nullopt;
  }
  const MeshBounds& b = std::get<MeshBounds>(bounds);
  const Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  const Box box{scale.cwiseProduct(b.min + b.max) / 2,
                scale.cwiseProduct(b.max - b.min).cwiseAbs()};
  std::ostringstream size;
  size.precision(4);
  size << box.size.x() << " x " << box.size.y() << " x " << box.size.z() << " m";
  if (!(box.size.minCoeff() > 0)) {
    warn(what + " is flat (" + size.str() + "): " + kMeshNotUsed);
    return std::nullopt;
  }
  warn(what + " is taken as its bounding box, " + size.str() +
       " (a box, cylinder or sphere collision says the shape exactly)");
  return box;
}

std::optional<Importer::ShapePoints> Importer::shape_points(const std::string& link,
                                                            const urdf::Geometry& g,
                                                            const Isometry3d& at,
                                                            const std::string& element,
                                                            bool quiet) {
  ShapePoints out;
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      const Vector3d half(b.dim.x / 2, b.dim.y / 2, b.dim.z / 2);
      for (int corner = 0; corner < 8; ++corner) {
        out.points.push_back(at * Vector3d(corner & 1 ? half.x() : -half.x(),
                                           corner & 2 ? half.y() : -half.y(),
                                           corner & 4 ? half.z() : -half.z()));
      }
      out.thinnest = 2 * half.cwiseAbs().minCoeff();
      out.shape = "box " + element;
      return out;
    }
    case urdf::Geometry::CYLINDER: {
      // Of each end's rim (URDF's cylinder stands along its frame's z) the point farthest
      // from the origin: out from the end's centre along the part of the centre that is
      // across the axis; the centre itself where the axis points at the origin (every rim
      // point is then as far, and the foot stays on the axis).
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      const Vector3d axis = at.linear().col(2);
      for (const double z : {-c.length / 2, c.length / 2}) {
        const Vector3d end = at * Vector3d(0, 0, z);
        const Vector3d across = end - end.dot(axis) * axis;
        out.points.push_back(across.norm() > 1e-9 * (end.norm() + c.radius)
                                 ? Vector3d(end + c.radius * across.normalized())
                                 : end);
      }
      out.thinnest = std::min(2 * c.radius, c.length);
      out.shape = "cylinder " + element;
      return out;
    }
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(g).radius;
      const Vector3d centre = at.translation();
      out.points.push_back(centre.norm() > 0 ? Vector3d(centre + r * centre.normalized()) : centre);
      out.thinnest = 2 * r;
      out.shape = "sphere " + element;
      return out;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      out.shape = "mesh " + element + " '" + m.filename + "'";
      const std::string resolved = resolve_resource(m.filename);
      if (const std::string missing = why_missing(resolved); !missing.empty()) {
        if (!quiet) {
          warn("link '" + link + "': " + out.shape + " " + missing +
               ": the foot is not placed by it");
        }
        return std::nullopt;
      }
      auto vertices = read_mesh_vertices(resolved);
      if (const auto* why = std::get_if<std::string>(&vertices)) {
        if (!quiet) {
          warn("link '" + link + "': " + out.shape + " could not be read (" + *why +
               "): the foot is not placed by it");
        }
        return std::nullopt;
      }
      const Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
      Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
      Vector3d hi = -lo;
      for (const Vector3d& v : std::get<std::vector<Vector3d>>(vertices)) {
        const Vector3d scaled = scale.cwiseProduct(v);
        lo = lo.cwiseMin(scaled);
        hi = hi.cwiseMax(scaled);
        out.points.push_back(at * scaled);
      }
      out.thinnest = (hi - lo).minCoeff();
      return out;
    }
  }
  return std::nullopt;
}

std::optional<Importer::FarEnd> Importer::far_end(const MergedBody& tip,
                                                  const std::string& only_link, bool quiet) {
  std::optional<FarEnd> best;
  double farthest = 0;
  const auto consider = [&](const std::string& link, const urdf::Geometry& g, const Isometry3d& at,
                            const std::string& element) {
    const std::optional<ShapePoints> shape = shape_points(link, g, at, element, quiet);
    if (!shape) return;
    for (const Vector3d& p : shape->points) {
      if (p.norm() > farthest) {
        farthest = p.norm();
        best = FarEnd{link, shape->shape, p, shape->thinnest};
      }
    }
  };
  for (const bool visual : {false, true}) {
    for (const auto& [name, frame] : tip.links) {
      if (!only_link.empty() && name != only_link) continue;
      const urdf::Link& link = *model_.getLink(name);
      if (!visual) {
        for (const urdf::CollisionSharedPtr& c : link.collision_array) {
          if (c && c->geometry)
            consider(name, *c->geometry, frame * to_isometry(c->origin), "collision");
        }
      } else {
        for (const urdf::VisualSharedPtr& v : link.visual_array) {
          if (v && v->geometry)
            consider(name, *v->geometry, frame * to_isometry(v->origin), "visual");
        }
      }
    }
    if (best) return best;
  }
  return best;
}

std::vector<Visual> Importer::visuals_of(const MergedBody& body) const {
  std::vector<Visual> out;
  for (const auto& [name, frame] : body.links) {
    for (const urdf::VisualSharedPtr& v : model_.getLink(name)->visual_array) {
      if (!v || !v->geometry) continue;
      Visual visual;
      const Isometry3d where = frame * to_isometry(v->origin);
      visual.position = where.translation();
      visual.rotation = where.linear();
      const urdf::Geometry& g = *v->geometry;
      if (g.type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(g);
        visual.size = {b.dim.x, b.dim.y, b.dim.z};
      } else if (g.type == urdf::Geometry::SPHERE) {
        visual.kind = Visual::Kind::Sphere;
        visual.size = {static_cast<const urdf::Sphere&>(g).radius, 0, 0};
      } else if (g.type == urdf::Geometry::CYLINDER) {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        visual.kind = Visual::Kind::Cylinder;
        visual.size = {c.radius, c.length, 0};
      } else if (g.type == urdf::Geometry::MESH) {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        visual.kind = Visual::Kind::Mesh;
        visual.mesh = resolve_resource(m.filename);
        visual.size = {m.scale.x, m.scale.y, m.scale.z};
        if (!why_missing(visual.mesh).empty()) continue;
        visual.mesh = fs::absolute(visual.mesh).lexically_normal().string();
      } else {
        continue;
      }
      out.push_back(std::move(visual));
    }
  }
  return out;
}

void Importer::check_visual_meshes(const urdf::Link& link) {
  for (const urdf::VisualSharedPtr& v : link.visual_array) {
    if (!v || !v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;
    const std::string& file = static_cast<const urdf::Mesh&>(*v->geometry).filename;
    const std::string missing = why_missing(resolve_resource(file));
    if (!missing.empty()) {
      warn("link '" + link.name + "': visual mesh '" + file + "' " + missing +
           "; visuals are not simulated, so nothing else changes");
    }
  }
}

std::string Importer::why_missing(const std::string& resolved) {
  if (resolved.empty()) {
    return "not found (no package path for it; set package_paths in the overlay or "
           "ROS_PACKAGE_PATH)";
  }
  std::error_code ec;
  return fs::exists(resolved, ec) ? "" : "not found at " + resolved;
}

std::string Importer::resolve_resource(const std::string& uri) const {
  const std::string package = "package://";
  if (uri.rfind(package, 0) == 0) {
    const std::string rest = uri.substr(package.size());
    const std::string name = rest.substr(0, rest.find('/'));
    const std::string inside = rest.size() > name.size() ? rest.substr(name.size() + 1) : "";
    if (auto it = overlay_.package_paths.find(name); it != overlay_.package_paths.end()) {
      return (fs::path(it->second) / inside).string();
    }
    if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
      std::istringstream dirs(ros);
      std::string dir;
      while (std::getline(dirs, dir, ':')) {
        const fs::path candidate = fs::path(dir) / name / inside;
        std::error_code ec;
        if (!dir.empty() && fs::exists(candidate, ec)) return candidate.string();
      }
    }
    return "";
  }
  const std::string file = "file://";
  if (uri.rfind(file, 0) == 0) return uri.substr(file.size());
  return (fs::path(path_).parent_path() / uri).string();
}

}  // namespace gaitlab::urdf_detail
