// The channels a run records in timeseries.csv, known before it runs: the core's own (the
// plan, and with physics everything the backend senses) and each analyser's, as its
// descriptor declares them. Validation checks filters against these names; the run records
// exactly these.
#pragma once

#include <vector>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// The core's channels, in order: time, body, then per leg its swing flag, its joints' and
// its foot's. `sensed`: a simulated run (a kinematic one records only the plan).
std::vector<ChannelSpec> core_channels(const RobotModel& robot, bool sensed);

// Every channel of a run of `config` on `robot`: the core's, then each analyser's (its
// StageConfig::channels). Throws InputError at the analyser's place for a name taken twice.
std::vector<ChannelSpec> run_channels(const PipelineConfig& config, const RobotModel& robot);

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
