// The immutable description of a legged robot: a floating body and N legs of three
// revolute joints (BodyCoxa, CoxaFemur, FemurTibia). Built once from a robot file and never
// changed, so one model can serve many runs (MuJoCo's mjModel, Pinocchio's Model).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace gaitlab {

// One rigid link of a leg. Its frame has x along the link from its proximal joint.
struct LinkModel {
  double length = 0;                 // m, joint to next joint (tibia: joint to foot centre)
  double mass = 0;                   // kg
  Eigen::Vector3d com{0, 0, 0};      // m, centre of mass in the link frame
  Eigen::Vector3d inertia{0, 0, 0};  // kg m^2, principal moments about the com, link axes
  double radius = 0;                 // m, of the rod that stands for the link in collisions
};

struct JointModel {
  double lower = 0;       // rad
  double upper = 0;       // rad
  double max_torque = 0;  // N m, actuator peak torque
  double max_speed = 0;   // rad/s, actuator peak speed
  double damping = 0;     // N m s/rad, viscous joint damping
};

enum LegJoint : int { kCoxa = 0, kFemur = 1, kTibia = 2 };

struct LegModel {
  std::string name;                  // "L1", "R3", ...
  Eigen::Vector3d mount{0, 0, 0};    // m, BodyCoxa joint in the body frame
  double mount_yaw = 0;              // rad, leg's neutral direction about body z
  std::array<LinkModel, 3> links;    // coxa, femur, tibia
  std::array<JointModel, 3> joints;  // BodyCoxa, CoxaFemur, FemurTibia
  double foot_radius = 0;            // m, contact sphere centred at the tibia tip
};

struct BodyModel {
  Eigen::Vector3d size{0, 0, 0};     // m, box extents x, y, z
  double mass = 0;                   // kg
  Eigen::Vector3d com{0, 0, 0};      // m, in the body frame
  Eigen::Vector3d inertia{0, 0, 0};  // kg m^2, principal moments about the com, body axes
};

class RobotModel {
 public:
  RobotModel(std::string name, BodyModel body, std::vector<LegModel> legs,
             const Eigen::Vector3d& nominal_stance, std::string source_file);

  const std::string& name() const { return name_; }
  const BodyModel& body() const { return body_; }
  const std::vector<LegModel>& legs() const { return legs_; }
  const LegModel& leg(std::size_t i) const { return legs_.at(i); }
  std::size_t leg_count() const { return legs_.size(); }
  std::size_t joint_count() const { return 3 * legs_.size(); }
  // Index of the leg called `name`, or -1.
  int leg_index(const std::string& name) const;
  // Joint angles (coxa, femur, tibia) of every leg in the nominal stance, rad.
  const Eigen::Vector3d& nominal_stance() const { return nominal_stance_; }
  double total_mass() const { return total_mass_; }
  const std::string& source_file() const { return source_file_; }

 private:
  std::string name_;
  BodyModel body_;
  std::vector<LegModel> legs_;
  Eigen::Vector3d nominal_stance_;
  double total_mass_ = 0;
  std::string source_file_;
};

// Reads a robot file (see configs/robots/hexapod.yaml). Throws InputError listing every
// error with file:line:column and the key path.
RobotModel load_robot_file(const std::string& path);
// The same for robot YAML held in memory; `source_name` stands in for the file name.
RobotModel load_robot_text(const std::string& text, const std::string& source_name);

}  // namespace gaitlab
