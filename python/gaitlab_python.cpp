// gaitlab._core: the C++ core as seen from Python. Thin on purpose: configs are loaded and
// run, robot models loaded and their kernels called, plugins listed; reading run folders
// into pandas is pure Python (gaitlab/results.py).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/install_location.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/study/study.hpp"
#include "gaitlab/version.hpp"
#include "python_plugins.hpp"

namespace py = pybind11;

namespace gaitlab {
namespace {

// A diagnostic in Python's words: what the command line calls --set and --out are the
// `set` and `out` arguments here.
Diagnostic in_python_words(Diagnostic d) {
  const auto replace_all = [](std::string& text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
      at += to.size();
    }
  };
  if (d.where.file.rfind("--set", 0) == 0) d.where.file = "set" + d.where.file.substr(5);
  if (d.key_path == "--out") d.key_path = "out";
  replace_all(d.message, "--out", "out");
  replace_all(d.message, "--set", "set");
  return d;
}

// An InputError becomes gaitlab.ConfigError (defined in Python, gaitlab/_errors.py) holding
// every diagnostic; its text is the lines the command line prints, in Python's words.
void raise_config_error(const InputError& e) {
  py::list items;
  for (const Diagnostic& given : e.diagnostics().items()) {
    const Diagnostic d = in_python_words(given);
    items.append(
        py::make_tuple(d.where.file, d.where.line, d.where.column, d.key_path, d.message, d.str()));
  }
  const py::object error_class = py::module_::import("gaitlab._errors").attr("ConfigError");
  PyErr_SetObject(error_class.ptr(), error_class(items).ptr());
}

std::vector<Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  return overrides;
}

std::vector<std::string> plugin_folders(const std::vector<std::string>& extra) {
  std::vector<std::string> folders = default_plugin_folders();
  folders.insert(folders.end(), extra.begin(), extra.end());
  return folders;
}

// ---- YAML as the core reads it ------------------------------------------------------------

// A YAML node as Python values, typed as the core reads them (YAML 1.2's core schema, as
// yaml-cpp does): a plain scalar that reads as an integer, a real or true/false is one
// (PyYAML, YAML 1.1, reads 1e-09 as a string); a quoted one stays a string; null is None.
py::object to_python(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : node) d[to_python(kv.first)] = to_python(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& item : node) l.append(to_python(item));
      return l;
    }
    case YAML::NodeType::Scalar: {
      const std::string& text = node.Scalar();
      if (node.Tag() == "?") {  // plain, not quoted
        long long i = 0;
        double x = 0;
        bool b = false;
        if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
        if (YAML::convert<double>::decode(node, x)) return py::float_(x);
        if ((text == "true" || text == "false") && YAML::convert<bool>::decode(node, b)) {
          return py::bool_(b);
        }
      }
      return py::str(text);
    }
    default: return py::none();
  }
}

// ---- robot models -------------------------------------------------------------------------

const LegModel& leg_at(const RobotModel& robot, const py::object& leg) {
  if (py::isinstance<py::str>(leg)) {
    const std::string name = leg.cast<std::string>();
    const int index = robot.leg_index(name);
    if (index < 0) throw py::key_error("robot '" + robot.name() + "' has no leg '" + name + "'");
    return robot.leg(static_cast<std::size_t>(index));
  }
  const auto index = leg.cast<long long>();
  if (index < 0 || static_cast<std::size_t>(index) >= robot.leg_count()) {
    throw py::index_error("leg " + std::to_string(index) + " of a robot with " +
                          std::to_string(robot.leg_count()) + " legs");
  }
  return robot.leg(static_cast<std::size_t>(index));
}

LegVector joint_vector(const LegModel& leg, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != leg.joint_count()) {
    throw py::value_error(std::string(what) + " has " + std::to_string(v.size()) +
                          " values; leg '" + leg.name + "' has " +
                          std::to_string(leg.joint_count()) + " joints");
  }
  return v;
}

