// The MJCF generator of mjcf_export.hpp.
#include "gaitlab/export/mjcf_export.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "../common/xml_text.hpp"

namespace gaitlab {
namespace {

using xml::escaped;
using xml::num;
using xml::triple;

// MuJoCo's quaternion order: w x y z.
std::string quat(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(rotation).normalized();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string frame(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  std::string s = "pos=\"" + triple(position) + "\"";
  if (!rotation.isIdentity(0.0)) s += " quat=\"" + quat(rotation) + "\"";
  return s;
}

std::string inertial(const Inertial& in) {
  const Eigen::Matrix3d& i = in.inertia;
  return "<inertial pos=\"" + triple(in.com) + "\" mass=\"" + num(in.mass) + "\" fullinertia=\"" +
         num(i(0, 0)) + " " + num(i(1, 1)) + " " + num(i(2, 2)) + " " + num(i(0, 1)) + " " +
         num(i(0, 2)) + " " + num(i(1, 2)) + "\"/>";
}

std::string solref(const MjcfOptions& o) {
  return num(o.solref[0]) + " " + num(o.solref[1]);
}
std::string solimp(const MjcfOptions& o) {
  return num(o.solimp[0]) + " " + num(o.solimp[1]) + " " + num(o.solimp[2]);
}

// The contact parameters of a robot geom: it decides its contacts with the terrain.
std::string contact(const MjcfOptions& o, double friction) {
  return "contype=\"2\" conaffinity=\"1\" priority=\"1\" condim=\"3\" friction=\"" + num(friction) +
         " 0 0\" solref=\"" + solref(o) + "\" solimp=\"" + solimp(o) + "\" margin=\"0\"";
}

std::string body_shape(const BodyShape& s, const MjcfOptions& o, double friction) {
  std::string geometry;
  switch (s.kind) {
    case BodyShape::Kind::Box:
      geometry = "type=\"box\" size=\"" + triple(0.5 * s.size) + "\"";
      break;
    case BodyShape::Kind::Sphere:
      geometry = "type=\"sphere\" size=\"" + num(s.size.x()) + "\"";
      break;
    case BodyShape::Kind::Cylinder:
      geometry = "type=\"cylinder\" size=\"" + num(s.size.x()) + " " + num(0.5 * s.size.y()) + "\"";
      break;
  }
  return "<geom " + geometry + " " + frame(s.position, s.rotation) + " " + contact(o, friction) +
         " rgba=\"0.6 0.6 0.7 1\"/>";
}

// A thin capsule from the link's frame to `to` (the next joint or the foot), for the viewer.
std::string link_visual(const Eigen::Vector3d& to) {
  if (to.norm() < 1e-6) return "";
  return "<geom type=\"capsule\" fromto=\"0 0 0 " + triple(to) +
         "\" size=\"0.006\" contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.8 0.5 0.2 1\"/>";
}

std::string joint_limits(const JointModel& j, const MjcfOptions& o) {
  if (!std::isfinite(j.lower) || !std::isfinite(j.upper)) return " limited=\"false\"";
  return " limited=\"true\" range=\"" + num(j.lower) + " " + num(j.upper) + "\" solreflimit=\"" +
         solref(o) + "\" solimplimit=\"" + solimp(o) + "\"";
}

// `servos`: the robot's servo gains per joint (MjcfStart::servos), whose kd joins the joint's
// damping; empty: the joint's own damping alone. `friction`: each joint's dry friction as
// frictionloss (MjcfStart::joint_friction).
void write_leg(std::ostringstream& out, const LegModel& leg, const MjcfOptions& o,
               double terrain_friction, const std::vector<ServoGains>& servos, bool friction) {
  std::string indent = "    ";
  for (int i = 0; i < leg.joint_count(); ++i) {
    const JointModel& j = leg.joints[static_cast<std::size_t>(i)];
    const std::size_t index = static_cast<std::size_t>(leg.first_joint + i);
    const double damping = j.damping + (servos.empty() ? 0.0 : servos.at(index).kd);
    indent += "  ";
    // The first joint's frame is the leg frame, placed by the mount (its origin is the
    // identity there, kept for a model that says otherwise).
    const Eigen::Vector3d position =
        i == 0 ? Eigen::Vector3d(leg.mount + leg.mount_rotation * j.origin) : j.origin;
    const Eigen::Matrix3d rotation =
        i == 0 ? Eigen::Matrix3d(leg.mount_rotation * j.origin_rotation) : j.origin_rotation;
    out << indent << "<body name=\"" << escaped(j.name) << "\" " << frame(position, rotation)
        << ">\n";
    out << indent << "  <joint name=\"" << escaped(j.name) << "\" type=\"hinge\" axis=\""
        << triple(j.axis) << "\"" << joint_limits(j, o) << " damping=\"" << num(damping) << "\"";
    if (friction && j.friction > 0) out << " frictionloss=\"" << num(j.friction) << "\"";
    out << "/>\n";
    out << indent << "  " << inertial(j.link) << "\n";
    const bool last = i + 1 == leg.joint_count();
    const Eigen::Vector3d next =
        last ? leg.foot : leg.joints[static_cast<std::size_t>(i) + 1].origin;
    if (const std::string visual = link_visual(next); !visual.empty()) {
      out << indent << "  " << visual << "\n";
    }
    if (last) {
      out << indent << "  <geom name=\"" << escaped(mjcf_foot_geom(leg))
          << "\" type=\"sphere\" size=\"" << num(leg.foot_radius) << "\" pos=\"" << triple(leg.foot)
          << "\" " << contact(o, terrain_friction * leg.foot_friction)
          << " rgba=\"0.2 0.2 0.2 1\"/>\n";
    }
  }
  for (int i = leg.joint_count(); i > 0; --i) {
    out << indent << "</body>\n";
    indent.resize(indent.size() - 2);
  }
}

// The one friction coefficient of the terrain, or an error naming where it differs.
double uniform_friction(const Heightfield& t) {
  const double first = t.friction_at(0, 0);
  for (int iy = 0; iy < t.ny(); ++iy) {
    for (int ix = 0; ix < t.nx(); ++ix) {
      if (t.friction_at(ix, iy) != first) {
        std::ostringstream why;  // short numbers: a message, not a model
        why << "the terrain's friction varies from cell to cell (" << first << " at cell (0, 0), "
            << t.friction_at(ix, iy) << " at (" << ix << ", " << iy
            << ")); an MJCF geom has one friction coefficient";
        throw std::invalid_argument(why.str());
      }
    }
  }
  return first;
}

std::vector<char> hfield_bytes(const Heightfield& t) {
  const double range = t.max_height() - t.min_height();
  const std::int32_t rows = t.ny(), cols = t.nx();
  std::vector<char> bytes(8 + 4 * static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  std::memcpy(bytes.data(), &rows, 4);
  std::memcpy(bytes.data() + 4, &cols, 4);
  std::size_t at = 8;
  for (const double h : t.heights()) {
    const auto unit = static_cast<float>(range > 0 ? (h - t.min_height()) / range : 0.0);
    std::memcpy(bytes.data() + at, &unit, 4);
    at += 4;
  }
  return bytes;
}

}  // namespace

std::string mjcf_foot_geom(const LegModel& leg) {
  return leg.name + "_foot";
}

MjcfOptions mjcf_options(const Params& p) {
  MjcfOptions o;
  o.timestep = p.real("timestep");
  const std::string& integrator = p.text("integrator");
  o.integrator = integrator == "euler" ? "Euler" : integrator == "rk4" ? "RK4" : "implicit";
  o.cone = p.text("cone");
  const std::string& solver = p.text("solver");
  o.solver = solver == "newton" ? "Newton" : solver == "cg" ? "CG" : "PGS";
  o.iterations = static_cast<int>(p.integer("iterations"));
  o.tolerance = p.real("tolerance");
  o.impratio = p.real("impratio");
  o.noslip_iterations = static_cast<int>(p.integer("noslip_iterations"));
  // The ground as stiff as the step integrates: MuJoCo's floor for a time constant is two
  // timesteps, and a softer ground is softer than a small robot's legs (docs/physics.md).
  const double timeconst = p.real("contact_timeconst");
  o.solref[0] = timeconst > 0 ? timeconst : 2 * o.timestep;
  o.solref[1] = p.real("contact_dampratio");
  o.solimp[0] = p.real("contact_dmin");
  o.solimp[1] = p.real("contact_dmax");
  o.solimp[2] = p.real("contact_width");
  return o;
}

MjcfModel robot_mjcf(const RobotModel& robot, const Heightfield& terrain, const MjcfOptions& o,
                     const MjcfStart& start, const std::string& stem) {
  const double friction = uniform_friction(terrain);
  MjcfModel model;
  model.hfield_file = stem + ".hfield.bin";
  model.hfield_bytes = hfield_bytes(terrain);
  const double half_x = 0.5 * (terrain.nx() - 1) * terrain.resolution();
  const double half_y = 0.5 * (terrain.ny() - 1) * terrain.resolution();
  const double range = terrain.max_height() - terrain.min_height();
  const std::size_t contacts = 20 * (robot.leg_count() + robot.body().shapes.size());

  std::ostringstream out;
  out << "<mujoco model=\"" << escaped(robot.name()) << "\">\n"
      << "  <!-- Written by gaitlab from "
      << escaped(std::filesystem::path(robot.source_file()).filename().string())
      << ": the model physics.mujoco builds. -->\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option timestep=\"" << num(o.timestep) << "\" gravity=\"" << triple(start.gravity)
      << "\" integrator=\"" << o.integrator << "\" cone=\"" << o.cone << "\" solver=\"" << o.solver
      << "\" iterations=\"" << o.iterations << "\" tolerance=\"" << num(o.tolerance)
      << "\" impratio=\"" << num(o.impratio) << "\" noslip_iterations=\"" << o.noslip_iterations
      << "\"/>\n"
      // Room for 20 contacts per foot and body shape (a sphere on an hfield touches up to
      // a few triangle prisms), three rows each, and two limit rows per joint: mjData's
      // buffers are sized by these, and zeroing a larger one costs every build.
      << "  <size nconmax=\"" << contacts << "\" njmax=\"" << 3 * contacts + 2 * robot.joint_count()
      << "\"/>\n"
      << "  <asset>\n    <hfield name=\"" << kMjcfTerrain << "\" file=\""
      << escaped(model.hfield_file) << "\" size=\"" << num(half_x) << " " << num(half_y) << " "
      << num(range > 0 ? range : 1.0) << " 0.1\"/>\n  </asset>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"" << kMjcfTerrain << "\" type=\"hfield\" hfield=\"" << kMjcfTerrain
      << "\" pos=\"" << num(terrain.origin().x() + half_x) << " "
      << num(terrain.origin().y() + half_y) << " " << num(terrain.min_height())
      << "\" contype=\"1\" conaffinity=\"1\" friction=\"0 0 0\" rgba=\"0.45 0.55 0.4 1\"/>\n"
      << "    <body name=\"" << kMjcfBody << "\" "
      << frame(start.body_position, start.body_orientation.toRotationMatrix()) << ">\n";
  if (!start.fixed_base) out << "      <freejoint name=\"" << kMjcfBody << "\"/>\n";
  out << "      " << inertial(robot.body().inertial) << "\n";
  for (const BodyShape& s : robot.body().shapes)
    out << "      " << body_shape(s, o, friction) << "\n";
  if (!start.servos.empty() && start.servos.size() != robot.joint_count()) {
    throw std::invalid_argument("robot_mjcf: " + std::to_string(start.servos.size()) +
                                " servos for " + std::to_string(robot.joint_count()) + " joints");
  }
  for (const LegModel& leg : robot.legs()) {
    write_leg(out, leg, o, friction, start.servos, start.joint_friction);
  }
  out << "    </body>\n  </worldbody>\n";
  if (!start.servos.empty()) {
    // A position servo per joint, force = kp (ctrl - q) within the actuator's peak torque;
    // its kd is in the joint's damping above, which MuJoCo integrates implicitly.
    out << "  <actuator>\n";
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const JointModel& joint = robot.joint(j);
      const double kp = start.servos[j].kp;
      out << "    <general name=\"" << escaped(joint.name) << "\" joint=\"" << escaped(joint.name)
          << "\" gainprm=\"" << num(kp) << "\" biastype=\"affine\" biasprm=\"0 " << num(-kp)
          << " 0\"";
      if (joint.max_torque > 0) {
        out << " forcelimited=\"true\" forcerange=\"" << num(-joint.max_torque) << " "
            << num(joint.max_torque) << "\"";
      }
      out << "/>\n";
    }
    out << "  </actuator>\n";
  }
  if (start.q.size() == static_cast<Eigen::Index>(robot.joint_count())) {
    out << "  <keyframe>\n    <key name=\"stance\" qpos=\"";
    if (!start.fixed_base) {
      const Eigen::Quaterniond& q = start.body_orientation;
      out << triple(start.body_position) << " " << num(q.w()) << " " << num(q.x()) << " "
          << num(q.y()) << " " << num(q.z());
    }
    for (Eigen::Index j = 0; j < start.q.size(); ++j) {
      out << (j == 0 && start.fixed_base ? "" : " ") << num(start.q[j]);
    }
    out << "\"";
    if (!start.servos.empty()) {  // the servos held at the stance
      out << " ctrl=\"";
      for (Eigen::Index j = 0; j < start.q.size(); ++j)
        out << (j == 0 ? "" : " ") << num(start.q[j]);
      out << "\"";
    }
    out << "/>\n  </keyframe>\n";
  }
  out << "</mujoco>\n";
  model.xml = out.str();
  return model;
}

}  // namespace gaitlab
