#include "gaitlab/analysis/butterworth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gaitlab {

FilterBand parse_filter_band(const std::string& name) {
  if (name == "low") return FilterBand::LowPass;
  if (name == "high") return FilterBand::HighPass;
  if (name == "band") return FilterBand::BandPass;
  throw std::invalid_argument("unknown filter band '" + name + "' (low, high or band)");
}

Butterworth::Butterworth(const ButterworthSpec& spec) : spec_(spec) {
  if (spec.order < 1 || spec.order > 16) throw std::invalid_argument("filter order must be 1..16");
  const double nyquist = 0.5 * spec.sample_rate;
  const auto check = [&](double f) {
    if (!(f > 0 && f < nyquist)) {
      throw std::invalid_argument("filter cutoff " + std::to_string(f) + " Hz is not in (0, " +
                                  std::to_string(nyquist) + ") Hz");
    }
  };
  check(spec.cutoff);
  if (spec.band == FilterBand::BandPass) {
    check(spec.upper_cutoff);
    if (!(spec.upper_cutoff > spec.cutoff)) {
      throw std::invalid_argument("band-pass: the upper cutoff must be above the lower");
    }
    design(FilterBand::HighPass, spec.cutoff);
    design(FilterBand::LowPass, spec.upper_cutoff);
  } else {
    design(spec.band, spec.cutoff);
  }
}

// The analog prototype's poles in conjugate pairs, s^2 + 2 sin((2k+1) pi / 2N) s + 1 (and
// s + 1 for odd N), each mapped by the bilinear transform with K = tan(pi fc / fs).
void Butterworth::design(FilterBand band, double cutoff) {
  const int n = spec_.order;
  const double k = std::tan(std::numbers::pi * cutoff / spec_.sample_rate);
  const bool low = band == FilterBand::LowPass;
  for (int i = 0; i < n / 2; ++i) {
    const double q = 2 * std::sin((2 * i + 1) * std::numbers::pi / (2 * n));
    const double norm = 1 / (1 + q * k + k * k);
    Section s{};
    if (low) {
      s.b0 = k * k * norm;
      s.b1 = 2 * s.b0;
    } else {
      s.b0 = norm;
      s.b1 = -2 * norm;
    }
    s.b2 = s.b0;
    s.a1 = 2 * (k * k - 1) * norm;
    s.a2 = (1 - q * k + k * k) * norm;
    sections_.push_back(s);
  }
  if (n % 2 == 1) {
    Section s{};
    s.b0 = low ? k / (1 + k) : 1 / (1 + k);
    s.b1 = low ? s.b0 : -s.b0;
    s.b2 = 0;
    s.a1 = (k - 1) / (k + 1);
    s.a2 = 0;
    sections_.push_back(s);
  }
}

std::vector<double> Butterworth::filter(const std::vector<double>& x) const {
  std::vector<double> y = x;
  for (const Section& s : sections_) {
    double z1 = 0, z2 = 0;  // transposed direct form II
    for (double& v : y) {
      const double in = v;
      const double out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
  return y;
}

std::vector<double> Butterworth::filter_zero_phase(const std::vector<double>& x) const {
  if (x.size() < 2) return x;
  // Odd reflection at both ends, so the start-up transients fall outside the signal.
  const std::size_t pad =
      std::min<std::size_t>(x.size() - 1, 6 * static_cast<std::size_t>(spec_.order) + 6);
  std::vector<double> ext;
  ext.reserve(x.size() + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) ext.push_back(2 * x.front() - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) ext.push_back(2 * x.back() - x[x.size() - 1 - i]);
  std::vector<double> y = filter(ext);
  std::reverse(y.begin(), y.end());
  y = filter(y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad),
          y.begin() + static_cast<std::ptrdiff_t>(pad + x.size())};
}

double Butterworth::magnitude(double frequency) const {
  const double w = std::numbers::pi * frequency / spec_.sample_rate;  // half the digital angle
  const auto low = [&](double fc) {
    const double r = std::tan(w) / std::tan(std::numbers::pi * fc / spec_.sample_rate);
    return 1 / std::sqrt(1 + std::pow(r, 2 * spec_.order));
  };
  const auto high = [&](double fc) {
    const double r = std::tan(std::numbers::pi * fc / spec_.sample_rate) / std::tan(w);
    return 1 / std::sqrt(1 + std::pow(r, 2 * spec_.order));
  };
  switch (spec_.band) {
    case FilterBand::LowPass: return low(spec_.cutoff);
    case FilterBand::HighPass: return high(spec_.cutoff);
    case FilterBand::BandPass: return high(spec_.cutoff) * low(spec_.upper_cutoff);
  }
  return 0;
}

}  // namespace gaitlab
