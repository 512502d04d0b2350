#include "robot_info.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "gaitlab/export/mjcf_export.hpp"
#include "gaitlab/export/urdf_export.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/urdf_import.hpp"

namespace gaitlab::cli {
namespace {

std::string format(const char* fmt, double a) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, a);
  return text;
}

std::string angle(double a) {
  return std::isfinite(a) ? format("%.4f", a) : (a > 0 ? "inf" : "-inf");
}

// The step and servo params every backend declares (backend_support.hpp), at their defaults:
// what physics.ode and physics.mujoco derive their servo gains from.
Params servo_defaults() {
  static constexpr ParamSpec kServoParams[] = {kTimestepParam, kServoKpParam, kServoKdParam,
                                               kServoModeParam};
  Diagnostics diagnostics;
  return validate_params(kServoParams, YAML::Node(), {"", "physics.params", ""}, diagnostics);
}

}  // namespace

std::string robot_info(const RobotModel& robot) {
  std::ostringstream out;
  const Inertial& body = robot.body().inertial;
  out << "robot " << robot.name() << " (" << robot.source_file() << ")\n"
      << "  legs " << robot.leg_count() << ", joints " << robot.joint_count() << ", total mass "
      << format("%.4f", robot.total_mass()) << " kg (body " << format("%.4f", body.mass) << " kg)\n"
      << "  standing height " << format("%.4f", stance_body_height(robot))
      << " m (body frame over flat ground)\n";
  if (robot.step_room() > 0) {
    // What the gaits' stride and step height are fitted to (docs/robots.md, "Stance and stride").
    out << "  step room " << format("%.4f", robot.step_room())
        << " m (the least half stride every leg can make about its stance foot)\n";
  }
  if (robot.leg_count() >= 4) {
    // How far inside its feet a crawl's sway keeps it (docs/robots.md, "The crawl's sway").
    out << "  crawl sway margin " << format("%.4f", crawl_sway_margin(robot))
        << " m (2 cm, at most a third of the least inradius of its stance feet with one lifted)\n";
  }
  // Where its legs cannot carry the body every way (docs/walking.md): said, as it changes how
  // the robot sways and is steered.
  if (const BodyDirections d = body_directions(robot); d.dimensions < 2) {
    out << "  body moves "
        << (d.dimensions == 1
                ? "along [" + format("%.3f", d.line.x()) + ", " + format("%.3f", d.line.y()) +
                      "] only (legs that step in parallel planes: steered, no side steps)"
                : std::string("no way over its standing feet (their legs share no direction)"))
        << "\n";
  }
  const Params backend_defaults = servo_defaults();
  for (const LegModel& leg : robot.legs()) {
    const Eigen::Vector3d foot = standing_foot(leg);
    double mass = 0;
    for (const JointModel& j : leg.joints) mass += j.link.mass;
    out << "  leg " << leg.name << ": " << leg.joint_count() << " joints"
        << (leg.yaw_pitch_pitch ? " (the chapter's topology: analytic kernels)" : "") << ", mass "
        << format("%.4f", mass) << " kg, foot radius " << format("%.4f", leg.foot_radius)
        << " m, foot friction x" << format("%.3g", leg.foot_friction) << ", reach "
        << format("%.4f", leg_reach(leg)) << " m\n"
        << "    mount [" << format("%.4f", leg.mount.x()) << ", " << format("%.4f", leg.mount.y())
        << ", " << format("%.4f", leg.mount.z()) << "], standing foot [" << format("%.4f", foot.x())
        << ", " << format("%.4f", foot.y()) << ", " << format("%.4f", foot.z())
        << "] (body frame)\n";
    for (int k = 0; k < leg.joint_count(); ++k) {
      const JointModel& j = leg.joints[static_cast<std::size_t>(k)];
      const Eigen::Vector3d axis = leg.mount_rotation * leg_frames(leg, leg.stance).joint_axis[k];
      out << "    " << j.name << ": axis (body, standing) [" << format("%.3f", axis.x()) << ", "
          << format("%.3f", axis.y()) << ", " << format("%.3f", axis.z()) << "], limits ["
          << angle(j.lower) << ", " << angle(j.upper) << "] rad, stance " << angle(leg.stance[k])
          << " rad, peak " << format("%.3g", j.max_torque) << " N m, "
          << (std::isfinite(j.max_speed) ? format("%.3g", j.max_speed) : std::string("inf"))
          << " rad/s, link mass " << format("%.4f", j.link.mass) << " kg\n"
          << "      servo kp " << format("%.4g", j.servo_kp)
          << (j.servo.kp_derived ? " (derived)" : "") << " kd " << format("%.4g", j.servo_kd)
          << (j.servo.kd_derived ? " (derived)" : "") << ": bandwidth "
          << format("%.3g", std::sqrt(j.servo_kp / j.servo.swing_inertia)) << " rad/s in swing ("
          << format("%.3g", j.servo.swing_inertia) << " kg m^2), "
          << format("%.3g", std::sqrt(j.servo_kp / j.servo.stance_inertia)) << " in stance ("
          << format("%.3g", j.servo.stance_inertia) << "), sag "
          << format("%.3g", j.servo.stance_load / j.servo_kp) << " rad under "
          << format("%.3g", j.servo.stance_load) << " N m of load\n";
      if (j.servo.kp_derived || j.servo.kd_derived) {
        // What ODE and MuJoCo apply by default to derived gains (backend_support.hpp).
        const ServoGains g = implicit_servo_gains(j, backend_defaults, kServoReferenceStep);
        out << "      solved with the step (physics.ode, physics.mujoco): kp "
            << format("%.4g", g.kp) << " kd " << format("%.4g", g.kd) << ": bandwidth "
            << format("%.3g", std::sqrt(g.kp / j.servo.swing_inertia)) << " rad/s in swing, "
            << format("%.3g", std::sqrt(g.kp / j.servo.stance_inertia)) << " in stance\n";
      }
    }
  }
  if (robot.warnings().empty()) {
    out << "warnings: none\n";
  } else {
    for (const std::string& w : robot.warnings()) out << "warning: " << w << "\n";
  }
  return out.str();
}

