// Steps per second of the reference hexapod in each physics backend: standing, and walking
// with a fixed periodic position-target pattern, on flat ground and on a rough heightfield.
// Prints each figure and the ratio between the backends, all measured in this one run.
//   build/release/bin/gaitlab_physics_bench [seconds of simulated time per case, default 5]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"

namespace {

namespace kit = gaitlab::testing;

gaitlab::Heightfield rough_ground() {
  // 8 x 8 m at 2.5 cm, a sum of three incommensurate waves of 1-3 cm: rough for a foot of
  // 12 mm radius, with no two cells alike.
  const int n = 321;
  const double res = 0.025;
  std::vector<double> h(static_cast<std::size_t>(n) * n);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = -4 + ix * res, y = -4 + iy * res;
      h[static_cast<std::size_t>(iy) * n + ix] = 0.03 * std::sin(x / 0.31) * std::cos(y / 0.23) +
                                                 0.01 * std::sin(1.7 * x + 2.3 * y) +
                                                 0.01 * std::cos(x / 0.07) * std::sin(y / 0.05);
    }
  }
  return gaitlab::Heightfield(n, n, res, {-4, -4}, h, 0.8);
}

// Wall seconds to simulate `seconds` of one case; the best of three runs.
double time_case(const std::string& module, bool walking, const gaitlab::Heightfield& ground,
                 double seconds) {
  const gaitlab::RobotModel& robot = kit::reference_hexapod();
  double best = 1e30;
  for (int repeat = 0; repeat < 3; ++repeat) {
    auto backend = kit::create<gaitlab::PhysicsBackend>(kit::load_module(module));
    gaitlab::WorldSetup setup;
    setup.initial_body.position = {0, 0,
                                   ground.height(0, 0) + 0.03 + gaitlab::stance_body_height(robot)};
    backend->build(robot, ground, setup);
    gaitlab::JointCommand command;
    command.mode = gaitlab::JointCommand::Mode::PositionServo;
    const auto joints = static_cast<Eigen::Index>(robot.joint_count());
    command.target_position.resize(joints);
    command.target_velocity = Eigen::VectorXd::Zero(joints);
    const auto steps = static_cast<int>(std::lround(seconds / backend->timestep()));
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      const double t = k * backend->timestep();
      for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
        gaitlab::LegVector q = robot.leg(leg).stance;
        if (walking) {
          // Tripod-like: legs 0, 4 and 2 (L1, R2, L3) half a cycle from the others, 1 s cycle.
          const double phase = 2 * M_PI * t + ((leg == 0 || leg == 2 || leg == 4) ? 0.0 : M_PI);
          q[0] += 0.25 * std::sin(phase);
          q[1] += 0.2 * std::max(0.0, std::cos(phase));
        }
        command.target_position.segment(robot.leg(leg).first_joint, q.size()) = q;
      }
      backend->apply(command);
      backend->step();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, wall / steps);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const std::string dir = GAITLAB_BUILD_PLUGIN_DIR;
  const std::vector<std::pair<std::string, std::string>> backends = {
      {"ode", dir + "/gaitlab-physics-ode.so"}, {"bullet", dir + "/gaitlab-physics-bullet.so"}};
  const gaitlab::Heightfield flat = gaitlab::Heightfield::flat(8, 0.25, 0, 0.8);
  const gaitlab::Heightfield rough = rough_ground();
  std::printf(
      "steps per second (1 ms steps, best of 3 runs of %.1f s simulated), reference hexapod\n\n",
      seconds);
  std::printf("%-22s %14s %14s %16s\n", "case", "physics.ode", "physics.bullet", "ode / bullet");
  for (const bool walking : {false, true}) {
    for (const bool is_rough : {false, true}) {
      std::map<std::string, double> rate;
      for (const auto& [name, module] : backends) {
        rate[name] = 1.0 / time_case(module, walking, is_rough ? rough : flat, seconds);
      }
      const std::string label =
          std::string(walking ? "walking" : "standing") + (is_rough ? ", rough" : ", flat");
      std::printf("%-22s %14.0f %14.0f %16.2f\n", label.c_str(), rate["ode"], rate["bullet"],
                  rate["ode"] / rate["bullet"]);
    }
  }
  return 0;
}
