// Gaits, controllers and analysers written in Python (gaitlab.Gait, gaitlab.Controller,
// gaitlab.Analyser; python/gaitlab/plugins.py). The C++ interfaces are bound with pybind11
// trampolines, so a Python subclass is a gaitlab::Gait the core calls as any other: each call
// takes the GIL (the run steps without it), hands Python copies of what it reads (a plugin may
// keep them) and turns what Python raised into the std::exception the run loop reports, with
// the Python file, line and function.
//
// The resolver installed here (plugin/python_plugins.hpp) turns a config's
// `python:MODULE.CLASS` into a PluginDefinition: gaitlab.plugins._definition reads the class
// (its parameters, kind, command mode, channels), this file makes the closures.
#include "python_plugins.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <csignal>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/python_plugins.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace py = pybind11;

namespace gaitlab {
namespace {

// A Python object held by C++ code that may run without the GIL (the run loop) or after the
// interpreter has ended (a program's exit): released with the GIL taken, or left alone once
// Python is gone.
class HeldObject {
 public:
  explicit HeldObject(py::object object) : object_(new py::object(std::move(object)), &drop) {}
  const py::object& get() const { return *object_; }

 private:
  static void drop(py::object* object) {
    if (Py_IsInitialized() != 0) {
      const py::gil_scoped_acquire gil;
      delete object;
    } else {
      (void)object->release();  // the interpreter freed it already
      delete object;
    }
  }
  std::shared_ptr<py::object> object_;
};

// What Python raised, in one line: "FILE:LINE in FUNCTION: Type: message" (the innermost
// frame of its traceback, where the plugin's code failed), or "Type: message" where that is
// gaitlab.plugins' own check of a class (the message says it all). The GIL is held.
std::string python_failure(const py::error_already_set& e) {
  std::string where;
  if (e.trace() &&
      !py::module_::import("gaitlab.plugins").attr("_raised_here")(e.trace()).cast<bool>()) {
    const py::list frames = py::module_::import("traceback").attr("extract_tb")(e.trace());
    if (!frames.empty()) {
      const py::object last = frames[frames.size() - 1];
      where = py::str(last.attr("filename")).cast<std::string>() + ":" +
              py::str(last.attr("lineno")).cast<std::string>() + " in " +
              py::str(last.attr("name")).cast<std::string>() + ": ";
    }
  }
  const std::string type = py::str(e.type().attr("__name__"));
  const std::string message = py::str(e.value());
  return where + type + (message.empty() ? "" : ": " + message);
}

// Runs `body` with the GIL held; what Python raises leaves as std::runtime_error. A Ctrl-C
// that Python saw in the plugin's code (KeyboardInterrupt) is a stop request, as on the
// command line: the run ends `interrupted`, and Python raises it again once the run returns.
template <class Body>
auto in_python(Body&& body) -> decltype(body()) {
  const py::gil_scoped_acquire gil;
  try {
    return body();
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_KeyboardInterrupt)) {
      request_stop(SIGINT);
      PyErr_SetInterrupt();
      throw PluginInterrupted("KeyboardInterrupt in a Python plugin");
    }
    throw std::runtime_error(python_failure(e));
  } catch (const py::cast_error& e) {
    throw std::runtime_error(std::string("a Python plugin returned the wrong type: ") + e.what());
  }
}

// The Python method overriding `name` (gaitlab.Gait and its siblings define every one, so a
// class that leaves one out is told by the Python base's NotImplementedError).
template <class Interface>
py::function python_method(const Interface* self, const char* name) {
  py::function method = py::get_override(self, name);
  if (!method) throw std::runtime_error(std::string("the Python plugin has no ") + name + "()");
  return method;
}

// gaitlab.Robot over a copy: a plugin may keep the robot it was prepared for.
py::object python_robot(const RobotModel& robot) {
  return py::module_::import("gaitlab.robot").attr("Robot")(RobotModel(robot));
}

// pybind11's stl.h casts the map and each value's variant.
py::dict python_params(const Params& params) {
  return py::cast(params.values());
}

// A summary dict, flattened by gaitlab.plugins._summary into (key, value) pairs of Python's
// own types.
SummarySection summary_from_python(const py::object& value) {
  SummarySection section;
  const py::list items = py::module_::import("gaitlab.plugins").attr("_summary")(value);
  for (const py::handle item : items) {
    const auto pair = item.cast<py::tuple>();
    const auto key = pair[0].cast<std::string>();
    const py::handle v = pair[1];
    if (py::isinstance<py::bool_>(v)) {
      section[key] = v.cast<bool>();
    } else if (py::isinstance<py::int_>(v)) {
      section[key] = v.cast<std::int64_t>();
    } else if (py::isinstance<py::float_>(v)) {
      section[key] = v.cast<double>();
    } else {
      section[key] = v.cast<std::string>();
    }
  }
  return section;
}