// Gravity in the leg frame for a level body, when the caller gives none.
Eigen::Vector3d gravity_leg(const LegModel& leg, const std::optional<Eigen::Vector3d>& given) {
  if (given) return *given;
  return gravity_in_leg_frame(leg, Eigen::Matrix3d::Identity(),
                              Eigen::Vector3d(0, 0, -kStandardGravity));
}

py::dict leg_dict(const LegModel& leg) {
  py::dict d;
  std::vector<std::string> joints;
  Eigen::VectorXd lower(leg.joint_count()), upper(leg.joint_count());
  for (int j = 0; j < leg.joint_count(); ++j) {
    joints.push_back(leg.joints[static_cast<std::size_t>(j)].name);
    lower[j] = leg.joints[static_cast<std::size_t>(j)].lower;
    upper[j] = leg.joints[static_cast<std::size_t>(j)].upper;
  }
  d["name"] = leg.name;
  d["joints"] = joints;
  d["mount"] = Eigen::Vector3d(leg.mount);
  d["mount_rotation"] = Eigen::Matrix3d(leg.mount_rotation);
  d["stance"] = Eigen::VectorXd(leg.stance);
  d["lower"] = lower;
  d["upper"] = upper;
  d["foot_radius"] = leg.foot_radius;
  d["first_joint"] = static_cast<long long>(leg.first_joint);
  return d;
}

// ---- runs ---------------------------------------------------------------------------------

// One run at a time in a process: the engines keep global state (ODE's collision caches and
// random generator) that two worlds stepping at once, or in turn, would share. A run waits
// for another; a Simulation holds the engines from its start to its close, and a run or a
// Simulation begun meanwhile is refused (in the same thread it would wait for ever).
std::mutex& engines() {
  static std::mutex m;
  return m;
}
std::atomic<bool>& simulation_open() {
  static std::atomic<bool> open{false};
  return open;
}

// Every 500 steps: Python's signals, then the caller's callback, the GIL held only for that.
// Ctrl-C (KeyboardInterrupt), or any exception a signal handler or the callback raises, stops
// the run at its next step with its record written, as a signal does on the command line;
// the exception is kept in `raised`, to be raised with the run attached.
ProgressCallback python_progress(const std::function<void(double, double, double)>& progress,
                                 std::optional<py::error_already_set>& raised) {
  return [progress, &raised](const RunProgress& p) {
    const py::gil_scoped_acquire gil;
    if (raised) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (progress) progress(p.sim_time, p.duration, p.wall_time);
    } catch (py::error_already_set& e) {
      raised = std::move(e);
      request_stop(SIGINT);
    }
  };
}

// A RunSession for Python (gaitlab.Simulation): the engines held while it is open.
class PythonSession {
 public:
  PythonSession(const PipelineConfig& config, const std::string& out_dir) {
    if (simulation_open().exchange(true)) {
      throw std::runtime_error(
          "a gaitlab.Simulation is open in this process: close it first (one run at a time: "
          "the engines' global state is shared)");
    }
    std::unique_lock<std::mutex> lock(engines(), std::try_to_lock);
    if (!lock.owns_lock()) {
      simulation_open() = false;
      throw std::runtime_error("a gaitlab.run is stepping in this process: one run at a time");
    }
    try {
      RunOptions options;
      options.out_dir = out_dir;
      options.progress = python_progress({}, raised_);
      clear_stop_requests();
      session_ = std::make_unique<RunSession>(config, options);
    } catch (...) {
      simulation_open() = false;
      throw;
    }
    lock_ = std::move(lock);
  }
  // Written and the engines freed, if close() was not called (no Python object made here:
  // this may run as the interpreter shuts down).
  ~PythonSession() { finish(); }

  // (running, the exception that stopped it or None)
  py::tuple advance(std::size_t steps) {
    bool running = false;
    {
      const py::gil_scoped_release released;
      running = session().advance(steps);
    }
    if (!raised_ && PyErr_CheckSignals() != 0) raised_ = py::error_already_set();
    py::object pending = py::none();
    if (raised_) {
      pending = raised_->value();
      raised_.reset();
    }
    return py::make_tuple(running, pending);
  }

