// Low-pass differentiator for irregularly sampled signals: the least-squares straight line through
// the samples of the last `window` seconds, per channel. Its slope is the derivative estimate, its
// value at the newest sample the smoothed signal.
//
// For uniform sampling this is the Lanczos "low-noise" differentiator (the order-1 Savitzky–Golay
// filter): it is exact for straight lines, its gain falls off above ≈ 1/window (a 100 ms window passes
// hand motion, 1–3 Hz, and attenuates tremor, 8–12 Hz, and sensor noise), and it lags a ramp's
// *slope* by nothing and a curving signal's slope by ≈ window/2. Because it fits actual time stamps
// rather than assuming a rate, jitter and dropped samples change only the noise, not the answer:
// a gap shrinks the number of points in the window, never the time scale.
//
// Allocation-free after construction, never throws. Capacity samples per window: at higher rates
// the oldest in-window samples are dropped (the effective window shrinks; 512 covers 100 ms at 5 kHz).
#pragma once

#include <array>

namespace telegrasp {

template <int kChannels>
class LineFitDifferentiator {
 public:
  static constexpr int kCapacity = 512;

  explicit LineFitDifferentiator(double window_s = 0.1) : window_(window_s) {}

  void reset() {
    size_ = 0;
    head_ = 0;
  }

  /// Adds a sample (t strictly greater than the previous one) and refits.
  void push(double t, const std::array<double, kChannels>& x) {
    // A gap longer than the window: nothing in it is recent, start again (not ready until refilled).
    if (size_ > 0 && t - times_[index(size_ - 1)] > window_) reset();
    // Drop samples that left the window (keep at least the newest two so a gap still gives a slope).
    while (size_ > 2 && t - times_[index(0)] > window_) pop_front();
    if (size_ == kCapacity) pop_front();
    const int slot = (head_ + size_) % kCapacity;
    times_[slot] = t;
    values_[slot] = x;
    ++size_;
    fit(t);
  }

  int size() const { return size_; }
  /// Time covered by the samples in the window (s).
  double span() const { return size_ > 0 ? times_[index(size_ - 1)] - times_[index(0)] : 0.0; }
  /// A slope exists (≥ 2 samples) and the window is at least half full in time.
  bool ready() const { return size_ >= 2 && span() >= 0.5 * window_; }
  double slope(int channel) const { return slope_[channel]; }
  double value(int channel) const { return value_[channel]; }
  double window() const { return window_; }

 private:
  int index(int i) const { return (head_ + i) % kCapacity; }
  void pop_front() {
    head_ = (head_ + 1) % kCapacity;
    --size_;
  }
  void fit(double t_now) {
    // Times relative to the newest sample keep the sums well conditioned.
    double s1 = 0, st = 0, stt = 0;
    std::array<double, kChannels> sx{}, stx{};
    for (int i = 0; i < size_; ++i) {
      const int k = index(i);
      const double tau = times_[k] - t_now;
      s1 += 1;
      st += tau;
      stt += tau * tau;
      for (int c = 0; c < kChannels; ++c) {
        sx[c] += values_[k][c];
        stx[c] += tau * values_[k][c];
      }
    }
    const double det = s1 * stt - st * st;
    for (int c = 0; c < kChannels; ++c) {
      if (size_ < 2 || det <= 1e-18) {
        slope_[c] = 0.0;
        value_[c] = size_ > 0 ? values_[index(size_ - 1)][c] : 0.0;
      } else {
        slope_[c] = (s1 * stx[c] - st * sx[c]) / det;
        value_[c] = (sx[c] - slope_[c] * st) / s1;  // the line at tau = 0
      }
    }
  }

  double window_;
  int size_ = 0;
  int head_ = 0;
  std::array<double, kCapacity> times_{};
  std::array<std::array<double, kChannels>, kCapacity> values_{};
  std::array<double, kChannels> slope_{}, value_{};
};

}  // namespace telegrasp
