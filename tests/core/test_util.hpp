// Helpers shared by the core tests.
#pragma once

#include <string>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::test {

inline std::string source_path(const std::string& relative) {
  return std::string(GAITLAB_SOURCE_DIR) + "/" + relative;
}

inline const RobotModel& reference_hexapod() {
  static const RobotModel model = load_robot_file(source_path("configs/robots/hexapod.yaml"));
  return model;
}

}  // namespace gaitlab::test
