// The pieces of gaitlab._core beyond gaitlab_python.cpp: plugins written in Python
// (python_plugins.cpp) and the plugin test kit for them (python_testing.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace gaitlab {

// LegPhase, StepShape, RobotState, JointTargets, ..., the Gait, Controller and Analyser bases;
// installs the core's resolver of `python:` types.
void bind_plugins(pybind11::module_& m);

// _core.testing: gaitlab::testing's robots and contract checks, for gaitlab.testing.
void bind_testing(pybind11::module_& parent);

}  // namespace gaitlab
