// Per-operator normalisation of seed 001 eq. 2 and the open-hand fingertip spread used by the
// contact-sphere mapper's scale factors (seed 000 §III).
//
// File format (YAML, `telegrasp-calibration/1`):
//   format: telegrasp-calibration/1
//   operator: alice                 # free text
//   d0: [0.018, 0.105]              # [closed, open] in m: seed 001 eq. 1 distances
//   d1: [0.006, 0.042]
//   d2: [0.020, 0.115]
//   d3: [0.020, 0.118]
//   rho_open: {thumb: 0.062, index: 0.055, middle: 0.058, ring: 0.060, pinky: 0.064}
//                                   # m: each fingertip's distance from the contact-sphere centre, hand open
// Written by `telegrasp calibrate` from a recording of the operator opening and closing the hand.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>

#include "telegrasp/operator/grasp_metrics.hpp"
#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

struct CalibrationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MetricRange {
  double lo = 0.0;  ///< closed hand
  double hi = 1.0;  ///< open hand
};

struct OperatorCalibration {
  std::string operator_name = "typical";
  std::array<MetricRange, kNumGraspDistances> d{};     ///< m
  std::array<double, kNumOperatorFingers> rho_open{};  ///< m
  bool measured = false;                               ///< false: typical hand dimensions (the detector then adapts online)

  /// Throws CalibrationError naming `where` and the field when a range is not finite, not positive or
  /// has hi ≤ lo.
  void validate(const std::string& where) const;
};

/// Typical adult hand on a 3-finger master or glove (hand length ≈ 0.17–0.20 m): the defaults when no
/// calibration is given. Chosen a little narrower than an average open hand so that a small hand's
/// closing still crosses the start threshold before the online adaptation has seen a grasp.
OperatorCalibration typical_calibration();

/// From a recording of the operator opening and closing the hand (ideally in every gesture): the
/// 1st/99th percentiles of each metric over the accepted samples, rho_open at the widest open-hand
/// samples. Throws CalibrationError when fewer than 20 samples are usable or the hand never closes
/// (d0, d2 or d3 varies by less than 5 mm).
OperatorCalibration calibration_from_samples(std::span<const OperatorSample> samples, const std::string& name);

OperatorCalibration load_calibration(const std::filesystem::path& path);
/// Writes the calibration YAML whole (telegrasp/util/output_file.hpp): throws OutputFileError when a
/// write fails (nothing partial left), OutputPathError for a path that cannot be an output.
void save_calibration(const OperatorCalibration& calibration, const std::filesystem::path& path);

}  // namespace telegrasp
