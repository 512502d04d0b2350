// The config's `filters:` applied to a run's recorded channels (pipeline_config.hpp).
#pragma once

#include <vector>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/output_files.hpp"

namespace gaitlab {

// The channels each filter names, by index into `names` (the recorded channels, in order);
// throws InputError at the filter's place in the config for a name or pattern that matches
// no recorded channel, or a filtered name that is already taken.
std::vector<std::vector<std::size_t>> match_filter_channels(
    const std::vector<FilterConfig>& filters, const std::vector<std::string>& names);

// Appends the filtered copy of every matched channel, sampled at `sample_rate` (the rate
// the rows were recorded at).
void add_filtered_channels(const std::vector<FilterConfig>& filters,
                           const std::vector<std::vector<std::size_t>>& matches, double sample_rate,
                           TimeSeries& series);

}  // namespace gaitlab
