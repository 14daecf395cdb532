#include "telegrasp/util/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

Histogram::Histogram(double bin_width, std::size_t bins) : bin_width_(bin_width), bins_(std::max<std::size_t>(bins, 1), 0) {}

void Histogram::add(double value) noexcept {
  const double b = std::clamp(value / bin_width_, 0.0, static_cast<double>(bins_.size() - 1));
  ++bins_[static_cast<std::size_t>(b)];
  ++n_;
  max_ = std::max(max_, value);
}

double Histogram::quantile(double q) const noexcept {
  if (n_ == 0) return 0.0;
  const auto want = std::max<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_))), 1);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= want) return static_cast<double>(i) * bin_width_;
  }
  return max_;
}

void Histogram::clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  n_ = 0;
  max_ = 0.0;
}

}  // namespace telegrasp
