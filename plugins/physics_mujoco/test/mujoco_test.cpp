// physics.mujoco beyond the conformance suite: the MJCF it builds read back by MuJoCo
// itself (masses, limits, the leg's mass matrix against gaitlab's model), the exported
// model being that one, and the terrains MJCF cannot hold refused with a clear message.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gaitlab/export/mjcf_export.hpp"
#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The module the tests build, and its params at their defaults (from its own schema).
const std::string kModule = std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-physics-mujoco.so";
Params default_params() {
  return kit::validated_params(*kit::load_module(kModule), "{}");
}

// The servo gains physics.mujoco applies on its defaults, per joint: what the export writes
// as its actuators.
std::vector<ServoGains> default_servos(const RobotModel& robot) {
  const Params params = default_params();
  std::vector<ServoGains> servos;
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    const JointModel& joint = robot.joint(j);
    servos.push_back(servo_solved_with_step(joint, params)
                         ? implicit_servo_gains(joint, params, params.real("timestep"))
                         : servo_gains(joint, params, params.real("timestep")));
  }
  return servos;
}

// The model `robot export --format mjcf` writes for a robot (the reference hexapod unless
// named), loaded by MuJoCo from the files.
struct Exported {
  explicit Exported(const std::string& robot_file = "configs/robots/hexapod.yaml") {
    dir = test::fresh_temp_folder("mujoco_export");
    xml = dir / "hexapod.xml";
    std::string out;
    code = test::run_cli(
        "robot export " + test::source_path(robot_file) + " --format mjcf --out " + xml.string(),
        &out);
    char error[1024] = "";
    model = mj_loadXML(xml.string().c_str(), nullptr, error, sizeof error);
    load_error = error;
  }
  ~Exported() {
    if (model != nullptr) mj_deleteModel(model);
  }
  fs::path dir, xml;
  int code = -1;
  mjModel* model = nullptr;
  std::string load_error;
};

TEST(PhysicsMujoco, TheExportedModelOpensInMujocoWithTheRobotsMassesAndLimits) {
  const Exported e;
  ASSERT_EQ(e.code, 0);
  ASSERT_NE(e.model, nullptr) << e.load_error;
  const RobotModel& robot = test::reference_hexapod();
  const mjModel* m = e.model;
  // A free joint (7 qpos, 6 dofs) and one hinge per joint.
  EXPECT_EQ(m->nq, 7 + static_cast<int>(robot.joint_count()));
  EXPECT_EQ(m->nv, 6 + static_cast<int>(robot.joint_count()));
  double mass = 0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_NEAR(mass, robot.total_mass(), 1e-12);
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    const JointModel& jm = robot.joint(j);
    const int id = mj_name2id(m, mjOBJ_JOINT, jm.name.c_str());
    ASSERT_GE(id, 0) << jm.name;
    EXPECT_EQ(m->jnt_range[2 * id], jm.lower) << jm.name;
    EXPECT_EQ(m->jnt_range[2 * id + 1], jm.upper) << jm.name;
    // The joint's damping and the servo's kd, which MuJoCo integrates implicitly.
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[id]], jm.damping + default_servos(robot)[j].kd)
        << jm.name;
  }
  // Each foot a sphere of the leg's foot radius, its friction the ground's 0.8 times the foot's
  // factor, as MuJoCo read them.
  for (const LegModel& leg : robot.legs()) {
    const int geom = mj_name2id(m, mjOBJ_GEOM, mjcf_foot_geom(leg).c_str());
    ASSERT_GE(geom, 0) << leg.name;
    EXPECT_EQ(m->geom_type[geom], mjGEOM_SPHERE) << leg.name;
    EXPECT_NEAR(m->geom_size[3 * geom], leg.foot_radius, 1e-12) << leg.name;
    EXPECT_NEAR(m->geom_friction[3 * geom], 0.8 * leg.foot_friction, 1e-12) << leg.name;
  }
  // The ground: the flat 10 m square the export stands the robot on.
  ASSERT_EQ(m->nhfield, 1);
  EXPECT_NEAR(m->hfield_size[0], 5.0, 1e-12);
  EXPECT_NEAR(m->hfield_size[1], 5.0, 1e-12);
}

TEST(PhysicsMujoco, TheExportIsTheModelTheBackendBuildsOnItsDefaultsWithItsServos) {
  const Exported e;
  ASSERT_EQ(e.code, 0);
  const RobotModel& robot = test::reference_hexapod();
  MjcfStart start;
  start.body_position = {0, 0, stance_body_height(robot)};
  start.q = robot.standing_q();
  start.servos = default_servos(robot);
  const MjcfModel expected = robot_mjcf(robot, Heightfield::flat(10, 0.1, 0, 0.8),
                                        mjcf_options(default_params()), start, "hexapod");
  EXPECT_EQ(read(e.xml), expected.xml);
  EXPECT_EQ(read(e.dir / "hexapod.hfield.bin"),
            std::string(expected.hfield_bytes.begin(), expected.hfield_bytes.end()));
}