// ---- the interfaces, as Python sees them ---------------------------------------------------

class PythonGait : public Gait {
 public:
  void prepare(const RobotModel& robot) override {
    in_python([&] { python_method<Gait>(this, "prepare")(python_robot(robot)); });
  }
  double cycle_time() const override { return number("cycle_time"); }
  double duty_factor() const override { return number("duty_factor"); }
  StepShape step_shape() const override {
    return in_python([&] { return python_method<Gait>(this, "step_shape")().cast<StepShape>(); });
  }
  bool statically_stable() const override {
    return in_python([&] { return python_method<Gait>(this, "statically_stable")().cast<bool>(); });
  }
  void phases(double t, OptionalRef<const RobotState> measured, std::span<LegPhase> out) override {
    in_python([&] {
      const py::object state = measured ? py::cast(measured->get()) : py::none();
      const py::object result = python_method<Gait>(this, "phases")(t, state);
      const auto legs = py::len(result);
      if (legs != out.size()) {
        throw std::runtime_error("phases() gave " + std::to_string(legs) +
                                 " legs' phases; the robot has " + std::to_string(out.size()) +
                                 " legs");
      }
      std::size_t i = 0;
      for (const py::handle leg : result) {
        if (py::isinstance<LegPhase>(leg)) {
          out[i] = leg.cast<LegPhase>();
        } else {
          const auto triple = leg.cast<py::sequence>();
          if (py::len(triple) != 3) {
            throw std::runtime_error("phases(): leg " + std::to_string(i) +
                                     " is not a LegPhase or (swing, cycle, progress)");
          }
          out[i] = {triple[0].cast<bool>(), triple[1].cast<double>(), triple[2].cast<double>()};
        }
        ++i;
      }
    });
  }

 private:
  double number(const char* name) const {
    return in_python([&] { return python_method<Gait>(this, name)().cast<double>(); });
  }
};

CommandMode command_mode_named(const std::string& name) {
  if (name == "torque") return CommandMode::Torque;
  if (name == "position") return CommandMode::PositionServo;
  throw std::runtime_error("command_mode is '" + name + "'; it must be 'torque' or 'position'");
}

class PythonController : public Controller {
 public:
  void prepare(const RobotModel& robot) override {
    in_python([&] {
      const py::object self =
          py::cast(static_cast<const Controller*>(this), py::return_value_policy::reference);
      mode_ = command_mode_named(py::str(self.attr("command_mode")));
      python_method<Controller>(this, "prepare")(python_robot(robot));
    });
  }
  // Python returns the torques (torque mode), or the target positions, or (positions, rates),
  // or (positions, rates, feed-forward torques).
  void compute(const RobotState& measured, const JointTargets& desired,
               JointCommand& out) override {
    in_python([&] {
      const py::object result =
          python_method<Controller>(this, "compute")(py::cast(measured), py::cast(desired));
      out.mode = mode_;
      if (mode_ == CommandMode::Torque) {
        out.torque = result.cast<Eigen::VectorXd>();
      } else if (py::isinstance<py::tuple>(result) &&
                 (py::len(result) == 2 || py::len(result) == 3)) {
        const auto parts = result.cast<py::tuple>();
        out.target_position = parts[0].cast<Eigen::VectorXd>();
        out.target_velocity = parts[1].cast<Eigen::VectorXd>();
        if (py::len(result) == 3) {
          out.feed_forward = parts[2].cast<Eigen::VectorXd>();
        } else {
          out.feed_forward.resize(0);
        }
      } else {
        out.target_position = result.cast<Eigen::VectorXd>();
        out.target_velocity.resize(0);
        out.feed_forward.resize(0);
      }
    });
  }
  SummarySection summary() const override {
    return in_python(
        [&] { return summary_from_python(python_method<Controller>(this, "summary")()); });
  }

 private:
  CommandMode mode_ = CommandMode::Torque;
};

// What an analyser is shown at a step, copied for Python (an analyser may keep it).
struct PythonStepView {
  RobotState state;
  JointTargets desired;
  JointCommand command;
  std::size_t step = 0;
  std::vector<LegPhase> phases;
  bool arrived = false;
  Eigen::MatrixXd feet;  // (legs, 3), m, each foot in its leg frame at the measured posture
  Eigen::Vector3d centre_of_mass;
};

