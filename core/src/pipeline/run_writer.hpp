// Writing a run folder from what a run recorded: the filtered channels, timeseries.csv,
// events.csv and summary.json (last: its presence says the folder is complete).
#pragma once

#include <string>

#include "built_run.hpp"
#include "simulation.hpp"
#include "stage_clock.hpp"

namespace gaitlab {

void write_run_folder(const std::string& folder, const BuiltRun& run, RunRecord& record,
                      StageClock& stage_clock);

}  // namespace gaitlab
