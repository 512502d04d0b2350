// The channels a run records in timeseries.csv, known before it runs, and the config's
// `filters:` matched against them: what validation checks a config's filters against and
// what the run then records (pipeline/recorded_channels.hpp writes the core's, and
// pipeline/channel_filters.hpp makes the filtered copies).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gaitlab/analysis/butterworth.hpp"
#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// The core's channels, in order: time, body, then per leg its swing flag, its joints' and
// its foot's. `sensed`: a simulated run (a kinematic one records only the plan).
std::vector<ChannelSpec> core_channels(const RobotModel& robot, bool sensed);

// What one analyser stage records, as its descriptor declares it, and where the config
// names it (for the error when two stages record one name).
struct StageChannels {
  SourceLocation where;
  std::string slot;  // "analysers[1]"
  std::string type;  // "analyser.slip"
  std::vector<ChannelSpec> channels;
};

// Every channel of a run on `robot`: the core's, then each analyser's, in order. Throws
// InputError at the analyser's place for a name taken twice.
std::vector<ChannelSpec> run_channels(const RobotModel& robot, bool sensed,
                                      const std::vector<StageChannels>& analysers);

// A Butterworth filter through which recorded channels are passed after the run; the
// filtered copy of channel NAME is recorded as NAME + suffix, in the same unit.
struct FilterConfig {
  SourceLocation where;               // the entry in the config, for errors found at run time
  std::string key_path;               // "filters[0]"
  std::vector<std::string> channels;  // names or shell patterns ("*_torque")
  ButterworthSpec spec;               // sample_rate: the run's record rate, set at run time
  bool zero_phase = true;
  std::string suffix;
};

// The channels each filter names, by index into `names` (the recorded channels, in order);
// throws InputError at the filter's place in the config for a name or pattern that matches
// no recorded channel, or a filtered name that is already taken.
std::vector<std::vector<std::size_t>> match_filter_channels(
    const std::vector<FilterConfig>& filters, const std::vector<std::string>& names);

}  // namespace gaitlab
