// Gaits, controllers and analysers written in Python: a config's `type: python:MODULE.CLASS`.
//
// The core does not link Python. The gaitlab Python package's extension, when imported,
// installs the resolver that turns such a type into a PluginDefinition (the class's
// parameters, its functions as closures). A program that is not Python (the command line)
// starts an interpreter the first time a config names a Python type, by loading the host
// library in the installed (or built) package, which imports the package; a run on C++
// plugins alone never loads Python.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gaitlab/plugin/loader.hpp"

namespace gaitlab {

inline constexpr const char* kPythonTypePrefix = "python:";

// True for "python:..." types.
bool is_python_type(const std::string& type);

// Turns "python:MODULE.CLASS" into a defined plugin, looking for MODULE on Python's sys.path
// and in `folders`; throws PluginLoadError saying what is wrong.
using PythonPluginResolver = std::function<std::shared_ptr<const PluginModule>(
    const std::string& type, const std::vector<std::string>& folders)>;

// Installed by the Python extension as it is imported; an empty resolver removes it.
void set_python_plugin_resolver(PythonPluginResolver resolver);

// The plugin for a Python type, starting an interpreter first where none runs; throws
// PluginLoadError (no Python in this build, the interpreter would not start, the class is
// not found or not a plugin).
std::shared_ptr<const PluginModule> find_python_plugin(const std::string& type,
                                                       const std::vector<std::string>& folders);

}  // namespace gaitlab