  py::dict state() const {
    const RobotState& s = session().state();
    const auto legs = static_cast<Eigen::Index>(s.feet.size());
    Eigen::MatrixXd point(legs, 3), normal(legs, 3), friction(legs, 3);
    Eigen::Matrix<bool, Eigen::Dynamic, 1> contact(legs);
    for (Eigen::Index l = 0; l < legs; ++l) {
      const FootContact& f = s.feet[static_cast<std::size_t>(l)];
      contact[l] = f.in_contact;
      point.row(l) = f.point.transpose();
      normal.row(l) = f.normal_force.transpose();
      friction.row(l) = f.friction_force.transpose();
    }
    const Eigen::Quaterniond& o = s.body.orientation;
    py::dict d;
    d["time"] = s.time;
    d["body_position"] = Eigen::Vector3d(s.body.position);
    d["body_orientation"] = Eigen::Vector4d(o.w(), o.x(), o.y(), o.z());
    d["body_linear_velocity"] = Eigen::Vector3d(s.body.linear_velocity);
    d["body_angular_velocity"] = Eigen::Vector3d(s.body.angular_velocity);
    d["q"] = Eigen::VectorXd(s.q);
    d["qd"] = Eigen::VectorXd(s.qd);
    d["torque"] = Eigen::VectorXd(s.torque);
    d["foot_contact"] = contact;
    d["foot_point"] = point;
    d["foot_normal_force"] = normal;
    d["foot_friction_force"] = friction;
    return d;
  }

  void set_command(const std::string& mode, const std::optional<Eigen::VectorXd>& first,
                   const std::optional<Eigen::VectorXd>& rate) {
    if (mode == "none") return session().set_command(std::nullopt);
    JointCommand c;
    if (mode == "torque") {
      c.mode = JointCommand::Mode::Torque;
      c.torque = first.value_or(Eigen::VectorXd());
    } else {
      c.mode = JointCommand::Mode::PositionServo;
      c.target_position = first.value_or(Eigen::VectorXd());
      c.target_velocity = rate.value_or(Eigen::VectorXd());
    }
    try {
      session().set_command(std::move(c));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

  bool running() const { return session_ && session_->running(); }
  std::size_t steps_taken() const { return session().steps_taken(); }
  const std::string& folder() const { return session().folder(); }

  // (folder, completed, error); the engines free again.
  py::tuple close() {
    finish();
    return py::make_tuple(result_.folder, result_.completed, result_.error);
  }

 private:
  RunSession& session() const {
    if (!session_) throw std::runtime_error("the simulation is closed");
    return *session_;
  }
  void finish() {
    if (!session_) return;
    result_ = session_->close();
    session_.reset();
    clear_stop_requests();
    if (lock_.owns_lock()) lock_.unlock();
    simulation_open() = false;
  }

  std::unique_ptr<RunSession> session_;
  std::optional<py::error_already_set> raised_;
  std::unique_lock<std::mutex> lock_;
  RunResult result_;
};

// ---- plugins ------------------------------------------------------------------------------

// A parameter's schema: its default typed (a real a float, a list a list; None where the
// config must give it), its choices a list (empty unless a choice).
py::dict param_dict(const ParamSpec& p) {
  py::dict d;
  d["name"] = p.name;
  d["type"] = to_string(p.type);
  d["default"] = py::none();
  if (p.default_value != nullptr) {
    const py::object value = to_python(YAML::Load(p.default_value));
    switch (p.type) {
      case ParamType::Real: d["default"] = py::float_(value); break;
      case ParamType::RealList: {
        py::list reals;
        for (const py::handle x : value) reals.append(x.cast<double>());
        d["default"] = reals;
        break;
      }
      case ParamType::Integer:
      case ParamType::Boolean: d["default"] = value; break;
      default:  // a string, a choice, a path: the text as it is
        d["default"] = py::str(p.default_value);
    }
  }
  d["min"] = p.min;
  d["max"] = p.max;
  d["unit"] = p.unit ? p.unit : "";
  d["doc"] = p.doc ? p.doc : "";
  py::list choices;
  if (p.choices != nullptr) {
    const std::string all = p.choices;
    for (std::size_t start = 0; start <= all.size();) {
      const std::size_t end = std::min(all.find('|', start), all.size());
      if (end > start) choices.append(all.substr(start, end - start));
      start = end + 1;
    }
  }
  d["choices"] = choices;
  return d;
}

py::list plugin_list(const std::vector<std::string>& extra_folders) {
  const PluginRegistry registry = PluginRegistry::scan(plugin_folders(extra_folders));
  py::list out;
  for (const PluginEntry& e : registry.entries()) {
    py::dict d;
    d["type"] = e.type;
    d["kind"] = to_string(e.kind);
    d["version"] = e.version;
    d["summary"] = e.summary;
    d["file"] = e.path;
    std::string why;
    py::list params;
    if (const auto module = registry.find(e.type, why)) {
      for (const ParamSpec& p : schema_of(module->descriptor())) params.append(param_dict(p));
    }
    d["parameters"] = params;
    out.append(d);
  }
  return out;
}

}  // namespace
}  // namespace gaitlab

