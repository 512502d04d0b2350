// Robots from URDF: the reference hexapod's URDF is its YAML model, the sample robots load
// on defaults, fixed joints are merged by the parallel-axis theorem, and every refusal
// names its file, line and what to do.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/export/mjcf_export.hpp"
#include "gaitlab/export/urdf_export.hpp"
#include "gaitlab/gait/periodic_gait.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/urdf_import.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

RobotModel load(const std::string& relative) {
  return load_robot_file(test::source_path(relative));
}

// Whether any of the robot's warnings holds `text`.
bool warned(const RobotModel& robot, const std::string& text) {
  return std::any_of(robot.warnings().begin(), robot.warnings().end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// The error text of loading `relative`, or "" when it loads.
std::string refusal(const std::string& relative, const YAML::Node& overlay = YAML::Node()) {
  try {
    load_robot(RobotSource{test::source_path(relative),
                           overlay.IsNull() ? nullptr : std::make_shared<const YAML::Node>(overlay),
                           "overlay"});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double max_abs(const Eigen::MatrixXd& m) {
  return m.size() ? m.cwiseAbs().maxCoeff() : 0.0;
}

TEST(Urdf, TheReferenceHexapodsUrdfIsItsYamlModel) {
  const RobotModel& yaml = test::reference_hexapod();
  const RobotModel urdf = load("configs/robots/hexapod.urdf");
  ASSERT_EQ(urdf.leg_count(), yaml.leg_count());
  EXPECT_EQ(urdf.name(), yaml.name());
  EXPECT_NEAR(urdf.total_mass(), yaml.total_mass(), 1e-12);
  EXPECT_LT(max_abs(urdf.body().inertial.inertia - yaml.body().inertial.inertia), 1e-15);
  EXPECT_TRUE(urdf.warnings().empty());
  for (std::size_t l = 0; l < yaml.leg_count(); ++l) {
    const LegModel& a = yaml.leg(l);
    const LegModel& b = urdf.leg(l);
    EXPECT_EQ(a.name, b.name);
    ASSERT_TRUE(b.yaw_pitch_pitch.has_value())
        << b.name << ": the chapter's topology, seen from URDF";
    EXPECT_LT(max_abs(a.mount - b.mount), 1e-15);
    EXPECT_LT(max_abs(a.mount_rotation - b.mount_rotation), 1e-15);
    EXPECT_LT(max_abs(a.foot - b.foot), 1e-15);
    EXPECT_EQ(a.foot_radius, b.foot_radius);
    EXPECT_LT(max_abs(a.stance - b.stance), 1e-15);
    for (int j = 0; j < 3; ++j) {
      const JointModel& ja = a.joints[static_cast<std::size_t>(j)];
      const JointModel& jb = b.joints[static_cast<std::size_t>(j)];
      EXPECT_EQ(ja.name, jb.name);
      EXPECT_LT(max_abs(ja.origin - jb.origin), 1e-15);
      EXPECT_LT(max_abs(ja.axis - jb.axis), 1e-15);
      EXPECT_EQ(ja.lower, jb.lower);
      EXPECT_EQ(ja.upper, jb.upper);
      EXPECT_EQ(ja.max_torque, jb.max_torque);
      EXPECT_EQ(ja.max_speed, jb.max_speed);
      EXPECT_EQ(ja.damping, jb.damping);
      EXPECT_EQ(ja.servo_kp, jb.servo_kp);
      EXPECT_EQ(ja.servo_kd, jb.servo_kd);
      EXPECT_EQ(ja.link.mass, jb.link.mass);
      EXPECT_LT(max_abs(ja.link.com - jb.link.com), 1e-15);
      EXPECT_LT(max_abs(ja.link.inertia - jb.link.inertia), 1e-18);
    }
  }
}

TEST(Urdf, TheCommittedHexapodUrdfIsAFreshExport) {
  // configs/robots/hexapod.urdf is gaitlab's own export: it must not drift from the YAML.
  EXPECT_EQ(test::read_file(test::source_path("configs/robots/hexapod.urdf")),
            export_urdf(test::reference_hexapod()));
  EXPECT_EQ(test::read_file(test::source_path("configs/robots/hexapod.overlay.yaml")),
            export_overlay(test::reference_hexapod()));
}

// The committed export against numbers written by hand from hexapod.yaml (not against the
// exporter itself): mounts and yaws, limits in degrees, effort, speed, damping, a link's mass,
// centre and rod inertia (x: m r^2 / 2; y, z: m (3 r^2 + l^2) / 12), the foot sphere.
TEST(Urdf, TheCommittedHexapodUrdfHoldsTheYamlsNumbers) {
  const std::string urdf = test::read_file(test::source_path("configs/robots/hexapod.urdf"));
  // The numbers of attribute `name` of the first <tag> after `element` in the file.
  const auto numbers = [&](const std::string& element, const std::string& tag,
                           const std::string& name) {
    const std::size_t at = urdf.find(element);
    EXPECT_NE(at, std::string::npos) << element;
    const std::size_t t = urdf.find("<" + tag + " ", at);
    const std::size_t v = urdf.find(name + "=\"", t) + name.size() + 2;
    std::istringstream in(urdf.substr(v, urdf.find('"', v) - v));
    std::vector<double> out;
    for (double x; in >> x;) out.push_back(x);
    return out;
  };
  const double pi = std::acos(-1.0), deg = pi / 180;
  const auto expect_near = [](const std::vector<double>& got, const std::vector<double>& want,
                              const std::string& what) {
    ASSERT_EQ(got.size(), want.size()) << what;
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-15) << what;
  };
  expect_near(numbers("<joint name=\"L1_coxa\"", "origin", "xyz"), {0.12, 0.08, 0}, "L1 mount");
  expect_near(numbers("<joint name=\"L1_coxa\"", "origin", "rpy"), {0, 0, 45 * deg}, "L1 yaw");
  expect_near(numbers("<joint name=\"R3_coxa\"", "origin", "xyz"), {-0.12, -0.08, 0}, "R3 mount");
  expect_near(numbers("<joint name=\"R3_coxa\"", "origin", "rpy"), {0, 0, -135 * deg}, "R3 yaw");
  expect_near(numbers("<joint name=\"L1_coxa\"", "limit", "lower"), {-60 * deg}, "coxa lower");
  expect_near(numbers("<joint name=\"L1_coxa\"", "limit", "upper"), {60 * deg}, "coxa upper");
  expect_near(numbers("<joint name=\"L2_tibia\"", "limit", "lower"), {-160 * deg}, "tibia lower");
  expect_near(numbers("<joint name=\"L2_tibia\"", "limit", "upper"), {0}, "tibia upper");
  expect_near(numbers("<joint name=\"L1_coxa\"", "limit", "effort"), {4}, "effort");
  expect_near(numbers("<joint name=\"L1_coxa\"", "limit", "velocity"), {6}, "velocity");
  expect_near(numbers("<joint name=\"L1_coxa\"", "dynamics", "damping"), {0.01}, "damping");
  const double m = 0.05, r = 0.01, l = 0.05;  // the coxa link
  expect_near(numbers("<link name=\"L1_coxa_link\"", "mass", "value"), {m}, "coxa mass");
  expect_near(numbers("<link name=\"L1_coxa_link\"", "origin", "xyz"), {l / 2, 0, 0},
              "coxa centre");
  expect_near(numbers("<link name=\"L1_coxa_link\"", "inertia", "ixx"), {m * r * r / 2}, "ixx");
  expect_near(numbers("<link name=\"L1_coxa_link\"", "inertia", "iyy"),
              {m * (3 * r * r + l * l) / 12}, "iyy");
  expect_near(numbers("<link name=\"L3_foot\"", "sphere", "radius"), {0.012}, "foot radius");
}

TEST(Urdf, FixedJointsAreMergedByTheParallelAxisTheorem) {
  // The quadruped's 0.05 kg foot link sits on a fixed joint 0.22 m along the calf (0.2 kg,
  // centre 0.10 m along it): one body of 0.25 kg, centre at (0.2 0.10 + 0.05 0.22) / 0.25.
  const RobotModel q = load("configs/robots/quadruped.urdf");
  const Inertial& calf = q.leg(0).joints[2].link;
  EXPECT_NEAR(calf.mass, 0.25, 1e-12);
  EXPECT_NEAR(calf.com.x(), (0.2 * 0.10 + 0.05 * 0.22) / 0.25, 1e-12);
  // Inertia about y: the rod's own, the foot's own, and both moved to the common centre.
  const double rod_yy = 0.2 * (3 * 0.015 * 0.015 + 0.22 * 0.22) / 12;
  const double d_rod = 0.10 - calf.com.x(), d_foot = 0.22 - calf.com.x();
  EXPECT_NEAR(calf.inertia(1, 1), rod_yy + 2e-5 + 0.2 * d_rod * d_rod + 0.05 * d_foot * d_foot,
              1e-12);
  // The foot is found on the fixed leaf link, with its sphere.
  EXPECT_LT((q.leg(0).foot - Eigen::Vector3d(0.22, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(q.leg(0).foot_radius, 0.025);
  EXPECT_NEAR(q.total_mass(), 12.6, 1e-12);
}

// The derived stance (docs/robots.md, "Stance and stride"): every foot at one height below
// its mount, every joint a margin inside its limits, and the step room it claims real: each
// foot reaches the room ahead and behind from its stance within the limits.
TEST(Urdf, SampleRobotsStandOnADerivedStance) {
  for (const char* file :
       {"configs/robots/quadruped.urdf", "configs/robots/hexapod_sideways.urdf"}) {
    const RobotModel r = load(file);
    EXPECT_TRUE(r.warnings().empty()) << file;
    EXPECT_GT(r.step_room(), 0.03 * leg_reach(r.leg(0))) << file;
    double foot_z = 0;
    for (const LegModel& leg : r.legs()) {
      EXPECT_FALSE(leg.yaw_pitch_pitch.has_value()) << file << " " << leg.name;
      const Eigen::Vector3d foot = leg_to_body(leg, leg_forward_kinematics(leg, leg.stance));
      if (&leg == &r.legs().front()) foot_z = foot.z();
      EXPECT_NEAR(foot.z(), foot_z, 1e-9) << leg.name;
      EXPECT_LT(foot.z(), leg.mount.z() - 0.3 * leg_reach(leg)) << leg.name;
      EXPECT_GE(std::abs(foot.y()), std::abs(leg.mount.y())) << leg.name;
      for (int j = 0; j < leg.joint_count(); ++j) {
        const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
        EXPECT_GE(leg.stance[j], joint.lower + 0.05) << joint.name;
        EXPECT_LE(leg.stance[j], joint.upper - 0.05) << joint.name;
      }
      for (const double dx : {r.step_room(), -r.step_room()}) {
        const Eigen::Vector3d target = body_to_leg(leg, foot + Eigen::Vector3d(dx, 0, 0));
        const IkResult ik = leg_inverse_kinematics(leg, target, leg.stance);
        EXPECT_TRUE(ik.ok()) << file << " " << leg.name << " " << dx;
      }
    }
  }
}

// The smallest singular value of the foot's Jacobian in leg's stance over its reach.
double least_lever(const LegModel& leg) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(leg_jacobian(leg, leg.stance));
  return svd.singularValues().minCoeff() / leg_reach(leg);
}

// The sample quadruped with every joint's effort set to `effort` (N m) by the overlay.
RobotModel quadruped_with_effort(double effort) {
  return load_robot(
      RobotSource{test::source_path("configs/robots/quadruped.urdf"),
                  std::make_shared<const YAML::Node>(load_yaml_text(
                      "{joint_defaults: {max_torque: " + std::to_string(effort) + "}}", "overlay")),
                  "overlay"});
}

// The largest static joint torque (N m) any leg of r needs at its stance to hold, on its
// foot, the weight shared by half the legs (J^T f, f vertical in the body frame).
double stance_torque_for_half_the_legs(const RobotModel& r) {
  const double load = 2 * r.total_mass() * kStandardGravity / static_cast<double>(r.leg_count());
  double most = 0;
  for (const LegModel& leg : r.legs()) {
    const Eigen::Vector3d f = leg_rotation(leg).transpose() * Eigen::Vector3d(0, 0, load);
    const Eigen::VectorXd torque = leg_jacobian(leg, leg.stance).transpose() * f;
    most = std::max(most, torque.cwiseAbs().maxCoeff());
  }
  return most;
}

// A derived stance holds the foot's load (docs/robots.md, "Stance and stride"): with joints
// too weak to hold the weight of half the legs on a foot in the stance strong joints get, the
// search takes another posture that does; with joints too weak for any, it keeps the posture
// with the most room and warns that the legs may not carry the robot.
TEST(Urdf, ADerivedStanceHoldsTheWeightOfHalfTheLegsWithinTheEffort) {
  const RobotModel strong = quadruped_with_effort(1000);
  const double needed = stance_torque_for_half_the_legs(strong);
  ASSERT_GT(needed, 1.0);
  EXPECT_FALSE(warned(strong, "holds"));

  const RobotModel weak = quadruped_with_effort(0.8 * needed);
  EXPECT_FALSE(warned(weak, "holds"));
  EXPECT_LE(stance_torque_for_half_the_legs(weak), 0.8 * needed + 1e-9);
  EXPECT_NE(weak.leg(0).stance, strong.leg(0).stance);
  EXPECT_GT(weak.step_room(), 0);

  const RobotModel feeble = quadruped_with_effort(0.01 * needed);
  EXPECT_TRUE(warned(feeble, "no standing posture with room to step holds"));
  for (std::size_t l = 0; l < strong.leg_count(); ++l) {
    EXPECT_EQ(feeble.leg(l).stance, strong.leg(l).stance) << strong.leg(l).name;
  }
  EXPECT_EQ(feeble.step_room(), strong.step_room());
}

// A stance leaves the joints a lever over the foot in every direction (docs/robots.md,
// "Stance and stride"): the zoo octopod's spread legs with continuous joints, free to fold
// under their coxas, stand with each foot's Jacobian's least singular value at 5 % of the
// reach or more. With the search before, which took the foot under the first joint where the
// limits allowed it, each foot stood on its coxa's axis (the least singular value 5e-13 of
// the reach), as the zoo's spread robots with continuous joints did, which fell within 2 s
// of standing (`tools/zoo_walk.py --stand --count 20`: zoo_1_1, zoo_1_12, zoo_1_13).
TEST(Urdf, ADerivedStanceIsNoSingularPosture) {
  std::string text = test::read_file(test::source_path("configs/robots/zoo_octopod.urdf"));
  text = std::regex_replace(text, std::regex("type=\"revolute\""), "type=\"continuous\"");
  text = std::regex_replace(text, std::regex("lower=\"[^\"]*\" upper=\"[^\"]*\" "), "");
  const RobotModel r = load_urdf_text(text, "zoo_octopod_continuous.urdf");
  ASSERT_EQ(r.leg_count(), 8u);
  for (const LegModel& leg : r.legs()) {
    ASSERT_TRUE(std::isinf(leg.joints.front().upper)) << leg.name;
    EXPECT_GE(least_lever(leg), 0.05) << leg.name;
  }
}

// A leg's inverse kinematics at its stance's foot, from its stance, is its stance: the
// reference hexapod's URDF with continuous joints and no overlay derives a stance whose knees
// bend the way the chapter's closed form does not solve for, so its legs keep the iterative
// kernels. With the build before, which gave them the closed form anyway, every knee flipped
// at the first plan (the zoo's zoo_1_12 jumped 20 cm up in its first 0.2 s and fell).
TEST(Urdf, EveryLegsKinematicsKeepItsStancesKneeBend) {
  std::string text = test::read_file(test::source_path("configs/robots/hexapod.urdf"));
  text = std::regex_replace(text, std::regex("type=\"revolute\""), "type=\"continuous\"");
  text = std::regex_replace(text, std::regex("lower=\"[^\"]*\" upper=\"[^\"]*\" "), "");
  const RobotModel r = load_urdf_text(text, "hexapod_continuous.urdf");
  int closed_form = 0;
  for (const LegModel& leg : r.legs()) {
    closed_form += leg.yaw_pitch_pitch ? 1 : 0;
    const Eigen::Vector3d foot = leg_forward_kinematics(leg, leg.stance);
    const IkResult ik = leg_inverse_kinematics(leg, foot, leg.stance);
    ASSERT_TRUE(ik.ok()) << leg.name;
    EXPECT_LT((ik.q - leg.stance).cwiseAbs().maxCoeff(), 1e-6) << leg.name;
  }
  std::cout << closed_form << " of " << r.leg_count() << " legs on the closed form\n";
  // The same file as it is keeps the closed form on every leg.
  const RobotModel plain = load("configs/robots/hexapod.urdf");
  for (const LegModel& leg : plain.legs()) {
    EXPECT_TRUE(leg.yaw_pitch_pitch.has_value()) << leg.name;
  }
}

// The knee's offset along the body's x from the line joining the joint before it to the foot,
// at the knee's height (leg_frames, independent of the stance search's own measure).
double knee_ahead(const LegModel& leg, const LegVector& q) {
  const LegFrames f = leg_frames(leg, q);
  const int n = leg.joint_count();
  const Eigen::Vector3d a = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 2)]);
  const Eigen::Vector3d k = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 1)]);
  const Eigen::Vector3d b = leg_to_body(leg, f.foot);
  const double t = (k.z() - a.z()) / (b.z() - a.z());
  return k.x() - (a.x() + t * (b.x() - a.x()));
}