// The exported robot stands in MuJoCo alone, from its keyframe on its own actuators (without
// them it would fold to the ground in two seconds): the reference hexapod and the sample
// quadruped, whose gains are derived.
TEST(PhysicsMujoco, TheExportedRobotStandsInMujocoOnItsActuators) {
  for (const char* file : {"configs/robots/hexapod.yaml", "configs/robots/quadruped.urdf"}) {
    const Exported e(file);
    ASSERT_EQ(e.code, 0) << file;
    ASSERT_NE(e.model, nullptr) << e.load_error;
    const mjModel* m = e.model;
    EXPECT_EQ(m->nu, m->nv - 6) << file;  // one actuator per hinge
    ASSERT_EQ(m->nkey, 1);
    mjData* d = mj_makeData(m);
    mj_resetDataKeyframe(m, d, 0);
    const double start_height = d->qpos[2];
    for (int i = 0; i < 2000; ++i) mj_step(m, d);  // 2 s at the model's 1 ms
    // Standing: the body within 10 % of its keyframe height, level within 0.1 rad (the
    // quaternion's x and y are sines of half the tilt), at rest.
    EXPECT_NEAR(d->qpos[2], start_height, 0.1 * start_height) << file;
    EXPECT_LT(std::hypot(d->qpos[4], d->qpos[5]), std::sin(0.05)) << file;
    EXPECT_LT(std::hypot(d->qvel[0], d->qvel[1], d->qvel[2]), 0.01) << file;
    mj_deleteData(d);
  }
}

// The frames, axes and inertias in MuJoCo are gaitlab's: with the body welded, a leg's block
// of MuJoCo's joint-space inertia is gaitlab's M(q) for that leg, at any angles.
TEST(PhysicsMujoco, ALegsMassMatrixInMujocoIsTheModels) {
  const RobotModel& robot = test::reference_hexapod();
  MjcfStart start;
  start.fixed_base = true;
  start.body_position = {0, 0, 1};
  start.q = robot.standing_q();
  const MjcfModel files = robot_mjcf(robot, Heightfield::flat(4, 0.5, 0, 0.8),
                                     mjcf_options(default_params()), start, "robot");
  const fs::path dir = test::fresh_temp_folder("mujoco_mass");
  std::ofstream(dir / "robot.xml") << files.xml;
  std::ofstream(dir / files.hfield_file, std::ios::binary)
      .write(files.hfield_bytes.data(), static_cast<std::streamsize>(files.hfield_bytes.size()));
  char error[1024] = "";
  mjModel* m = mj_loadXML((dir / "robot.xml").string().c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  const Eigen::Vector3d angles[] = {{0.3, 0.2, -0.6}, {-0.5, 0.9, -1.9}, {0, 0, 0}};
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    const LegModel& lm = robot.leg(leg);
    for (const Eigen::Vector3d& q : angles) {
      mj_resetData(m, d);
      for (int i = 0; i < 3; ++i) d->qpos[lm.first_joint + i] = q[i];
      mj_forward(m, d);
      std::vector<mjtNum> full(static_cast<std::size_t>(m->nv) * m->nv);
      mj_fullM(m, full.data(), d->qM);
      const Eigen::Matrix3d model = mass_matrix(lm, q);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          const auto at =
              static_cast<std::size_t>((lm.first_joint + r) * m->nv + lm.first_joint + c);
          EXPECT_NEAR(full[at], model(r, c), 1e-12) << lm.name << " M(" << r << ", " << c << ")";
        }
      }
    }
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(PhysicsMujoco, ATerrainWhoseFrictionVariesIsRefusedWithTheReason) {
  const int n = 5;
  std::vector<double> friction(static_cast<std::size_t>(n) * n, 0.8);
  friction[7] = 0.3;  // cell (2, 1)
  const Heightfield patchy(n, n, 0.5, {-1, -1}, std::vector<double>(friction.size(), 0.0), 0.8,
                           friction);
  auto backend = kit::create<PhysicsBackend>(kit::load_module(kModule), "{}");
  WorldSetup setup;
  setup.initial_body.position = {0, 0, 0.5};
  try {
    backend->build(test::reference_hexapod(), patchy, setup);
    FAIL() << "built";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "physics.mujoco: the terrain's friction varies from cell to cell (0.8 at cell "
              "(0, 0), 0.3 at (2, 1)); an MJCF geom has one friction coefficient");
  }
}

}  // namespace
}  // namespace gaitlab
