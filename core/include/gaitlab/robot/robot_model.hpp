// The immutable description of a legged robot: a floating body and N legs, each a serial
// chain of 2 to 6 revolute joints with any axes and any fixed transforms between them,
// ending in a spherical foot. Built once from a robot file (gaitlab's YAML or a URDF) and
// never changed, so one model can serve many runs (MuJoCo's mjModel, Pinocchio's Model).
//
// Frames: a leg frame is its first joint's frame at zero angle, placed in the body frame by
// the leg's mount. Joint i's frame is its link's frame: at q = 0 it sits at `origin` in the
// previous link's frame (the leg frame for the first joint, whose origin is the identity),
// and the joint turns it about `axis` (unit, in the joint's own frame).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace gaitlab {

// The most joints a leg may have: the size every per-leg kernel works in without
// allocating (Eigen's fixed maximum sizes).
inline constexpr int kMaxLegJoints = 6;
using LegVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegJoints, 1>;
using LegJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxLegJoints>;
using LegMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                kMaxLegJoints, kMaxLegJoints>;

// A rigid body's mass properties in its own frame.
struct Inertial {
  double mass = 0;                                    // kg
  Eigen::Vector3d com{0, 0, 0};                       // m, centre of mass
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2, about the com
};

// How a link looks (a URDF's <visual>): drawn by the replay page, never simulated.
struct Visual {
  enum class Kind { Box, Sphere, Cylinder, Mesh };
  Kind kind = Kind::Box;
  Eigen::Vector3d position{0, 0, 0};  // m, in the link's frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d size{0, 0, 0};  // box: extents; sphere: (radius, -, -); cylinder: (radius,
                                  // length along its z, -); mesh: the file's scale
  std::string mesh;               // mesh: the file, resolved (absolute)
};

// What a joint's servo moves and holds in the standing posture, from which its gains are
// derived (RobotModel; docs/robots.md, "Servo gains").
struct ServoDerivation {
  double swing_inertia = 0;   // kg m^2, the least the joint moves (leg in the air, body free)
  double stance_inertia = 0;  // kg m^2, the most: swing plus the body's share about the foot
  double stance_load = 0;     // N m, the gravity torque of that share in the stance
  bool kp_derived = false;    // servo_kp derived (the robot file gave none)
  bool kd_derived = false;    // servo_kd derived
};

// One revolute joint of a leg and the link it moves.
struct JointModel {
  std::string name;                 // "L1_coxa", a URDF joint's name
  Eigen::Vector3d origin{0, 0, 0};  // m, in the previous link's frame
  Eigen::Matrix3d origin_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis{0, 0, 1};  // unit, in this joint's frame
  double lower = 0;               // rad
  double upper = 0;               // rad
  double max_torque = 0;          // N m, actuator peak torque
  double max_speed = 0;           // rad/s, actuator peak speed
  double damping = 0;             // N m s/rad, viscous joint damping
  double friction = 0;            // N m, dry (Coulomb) joint friction: URDF <dynamics friction>
  double armature = 0;            // kg m^2, reflected rotor inertia (used to derive servo gains)
  // The position servo's gains, N m/rad and N m s/rad. Left 0 by a robot file, they are
  // derived (see RobotModel).
  double servo_kp = 0;
  double servo_kd = 0;
  ServoDerivation servo;
  Inertial link;                // the link this joint moves, in this joint's frame
  std::vector<Visual> visuals;  // how that link looks, in this joint's frame; may be empty
};

// The yaw-pitch-pitch leg, the chapter's (a coxa about z, then a femur and a tibia about the
// horizontal axis normal to the leg plane, links along x): its link lengths, for the closed
// forms of its kinematics and dynamics (namespace yaw_pitch_pitch).
struct YawPitchPitchLeg {
  double coxa = 0, femur = 0, tibia = 0;  // m
};

// A three-joint leg whose second and third joints turn about parallel axes: a hip, then a
// thigh and a knee that move the foot in one plane (most legged robots' legs, both sample
// URDFs'). Its inverse kinematics has a closed form; these are the constants it needs, all
// in the hip's link frame (the first joint's, after its rotation), at zero thigh and knee angles.
struct ParallelPairLeg {
  Eigen::Vector3d axis{0, 1, 0};     // unit, the thigh's axis; the knee's is knee_sign * axis
  double knee_sign = 1;              // +1 or -1
  Eigen::Vector3d thigh{0, 0, 0};    // m, the thigh joint's point
  double plane_offset = 0;           // m, axis . the foot: the same at every thigh and knee angle
  Eigen::Vector3d to_knee{0, 0, 0};  // m, thigh joint to knee joint, across the axis
  Eigen::Vector3d to_foot{0, 0, 0};  // m, knee joint to foot, across the axis
};

// The largest foot friction factor a robot file may give (terrains cap their coefficient at 10).
inline constexpr double kMaxFootFriction = 10;