// `knees:` in the overlay picks the bend of a derived stance: the sample quadruped's knees
// (range 0.4..2.7 rad) bend one way only, so one choice gives the stance it derives anyway and
// the other is refused at the key; the zoo octopod's legs can bend both ways.
TEST(Urdf, KneesInTheOverlayPickTheStancesBend) {
  const std::string quadruped = "configs/robots/quadruped.urdf";
  const RobotModel free = load(quadruped);
  const double ahead = knee_ahead(free.leg(0), free.leg(0).stance);
  ASSERT_GT(std::abs(ahead), 0.01) << "the derived stance bends the knee";
  const std::string same = ahead > 0 ? "forward" : "backward";
  const std::string other = ahead > 0 ? "backward" : "forward";
  const RobotModel bent = load_robot(RobotSource{
      test::source_path(quadruped),
      std::make_shared<const YAML::Node>(load_yaml_text("{knees: " + same + "}", "overlay")),
      "overlay"});
  for (std::size_t l = 0; l < bent.leg_count(); ++l) {
    EXPECT_EQ(bent.leg(l).stance, free.leg(l).stance) << bent.leg(l).name;
  }
  const std::string refused =
      refusal(quadruped, load_yaml_text("{knees: " + other + "}", "overlay"));
  EXPECT_NE(refused.find("overlay:1:9: knees: no standing posture of leg"), std::string::npos)
      << refused;
  EXPECT_NE(refusal(quadruped, load_yaml_text("{knees: up}", "overlay"))
                .find("overlay:1:9: knees: must be any, forward, backward, inward or outward"),
            std::string::npos);

  // A leg's own `knees` over the overlay's, refused at its own key.
  const std::string first = free.leg(0).joints.front().name;
  const std::string leg_refused = refusal(
      quadruped,
      load_yaml_text("{knees: " + same + ", legs: [{joint: " + first + ", knees: " + other + "}]}",
                     "overlay"));
  EXPECT_NE(leg_refused.find("legs[0].knees: no standing posture of leg " + free.leg(0).name),
            std::string::npos)
      << leg_refused;
  EXPECT_EQ(std::count(leg_refused.begin(), leg_refused.end(), '\n'), 0) << leg_refused;

  // The zoo octopod's spread legs stand with the knee out (up and away from the body's centre,
  // measured here along the line from the centre to the mount), not in.
  const std::string octopod = "configs/robots/zoo_octopod.urdf";
  const RobotModel out = load_robot(
      RobotSource{test::source_path(octopod),
                  std::make_shared<const YAML::Node>(load_yaml_text("{knees: outward}", "overlay")),
                  "overlay"});
  for (const LegModel& leg : out.legs()) {
    const LegFrames f = leg_frames(leg, leg.stance);
    const int n = leg.joint_count();
    Eigen::Vector3d radial = leg.mount;
    radial.z() = 0;
    const Eigen::Vector3d a = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 2)]);
    const Eigen::Vector3d k = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 1)]);
    const Eigen::Vector3d b = leg_to_body(leg, f.foot);
    EXPECT_GT((k - (a + b) / 2).dot(radial.normalized()), 0) << leg.name;
  }
  EXPECT_NE(refusal(octopod, load_yaml_text("{knees: inward}", "overlay")).find("knees: no"),
            std::string::npos);
}

