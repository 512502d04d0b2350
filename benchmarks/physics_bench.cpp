// Steps per second of the reference hexapod in each physics backend: standing, and walking
// with a fixed periodic position-target pattern, on flat ground and on a rough heightfield.
// Then the chapter's rough ripple walk (configs/seed/test3_rough_ripple.yaml) through the
// whole pipeline (planner, controller, every analyser, recording) on ODE and on MuJoCo, and
// the same MJCF stepped by bare mj_step through the same walk (the pipeline's recorded joint
// targets, replayed by the same servo law), no gaitlab around it.
// Prints each figure and the ratios, all measured in this one run.
//   build/release/bin/gaitlab_physics_bench [seconds of simulated time per case, default 5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/export/mjcf_export.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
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

const std::string kRoughWalk =
    std::string(GAITLAB_SOURCE_DIR) + "/configs/seed/test3_rough_ripple.yaml";

gaitlab::PipelineConfig rough_walk(const std::string& backend) {
  return gaitlab::load_pipeline_config(kRoughWalk,
                                       {gaitlab::parse_override("physics.type=" + backend)},
                                       gaitlab::default_plugin_folders());
}

// The joint targets a walk's planner gave, as recorded (the *_q_desired channels), one row
// per record step.
struct RecordedTargets {
  double period = 0;                      // s between rows
  std::vector<std::vector<double>> rows;  // per row, one target per joint, rad
};

// The cells of one CSV line (the time series' cells hold no commas).
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  for (std::size_t start = 0; start <= line.size();) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    cells.push_back(line.substr(start, end - start));
    start = end + 1;
  }
  return cells;
}

RecordedTargets read_targets(const std::string& csv, int joints) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::size_t> columns;
  const std::vector<std::string> header = cells_of(line);
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c].find("_q_desired[") != std::string::npos) columns.push_back(c);
  }
  if (static_cast<int>(columns.size()) != joints) throw std::runtime_error(csv + ": targets?");
  RecordedTargets out;
  std::vector<double> times;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = cells_of(line);
    times.push_back(std::stod(cells[0]));
    std::vector<double> row;
    for (const std::size_t column : columns) row.push_back(std::stod(cells[column]));
    out.rows.push_back(std::move(row));
  }
  out.period = times.size() > 1 ? times[1] - times[0] : 1.0;
  return out;
}

// Steps per second of the whole pipeline on the rough walk: the steps over the stepping
// loop's wall time (summary.json's run.wall_time; writing the files is not in it). Keeps the
// walk's recorded joint targets in `targets` when given.
double pipeline_rate(const std::string& backend, RecordedTargets* targets = nullptr) {
  const gaitlab::PipelineConfig config = rough_walk(backend);
  const std::string out =
      (std::filesystem::temp_directory_path() / ("gaitlab_bench_walk_" + backend)).string();
  std::filesystem::remove_all(out);
  gaitlab::run_pipeline(config, {out, {}});
  std::ifstream in(out + "/summary.json");
  const auto summary = nlohmann::json::parse(in);
  if (targets != nullptr) {
    *targets =
        read_targets(out + "/timeseries.csv", static_cast<int>(config.robot_model->joint_count()));
  }
  std::filesystem::remove_all(out);
  const double steps =
      summary["run"]["sim_time"].get<double>() / summary["run"]["timestep"].get<double>();
  return steps / summary["run"]["wall_time"].get<double>();
}