PythonStepView python_step(const StepView& v) {
  PythonStepView out{v.state,
                     v.desired,
                     v.command,
                     v.step,
                     {v.phases.begin(), v.phases.end()},
                     v.arrived,
                     Eigen::MatrixXd(static_cast<Eigen::Index>(v.frames.size()), 3),
                     v.centre_of_mass};
  for (std::size_t i = 0; i < v.frames.size(); ++i) {
    out.feet.row(static_cast<Eigen::Index>(i)) = v.frames[i].foot.transpose();
  }
  return out;
}

struct PythonContext {
  py::object robot;
  Eigen::MatrixXd waypoints;  // (N, 2), m
  Heightfield terrain;
};

class PythonAnalyser : public Analyser {
 public:
  void prepare(const AnalysisContext& context, AnalysisSink& sink) override {
    in_python([&] {
      Eigen::MatrixXd waypoints(static_cast<Eigen::Index>(context.waypoints.size()), 2);
      for (std::size_t i = 0; i < context.waypoints.size(); ++i) {
        waypoints.row(static_cast<Eigen::Index>(i)) = context.waypoints[i].transpose();
      }
      python_method<Analyser>(this, "prepare")(
          PythonContext{python_robot(context.robot), waypoints, context.terrain},
          py::cast(&sink, py::return_value_policy::reference));
    });
  }
  void observe(const StepView& step, AnalysisSink& sink) override {
    in_python([&] {
      python_method<Analyser>(this, "observe")(python_step(step),
                                               py::cast(&sink, py::return_value_policy::reference));
    });
  }
  SummarySection finish(AnalysisSink& sink) override {
    return in_python([&] {
      return summary_from_python(python_method<Analyser>(
          this, "finish")(py::cast(&sink, py::return_value_policy::reference)));
    });
  }
};

// A vector of each foot, as rows: (legs, 3).
Eigen::MatrixXd foot_rows(const RobotState& s, Eigen::Vector3d FootContact::*member) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(s.feet.size()), 3);
  for (std::size_t l = 0; l < s.feet.size(); ++l)
    rows.row(static_cast<Eigen::Index>(l)) = (s.feet[l].*member).transpose();
  return rows;
}

// ---- the resolver ----------------------------------------------------------------------------

PluginKind kind_named(const std::string& name) {
  const std::optional<PluginKind> kind = plugin_kind_named(name);
  if (!kind || (*kind != PluginKind::Gait && *kind != PluginKind::Controller &&
                *kind != PluginKind::Analyser)) {
    throw std::runtime_error("a Python plugin cannot be a " + name);
  }
  return *kind;
}

ParamType param_type_named_or_throw(const std::string& name) {
  const std::optional<ParamType> type = param_type_named(name);
  if (!type) throw std::runtime_error("unknown parameter type '" + name + "'");
  return *type;
}

// The C++ interface pointer of a Python plugin object, as create() returns it.
void* interface_of(const py::object& object, PluginKind kind) {
  switch (kind) {
    case PluginKind::Gait: return static_cast<void*>(object.cast<Gait*>());
    case PluginKind::Controller: return static_cast<void*>(object.cast<Controller*>());
    case PluginKind::Analyser: return static_cast<void*>(object.cast<Analyser*>());
    default: break;
  }
  throw std::runtime_error("not a plugin kind Python can define");
}