// A joint's dry friction (<dynamics friction>, or the overlay's `friction`) is read, and kept
// by the URDF export (read back the same) and robot export's MJCF (frictionloss); the import
// warns that it is not simulated.
TEST(Urdf, JointFrictionIsReadAndExported) {
  std::string text = test::read_file(test::source_path("configs/robots/quadruped.urdf"));
  const std::string limit = "<limit lower=\"0.4\" upper=\"2.7\" effort=\"35\" velocity=\"12\"/>";
  const std::size_t at = text.find(limit);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + limit.size(), "\n    <dynamics damping=\"0.125\" friction=\"0.25\"/>");
  const RobotModel r = load_urdf_text(text, "with_friction.urdf");
  const JointModel& knee = r.leg(0).joints[2];
  EXPECT_EQ(knee.name, "FL_knee_joint");
  EXPECT_EQ(knee.friction, 0.25);
  EXPECT_EQ(knee.damping, 0.125);
  EXPECT_EQ(r.leg(1).joints[2].friction, 0.0);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("1 joint(s) have dry friction"), std::string::npos)
      << r.warnings()[0];
  const std::string exported = export_urdf(r);
  EXPECT_NE(exported.find("<dynamics damping=\"0.125\" friction=\"0.25\"/>"), std::string::npos)
      << exported.substr(exported.find("FL_knee_joint"), 600);
  EXPECT_EQ(load_urdf_text(exported, "exported.urdf").leg(0).joints[2].friction, 0.25);
  MjcfOptions options;
  options.timestep = 0.001;
  MjcfStart start;
  start.q = r.standing_q();
  const Heightfield ground = Heightfield::flat(4, 0.5, 0, 0.8);
  EXPECT_EQ(robot_mjcf(r, ground, options, start, "robot").xml.find("frictionloss"),
            std::string::npos);  // physics.mujoco's model: no backend simulates it yet
  start.joint_friction = true;   // robot export's
  const std::string mjcf = robot_mjcf(r, ground, options, start, "robot").xml;
  EXPECT_NE(mjcf.find("frictionloss=\"0.25\""), std::string::npos);

  const RobotModel overlaid =
      load_robot(RobotSource{test::source_path("configs/robots/quadruped.urdf"),
                             std::make_shared<const YAML::Node>(load_yaml_text(
                                 "{joints: {HR_knee_joint: {friction: 0.7}}}", "overlay")),
                             "overlay"});
  EXPECT_EQ(overlaid.leg(3).joints[2].name, "HR_knee_joint");
  EXPECT_EQ(overlaid.leg(3).joints[2].friction, 0.7);
}

