// The Python interpreter of a program that is not Python (the gaitlab command line, a study's
// runs): the core loads this library (plugin/python_plugins.cpp) the first time a config names
// a `python:` plugin, and calls gaitlab_python_host_start once. It starts the interpreter the
// package was built for, puts the package on sys.path and imports it; the package's extension
// then installs the core's resolver. The C API only: the host needs nothing of the core.
#include <Python.h>

#include <cstdio>
#include <cstdlib>

namespace {

PyThreadState* main_thread_state = nullptr;

// What a failed import raised, as "Type: message".
void describe_python_error(char* message, std::size_t size) {
  PyObject* type = nullptr;
  PyObject* value = nullptr;
  PyObject* trace = nullptr;
  PyErr_Fetch(&type, &value, &trace);
  PyErr_NormalizeException(&type, &value, &trace);
  PyObject* text = value != nullptr ? PyObject_Str(value) : nullptr;
  const char* name = type != nullptr ? reinterpret_cast<PyTypeObject*>(type)->tp_name : "error";
  const char* what = text != nullptr ? PyUnicode_AsUTF8(text) : nullptr;
  std::snprintf(message, size, "%s: %s", name, what != nullptr ? what : "(no message)");
  Py_XDECREF(text);
  Py_XDECREF(type);
  Py_XDECREF(value);
  Py_XDECREF(trace);
}

// At exit, with the GIL taken back: Python's own exit work (its atexit functions, flushing
// sys.stdout, where a plugin's prints wait when the output is a pipe).
void finish_python() {
  if (main_thread_state == nullptr || Py_IsInitialized() == 0) return;
  PyEval_RestoreThread(main_thread_state);
  main_thread_state = nullptr;
  Py_FinalizeEx();
}

}  // namespace

// 0 when Python runs with the gaitlab package imported, the GIL released for the program's
// threads (each plugin call takes it); else 1 and the reason in `message`.
extern "C" __attribute__((visibility("default"))) int gaitlab_python_host_start(
    const char* package_parent, char* message, std::size_t size) {
  if (Py_IsInitialized() != 0) {
    std::snprintf(message, size, "an interpreter already runs in this process");
    return 1;
  }
  PyConfig config;
  PyConfig_InitPythonConfig(&config);
  // The program's own handlers for SIGINT and SIGTERM stay: a run stops and writes its record.
  config.install_signal_handlers = 0;
  config.parse_argv = 0;
  // The interpreter the package (and Debian's numpy) was built for, whatever PATH finds first:
  // Python finds its standard library and site-packages from it.
  PyStatus status = PyConfig_SetBytesString(&config, &config.program_name, GAITLAB_PYTHON);
  if (PyStatus_Exception(status) == 0) status = Py_InitializeFromConfig(&config);
  PyConfig_Clear(&config);
  if (PyStatus_Exception(status) != 0) {
    std::snprintf(message, size, "%s", status.err_msg != nullptr ? status.err_msg : "failed");
    return 1;
  }
  PyObject* path = PySys_GetObject("path");  // borrowed
  PyObject* folder = PyUnicode_DecodeFSDefault(package_parent);
  if (path == nullptr || folder == nullptr || PyList_Insert(path, 0, folder) != 0) {
    Py_XDECREF(folder);
    describe_python_error(message, size);
    return 1;
  }
  Py_DECREF(folder);
  PyObject* package = PyImport_ImportModule("gaitlab");
  if (package == nullptr) {
    describe_python_error(message, size);
    return 1;
  }
  Py_DECREF(package);
  main_thread_state = PyEval_SaveThread();
  std::atexit(finish_python);
  return 0;
}
