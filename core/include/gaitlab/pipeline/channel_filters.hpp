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

// The filtered copies' names (NAME + the filter's suffix) and units, in the order
// filter_channels makes them: what the time series announces before its first row.
struct ChannelNames {
  std::vector<std::string> names;
  std::vector<std::string> units;
};
ChannelNames filtered_channel_names(const std::vector<FilterConfig>& filters,
                                    const std::vector<std::vector<std::size_t>>& matches,
                                    const TimeSeries& series);

// The filtered copies of the matched channels, one value per row each (every matched channel
// kept in `series`, and released once filtered), sampled at `sample_rate` (the rate the rows
// were recorded at).
std::vector<std::vector<double>> filter_channels(
    const std::vector<FilterConfig>& filters, const std::vector<std::vector<std::size_t>>& matches,
    double sample_rate, TimeSeries& series);

}  // namespace gaitlab
