#include "gaitlab/pipeline/run.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/version.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

std::string new_run_folder(const PipelineConfig& config, const RunOptions& options) {
  if (!options.out_dir.empty()) {
    fs::create_directories(options.out_dir);
    return fs::absolute(options.out_dir).lexically_normal().string();
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const std::string base =
      (fs::path(config.output.folder) / (fs::path(config.file).stem().string() + "_" + stamp))
          .string();
  std::string folder = base;
  for (int n = 2; fs::exists(folder); ++n) folder = base + "-" + std::to_string(n);
  fs::create_directories(folder);
  return folder;
}

// Sets "a.b.c" inside `root`, making objects on the way.
void set_path(nlohmann::json& root, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    if (dot == std::string::npos) {
      (*node)[path.substr(start)] = value;
      return;
    }
    node = &(*node)[path.substr(start, dot - start)];
    start = dot + 1;
  }
}

nlohmann::json to_json(const SummaryValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json plugin_json(const StageConfig& stage) {
  return {{"type", stage.type},
          {"version", stage.module->descriptor().version},
          {"file", stage.module->path()}};
}

// Collects analysers' channels into the time series and their events into one list.
class RunSink : public AnalysisSink {
 public:
  explicit RunSink(TimeSeries& series) : series_(series) {}
  int declare_channel(const std::string& name, const std::string& unit) override {
    return series_.declare(name, unit);
  }
  void set(int channel, double value) override {
    // A NaN in a result file is never written: it is an analyser's bug, stopped here.
    if (!std::isfinite(value)) throw std::runtime_error("an analyser recorded a non-finite value");
    series_.set(channel, value);
  }
  void raise(Event event) override { events.push_back(std::move(event)); }
  std::vector<Event> events;

 private:
  TimeSeries& series_;
};

// Swing foot height profile: zero height, velocity and acceleration at lift-off and
// touchdown, peak 1 at mid-swing.
double lift_profile(double p) {
  return 64.0 * p * p * p * (1 - p) * (1 - p) * (1 - p);
}
// Smooth 0 -> 1 with zero velocity and acceleration at both ends (quintic).
double smooth_step(double p) {
  return p * p * p * (10 + p * (-15 + 6 * p));
}

// A polyline through the waypoints, walked at constant speed.
struct Path {
  std::vector<Eigen::Vector2d> points;
  double length() const {
    double l = 0;
    for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
    return l;
  }
  // Position and unit direction at arc length s.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> at(double s) const {
    Eigen::Vector2d dir(1, 0);
    for (std::size_t i = 1; i < points.size(); ++i) {
      const Eigen::Vector2d seg = points[i] - points[i - 1];
      const double l = seg.norm();
      if (l <= 0) continue;
      dir = seg / l;
      if (s <= l) return {points[i - 1] + s * dir, dir};
      s -= l;
    }
    return {points.back(), dir};
  }
};

}  // namespace

RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  const RobotModel robot = load_robot_file(config.robot_file);
  result.folder = new_run_folder(config, options);
  const fs::path folder(result.folder);
  write_file_atomically((folder / "config.resolved.yaml").string(), to_yaml_text(config.resolved));

  if (config.physics) {
    throw std::runtime_error(config.file +
                             ": physics: the physics step loop is not part of this "
                             "build yet; omit `physics:` for a kinematics-only run");
  }

  auto gait = create_plugin<Gait>(config.gait.module, config.gait.params);
  try {
    gait->prepare(robot);
  } catch (const std::exception& e) {
    throw std::runtime_error(config.gait.module->path() + ": " + config.gait.type + ": " +
                             e.what());
  }
  std::optional<Heightfield> terrain;
  if (config.terrain) {
    auto source = create_plugin<TerrainSource>(config.terrain->module, config.terrain->params);
    terrain = source->produce({config.task.seed});
  }
  std::vector<PluginPtr<Analyser>> analysers;
  for (const StageConfig& stage : config.analysers) {
    analysers.push_back(create_plugin<Analyser>(stage.module, stage.params));
  }

  TimeSeries series;
  RunSink sink(series);
  const int ch_time = series.declare("time", "s");
  const int ch_body_x = series.declare("body_x", "m");
  const int ch_body_y = series.declare("body_y", "m");
  const int ch_body_z = series.declare("body_z", "m");
  std::vector<int> ch_swing, ch_q;
  static constexpr const char* kJointNames[3] = {"coxa", "femur", "tibia"};
  for (const LegModel& leg : robot.legs()) {
    ch_swing.push_back(series.declare(leg.name + "_swing", "bool"));
    for (const char* j : kJointNames) ch_q.push_back(series.declare(leg.name + "_q_" + j, "rad"));
  }
  for (auto& a : analysers) a->prepare(robot, sink);

  const StepShape shape = gait->step_shape();
  const double speed = shape.stride_length / (gait->duty_factor() * gait->cycle_time());
  const Path path{config.task.waypoints};
  const double path_length = path.length();
  const Eigen::Vector3d foot_nominal = leg_forward_kinematics(robot.leg(0), robot.nominal_stance());
  const auto ground = [&](double x, double y) { return terrain ? terrain->height(x, y) : 0.0; };

  const double dt = 1.0 / config.task.control_rate;
  const auto steps = static_cast<std::size_t>(std::floor(config.task.duration / dt + 1e-9));
  const auto record_every = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(std::lround(config.task.control_rate / config.output.record_rate)));

  RobotState state(robot);
  RobotState previous(robot);
  JointTargets desired{Eigen::VectorXd::Zero(state.q.size()), Eigen::VectorXd::Zero(state.q.size()),
                       Eigen::VectorXd::Zero(state.q.size())};
  JointCommand command;
  command.mode = JointCommand::Mode::PositionServo;
  std::vector<LegPhase> phases(robot.leg_count());
  std::vector<bool> leg_unreachable(robot.leg_count(), false);
  bool arrived = path_length <= 0.0;
  std::size_t step = 0;
  double travelled = 0;

  for (; step <= steps && !arrived; ++step) {
    const double t = static_cast<double>(step) * dt;
    travelled = std::min(speed * t, path_length);
    const auto [xy, dir] = path.at(travelled);
    gait->phases(t, nullptr, phases);
    const double body_z = ground(xy.x(), xy.y()) - foot_nominal.z() + robot.leg(0).foot_radius;
    state.time = t;
    state.body.position = {xy.x(), xy.y(), body_z};
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const LegModel& model = robot.leg(leg);
      const LegPhase& ph = phases[leg];
      const double along = ph.swing ? -0.5 + smooth_step(ph.progress) : 0.5 - ph.progress;
      Eigen::Vector3d foot_body =
          leg_to_body(model, leg_forward_kinematics(model, robot.nominal_stance()));
      foot_body.head<2>() += shape.stride_length * along * dir;
      const Eigen::Vector3d foot_world = state.body.position + foot_body;
      const double lift = ph.swing ? shape.step_height * lift_profile(ph.progress) : 0.0;
      foot_body.z() = ground(foot_world.x(), foot_world.y()) + model.foot_radius + lift - body_z;
      const IkResult ik = leg_inverse_kinematics(model, body_to_leg(model, foot_body));
      if (!ik.ok() && !leg_unreachable[leg]) {
        std::string detail = to_string(ik.status);
        if (ik.joint >= 0) detail += std::string(" (") + kJointNames[ik.joint] + ")";
        sink.raise({t, "unreachable", model.name, detail});
      }
      leg_unreachable[leg] = !ik.ok();
      state.q.segment<3>(static_cast<Eigen::Index>(3 * leg)) = ik.q;
      state.feet[leg].in_contact = !ph.swing;
      state.feet[leg].point = foot_world;
    }
    if (step > 0) {
      state.qd = (state.q - previous.q) / dt;
      state.qdd = (state.qd - previous.qd) / dt;
    }
    desired.q = state.q;
    desired.qd = state.qd;
    desired.qdd = state.qdd;
    command.target_position = state.q;
    command.target_velocity = state.qd;
    for (auto& a : analysers) a->observe({state, desired, command, step}, sink);
    if (step % record_every == 0) {
      series.set(ch_time, t);
      series.set(ch_body_x, state.body.position.x());
      series.set(ch_body_y, state.body.position.y());
      series.set(ch_body_z, state.body.position.z());
      for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
        series.set(ch_swing[leg], phases[leg].swing ? 1.0 : 0.0);
        for (int j = 0; j < 3; ++j)
          series.set(ch_q[3 * leg + j], state.q[static_cast<Eigen::Index>(3 * leg + j)]);
      }
      series.commit_row();
    }
    previous = state;
    arrived = path_length > 0.0 && travelled >= path_length;
  }
  result.completed = true;

  nlohmann::json summary;
  summary["gaitlab_version"] = version();
  summary["config"] = fs::absolute(config.file).lexically_normal().string();
  summary["seed"] = config.task.seed;
  summary["plugins"]["gait"] = plugin_json(config.gait);
  if (config.terrain) summary["plugins"]["terrain"] = plugin_json(*config.terrain);
  for (const StageConfig& s : config.analysers)
    summary["plugins"]["analysers"].push_back(plugin_json(s));
  for (std::size_t i = 0; i < analysers.size(); ++i) {
    nlohmann::json section = nlohmann::json::object();
    for (const auto& [key, value] : analysers[i]->finish()) set_path(section, key, to_json(value));
    summary[config.analysers[i].type] = section;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double sim_time = static_cast<double>(step > 0 ? step - 1 : 0) * dt;
  summary["run"] = {{"mode", "kinematic"},
                    {"gait", config.gait.type},
                    {"sim_time", sim_time},
                    {"wall_time", wall},
                    {"real_time_factor", wall > 0 ? sim_time / wall : 0.0},
                    {"completed", result.completed},
                    {"arrived", arrived},
                    {"distance_travelled", travelled},
                    {"events", sink.events.size()}};
  write_file_atomically((folder / "timeseries.csv").string(), series.to_csv());
  write_file_atomically((folder / "events.csv").string(), events_to_csv(sink.events));
  // summary.json last: its presence says the run folder is complete.
  write_file_atomically((folder / "summary.json").string(), summary.dump(2) + "\n");
  spdlog::info("run written to {}", result.folder);
  return result;
}

}  // namespace gaitlab
