#include "gaitlab/pipeline/channel_filters.hpp"

#include <algorithm>

namespace gaitlab {

ChannelNames filtered_channel_names(const std::vector<FilterConfig>& filters,
                                    const std::vector<std::vector<std::size_t>>& matches,
                                    const TimeSeries& series) {
  ChannelNames out;
  for (std::size_t i = 0; i < filters.size(); ++i) {
    for (const std::size_t c : matches[i]) {
      out.names.push_back(series.names()[c] + filters[i].suffix);
      out.units.push_back(series.unit(c));
    }
  }
  return out;
}

std::vector<std::vector<double>> filter_channels(
    const std::vector<FilterConfig>& filters, const std::vector<std::vector<std::size_t>>& matches,
    double sample_rate, TimeSeries& series) {
  std::vector<std::vector<double>> out;
  // Each input is released after its last filter: the inputs and the copies are not all
  // in memory at once.
  std::vector<std::size_t> uses(series.channels(), 0);
  for (const auto& channels : matches) {
    for (const std::size_t c : channels) ++uses.at(c);
  }
  for (std::size_t i = 0; i < filters.size(); ++i) {
    ButterworthSpec spec = filters[i].spec;
    spec.sample_rate = sample_rate;
    const Butterworth filter(spec);
    for (const std::size_t c : matches[i]) {
      const std::vector<double>& x = series.column(c);
      out.push_back(filters[i].zero_phase ? filter.filter_zero_phase(x) : filter.filter(x));
      if (--uses[c] == 0) series.release(c);
    }
  }
  return out;
}

}  // namespace gaitlab
