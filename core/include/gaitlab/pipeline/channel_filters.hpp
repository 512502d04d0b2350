// The config's `filters:` applied to a run's recorded channels (channels/channels.hpp matches
// them to the channels).
#pragma once

#include <vector>

#include "gaitlab/channels/channels.hpp"
#include "gaitlab/pipeline/output_files.hpp"

namespace gaitlab {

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