// The rough walk's robot and terrain as physics.mujoco builds them (robot_mjcf, the exported
// model), stepped by mj_step alone for the walk's duration, each joint driven to the walk's
// recorded targets (linear between record steps, rates by their differences) by the servo
// law physics.mujoco applies less its speed limit (actuator_torque: a PD and a clamp per
// joint; the limit adds a few operations per joint), no gaitlab around it: the same walk,
// bare.
double bare_mujoco_rate(const RecordedTargets& walk) {
  const gaitlab::PipelineConfig config = rough_walk("physics.mujoco");
  const gaitlab::RobotModel& robot = *config.robot_model;
  const gaitlab::Heightfield terrain =
      gaitlab::create_plugin<gaitlab::TerrainSource>(config.terrain->module, config.terrain->params)
          ->produce({config.task.seed});
  gaitlab::MjcfStart start;
  start.body_position = {0, 0, terrain.height(0, 0) + 0.03 + gaitlab::stance_body_height(robot)};
  start.q = robot.standing_q();
  const gaitlab::MjcfModel files = gaitlab::robot_mjcf(
      robot, terrain, gaitlab::mjcf_options(config.physics->params), start, "walk");
  const auto dir = std::filesystem::temp_directory_path() / "gaitlab_bench_mjcf";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "walk.xml") << files.xml;
  std::ofstream(dir / files.hfield_file, std::ios::binary)
      .write(files.hfield_bytes.data(), static_cast<std::streamsize>(files.hfield_bytes.size()));
  char error[1024] = "";
  mjModel* m = mj_loadXML((dir / "walk.xml").string().c_str(), nullptr, error, sizeof error);
  std::filesystem::remove_all(dir);
  if (m == nullptr) throw std::runtime_error(error);
  mjData* d = mj_makeData(m);
  const int joints = static_cast<int>(robot.joint_count());
  std::vector<double> kp(joints), kd(joints), max_torque(joints);
  for (int j = 0; j < joints; ++j) {
    const gaitlab::ServoGains g =
        gaitlab::servo_gains(robot.joint(j), config.physics->params, m->opt.timestep);
    kp[j] = g.kp;
    kd[j] = g.kd;
    max_torque[j] = robot.joint(j).max_torque;
    d->qpos[7 + j] = robot.standing_q()[j];
  }
  gaitlab::JointCommand command;
  command.mode = gaitlab::JointCommand::Mode::PositionServo;
  command.target_position.resize(joints);
  command.target_velocity.resize(joints);
  const auto steps = static_cast<long>(std::lround(config.task.duration / m->opt.timestep));
  const auto last = static_cast<double>(walk.rows.size() - 1);
  const auto begin = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    const double at = std::min(k * m->opt.timestep / walk.period, last - 1e-9);
    const auto row = static_cast<std::size_t>(at);
    const double blend = at - static_cast<double>(row);
    const std::vector<double>& a = walk.rows[row];
    const std::vector<double>& b = walk.rows[row + 1];
    for (int j = 0; j < joints; ++j) {
      command.target_position[j] = a[j] + blend * (b[j] - a[j]);
      command.target_velocity[j] = (b[j] - a[j]) / walk.period;
      d->qfrc_applied[6 + j] = gaitlab::actuator_torque(command, j, d->qpos[7 + j], d->qvel[6 + j],
                                                        kp[j], kd[j], max_torque[j]);
    }
    mj_step(m, d);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  mj_deleteData(d);
  mj_deleteModel(m);
  return static_cast<double>(steps) / wall;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const std::string dir = GAITLAB_BUILD_PLUGIN_DIR;
  const std::vector<std::pair<std::string, std::string>> backends = {
      {"ode", dir + "/gaitlab-physics-ode.so"},
      {"bullet", dir + "/gaitlab-physics-bullet.so"},
      {"mujoco", dir + "/gaitlab-physics-mujoco.so"}};
  const gaitlab::Heightfield flat = gaitlab::Heightfield::flat(8, 0.25, 0, 0.8);
  const gaitlab::Heightfield rough = rough_ground();
  std::printf(
      "steps per second (1 ms steps, best of 3 runs of %.1f s simulated), reference hexapod\n\n",
      seconds);
  std::printf("%-18s %12s %12s %12s %14s %14s\n", "case", "ode", "bullet", "mujoco", "mujoco / ode",
              "mujoco / bullet");
  for (const bool walking : {false, true}) {
    for (const bool is_rough : {false, true}) {
      std::map<std::string, double> rate;
      for (const auto& [name, module] : backends) {
        rate[name] = 1.0 / time_case(module, walking, is_rough ? rough : flat, seconds);
      }
      const std::string label =
          std::string(walking ? "walking" : "standing") + (is_rough ? ", rough" : ", flat");
      std::printf("%-18s %12.0f %12.0f %12.0f %14.2f %14.2f\n", label.c_str(), rate["ode"],
                  rate["bullet"], rate["mujoco"], rate["mujoco"] / rate["ode"],
                  rate["mujoco"] / rate["bullet"]);
    }
  }
  std::printf("\nthe rough ripple walk (%s), steps per second, best of 3 taken in turn\n",
              kRoughWalk.c_str());
  // The best of three of each, taken in turn: this machine's speed drifts within a minute,
  // and a pipeline run and a bare run measured far apart compare the drift.
  double ode = 0, mujoco = 0, bare = 0;
  RecordedTargets walk;
  for (int repeat = 0; repeat < 3; ++repeat) {
    ode = std::max(ode, pipeline_rate("physics.ode"));
    mujoco = std::max(mujoco, pipeline_rate("physics.mujoco", &walk));
    bare = std::max(bare, bare_mujoco_rate(walk));
  }
  std::printf("  pipeline on physics.ode      %10.0f\n", ode);
  std::printf("  pipeline on physics.mujoco   %10.0f   %.2f x physics.ode\n", mujoco, mujoco / ode);
  std::printf("  bare mj_step, the same walk  %10.0f   pipeline / bare = %.2f\n", bare,
              mujoco / bare);
  return 0;
}
