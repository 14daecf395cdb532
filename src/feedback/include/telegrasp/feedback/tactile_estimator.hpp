// Tactile cells → contact (issue 6, first part): per fingertip, from the four TakkTile cells' raw counts,
// contact detection, the contact location on the pad and the normal force, with every bad reading
// flagged and never turned into a force spike.
//
// Cell layout (the same as src/sim/tactile.hpp, documented in docs/sim.md): a 2 × 2 grid of pitch
// 2h = 6 mm centred on the pad centre p_LF; pad axes t1 = n × z_L (n × x_L when n ∥ z_L), t2 = n × t1;
// c0 (−h, −h), c1 (+h, −h), c2 (−h, +h), c3 (+h, +h) in (t1, t2).
//
// Contact model: a point contact at (u1, u2) on the pad with normal force F loads cell k by
//   z_k = c · F · exp(−|u − c_k|² / 2σ²)     (c counts per newton, σ the rubber's spread)
// where z_k is the zeroed reading (raw − raw at zeroing). Taking logs, ln z_k = A + (u · c_k)/σ² is
// linear in (A, u1, u2) (|c_k|² is the same for every cell), so the location is a weighted linear
// least-squares fit over the cells (weights z_k²: a faint far cell's log is noisy), and the force follows
//   F = Σ z_k / (c · Σ_k exp(−|u − c_k|²/2σ²)),
// exact for one point contact under the model (three usable cells suffice); several contacts on one pad
// read as one at a weighted location. u is clamped to the pad (±max_offset_m).
// What the cells cannot observe: tangential (shear) force — the barometers measure pressure only; the
// estimator reports the friction-cone bound μ·F on its magnitude, not a value.
//
// Robustness: a reading outside the ADC's 0…1023 or non-finite is invalid (the fingertip reports no
// force); a cell at 1023 is saturated (F is then a lower bound, flagged); a cell that reads exactly the
// same for stuck_frames frames while another cell of the pad moves by more than stuck_motion_counts is
// stuck and left out (the location falls back to the axis the other cells still resolve); a gap in the
// frame sequence or a frame older than stale_s is stale. The output force never jumps: it moves towards
// the estimate by at most max_force_rate_n_per_s, and decays to 0 over invalid or stale frames.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct TactileCalibration {
  double counts_per_newton = 40.0;  ///< the sim's default; calibrate per sensor
  double spread_m = 0.004;
  double pitch_m = 0.006;
  double contact_threshold_counts = 5.0;  ///< the ROS driver's contact_threshold (per cell, zeroed)
  double max_offset_m = 0.008;            ///< location clamp on each pad axis
  double friction_coefficient = 1.0;      ///< for the tangential bound
  int stuck_frames = 30;                  ///< 0.5 s at 60 Hz
  double stuck_motion_counts = 20.0;
  double stale_s = 0.1;                   ///< six frames at 60 Hz
  double max_force_rate_n_per_s = 200.0;  ///< output rate limit (N/s)
};

enum TactileFlag : unsigned {
  kTactileOk = 0,
  kTactileInvalid = 1u << 0,    ///< a non-finite or out-of-range reading in this frame
  kTactileSaturated = 1u << 1,  ///< a cell at 1023: the force is a lower bound
  kTactileStuckCell = 1u << 2,  ///< a cell left out as stuck
  kTactileStale = 1u << 3,      ///< a frame gap or no frame for stale_s
  kTactileNotZeroed = 1u << 4,  ///< zero() has not been called since the last reset
};

struct FingertipContact {
  bool contact = false;
  Eigen::Vector2d u_m = Eigen::Vector2d::Zero();  ///< location on the pad in (t1, t2), m
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  ///< the same in the fingertip link's frame, m
  double normal_force_n = 0.0;                    ///< rate-limited output (N, pushing into the object along the pad normal)
  double estimate_n = 0.0;                        ///< this frame's raw estimate (N)
  double tangential_bound_n = 0.0;                ///< μ · normal force: what the cells cannot observe, bounded
  unsigned flags = kTactileOk;
};

class TactileEstimator {
 public:
  /// Throws ModelError for non-positive calibration values.
  TactileEstimator(HandModelPtr model, const TactileCalibration& calibration = {});
  /// Shares a copy of model.
  TactileEstimator(const HandModel& model, const TactileCalibration& calibration = {}) : TactileEstimator(share(model), calibration) {}

  /// Stores the current raw readings as the zero of every cell (call immediately before each grasp).
  void zero(const std::vector<std::array<int, 4>>& raw);
  /// One tactile frame (raw counts per fingertip, HandModel order) at time t (s) with its sequence
  /// number. Allocates nothing; never throws (a wrong-size frame is flagged invalid on every tip).
  void update(double t, std::uint64_t seq, const std::vector<std::array<int, 4>>& raw);
  /// No frame arrived: advances time, decays outputs once stale.
  void tick(double t);
  const std::vector<FingertipContact>& contacts() const { return out_; }
  const TactileCalibration& calibration() const { return cal_; }
  /// Cell centre in the fingertip link frame (the layout above).
  Eigen::Vector3d cell_position_L(int fingertip, int cell) const;

 private:
  void relax(size_t f, double target, double dt);

  HandModelPtr model_;
  TactileCalibration cal_;
  std::vector<Eigen::Vector3d> t1_, t2_;
  std::vector<std::array<double, 4>> zero_;
  std::vector<std::array<int, 4>> last_raw_;
  std::vector<std::array<int, 4>> same_count_;  // consecutive frames a cell read exactly the same
  std::vector<std::array<double, 4>> motion_;   // the other cells' total variation meanwhile (counts)
  std::vector<FingertipContact> out_;
  bool zeroed_ = false;
  double last_t_ = 0.0, last_frame_t_ = 0.0;
  std::uint64_t last_seq_ = 0;
};

}  // namespace telegrasp
