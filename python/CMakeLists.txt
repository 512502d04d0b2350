# The Python package `gaitlab` (Debian: pybind11-dev, python3-pybind11, python3-dev for
# Python.h): the pybind11 extension gaitlab._core over the core, and the
# pure-Python modules beside it. Both land in BUILD/python/gaitlab, so PYTHONPATH=BUILD/python
# imports the build tree's; `cmake --install` puts the package in
# PREFIX/LIBDIR/python3.X/site-packages (the PYTHONPATH the README gives).
#
# Built for Debian's interpreter (GAITLAB_PYTHON, /usr/bin/python3): the one Debian's
# python3-pybind11, numpy and pandas belong to, whatever `python3` a PATH finds first.
set(GAITLAB_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter to build the gaitlab package for")
set(PYTHON_EXECUTABLE ${GAITLAB_PYTHON})
find_package(pybind11 2.10 CONFIG REQUIRED)

set(GAITLAB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/gaitlab)
# NO_EXTRAS: no link-time optimisation (the extension only forwards to the core; LTO would
# double its link time) and no stripping.
# With the plugin test kit (static, GoogleTest inside) for gaitlab.testing.
pybind11_add_module(gaitlab_python MODULE NO_EXTRAS gaitlab_python.cpp python_plugins.cpp python_testing.cpp)
target_link_libraries(gaitlab_python PRIVATE gaitlab_core gaitlab_testing gaitlab_warnings spdlog::spdlog)
# The extension sits in python/gaitlab/ (build tree) or LIBDIR/python3.X/site-packages/gaitlab/
# (installed); the core library in lib/ or LIBDIR.
set_target_properties(gaitlab_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${GAITLAB_PYTHON_DIR}
  BUILD_RPATH "$ORIGIN/../../lib"
  INSTALL_RPATH "$ORIGIN/../../..")

# The interpreter of a program that is not Python: the core loads it from the package's folder
# the first time a config names a `python:` plugin (plugin/python_plugins.cpp). It links
# libpython (pybind11::embed), which nothing else of gaitlab does.
add_library(gaitlab_python_host SHARED python_host.cpp)
target_link_libraries(gaitlab_python_host PRIVATE pybind11::embed gaitlab_warnings)
target_compile_definitions(gaitlab_python_host PRIVATE GAITLAB_PYTHON="${GAITLAB_PYTHON}")
set_target_properties(gaitlab_python_host PROPERTIES
  OUTPUT_NAME gaitlab_python_host
  LIBRARY_OUTPUT_DIRECTORY ${GAITLAB_PYTHON_DIR}
  CXX_VISIBILITY_PRESET hidden)

# The pure-Python modules, copied beside the extension at build time.
set(GAITLAB_PYTHON_SOURCES __init__.py _errors.py plugins.py results.py robot.py simulation.py testing.py _core.pyi py.typed)
set(copied)
foreach(f ${GAITLAB_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${GAITLAB_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/gaitlab/${f} ${GAITLAB_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gaitlab/${f})
  list(APPEND copied ${GAITLAB_PYTHON_DIR}/${f})
endforeach()
add_custom_target(gaitlab_python_files ALL DEPENDS ${copied})
add_dependencies(gaitlab_python gaitlab_python_files)

execute_process(COMMAND ${GAITLAB_PYTHON} -c "import sys; print(f'python{sys.version_info[0]}.{sys.version_info[1]}')"
  OUTPUT_VARIABLE GAITLAB_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
set(GAITLAB_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/${GAITLAB_PYTHON_VERSION}/site-packages/gaitlab)
install(TARGETS gaitlab_python gaitlab_python_host LIBRARY DESTINATION ${GAITLAB_PYTHON_INSTALL_DIR})
# Where the core finds the package (install_location.cpp): installed, from its own folder;
# else the build tree's.
target_compile_definitions(gaitlab_core PRIVATE
  GAITLAB_LIBDIR_TO_PYTHON_PACKAGE="${GAITLAB_PYTHON_VERSION}/site-packages/gaitlab"
  GAITLAB_BUILD_PYTHON_PACKAGE="${GAITLAB_PYTHON_DIR}")
list(TRANSFORM GAITLAB_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/gaitlab/)
install(FILES ${GAITLAB_PYTHON_SOURCES} DESTINATION ${GAITLAB_PYTHON_INSTALL_DIR})