TEST(Urdf, ForwardOfInverseKinematicsOverRandomReachableTargets) {
  // Per sample robot: random postures within the limits, their feet as targets, IK started
  // 0.2 rad away (a walk's last solution): the foot must land on the target.
  for (const char* file : {"configs/robots/quadruped.urdf", "configs/robots/hexapod_sideways.urdf",
                           "tests/robots/biped.urdf"}) {
    const RobotModel r = load(file);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0, 1), nudge(-0.2, 0.2);
    double worst = 0;
    int checked = 0;
    for (const LegModel& leg : r.legs()) {
      for (int k = 0; k < 500; ++k) {
        LegVector q(leg.joint_count()), seed(leg.joint_count());
        for (int j = 0; j < leg.joint_count(); ++j) {
          const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
          q[j] = joint.lower + (joint.upper - joint.lower) * unit(rng);
          seed[j] = std::clamp(q[j] + nudge(rng), joint.lower, joint.upper);
        }
        const Eigen::Vector3d target = leg_forward_kinematics(leg, q);
        const IkResult ik = leg_inverse_kinematics(leg, target, seed);
        EXPECT_TRUE(ik.ok()) << file << " " << leg.name << ": " << to_string(ik.status) << " q "
                             << q.transpose() << " seed " << seed.transpose() << " got "
                             << ik.q.transpose();
        worst = std::max(worst, (leg_forward_kinematics(leg, ik.q) - target).norm());
        ++checked;
      }
    }
    EXPECT_LT(worst, 1e-9) << file << ": worst foot error over " << checked << " targets, m";
  }
}