std::shared_ptr<const PluginModule> resolve_python_type(const std::string& type,
                                                        const std::vector<std::string>& folders) {
  const py::gil_scoped_acquire gil;
  PluginDefinition def;
  def.type_name = type;
  try {
    const py::dict info = py::module_::import("gaitlab.plugins").attr("_definition")(type, folders);
    def.origin = info["origin"].cast<std::string>();
    def.kind = kind_named(info["kind"].cast<std::string>());
    def.version = info["version"].cast<std::string>();
    def.summary = info["summary"].cast<std::string>();
    if (!info["command_mode"].is_none()) {
      def.command_mode = command_mode_named(info["command_mode"].cast<std::string>());
    }
    for (const py::handle p : info["parameters"]) {
      const auto d = p.cast<py::dict>();
      ParamDefinition param;
      param.name = d["name"].cast<std::string>();
      param.type = param_type_named_or_throw(d["type"].cast<std::string>());
      if (!d["default"].is_none()) param.default_value = d["default"].cast<std::string>();
      param.min = d["min"].cast<double>();
      param.max = d["max"].cast<double>();
      param.unit = d["unit"].cast<std::string>();
      param.doc = d["doc"].cast<std::string>();
      param.choices = d["choices"].cast<std::string>();
      def.params.push_back(std::move(param));
    }
    // Every object made, by its interface pointer, kept alive until the core destroys it.
    // Touched only with the GIL held.
    auto alive = std::make_shared<std::map<void*, HeldObject>>();
    const HeldObject factory(info["factory"]);
    const PluginKind kind = def.kind;
    def.create = [factory, alive, kind](const Params& params) -> void* {
      return in_python([&] {
        const py::object object = factory.get()(python_params(params));
        void* pointer = interface_of(object, kind);
        alive->emplace(pointer, HeldObject(object));
        return pointer;
      });
    };
    def.destroy = [alive](void* object) {
      if (Py_IsInitialized() == 0) return;  // at exit: Python has freed them
      const py::gil_scoped_acquire g;
      alive->erase(object);
    };
    if (!info["channels"].is_none()) {
      const HeldObject channels(info["channels"]);
      def.channels = [channels](const Params& params, const RobotModel& robot) {
        return in_python([&] {
          std::vector<ChannelSpec> specs;
          for (const py::handle c : channels.get()(python_params(params), python_robot(robot))) {
            const auto pair = c.cast<py::sequence>();
            specs.push_back({pair[0].cast<std::string>(), pair[1].cast<std::string>()});
          }
          return specs;
        });
      };
    }
  } catch (py::error_already_set& e) {
    throw PluginLoadError(type + ": " + python_failure(e));
  } catch (const std::exception& e) {
    throw PluginLoadError(type + ": " + e.what());
  }
  return PluginModule::define(std::move(def));
}

}  // namespace

