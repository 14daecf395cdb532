#include "telegrasp/feedback/tactile_estimator.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace telegrasp {

TactileEstimator::TactileEstimator(HandModelPtr model_ptr, const TactileCalibration& c) : model_(std::move(model_ptr)), cal_(c) {
  const HandModel& model = *model_;
  if (!(c.counts_per_newton > 0) || !(c.spread_m > 0) || !(c.pitch_m > 0) || !(c.contact_threshold_counts > 0) || !(c.max_offset_m > 0) ||
      !(c.friction_coefficient >= 0) || c.stuck_frames < 2 || !(c.stuck_motion_counts > 0) || !(c.stale_s > 0) ||
      !(c.max_force_rate_n_per_s > 0))
    throw ModelError(
        "tactile calibration: counts_per_newton, spread_m, pitch_m, contact_threshold_counts, max_offset_m, stale_s, "
        "max_force_rate_n_per_s and stuck_motion_counts must be > 0, stuck_frames >= 2, friction_coefficient >= 0");
  const size_t nf = model.fingertips.size();
  t1_.resize(nf);
  t2_.resize(nf);
  for (size_t f = 0; f < nf; ++f) pad_axes(model.fingertips[f], t1_[f], t2_[f]);
  zero_.assign(nf, {0.0, 0.0, 0.0, 0.0});
  last_raw_.assign(nf, {-1, -1, -1, -1});
  same_count_.assign(nf, {0, 0, 0, 0});
  motion_.assign(nf, {0.0, 0.0, 0.0, 0.0});
  out_.assign(nf, FingertipContact{});
  for (auto& o : out_) o.flags = kTactileNotZeroed;
}

Eigen::Vector3d TactileEstimator::cell_position_L(int f, int k) const {
  return pad_cell_position(model_->fingertips[static_cast<size_t>(f)], cal_.pitch_m, k);
}

void TactileEstimator::zero(const std::vector<std::array<int, 4>>& raw) {
  if (raw.size() != zero_.size()) return;
  for (size_t f = 0; f < raw.size(); ++f)
    for (size_t k = 0; k < 4; ++k) zero_[f][k] = raw[f][k];
  zeroed_ = true;
}

void TactileEstimator::relax(size_t f, double target, double dt) {
  FingertipContact& o = out_[f];
  const double step = cal_.max_force_rate_n_per_s * std::max(0.0, dt);
  o.normal_force_n += std::clamp(target - o.normal_force_n, -step, step);
  o.tangential_bound_n = cal_.friction_coefficient * o.normal_force_n;
}

void TactileEstimator::tick(double t) {
  if (!std::isfinite(t)) return;
  const double dt = t - last_t_;
  if (dt <= 0) return;
  last_t_ = t;
  if (t - last_frame_t_ <= cal_.stale_s) return;
  for (size_t f = 0; f < out_.size(); ++f) {
    out_[f].flags |= kTactileStale;
    out_[f].contact = false;
    relax(f, 0.0, dt);
  }
}

void TactileEstimator::update(double t, std::uint64_t seq, const std::vector<std::array<int, 4>>& raw) {
  const size_t nf = out_.size();
  const double dt = std::isfinite(t) && t > last_t_ ? t - last_t_ : 0.0;
  const bool gap = last_seq_ != 0 && seq != last_seq_ + 1;
  if (std::isfinite(t) && t > last_t_) last_t_ = t;
  last_frame_t_ = last_t_;
  last_seq_ = seq;
  const double h = 0.5 * cal_.pitch_m;
  const double s2 = cal_.spread_m * cal_.spread_m;
  for (size_t f = 0; f < nf; ++f) {
    FingertipContact& o = out_[f];
    o.flags = (zeroed_ ? kTactileOk : kTactileNotZeroed) | (gap ? kTactileStale : 0u);
    if (raw.size() != nf) {
      o.flags |= kTactileInvalid;
      o.contact = false;
      relax(f, 0.0, dt);
      continue;
    }
    const std::array<int, 4>& r = raw[f];
    bool invalid = false, saturated = false;
    for (int v : r) {
      invalid = invalid || v < 0 || v > 1023;
      saturated = saturated || v == 1023;
    }
    if (invalid || !zeroed_) {
      if (invalid) o.flags |= kTactileInvalid;
      o.contact = false;
      o.estimate_n = 0.0;
      relax(f, 0.0, dt);
      continue;
    }
    if (saturated) o.flags |= kTactileSaturated;
    // Stuck cells: exactly the same reading for stuck_frames frames while the others moved.
    std::array<bool, 4> use{true, true, true, true};
    for (size_t k = 0; k < 4; ++k) {
      if (r[k] == last_raw_[f][k]) ++same_count_[f][k];
      else same_count_[f][k] = 0, motion_[f][k] = 0.0;
      for (size_t j = 0; j < 4; ++j)
        if (j != k && last_raw_[f][j] >= 0) motion_[f][k] += std::abs(r[j] - last_raw_[f][j]);
      if (same_count_[f][k] >= cal_.stuck_frames && motion_[f][k] > cal_.stuck_motion_counts) {
        use[k] = false;
        o.flags |= kTactileStuckCell;
      }
    }
    last_raw_[f] = r;
    std::array<double, 4> z{};
    double zmax = 0.0, zsum = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      z[k] = r[k] - zero_[f][k];
      if (use[k]) zmax = std::max(zmax, z[k]), zsum += std::max(0.0, z[k]);
    }
    o.contact = zmax > cal_.contact_threshold_counts;
    if (!o.contact) {
      o.estimate_n = 0.0;
      o.u_m.setZero();
      relax(f, 0.0, dt);
      continue;
    }
    // Location: ln z_k = A + (u · c_k)/σ² (|c_k|² is the same for every cell), a weighted least-squares
    // fit over the usable cells with weights z_k² (the variance of ln z falls as 1/z²: a faint far cell
    // says little).
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    int used = 0;
    for (size_t k = 0; k < 4; ++k) {
      if (!use[k] || !(z[k] >= 1.0)) continue;
      const Eigen::Vector3d row(1.0, ((k & 1) ? h : -h) / s2, ((k & 2) ? h : -h) / s2);
      const double w = z[k] * z[k];
      N += w * row * row.transpose();
      b += w * row * std::log(z[k]);
      ++used;
    }
    o.u_m.setZero();
    if (used >= 3) {
      const Eigen::Vector3d x = N.ldlt().solve(b);
      if (x.allFinite())
        o.u_m = Eigen::Vector2d(std::clamp(x[1], -cal_.max_offset_m, cal_.max_offset_m),
                                std::clamp(x[2], -cal_.max_offset_m, cal_.max_offset_m));
    }
    double wsum = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      if (!use[k]) continue;
      const double d1 = o.u_m.x() - ((k & 1) ? h : -h), d2 = o.u_m.y() - ((k & 2) ? h : -h);
      wsum += std::exp(-(d1 * d1 + d2 * d2) / (2.0 * s2));
    }
    o.estimate_n = wsum > 0 ? zsum / (cal_.counts_per_newton * wsum) : 0.0;
    const Fingertip& tip = model_->fingertips[f];
    o.p_L = tip.p_LF + o.u_m.x() * t1_[f] + o.u_m.y() * t2_[f];
    relax(f, o.estimate_n, dt);
  }
}

}  // namespace telegrasp
