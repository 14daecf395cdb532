#include "telegrasp/sim/tactile.hpp"

#include <algorithm>
#include <cmath>

#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {

TactileSim::TactileSim(HandModelPtr model_ptr, const TactileOptions& o) : model_(std::move(model_ptr)), options_(o), rng_(o.seed) {
  const HandModel& model = *model_;
  if (!(o.rate_hz > 0) || !(o.counts_per_newton > 0) || !(o.spread_m > 0) || !(o.pitch_m > 0) || !(o.noise_counts >= 0) ||
      !(o.drift_walk_counts_per_sqrt_s >= 0) || !std::isfinite(o.drift_counts_per_s) || !std::isfinite(o.baseline_counts))
    throw ModelError("tactile options: rate_hz, counts_per_newton, spread_m and pitch_m must be > 0, noise and drift finite and >= 0");
  const size_t nf = model.fingertips.size();
  t1_.resize(nf);
  t2_.resize(nf);
  baseline_.resize(nf);
  walk_.assign(nf, {0.0, 0.0, 0.0, 0.0});
  load_.assign(nf, {0.0, 0.0, 0.0, 0.0});
  calibration_.resize(nf);
  frame_.raw.assign(nf, {0, 0, 0, 0});
  for (size_t f = 0; f < nf; ++f) {
    pad_axes(model.fingertips[f], t1_[f], t2_[f]);
    for (int k = 0; k < kTactileCells; ++k) {
      baseline_[f][static_cast<size_t>(k)] = o.baseline_counts + o.baseline_spread_counts * std::clamp(gauss_(rng_), -1.0, 1.0);
      calibration_[f][static_cast<size_t>(k)] = -static_cast<int>(std::lround(baseline_[f][static_cast<size_t>(k)]));
    }
  }
}

Eigen::Vector3d TactileSim::cell_position_L(int f, int k) const {
  return pad_cell_position(model_->fingertips[static_cast<size_t>(f)], options_.pitch_m, k);
}

bool TactileSim::update(const SimWorld& world) {
  const double t = world.time_s();
  if (t + 1e-12 < next_t_) return false;
  const double period = 1.0 / options_.rate_hz;
  const double dt_sample = frame_.seq == 0 ? 0.0 : t - frame_.t;
  next_t_ = (frame_.seq == 0 ? t : next_t_) + period;
  if (next_t_ <= t) next_t_ = t + period;  // the world jumped ahead: resume from now
  const HandModel& m = *model_;
  const size_t nf = m.fingertips.size();
  for (auto& l : load_) l.fill(0.0);
  const double cos_tilt = std::cos(options_.max_tilt_rad);
  const double inv2s2 = 1.0 / (2.0 * options_.spread_m * options_.spread_m);
  for (const SimContact& c : world.contacts()) {
    if (c.link < 0 || !(c.normal_force_n > 0)) continue;
    for (size_t f = 0; f < nf; ++f) {
      const Fingertip& tip = m.fingertips[f];
      if (tip.link != c.link) continue;
      const Pose X_WL = world.link_pose(tip.link);
      const Eigen::Vector3d n_W = X_WL.R * tip.n_L;
      // The contact normal points from the link into the object; the pad must face it.
      if (n_W.dot(c.n_W) < cos_tilt) continue;
      const Eigen::Vector3d p_L = X_WL.R.transpose() * (c.p_W - X_WL.p);
      for (int k = 0; k < kTactileCells; ++k) {
        Eigen::Vector3d d = p_L - cell_position_L(static_cast<int>(f), k);
        d -= d.dot(tip.n_L) * tip.n_L;
        load_[f][static_cast<size_t>(k)] += options_.counts_per_newton * c.normal_force_n * std::exp(-d.squaredNorm() * inv2s2);
      }
    }
  }
  const double common = options_.drift_counts_per_s * t;
  const double walk_step = options_.drift_walk_counts_per_sqrt_s * std::sqrt(std::max(0.0, dt_sample));
  for (size_t f = 0; f < nf; ++f)
    for (size_t k = 0; k < kTactileCells; ++k) {
      walk_[f][k] += walk_step * gauss_(rng_);
      const double v = baseline_[f][k] + common + walk_[f][k] + load_[f][k] + options_.noise_counts * gauss_(rng_);
      frame_.raw[f][k] = static_cast<int>(std::lround(std::clamp(v, 0.0, 1023.0)));
    }
  frame_.t = t;
  ++frame_.seq;
  return true;
}

void TactileSim::zero() {
  for (size_t f = 0; f < calibration_.size(); ++f)
    for (size_t k = 0; k < kTactileCells; ++k) calibration_[f][k] = -frame_.raw[f][k];
}

int TactileSim::zeroed(int f, int k) const {
  return frame_.raw[static_cast<size_t>(f)][static_cast<size_t>(k)] + calibration_[static_cast<size_t>(f)][static_cast<size_t>(k)];
}

}  // namespace telegrasp
