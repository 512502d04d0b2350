// _core.testing: the plugin test kit (gaitlab::testing) for plugins written in Python, so a
// Python gait meets the contract checks a C++ gait does (python/gaitlab/testing.py wraps it).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "gaitlab/testing/plugin_test_kit.hpp"
#include "python_plugins.hpp"

namespace py = pybind11;

namespace gaitlab {
void bind_testing(py::module_& parent) {
  py::module_ m = parent.def_submodule("testing", "gaitlab::testing's robots and checks");
  m.def("reference_hexapod", [] { return RobotModel(testing::reference_hexapod()); });
  m.def("sample_quadruped", [] { return RobotModel(testing::sample_quadruped()); });
  m.def("sideways_hexapod", [] { return RobotModel(testing::sideways_hexapod()); });
  m.def("zoo_octopod", [] { return RobotModel(testing::zoo_octopod()); });
  m.def("standing_state", &testing::standing_state, py::arg("robot"), py::arg("t") = 0.0);
  m.def(
      "check_gait_contract",
      [](Gait& gait, const RobotModel& robot, int samples_per_cycle, int cycles) {
        const ::testing::AssertionResult result =
            testing::check_gait_contract(gait, robot, {samples_per_cycle, cycles});
        return py::make_tuple(static_cast<bool>(result), std::string(result.message()));
      },
      py::arg("gait"), py::arg("robot"), py::arg("samples_per_cycle") = 2000, py::arg("cycles") = 3,
      "(kept, what broke it)");
  m.def("command_for", &testing::command_for, py::arg("controller"), py::arg("measured"),
        py::arg("desired"));
  m.def(
      "run_analyser",
      [](Analyser& analyser, const RobotModel& robot, const std::vector<RobotState>& states,
         const std::vector<Eigen::Vector2d>& waypoints) {
        const testing::AnalyserOutput out =
            testing::run_analyser(analyser, robot, states, waypoints);
        py::list events;
        for (const Event& e : out.events) {
          py::dict values;
          for (const EventValue& v : e.values)
            values[py::str(v.name)] = py::make_tuple(v.value, v.unit);
          py::dict d;
          d["time"] = e.time;
          d["type"] = e.type;
          d["subject"] = e.subject;
          d["detail"] = e.detail;
          d["values"] = values;
          events.append(d);
        }
        py::dict d;
        d["channels"] = out.channels;
        d["rows"] = out.rows;
        d["events"] = events;
        d["summary"] = out.summary;  // a dict of its values' variants (stl.h)
        return d;
      },
      py::arg("analyser"), py::arg("robot"), py::arg("states"), py::arg("waypoints"));
}

}  // namespace gaitlab
