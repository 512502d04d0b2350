// A robot on a terrain as MuJoCo's MJCF: the model physics.mujoco builds and
// `gaitlab robot export --format mjcf` writes, from one generator, so the model a user opens
// in MuJoCo's viewer is the one the backend ran. Text only: no MuJoCo dependency here.
//
// The model: the body with a free joint (welded to the world for a fixed base), each leg a
// chain of bodies whose frames are gaitlab's link frames, so MuJoCo's hinge angles are
// gaitlab's q; hinges on the model's axes with its limits and viscous damping (MuJoCo
// integrates the damping implicitly); the model's masses and inertias as explicit inertials
// (nothing from geoms); a sphere at each foot; the body's collision shapes; thin capsules
// along the links for the viewer only (they neither collide nor weigh). The terrain is an
// hfield whose samples are the Heightfield's cell centres (MuJoCo's row r, column c is
// gaitlab's cell (c, r)), elevations normalised to [0, 1] over the terrain's height range,
// stored in MuJoCo's binary hfield file format. Contacts take their parameters from the
// robot's geoms (priority 1): friction the terrain's coefficient times the foot's factor,
// and the backend's solref and solimp; joint limits use the same solref and solimp.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// MJCF's <option> and the contact parameters, from physics.mujoco's params (the plugin
// declares them; `robot export --format mjcf` reads their defaults from its schema, so the
// exported model and a run on the backend's defaults agree).
struct MjcfOptions {
  double timestep = 0;     // s
  std::string integrator;  // MJCF spelling: Euler, implicit, RK4
  std::string cone;        // elliptic, pyramidal
  std::string solver;      // Newton, CG, PGS
  int iterations = 0;
  double tolerance = 0;
  double impratio = 0;
  int noslip_iterations = 0;
  double solref[2] = {};  // time constant s, damping ratio
  double solimp[3] = {};  // dmin, dmax, width m
};
// From physics.mujoco's validated params.
MjcfOptions mjcf_options(const Params& params);

// Where the world starts: the body's pose (its frame, not its centre of mass) and whether
// it is welded there; the joint angles of the model's "stance" keyframe.
struct MjcfStart {
  Eigen::Vector3d gravity{0, 0, -9.80665};
  Eigen::Vector3d body_position{0, 0, 0};
  Eigen::Quaterniond body_orientation = Eigen::Quaterniond::Identity();
  bool fixed_base = false;
  Eigen::VectorXd q;  // rad, per joint
  // Per joint, the gains of a position actuator to write (`robot export --format mjcf`, so
  // the model stands in MuJoCo's own viewer): force kp (ctrl - q) within the joint's peak
  // torque, kd added to the joint's damping, the keyframe's ctrl the stance. Empty: no
  // actuators (physics.mujoco applies its servo itself).
  std::vector<ServoGains> servos;
  // Each joint's dry friction as MuJoCo's frictionloss (`robot export --format mjcf`: the
  // file says what the robot is). physics.mujoco leaves it out: no backend simulates joint
  // friction yet, and the engines are to differ only in their physics.
  bool joint_friction = false;
};

struct MjcfModel {
  std::string xml;                 // refers to hfield_file by name
  std::string hfield_file;         // "<stem>.hfield.bin"
  std::vector<char> hfield_bytes;  // MuJoCo's custom format: int32 nrow, ncol; float32 data
};

// The model. `stem` names the files (stem.xml, stem.hfield.bin). Throws
// std::invalid_argument where MJCF cannot say what the terrain holds: friction that varies
// from cell to cell (an MJCF geom has one coefficient).
MjcfModel robot_mjcf(const RobotModel& robot, const Heightfield& terrain,
                     const MjcfOptions& options, const MjcfStart& start, const std::string& stem);

// MJCF's names of the model's parts, which the backend looks up.
std::string mjcf_foot_geom(const LegModel& leg);  // the foot sphere
inline constexpr const char* kMjcfBody = "body";
inline constexpr const char* kMjcfTerrain = "terrain";

}  // namespace gaitlab
