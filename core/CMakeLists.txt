# libgaitlab_core: plugin API and loader, config, robot model, terrain grid, pipeline.
# Links Eigen, yaml-cpp, spdlog, nlohmann-json, liburdfdom (with its tinyxml) and assimp only
# (and the system's threads: the time series is written on a thread of its own).
file(GLOB_RECURSE GAITLAB_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(gaitlab_core SHARED ${GAITLAB_CORE_SOURCES})
add_library(gaitlab::core ALIAS gaitlab_core)
# The installed headers use C++20 (std::span, concepts): a plugin built against them must be too.
target_compile_features(gaitlab_core PUBLIC cxx_std_20)
set_target_properties(gaitlab_core PROPERTIES OUTPUT_NAME gaitlab_core EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(gaitlab_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitlab_core
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json urdfdom::urdfdom_model assimp::assimp
          Threads::Threads Boost::headers ${CMAKE_DL_LIBS}
          gaitlab_warnings)
# Where the installed data (share/gaitlab) and the command line (bin/gaitlab) are from the
# installed library's folder: ../share and ../bin, or ../../share and ../../bin where the
# libraries go to lib/<multiarch> (the prefix /usr). In a build tree, lib/ -> bin/ holds too,
# and the plot scripts are the source tree's tools/.
file(RELATIVE_PATH GAITLAB_LIBDIR_TO_DATADIR ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR})
file(RELATIVE_PATH GAITLAB_LIBDIR_TO_BINDIR ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_BINDIR})
target_compile_definitions(gaitlab_core PRIVATE
  GAITLAB_VERSION="${PROJECT_VERSION}"
  GAITLAB_LIBDIR_TO_DATADIR="${GAITLAB_LIBDIR_TO_DATADIR}"
  GAITLAB_LIBDIR_TO_BINDIR="${GAITLAB_LIBDIR_TO_BINDIR}"
  GAITLAB_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  GAITLAB_BUILD_PLUGIN_DIR="${GAITLAB_BUILD_PLUGIN_DIR}"
  GAITLAB_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${GAITLAB_INSTALL_PLUGIN_DIR}")
install(TARGETS gaitlab_core gaitlab_warnings EXPORT gaitlabTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gaitlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
