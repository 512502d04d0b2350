// The core's own channels (the plan, and with physics everything the backend senses) written
// into the run's time series at each recorded step, in channels/channels.hpp's order.
#pragma once

#include <vector>

#include "gaitlab/channels/channels.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// Writes the core's channels (declared first, in core_channels' order) into a row.
class CoreChannelRecorder {
 public:
  CoreChannelRecorder(const RobotModel& robot, bool sensed, TimeSeries& series);
  void record(TimeSeries& series, const RobotState& state, const MotionPlan& plan) const;

 private:
  bool sensed_;
  int first_ = 0;
  std::vector<int> leg_joints_;  // joints per leg
};

}  // namespace gaitlab