// A foot without a sphere is at the far end of its shank's collision (docs/robots.md, "Your
// robot"): the left shank's mesh points down to -0.12 m and is 16 mm wide, so the foot is a
// sphere of 8 mm inside its point; the right's cylinder (radius 1 cm) ends at -0.12 m on its
// axis, so the foot is a 1 cm sphere on the axis. Each with a warning naming the shape.
TEST(Urdf, AFootWithoutASphereIsAtTheFarEndOfItsShanksShape) {
  const RobotModel r = load("tests/robots/biped_shank_feet.urdf");
  const LegModel& left = r.leg(static_cast<std::size_t>(r.leg_index("left_shank")));
  EXPECT_LT((left.foot - Eigen::Vector3d(0, 0, -0.112)).norm(), 1e-9) << left.foot.transpose();
  EXPECT_NEAR(left.foot_radius, 0.008, 1e-12);
  const LegModel& right = r.leg(static_cast<std::size_t>(r.leg_index("right_shank")));
  EXPECT_LT((right.foot - Eigen::Vector3d(0, 0, -0.11)).norm(), 1e-9) << right.foot.transpose();
  EXPECT_NEAR(right.foot_radius, 0.01, 1e-12);
  ASSERT_EQ(r.warnings().size(), 2u);
  EXPECT_NE(r.warnings()[0].find(
                "leg at link 'left_shank': no sphere collision, so the foot is "
                "a sphere of radius 0.008000 m inside the far end of its mesh "
                "collision 'meshes/shank_mm.stl', [0.0000, 0.0000, -0.1200] m from joint "
                "'left_knee'"),
            std::string::npos)
      << r.warnings()[0];
  EXPECT_NE(r.warnings()[1].find("far end of its cylinder collision"), std::string::npos)
      << r.warnings()[1];
  // A sphere short of where the leg's other shapes end (a knee bumper) is not the foot; a
  // sphere at the end of its shank's cylinder is.
  const RobotModel bumper = load("tests/robots/knee_bumper.urdf");
  const LegModel& bumped = bumper.leg(static_cast<std::size_t>(bumper.leg_index("left_shank")));
  EXPECT_LT((bumped.foot - Eigen::Vector3d(0, 0, -0.11)).norm(), 1e-9) << bumped.foot.transpose();
  EXPECT_NEAR(bumped.foot_radius, 0.01, 1e-12);
  const LegModel& plain = bumper.leg(static_cast<std::size_t>(bumper.leg_index("right_shank")));
  EXPECT_LT((plain.foot - Eigen::Vector3d(0, 0, -0.1)).norm(), 1e-12);
  EXPECT_EQ(plain.foot_radius, 0.02);
  ASSERT_EQ(bumper.warnings().size(), 2u);
  EXPECT_NE(bumper.warnings()[0].find("leg at link 'left_shank': its sphere reaches 0.015 m from "
                                      "joint 'left_knee', its cylinder collision 0.12 m: the "
                                      "sphere is not the foot"),
            std::string::npos)
      << bumper.warnings()[0];
  // The overlay's foot_radius is taken as given, inside the same point.
  const RobotModel given = load_robot(RobotSource{
      test::source_path("tests/robots/biped_shank_feet.urdf"),
      std::make_shared<const YAML::Node>(load_yaml_text("{foot_radius: 0.005}", "overlay")),
      "overlay"});
  const LegModel& small = given.leg(static_cast<std::size_t>(given.leg_index("left_shank")));
  EXPECT_LT((small.foot - Eigen::Vector3d(0, 0, -0.115)).norm(), 1e-9);
  EXPECT_EQ(small.foot_radius, 0.005);
}

// A massless `world` root with one floating joint is the floating base gaitlab always has:
// the robot is the biped under it, the same to the bit.
TEST(Urdf, AFloatingJointFromAMasslessRootIsTheFloatingBase) {
  const RobotModel floating = load("tests/robots/floating_root.urdf");
  const RobotModel plain = load("tests/robots/biped.urdf");
  EXPECT_EQ(floating.total_mass(), plain.total_mass());
  EXPECT_TRUE(floating.warnings().empty());
  ASSERT_EQ(floating.leg_count(), plain.leg_count());
  for (std::size_t l = 0; l < plain.leg_count(); ++l) {
    EXPECT_EQ(floating.leg(l).name, plain.leg(l).name);
    EXPECT_EQ(floating.leg(l).mount, plain.leg(l).mount);
    EXPECT_EQ(floating.leg(l).stance, plain.leg(l).stance);
  }
}

// A moving link without an <inertial> weighs what water filling its collision would, as in
// MuJoCo: the left shank's pointed mesh (a 100 x 16 x 16 mm rod and a 20 mm point) holds
// 27306.67 mm^3, so 0.0273067 kg, its centroid 53.4375 mm down the shank; its inertia is
// repaired as a placeholder's is. Refused with `inertia: check`.
TEST(Urdf, AMovingLinkWithoutMassWeighsWaterFillingItsCollision) {
  const RobotModel r = load("tests/robots/massless_shank.urdf");
  const JointModel& knee = r.leg(static_cast<std::size_t>(r.leg_index("left_shank"))).joints[1];
  EXPECT_NEAR(knee.link.mass, 0.0273067, 1e-7);
  EXPECT_LT((knee.link.com - Eigen::Vector3d(0, 0, -0.0534375)).norm(), 1e-9)
      << knee.link.com.transpose();
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(knee.link.inertia).eigenvalues()[0], 0);
  EXPECT_TRUE(warned(r,
                     "link 'left_shank' has no mass: given 0.02731 kg, water filling its "
                     "collision (mesh 'meshes/shank_mm.stl', 2.731e-05 m^3)"));
  EXPECT_NE(refusal("tests/robots/massless_shank.urdf", load_yaml_text("{inertia: check}", "ov"))
                .find("link 'left_shank': has no mass, but joint 'left_knee' moves it"),
            std::string::npos);
}

TEST(Urdf, UnreachableAndNonFiniteTargetsAreReportedNeverNaN) {
  const RobotModel q = load("configs/robots/quadruped.urdf");
  const LegModel& leg = q.leg(0);
  const IkResult far = leg_inverse_kinematics(leg, {2.0, 0, 0}, leg.stance);
  EXPECT_EQ(far.status, IkStatus::OutOfReach);
  EXPECT_TRUE(far.q.allFinite());
  const IkResult nan = leg_inverse_kinematics(leg, {NAN, 0, 0}, leg.stance);
  EXPECT_EQ(nan.status, IkStatus::NotFinite);
  EXPECT_TRUE(nan.q.allFinite());
}