void bind_plugins(py::module_& m) {
  py::class_<LegPhase>(m, "LegPhase", "A leg's phase: in swing, its cycle phase, its progress")
      .def(py::init([](bool swing, double cycle, double progress) {
             return LegPhase{swing, cycle, progress};
           }),
           py::arg("swing"), py::arg("cycle"), py::arg("progress"))
      .def_readwrite("swing", &LegPhase::swing, "in the air")
      .def_readwrite("cycle", &LegPhase::cycle, "the leg's phase in its cycle, [0, 1)")
      .def_readwrite("progress", &LegPhase::progress, "through its swing or stance, [0, 1)")
      .def("__repr__", [](const LegPhase& p) {
        return std::string("LegPhase(swing=") + (p.swing ? "True" : "False") +
               ", cycle=" + std::to_string(p.cycle) + ", progress=" + std::to_string(p.progress) +
               ")";
      });

  py::class_<StepShape>(m, "StepShape", "The step a gait asks for: clearance and stride, m")
      .def(py::init([](double step_height, double stride_length) {
             return StepShape{step_height, stride_length};
           }),
           py::arg("step_height"), py::arg("stride_length"))
      .def_readwrite("step_height", &StepShape::step_height)
      .def_readwrite("stride_length", &StepShape::stride_length);

  // Numpy copies on each read, named as gaitlab.Simulation's state.
  py::class_<RobotState>(m, "RobotState", "The sensed state at one step (arrays are copies)")
      .def_readonly("time", &RobotState::time, "s")
      .def_property_readonly("body_position",
                             [](const RobotState& s) { return Eigen::Vector3d(s.body.position); })
      .def_property_readonly(
          "body_orientation",
          [](const RobotState& s) {
            const Eigen::Quaterniond& o = s.body.orientation;
            return Eigen::Vector4d(o.w(), o.x(), o.y(), o.z());
          },
          "body to world, (w, x, y, z)")
      .def_property_readonly(
          "body_linear_velocity",
          [](const RobotState& s) { return Eigen::Vector3d(s.body.linear_velocity); })
      .def_property_readonly(
          "body_angular_velocity",
          [](const RobotState& s) { return Eigen::Vector3d(s.body.angular_velocity); })
      .def_property_readonly("q", [](const RobotState& s) { return Eigen::VectorXd(s.q); })
      .def_property_readonly("qd", [](const RobotState& s) { return Eigen::VectorXd(s.qd); })
      .def_property_readonly("torque",
                             [](const RobotState& s) { return Eigen::VectorXd(s.torque); })
      .def_property_readonly(
          "foot_contact",
          [](const RobotState& s) {
            Eigen::Matrix<bool, Eigen::Dynamic, 1> c(static_cast<Eigen::Index>(s.feet.size()));
            for (std::size_t l = 0; l < s.feet.size(); ++l)
              c[static_cast<Eigen::Index>(l)] = s.feet[l].in_contact;
            return c;
          })
      .def_property_readonly("foot_point",
                             [](const RobotState& s) { return foot_rows(s, &FootContact::point); })
      .def_property_readonly(
          "foot_normal_force",
          [](const RobotState& s) { return foot_rows(s, &FootContact::normal_force); })
      .def_property_readonly("foot_friction_force", [](const RobotState& s) {
        return foot_rows(s, &FootContact::friction_force);
      });

  py::class_<JointTargets>(m, "JointTargets",
                           "Desired joint motion: q, qd, qdd (rad, /s, /s^2) and the torque tau "
                           "(N m) each joint is planned to carry")
      .def(py::init(
               [](Eigen::VectorXd q, Eigen::VectorXd qd, Eigen::VectorXd qdd, Eigen::VectorXd tau) {
                 return JointTargets{std::move(q), std::move(qd), std::move(qdd), std::move(tau)};
               }),
           py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("tau") = Eigen::VectorXd())
      .def_readonly("q", &JointTargets::q)
      .def_readonly("qd", &JointTargets::qd)
      .def_readonly("qdd", &JointTargets::qdd)
      .def_readonly("tau", &JointTargets::tau);

  py::class_<JointCommand>(m, "JointCommand", "What the controller commanded at a step")
      .def_property_readonly("mode",
                             [](const JointCommand& c) {
                               return c.mode == CommandMode::Torque ? "torque" : "position";
                             })
      .def_readonly("torque", &JointCommand::torque)
      .def_readonly("target_position", &JointCommand::target_position)
      .def_readonly("target_velocity", &JointCommand::target_velocity)
      .def_readonly("feed_forward", &JointCommand::feed_forward);

  py::class_<PythonStepView>(m, "StepView", "What an analyser sees at one step (copies)")
      .def_readonly("state", &PythonStepView::state)
      .def_readonly("desired", &PythonStepView::desired)
      .def_readonly("command", &PythonStepView::command)
      .def_readonly("step", &PythonStepView::step)
      .def_readonly("phases", &PythonStepView::phases, "per leg, as planned; empty: all stand")
      .def_readonly("arrived", &PythonStepView::arrived)
      .def_readonly("feet", &PythonStepView::feet, "(legs, 3), m, each foot in its leg frame")
      .def_readonly("centre_of_mass", &PythonStepView::centre_of_mass, "m, world");

  py::class_<Heightfield>(m, "Terrain", "The ground of a run")
      .def("height", &Heightfield::height, py::arg("x"), py::arg("y"), "m at (x, y), world");

  py::class_<PythonContext>(m, "AnalysisContext", "What an analyser knows before its first step")
      .def_readonly("robot", &PythonContext::robot)
      .def_readonly("waypoints", &PythonContext::waypoints, "(N, 2), m, world")
      .def_readonly("terrain", &PythonContext::terrain);

  py::class_<AnalysisSink>(m, "AnalysisSink",
                           "Where an analyser records (valid during the run it is given for)")
      .def("declare_channel", &AnalysisSink::declare_channel, py::arg("name"), py::arg("unit"),
           "In prepare(): a channel of timeseries.csv; returns its id")
      .def("set", &AnalysisSink::set, py::arg("channel"), py::arg("value"), "This step's value")
      .def(
          "raise_event",
          [](AnalysisSink& sink, double time, const std::string& type, const std::string& subject,
             const std::string& detail, const py::dict& values) {
            Event event{time, type, subject, detail, {}};
            for (const auto& [name, value] : values) {
              if (py::isinstance<py::tuple>(value)) {
                const auto pair = value.cast<py::tuple>();
                event.values.push_back({name.cast<std::string>(), pair[1].cast<std::string>(),
                                        pair[0].cast<double>()});
              } else {
                event.values.push_back({name.cast<std::string>(), "", value.cast<double>()});
              }
            }
            sink.raise(std::move(event));
          },
          py::arg("time"), py::arg("type"), py::arg("subject"), py::arg("detail") = "",
          py::arg("values") = py::dict(),
          "An event of events.csv; values: {name: number or (number, unit)}");

  py::class_<Gait, PythonGait>(m, "Gait", "The C++ gait interface (subclass gaitlab.Gait)")
      .def(py::init<>());
  py::class_<Controller, PythonController>(m, "Controller",
                                           "The C++ controller interface (gaitlab.Controller)")
      .def(py::init<>());
  py::class_<Analyser, PythonAnalyser>(m, "Analyser",
                                       "The C++ analyser interface (gaitlab.Analyser)")
      .def(py::init<>());

  set_python_plugin_resolver(&resolve_python_type);
}

}  // namespace gaitlab
