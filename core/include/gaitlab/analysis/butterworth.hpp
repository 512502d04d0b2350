// Butterworth filters for recorded channels (the chapter cleans its sensor signals with a
// 6th-order one): low-pass, high-pass, or band-pass (a high-pass at the lower cutoff in
// series with a low-pass at the upper one), designed by the bilinear transform with
// pre-warped cutoffs, run as second-order sections. `filter` is causal; `filter_zero_phase`
// runs it forward and backward (offline: zero phase, the magnitude squared, twice the order).
#pragma once

#include <string>
#include <vector>

namespace gaitlab {

enum class FilterBand { LowPass, HighPass, BandPass };
FilterBand parse_filter_band(const std::string& name);  // "low", "high", "band"

struct ButterworthSpec {
  int order = 6;  // 1..16 (each band of a band-pass has this order)
  FilterBand band = FilterBand::LowPass;
  double cutoff = 10;        // Hz: low- or high-pass, or the band's lower edge
  double upper_cutoff = 0;   // Hz: the band's upper edge (band-pass only)
  double sample_rate = 100;  // Hz
};

class Butterworth {
 public:
  // Throws std::invalid_argument for an order out of range or a cutoff not in (0, fs/2).
  explicit Butterworth(const ButterworthSpec& spec);

  std::vector<double> filter(const std::vector<double>& x) const;
  std::vector<double> filter_zero_phase(const std::vector<double>& x) const;
  // |H(e^{j 2 pi f / fs})| of the causal filter, from its analytic form.
  double magnitude(double frequency) const;

 private:
  struct Section {
    double b0, b1, b2, a1, a2;  // a0 = 1
  };
  void design(FilterBand band, double cutoff);
  ButterworthSpec spec_;
  std::vector<Section> sections_;
};

}  // namespace gaitlab