TEST(Urdf, WarningsForFeetWithoutSpheresAndRepairedInertias) {
  const RobotModel r = load("tests/robots/biped_no_spheres.urdf");
  ASSERT_EQ(r.warnings().size(), 2u);
  EXPECT_NE(r.warnings()[0].find("no sphere collision, so the foot is the link's origin"),
            std::string::npos)
      << r.warnings()[0];
  // The same robot with a bad inertia: repaired by default (its moments' mean, as MuJoCo's
  // balanceinertia), with a warning naming the link; refused with `inertia: check`.
  const RobotModel repaired = load("tests/robots/bad_inertia.urdf");
  ASSERT_EQ(repaired.warnings().size(), 1u);
  EXPECT_NE(repaired.warnings()[0].find("link 'body': the inertia breaks the triangle"),
            std::string::npos)
      << repaired.warnings()[0];
  EXPECT_NEAR(repaired.body().inertial.inertia(0, 0), 0.012 / 3, 1e-15);
  const YAML::Node check = load_yaml_text("{inertia: check}", "overlay");
  EXPECT_NE(refusal("tests/robots/bad_inertia.urdf", check)
                .find("bad_inertia.urdf:4: link 'body' <inertia>: the inertia breaks the triangle"),
            std::string::npos);
  // A xacro namespace on <robot> is what generated URDFs carry: fine.
  EXPECT_EQ(refusal("tests/robots/xacro_namespace_only.urdf"), "");
}

// Only merged bodies must be physical: massless caps and sensors with placeholder inertias on
// fixed joints load without a word, even under `inertia: check`, and add their masses.
TEST(Urdf, FixedChildrenAreCheckedOnlyOnceMerged) {
  const RobotModel plain = load("tests/robots/biped.urdf");
  const YAML::Node check = load_yaml_text("{inertia: check}", "overlay");
  EXPECT_EQ(refusal("tests/robots/sloppy_fixed_links.urdf", check), "");
  const RobotModel sloppy = load("tests/robots/sloppy_fixed_links.urdf");
  EXPECT_TRUE(sloppy.warnings().empty()) << sloppy.warnings()[0];
  EXPECT_NEAR(sloppy.body().inertial.mass, plain.body().inertial.mass + 0.03, 1e-12);
  // A body whose own tensor is a placeholder (1e-6 kg m^2 on a 1 kg body 0.2 m long) is
  // repaired from its extent, with a warning naming it; `inertia: check` refuses it.
  const RobotModel placeholder = load("tests/robots/placeholder_body_inertia.urdf");
  ASSERT_EQ(placeholder.warnings().size(), 1u);
  EXPECT_NE(placeholder.warnings()[0].find("link 'body': the inertia is far smaller than a solid"),
            std::string::npos)
      << placeholder.warnings()[0];
  const Eigen::Matrix3d& i = placeholder.body().inertial.inertia;
  EXPECT_GT(i(0, 0), 1e-4);  // a box over the hips and the 0.2 x 0.1 x 0.05 m collision
  EXPECT_LE(i(2, 2), i(0, 0) + i(1, 1));
  EXPECT_NE(refusal("tests/robots/placeholder_body_inertia.urdf", check).find("far smaller"),
            std::string::npos);
}