std::string export_robot(const RobotModel& robot, const std::string& out_urdf) {
  const std::string overlay = overlay_path_for(out_urdf);
  write_file_atomically(out_urdf, export_urdf(robot));
  write_file_atomically(overlay, export_overlay(robot));
  return out_urdf + "\n" + overlay;
}

std::string export_robot_mjcf(const RobotModel& robot, const std::string& out_xml,
                              const Params& mujoco_params) {
  MjcfStart start;
  start.body_position = {0, 0, stance_body_height(robot)};
  start.q = robot.standing_q();
  start.joint_friction = true;
  // The servo physics.mujoco applies with these params, as actuators the model carries.
  const MjcfOptions options = mjcf_options(mujoco_params);
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    const JointModel& joint = robot.joint(j);
    start.servos.push_back(servo_solved_with_step(joint, mujoco_params)
                               ? implicit_servo_gains(joint, mujoco_params, options.timestep)
                               : servo_gains(joint, mujoco_params, options.timestep));
  }
  // Flat ground of 10 m by 10 m at the terrains' default friction, the robot standing on it.
  const Heightfield ground = Heightfield::flat(10, 0.1, 0, 0.8);
  const std::filesystem::path xml(out_xml);
  const std::string stem = xml.stem().string();
  const MjcfModel model = robot_mjcf(robot, ground, options, start, stem);
  const std::string bin = (xml.parent_path() / model.hfield_file).string();
  write_file_atomically(bin, std::string(model.hfield_bytes.begin(), model.hfield_bytes.end()));
  write_file_atomically(out_xml, model.xml);
  return out_xml + "\n" + bin;
}

}  // namespace gaitlab::cli