PYBIND11_MODULE(_core, m) {
  using namespace gaitlab;
  // The core logs to stderr, as the command line does: standard output stays the caller's.
  if (!spdlog::get("gaitlab")) spdlog::set_default_logger(spdlog::stderr_color_mt("gaitlab"));
  m.doc() = "gaitlab's C++ core: configs, runs, robot models and plugins";
  m.attr("__version__") = version();

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_config_error(e);
    }
  });

  py::class_<PipelineConfig>(m, "Config", "A loaded, validated pipeline config")
      .def_property_readonly("file", [](const PipelineConfig& c) { return c.file; })
      .def_property_readonly(
          "resolved_yaml", [](const PipelineConfig& c) { return to_yaml_text(c.resolved); },
          "the config with every default filled in, as YAML text")
      .def_property_readonly(
          "resolved", [](const PipelineConfig& c) { return to_python(c.resolved); },
          "the config with every default filled in, as a dict typed as the core reads it")
      .def("__repr__", [](const PipelineConfig& c) { return "<gaitlab.Config " + c.file + ">"; });

  m.def(
      "load_yaml_file", [](const std::string& path) { return to_python(load_yaml_file(path)); },
      py::arg("path"),
      "A YAML file as Python values, typed as the core reads them (YAML 1.2: 1e-09 is a float); "
      "raises ConfigError at the place of a syntax error.");
  m.def(
      "validate_study",
      [](const std::string& path, const std::vector<std::string>& sets) {
        const StudyConfig study = load_study_config(path);
        validate_study(study, expand_study(study, overrides_of(sets)), default_plugin_folders());
      },
      py::arg("path"), py::arg("set") = std::vector<std::string>{},
      "Checks a study file and every run's config; raises ConfigError with every error.");
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const auto parsed = spdlog::level::from_str(level);
        if (parsed == spdlog::level::off && level != "off") {
          throw py::value_error("log level '" + level +
                                "': must be trace, debug, info, warn, error or off");
        }
        spdlog::set_level(parsed);
      },
      py::arg("level"), "What the core logs to stderr: trace, debug, info, warn, error or off.");
  m.def(
      "plot_scripts_folder", [] { return plot_scripts_folder().string(); },
      "Where plot_run.py and plot_study.py are: share/gaitlab once installed, else the source "
      "tree's tools/.");
  m.def(
      "command_line", [] { return command_line_program().string(); },
      "The gaitlab command line installed (or built) beside this core.");

  m.def(
      "load_config",
      [](const std::string& path, const std::vector<std::string>& sets,
         const std::vector<std::string>& plugin_paths) {
        return load_pipeline_config(path, overrides_of(sets), plugin_folders(plugin_paths));
      },
      py::arg("path"), py::arg("set") = std::vector<std::string>{},
      py::arg("plugin_paths") = std::vector<std::string>{},
      "Loads and validates a config file; raises ConfigError with every error found.");
  m.def(
      "load_config_text",
      [](const std::string& text, const std::string& source_name, const std::string& base_dir,
         const std::vector<std::string>& sets, const std::vector<std::string>& plugin_paths) {
        return load_pipeline_config_text(text, source_name, base_dir, overrides_of(sets),
                                         plugin_folders(plugin_paths));
      },
      py::arg("text"), py::arg("source_name"), py::arg("base_dir"),
      py::arg("set") = std::vector<std::string>{},
      py::arg("plugin_paths") = std::vector<std::string>{},
      "Loads and validates a config held as YAML text; relative paths from base_dir.");

  m.def(
      "run",
      [](const PipelineConfig& config, const std::string& out_dir,
         const std::function<void(double, double, double)>& progress) {
        RunOptions options;
        options.out_dir = out_dir;
        // Python's signals and the callback (python_progress): the exception is handed back
        // to be raised with the run attached (gaitlab.run).
        std::optional<py::error_already_set> raised;
        options.progress = python_progress(progress, raised);
        if (simulation_open()) {
          throw std::runtime_error(
              "a gaitlab.Simulation is open in this process: close it first (one run at a "
              "time: the engines' global state is shared)");
        }
        RunResult result;
        {
          const py::gil_scoped_release released;
          // Parallel runs are processes (gaitlab study); other Python threads run meanwhile.
          const std::lock_guard<std::mutex> lock(engines());
          clear_stop_requests();
          result = run_pipeline(config, options);
          clear_stop_requests();
        }
        // A Ctrl-C a Python plugin's code saw ended the run and is raised again here.
        if (!raised && PyErr_CheckSignals() != 0) raised = py::error_already_set();
        py::object pending = py::none();
        if (raised) pending = raised->value();
        return py::make_tuple(result.folder, result.completed, result.error, pending);
      },
      py::arg("config"), py::arg("out_dir") = std::string(),
      py::arg("progress") = std::function<void(double, double, double)>(),
      "Runs a loaded config, the GIL released while it steps; returns (folder, completed, "
      "error, the exception that stopped it or None).");

  py::class_<PythonSession>(m, "Session",
                            "A run stepped from Python (gaitlab.Simulation wraps it).")
      // The run holds the config by reference: the Config lives as long as the Session.
      .def(py::init<const PipelineConfig&, const std::string&>(), py::arg("config"),
           py::arg("out_dir") = std::string(), py::keep_alive<1, 2>())
      .def("advance", &PythonSession::advance, py::arg("steps"),
           "Up to `steps` more steps, the GIL released; (running, the exception that stopped "
           "it or None).")
      .def_property_readonly("state", &PythonSession::state)
      .def_property_readonly("running", &PythonSession::running)
      .def_property_readonly("steps_taken", &PythonSession::steps_taken)
      .def_property_readonly("folder", &PythonSession::folder)
      .def("set_command", &PythonSession::set_command, py::arg("mode"),
           py::arg("values") = std::nullopt, py::arg("rates") = std::nullopt)
      .def("close", &PythonSession::close);

  py::class_<RobotModel>(m, "RobotModel",
                         "A robot model (gaitlab YAML, or URDF with its overlay): "
                         "Robot.load(path). Kernels per leg (by index or name) on numpy "
                         "arrays, in the leg's frame: forward_kinematics, inverse_kinematics, "
                         "jacobian, jacobian_dot, mass_matrix, coriolis_torque, "
                         "gravity_torque, inverse_dynamics.")
      .def_static("load", &load_robot_file, py::arg("path"),
                  "Reads a robot file (gaitlab YAML or URDF with its overlay).")
      .def_property_readonly("name", &RobotModel::name)
      .def_property_readonly("source_file", &RobotModel::source_file)
      .def_property_readonly("total_mass", &RobotModel::total_mass, "kg")
      .def_property_readonly("standing_q", &RobotModel::standing_q, "rad, every joint in order")
      .def_property_readonly("warnings", &RobotModel::warnings)
      .def_property_readonly("leg_count", &RobotModel::leg_count)
      .def_property_readonly("joint_count", &RobotModel::joint_count)
      .def("leg",
           [](const RobotModel& r, const py::object& leg) { return leg_dict(leg_at(r, leg)); })
      .def(
          "forward_kinematics",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::Vector3d(leg_forward_kinematics(l, joint_vector(l, q, "q")));
          },
          py::arg("leg"), py::arg("q"))
      .def(
          "inverse_kinematics",
          [](const RobotModel& r, const py::object& leg, const Eigen::Vector3d& foot,
             const std::optional<Eigen::VectorXd>& seed) {
            const LegModel& l = leg_at(r, leg);
            const IkResult ik = leg_inverse_kinematics(
                l, foot, seed ? joint_vector(l, *seed, "seed") : LegVector());
            return py::make_tuple(Eigen::VectorXd(ik.q), std::string(to_string(ik.status)),
                                  ik.joint);
          },
          py::arg("leg"), py::arg("foot"), py::arg("seed") = std::nullopt)
      .def(
          "jacobian",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::MatrixXd(leg_jacobian(l, joint_vector(l, q, "q")));
          },
          py::arg("leg"), py::arg("q"))
      .def(
          "jacobian_dot",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q,
             const Eigen::VectorXd& qd) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::MatrixXd(
                leg_jacobian_dot(l, joint_vector(l, q, "q"), joint_vector(l, qd, "qd")));
          },
          py::arg("leg"), py::arg("q"), py::arg("qd"))
      .def(
          "mass_matrix",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::MatrixXd(mass_matrix(l, joint_vector(l, q, "q")));
          },
          py::arg("leg"), py::arg("q"))
      .def(
          "coriolis_torque",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q,
             const Eigen::VectorXd& qd) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::VectorXd(
                coriolis_torque(l, joint_vector(l, q, "q"), joint_vector(l, qd, "qd")));
          },
          py::arg("leg"), py::arg("q"), py::arg("qd"))
      .def(
          "gravity_torque",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q,
             const std::optional<Eigen::Vector3d>& gravity) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::VectorXd(
                gravity_torque(l, joint_vector(l, q, "q"), gravity_leg(l, gravity)));
          },
          py::arg("leg"), py::arg("q"), py::arg("gravity") = std::nullopt)
      .def(
          "inverse_dynamics",
          [](const RobotModel& r, const py::object& leg, const Eigen::VectorXd& q,
             const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
             const std::optional<Eigen::Vector3d>& gravity, const Eigen::Vector3d& foot_force) {
            const LegModel& l = leg_at(r, leg);
            return Eigen::VectorXd(
                inverse_dynamics(l, joint_vector(l, q, "q"), joint_vector(l, qd, "qd"),
                                 joint_vector(l, qdd, "qdd"), gravity_leg(l, gravity), foot_force));
          },
          py::arg("leg"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
          py::arg("gravity") = std::nullopt, py::arg("foot_force") = Eigen::Vector3d::Zero().eval())
      .def(
          "gravity_in_leg_frame",
          [](const RobotModel& r, const py::object& leg, const Eigen::Matrix3d& body_to_world) {
            return gravity_in_leg_frame(leg_at(r, leg), body_to_world,
                                        Eigen::Vector3d(0, 0, -kStandardGravity));
          },
          py::arg("leg"), py::arg("body_to_world") = Eigen::Matrix3d::Identity().eval())
      .def(
          "leg_to_body",
          [](const RobotModel& r, const py::object& leg, const Eigen::Vector3d& p) {
            return leg_to_body(leg_at(r, leg), p);
          },
          py::arg("leg"), py::arg("point"))
      .def(
          "body_to_leg",
          [](const RobotModel& r, const py::object& leg, const Eigen::Vector3d& p) {
            return body_to_leg(leg_at(r, leg), p);
          },
          py::arg("leg"), py::arg("point"));

  m.def("plugins", &plugin_list, py::arg("plugin_paths") = std::vector<std::string>{},
        "Every plugin the loader finds (the default folders, then plugin_paths), with its "
        "parameter schema.");
  m.def("default_plugin_folders", &default_plugin_folders);

  bind_plugins(m);
  bind_testing(m);
}