// A mesh collision on the body is its bounding box, placed by the collision's origin and
// scaled; an unreadable one and a missing visual are warnings. package:// resolves through
// the overlay's package_paths, and without them a mesh is a warning too, never a failure.
TEST(Urdf, AMeshCollisionIsItsBoundingBox) {
  const std::string meshes = test::source_path("tests/robots/meshes");
  const RobotModel r =
      load_robot({test::source_path("tests/robots/biped_mesh.urdf"),
                  std::make_shared<const YAML::Node>(load_yaml_text(
                      "{package_paths: {gaitlab_test_meshes: '" + meshes + "'}}", "overlay")),
                  "overlay"});
  ASSERT_EQ(r.body().shapes.size(), 1u);
  const BodyShape& box = r.body().shapes[0];
  EXPECT_EQ(box.kind, BodyShape::Kind::Box);
  // 200 x 100 x 50 mm at scale 0.001, its centre (0.1, 0.05, 0.025) turned a quarter about z
  // to (-0.05, 0.1, 0.025) and shifted by the origin (0.05, -0.1, -0.025): the body's origin,
  // up to the file's 12 digits of the quarter turn (1.57079632679 rad).
  EXPECT_LT((box.size - Eigen::Vector3d(0.2, 0.1, 0.05)).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Matrix3d quarter =
      Eigen::AngleAxisd(1.57079632679, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre =
      Eigen::Vector3d(0.05, -0.1, -0.025) + quarter * Eigen::Vector3d(0.1, 0.05, 0.025);
  EXPECT_LT((box.position - centre).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(centre.norm(), 1e-12);
  EXPECT_LT((box.rotation - quarter).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_EQ(r.warnings().size(), 3u);
  EXPECT_TRUE(warned(r,
                     "mesh collision 'package://gaitlab_test_meshes/body_mm.stl' is taken as "
                     "its bounding box, 0.2 x 0.1 x 0.05 m"));
  EXPECT_TRUE(warned(r,
                     "mesh collision 'package://gaitlab_test_meshes/not_a_mesh.stl' could not "
                     "be read"));
  EXPECT_TRUE(warned(r, "visual mesh 'package://gaitlab_test_meshes/missing.dae' not found at " +
                            meshes + "/missing.dae"));
  // No package path: every mesh is a warning and the body has no collision left.
  const RobotModel bare = load("tests/robots/biped_mesh.urdf");
  EXPECT_TRUE(bare.body().shapes.empty());
  ASSERT_EQ(bare.warnings().size(), 4u);
  EXPECT_NE(bare.warnings()[0].find("no package path for it"), std::string::npos)
      << bare.warnings()[0];
  EXPECT_NE(bare.warnings()[3].find("the body has no box, cylinder or sphere collision"),
            std::string::npos)
      << bare.warnings()[3];
}

// A URDF's <visual> elements, for the replay page: the trunk's mesh (resolved beside the
// file), each thigh's cylinder and calf's box, in their links' frames; a missing visual mesh
// is left out (biped_mesh.urdf's). The page draws the mesh's triangles (replay/test).
TEST(Urdf, VisualsAreKeptInTheirLinksFrames) {
  const RobotModel r = load("tests/robots/quadruped_visuals.urdf");
  ASSERT_EQ(r.body().visuals.size(), 1u);
  const Visual& trunk = r.body().visuals[0];
  EXPECT_EQ(trunk.kind, Visual::Kind::Mesh);
  EXPECT_EQ(trunk.mesh, test::source_path("tests/robots/meshes/trunk_mm.stl"));
  EXPECT_EQ(trunk.size, Eigen::Vector3d(0.001, 0.001, 0.001));
  EXPECT_EQ(trunk.position, Eigen::Vector3d(-0.24, -0.13, -0.055));
  const LegModel& leg = r.leg(static_cast<std::size_t>(r.leg_index("FL_foot")));
  ASSERT_EQ(leg.joints[0].visuals.size(), 0u);  // the hip has none
  ASSERT_EQ(leg.joints[1].visuals.size(), 1u);
  const Visual& thigh = leg.joints[1].visuals[0];
  EXPECT_EQ(thigh.kind, Visual::Kind::Cylinder);
  EXPECT_EQ(thigh.size.head<2>(), Eigen::Vector2d(0.025, 0.22));
  EXPECT_LT((thigh.position - Eigen::Vector3d(0.11, 0, 0)).norm(), 1e-15);
  // Pitched a quarter turn: the cylinder's z along the link's x, up to the file's 12 digits of
  // the quarter turn (cos 1.57079632679 = 4.9e-12).
  EXPECT_LT((thigh.rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-11);
  ASSERT_EQ(leg.joints[2].visuals.size(), 1u);
  EXPECT_EQ(leg.joints[2].visuals[0].kind, Visual::Kind::Box);
  EXPECT_EQ(leg.joints[2].visuals[0].size, Eigen::Vector3d(0.22, 0.03, 0.03));
  EXPECT_TRUE(load("tests/robots/biped_mesh.urdf").body().visuals.empty());

  // An export keeps them: read back, every link looks as it did.
  const auto dir = test::fresh_temp_folder("visuals_export");
  const std::string exported = (dir / "q.urdf").string();
  std::ofstream(exported) << export_urdf(r);
  const RobotModel back = load_robot({exported, nullptr, ""});
  ASSERT_EQ(back.body().visuals.size(), 1u);
  EXPECT_EQ(back.body().visuals[0].mesh, trunk.mesh);
  EXPECT_LT((back.body().visuals[0].position - trunk.position).norm(), 1e-12);
  // Without the overlay beside it, the legs are named after the exported foot links; their
  // order is the joints', as before.
  const LegModel& back_leg = back.leg(static_cast<std::size_t>(r.leg_index("FL_foot")));
  EXPECT_EQ(back_leg.joints[0].name, leg.joints[0].name);
  for (std::size_t j = 0; j < 3; ++j) {
    ASSERT_EQ(back_leg.joints[j].visuals.size(), leg.joints[j].visuals.size()) << j;
    for (std::size_t v = 0; v < leg.joints[j].visuals.size(); ++v) {
      EXPECT_EQ(back_leg.joints[j].visuals[v].kind, leg.joints[j].visuals[v].kind);
      EXPECT_LT((back_leg.joints[j].visuals[v].size - leg.joints[j].visuals[v].size).norm(), 1e-12);
    }
  }
}

// A foot's friction factor, for all feet or one, from the overlay (and YAML's legs).
TEST(Urdf, FootFrictionComesFromTheOverlay) {
  const RobotModel plain = load("tests/robots/biped.urdf");
  for (const LegModel& leg : plain.legs()) EXPECT_EQ(leg.foot_friction, 1.0);
  const RobotModel r = load_robot(
      {test::source_path("tests/robots/biped.urdf"),
       std::make_shared<const YAML::Node>(load_yaml_text(
           "{foot_friction: 0.5, legs: [{joint: right_hip, foot_friction: 0.25}]}", "overlay")),
       "overlay"});
  ASSERT_EQ(r.leg_count(), 2u);
  for (const LegModel& leg : r.legs()) {
    EXPECT_EQ(leg.foot_friction, leg.joints.front().name == "right_hip" ? 0.25 : 0.5) << leg.name;
  }
  // The export carries it, so the round trip keeps it.
  EXPECT_NE(export_overlay(r).find("foot_friction: 0.25"), std::string::npos);
  EXPECT_NE(refusal("tests/robots/biped.urdf", load_yaml_text("{foot_friction: -1}", "ov.yaml"))
                .find("overlay:1:17: foot_friction: -1 is below the minimum"),
            std::string::npos);
}

TEST(Urdf, EveryRefusedFileNamesItsPlaceAndWhatToDo) {
  const struct {
    const char* file;
    const char* expected;
  } cases[] = {
      {"not_xml.urdf", "not_xml.urdf: not a URDF: the XML does not parse"},
      {"too_deep.urdf", "too_deep.urdf:1: not a URDF: elements nested deeper than 100 levels"},
      {"truncated.urdf", "truncated.urdf:40:10: not a URDF: the XML does not parse"},
      {"xacro.urdf", "xacro.urdf:4:3: <xacro:property>: is a xacro element"},
      {"mimic.urdf", "mimic.urdf:28:5: joint 'left_hip' <mimic>: mimic joints are not supported"},
      {"prismatic.urdf", "prismatic.urdf:22: joint 'left_hip': is prismatic"},
      {"nan.urdf", "nan.urdf:43:5: <origin> xyz: 'nan 0 -0.1' is not a finite number"},
      {"no_legs.urdf", "no_legs.urdf:4: link 'body': no legs"},
      {"one_joint_leg.urdf",
       "one_joint_leg.urdf:22: joint 'left_hip': leads to a leaf after 1 joint"},
      {"no_range.urdf",
       "no_range.urdf:40: joint 'left_knee' <limit>: has no range: lower and upper are both 0"},
      {"self_joint.urdf",
       "self_joint.urdf:40:3: joint 'left_knee': its parent and child are "
       "the same link 'left_shank'"},
      {"loop.urdf",
       "loop.urdf:79:3: joint 'loop_closure': closes a loop of links (body -> "
       "right_thigh -> right_shank -> body)"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(std::string("tests/robots/") + c.file);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.file << ": " << message;
  }
  EXPECT_NE(refusal("tests/robots/xacro.urdf").find("run `xacro in.urdf.xacro > out.urdf` first"),
            std::string::npos);
}

TEST(Urdf, OverlayErrorsAreAtTheirPlace) {
  std::string message = refusal("tests/robots/biped.urdf",
                                load_yaml_text("\njoints: {nosuch: {max_torque: 2}}", "ov.yaml"));
  EXPECT_NE(message.find("overlay:2:9: joints.nosuch: no leg joint of this name"),
            std::string::npos)
      << message;
  message =
      refusal("tests/robots/biped.urdf", load_yaml_text("stance: {left_hip: 0.1}", "ov.yaml"));
  EXPECT_NE(message.find("overlay:1:9: stance: names some of leg left_shank's joints but not all"),
            std::string::npos)
      << message;
  message = refusal("tests/robots/biped.urdf",
                    load_yaml_text("stance: {left_hip: 3, left_knee: 1}", "ov.yaml"));
  EXPECT_NE(
      message.find("overlay:1:9: stance.left_hip: 3.000000 rad is outside the joint's limits"),
      std::string::npos)
      << message;
}

TEST(Urdf, GaitsOrderLegsByWhereTheyAreMounted) {
  const RobotModel q = load("configs/robots/quadruped.urdf");  // legs FL FR HL HR
  const LegLayout layout = leg_layout(q);
  EXPECT_EQ(layout.left, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(layout.right, (std::vector<std::size_t>{1, 3}));
  // The crawl: left hind, left fore, right hind, right fore.
  EXPECT_EQ(wave_pattern(q, layout).offsets, (std::vector<double>{0.25, 0.75, 0.0, 0.5}));
  EXPECT_FALSE(wave_pattern(q, layout).statically_stable);
  // The trot: diagonal pairs.
  EXPECT_EQ(trot_pattern(q, layout).offsets, (std::vector<double>{0.0, 0.5, 0.5, 0.0}));
  try {
    tripod_pattern(q, layout);
    ADD_FAILURE() << "tripod drove four legs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("three legs a side"), std::string::npos) << e.what();
  }
  // The sideways hexapod's legs are named l_front... r_rear: ripple gives each the offset of
  // the reference hexapod's leg in its place.
  const RobotModel h = load("configs/robots/hexapod_sideways.urdf");
  const RobotModel& ref = test::reference_hexapod();
  const GaitPattern mine = ripple_pattern(h, leg_layout(h));
  const GaitPattern chapter = ripple_pattern(ref, leg_layout(ref));
  for (std::size_t i = 0; i < h.leg_count(); ++i) {
    for (std::size_t k = 0; k < ref.leg_count(); ++k) {
      if ((h.leg(i).mount.head<2>().cwiseSign() - ref.leg(k).mount.head<2>().cwiseSign()).norm() ==
              0 &&
          (h.leg(i).mount.x() == 0) == (ref.leg(k).mount.x() == 0)) {
        EXPECT_EQ(mine.offsets[i], chapter.offsets[k])
            << h.leg(i).name << " vs " << ref.leg(k).name;
      }
    }
  }
}

TEST(Urdf, ValidateRefusesAGaitThatCannotDriveTheRobot) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  std::string out;
  const int code =
      test::run_cli("validate " + test::source_path("configs/examples/quadruped_trot.yaml") +
                        " --set gait.type=gait.tripod",
                    &out);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("gait: gait.tripod cannot drive robot sample_quadruped: gait.tripod needs "
                     "three legs a side; this robot has 2 left and 2 right"),
            std::string::npos)
      << out;
}

// robot info takes a pipeline config (its robot, with the config's overlay) or a URDF with
// an inline overlay; the overlay's forward axis turns the body frame (the first leg's mount
// at (x, y) in the root's frame is at (y, -x) when the robot walks along +y).
TEST(Urdf, RobotInfoTakesAConfigOrAnInlineOverlay) {
  std::string out;
  ASSERT_EQ(
      test::run_cli(
          "robot info " + test::source_path("configs/examples/hexapod_sideways_ripple.yaml"), &out),
      0)
      << out;
  EXPECT_NE(out.find("robot sample_hexapod_sideways"), std::string::npos) << out;
  const std::string urdf = test::source_path("configs/robots/hexapod_sideways.urdf");
  ASSERT_EQ(test::run_cli("robot info " + urdf + " --overlay '{forward: +y}'", &out), 0) << out;
  EXPECT_NE(out.find("mount [0.0700, -0.1100, 0.0000]"), std::string::npos) << out;
  EXPECT_EQ(test::run_cli("robot info " + urdf + " --overlay '{forward: +z}'", &out), 2) << out;
  EXPECT_NE(out.find("forward: must be +x, -x, +y or -y"), std::string::npos) << out;
}

TEST(Urdf, RobotInfoPrintsLegsJointsStanceAndWarnings) {
  std::string out;
  ASSERT_EQ(
      test::run_cli("robot info " + test::source_path("tests/robots/biped_no_spheres.urdf"), &out),
      0)
      << out;
  for (const char* part : {"legs 2, joints 4", "standing height", "left_hip: axis", "stance",
                           "warning: leg at link 'left_shank': no sphere collision"}) {
    EXPECT_NE(out.find(part), std::string::npos) << part << "\n" << out;
  }
}

TEST(Urdf, ARobotMappingInAConfigIsTheUrdfsOverlay) {
  const auto dir = test::fresh_temp_folder("robot_mapping");
  const std::string config = (dir / "c.yaml").string();
  std::ofstream(config) << "robot: {urdf: " << test::source_path("tests/robots/bad_inertia.urdf")
                        << ", inertia: repair, stance: {left_hip: 0.2, left_knee: 0.5, "
                           "right_hip: 0.2, right_knee: 0.5}}\ntask: {waypoints: [[0, 0]], "
                           "duration: 0.1}\n";
  std::string out;
  EXPECT_EQ(test::run_cli("validate " + config, &out), 0) << out;
  EXPECT_NE(out.find("inertia: repair"), std::string::npos) << out;
  std::ofstream(config) << "robot: {urdf: " << test::source_path("tests/robots/biped.urdf")
                        << ", stance: {left_hip: 9}}\ntask: {waypoints: [[0, 0]], duration: 1}\n";
  EXPECT_EQ(test::run_cli("validate " + config, &out), 2) << out;
  EXPECT_NE(out.find("c.yaml:1:"), std::string::npos) << out;
}

}  // namespace
}  // namespace gaitlab
