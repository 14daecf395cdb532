// Simulated TakkTile fingertip sensors (issue 5; the format facts from ../shared/reference/notes/takktile.md).
//
// Each fingertip pad carries four MPL115A2 barometer cells under rubber, in a 2 × 2 grid of 6 mm pitch
// (the TakkTile board pitch) centred on the pad centre p_LF, in the pad plane (normal n_L):
//   t1 = the unit of n_L × z_L (x_L when n_L is along z_L), t2 = n_L × t1;
//   c0 at (−3, −3) mm, c1 at (+3, −3), c2 at (−3, +3), c3 at (+3, +3) in (t1, t2).
// docs/sim.md lists the resulting axes for the bundled hands.
//
// Cell model: a contact on the fingertip link whose normal is within 60° of the pad normal (the pad
// faces it) loads the cells through the rubber as a Gaussian of the in-plane distance d from each cell:
//   counts_k = counts_per_newton · F_n · exp(−d_k² / (2 σ²)),   σ = spread_m (4 mm).
// Raw reading = the cell's baseline (atmospheric pressure, ≈ 807 counts of the 10-bit ADC over
// 50–115 kPa, each cell offset by a fixed ± 20 counts) + thermal drift (a common ramp plus a per-cell
// random walk) + the load counts + Gaussian noise, rounded and clamped to the ADC's 0…1023 (a
// saturated cell reads 1023). Sampled at rate_hz (60 Hz, the ROS driver's loop), held between samples.
// Zeroing (the driver's /takktile/zero) stores −raw per cell; zeroed = raw + calibration.
// counts_per_newton is the counts-to-newtons calibration (default 40 counts/N, an assumption: the
// data sheets give kPa per count, not newtons, and the rubber's load spread is not published); the
// feedback layer (issue 6) takes it as a parameter.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

class SimWorld;

struct TactileOptions {
  double rate_hz = 60.0;
  double counts_per_newton = 40.0;
  double spread_m = 0.004;
  double pitch_m = 0.006;
  double baseline_counts = 807.0;
  double baseline_spread_counts = 20.0;
  double noise_counts = 1.0;         ///< Gaussian, per sample
  double drift_counts_per_s = 0.05;  ///< common thermal ramp
  double drift_walk_counts_per_sqrt_s = 0.3;
  double max_tilt_rad = 60.0 * 3.14159265358979323846 / 180.0;
  unsigned seed = 1;
};

inline constexpr int kTactileCells = 4;

/// One sample of every fingertip's cells.
struct TactileFrame {
  double t = 0.0;                                   ///< simulation time of the sample (s)
  std::uint64_t seq = 0;                            ///< sample number, from 1
  std::vector<std::array<int, kTactileCells>> raw;  ///< per fingertip (HandModel order), ADC counts 0…1023
};

class TactileSim {
 public:
  /// Throws ModelError for non-positive rate, calibration, spread or pitch.
  TactileSim(HandModelPtr model, const TactileOptions& options = {});
  /// Shares a copy of model.
  TactileSim(const HandModel& model, const TactileOptions& options = {}) : TactileSim(share(model), options) {}

  /// Samples the world when a sample is due (every 1/rate_hz of simulation time); returns whether a
  /// new frame was produced. Allocates nothing after construction.
  bool update(const SimWorld& world);
  const TactileFrame& frame() const { return frame_; }
  /// Zeroes every cell at its current raw reading (call immediately before each grasp).
  void zero();
  /// raw + calibration (counts; 0 right after zero()).
  int zeroed(int fingertip, int cell) const;
  /// Cell centre in the fingertip link's frame (m).
  Eigen::Vector3d cell_position_L(int fingertip, int cell) const;
  /// The pad's in-plane axes t1, t2 (link frame, unit).
  const Eigen::Vector3d& t1_L(int fingertip) const { return t1_[static_cast<size_t>(fingertip)]; }
  const Eigen::Vector3d& t2_L(int fingertip) const { return t2_[static_cast<size_t>(fingertip)]; }
  const TactileOptions& options() const { return options_; }
  /// The noiseless load counts the last sample added per cell (for tests and diagnostics).
  const std::vector<std::array<double, kTactileCells>>& load_counts() const { return load_; }

 private:
  HandModelPtr model_;
  TactileOptions options_;
  std::vector<Eigen::Vector3d> t1_, t2_;
  std::vector<std::array<double, kTactileCells>> baseline_, walk_, load_;
  std::vector<std::array<int, kTactileCells>> calibration_;
  TactileFrame frame_;
  double next_t_ = 0.0;
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace telegrasp