struct LegModel {
  std::string name;                                              // "L1", "front_left", ...
  Eigen::Vector3d mount{0, 0, 0};                                // m, leg frame in body frame
  Eigen::Matrix3d mount_rotation = Eigen::Matrix3d::Identity();  // leg frame to body frame
  std::vector<JointModel> joints;                                // proximal to distal
  Eigen::Vector3d foot{0, 0, 0};  // m, foot sphere's centre in the last link's frame
  double foot_radius = 0;         // m
  // A factor on the terrain's friction coefficient under this foot: a contact's coefficient
  // is terrain x foot (the product, as Bullet combines materials); 1 keeps the terrain's.
  double foot_friction = 1;
  LegVector stance;              // rad, the standing posture
  Eigen::Index first_joint = 0;  // this leg's first entry in the robot's joint vectors
  // Set when the chain is a yaw-pitch-pitch leg: the closed-form kernels then apply.
  std::optional<YawPitchPitchLeg> yaw_pitch_pitch;
  // Set when the chain has a parallel thigh and knee: the closed-form inverse kinematics applies.
  std::optional<ParallelPairLeg> parallel_pair;

  int joint_count() const { return static_cast<int>(joints.size()); }
};

// A collision shape of the body, in the body frame.
struct BodyShape {
  enum class Kind { Box, Sphere, Cylinder };
  Kind kind = Kind::Box;
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d size{0, 0, 0};  // box: extents; sphere: (radius, -, -); cylinder: (radius,
                                  // length along its z, -)
};

// The physics step the derived servo gains stored in JointModel are made for, s (the
// backends' default); a backend derives them anew for its own step (servo_gains in
// backend_support.hpp).
inline constexpr double kServoReferenceStep = 0.001;
// The error at which a derived servo asks for the actuator's peak torque, rad, at least:
// stiffer it need not be, past that it saturates.
inline constexpr double kServoSaturationBand = 0.1;
// A derived servo's natural frequency times the step, at most, on the least inertia the joint
// moves: a PD applied explicitly is stable below about 1 (semi-implicit Euler at critical
// damping); 0.2 leaves the margin of its inertia being smaller than the model says.
inline constexpr double kServoStepBandwidth = 0.2;
// A derived servo's damping times the step over that inertia, at most (explicit damping is
// stable below 2).
inline constexpr double kServoStepDamping = 0.5;

struct BodyModel {
  Inertial inertial;              // in the body frame
  std::vector<BodyShape> shapes;  // collision; may be empty
  std::vector<Visual> visuals;    // how it looks; may be empty
};

class RobotModel {
 public:
  // Checks the chains (2..kMaxLegJoints joints, unit axes, stance within limits), sets each
  // leg's first_joint, detects the chapter's topology and derives the servo gains a joint
  // lacks (derive_servo_gains). Throws std::invalid_argument.
  RobotModel(std::string name, BodyModel body, std::vector<LegModel> legs, std::string source_file);

  const std::string& name() const { return name_; }
  const BodyModel& body() const { return body_; }
  const std::vector<LegModel>& legs() const { return legs_; }
  const LegModel& leg(std::size_t i) const { return legs_.at(i); }
  std::size_t leg_count() const { return legs_.size(); }
  std::size_t joint_count() const { return joint_count_; }
  // Index of the leg called `name`, or -1.
  int leg_index(const std::string& name) const;
  // Every joint's standing angle, in joint order, rad.
  const Eigen::VectorXd& standing_q() const { return standing_q_; }
  // Joint `j` of the robot's joint vectors (leg by leg, proximal to distal).
  const JointModel& joint(std::size_t j) const;
  double total_mass() const { return total_mass_; }
  const std::string& source_file() const { return source_file_; }
  // Warnings the loader had (a foot without a sphere, a repaired inertia, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }
  void add_warning(std::string warning) { warnings_.push_back(std::move(warning)); }
  // The largest half stride every leg can make about its derived stance foot within its
  // joint limits (m; the URDF importer's stance search), or 0 when the stance was given. A
  // gait's stride and step height default to it (docs/robots.md, "Stance and stride").
  double step_room() const { return step_room_; }
  void set_step_room(double metres) { step_room_ = metres; }

 private:
  std::string name_;
  BodyModel body_;
  std::vector<LegModel> legs_;
  std::vector<std::pair<std::size_t, std::size_t>> joint_index_;  // (leg, joint in leg)
  Eigen::VectorXd standing_q_;
  std::size_t joint_count_ = 0;
  double total_mass_ = 0;
  std::string source_file_;
  std::vector<std::string> warnings_;
  double step_room_ = 0;
};

// Whether a leg is a yaw-pitch-pitch chain (the chapter's); its link lengths if so.
std::optional<YawPitchPitchLeg> yaw_pitch_pitch_topology(const LegModel& leg);
// Whether a leg's thigh and knee turn about parallel axes (with a hip that moves their plane);
// its constants if so.
std::optional<ParallelPairLeg> parallel_pair_topology(const LegModel& leg);

// Reads a robot file: gaitlab's YAML (see configs/robots/hexapod.yaml) or, for a file ending
// in .urdf, a URDF with an optional overlay beside it (see urdf_import.hpp). Throws
// InputError listing every error with file:line:column and the key path.
RobotModel load_robot_file(const std::string& path);
// The same for robot YAML held in memory; `source_name` stands in for the file name.
RobotModel load_robot_text(const std::string& text, const std::string& source_name);

}  // namespace gaitlab
