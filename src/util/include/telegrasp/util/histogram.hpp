// Percentiles: of a sample set (sorted copy, linear interpolation), and of a stream kept in a fixed
// histogram so that adding a value on a real-time thread never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace telegrasp {

/// q-quantile (q in 0..1, clamped) of values, linearly interpolated between order statistics; 0 for
/// none. values is taken by copy and sorted.
double quantile(std::vector<double> values, double q);

/// A stream's percentiles from fixed-width bins: [0, bin_width · bins); larger values land in the last
/// bin (max() is exact). add() is allocation-free and never throws; the storage is allocated once.
class Histogram {
 public:
  /// Defaults: 0.1 µs bins up to 20 ms, for tick timings in µs.
  explicit Histogram(double bin_width = 0.1, std::size_t bins = 200000);

  void add(double value) noexcept;
  /// The lower edge of the bin holding the ceil(q·n)-th smallest value; 0 when empty.
  double quantile(double q) const noexcept;
  double max() const noexcept { return max_; }
  std::uint64_t count() const noexcept { return n_; }
  void clear() noexcept;

 private:
  double bin_width_;
  std::vector<std::uint32_t> bins_;
  std::uint64_t n_ = 0;
  double max_ = 0.0;
};

}  // namespace telegrasp
