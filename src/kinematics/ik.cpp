#include "telegrasp/kinematics/ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace telegrasp {

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved: return "solved";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

namespace {
constexpr int kMaxSubChain = 24;

std::vector<int> chain_to(const HandModel& model, int link) {
  std::vector<int> chain;
  for (int l = link; l > 0; l = model.links[l].parent_link) chain.push_back(model.links[l].parent_joint);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

double joint_value(const HandModel& model, const Joint& j, const Eigen::Ref<const Eigen::VectorXd>& a, double* slope) {
  const Coupling& c = model.couplings[j.q_index];
  return evaluate_coupling(c, j, c.actuator >= 0 ? a[c.actuator] : 0.0, slope);
}
}  // namespace

// ------------------------------------------------------------------------------------------------
// FingerIk

FingerIk::FingerIk(HandModelPtr model_ptr, int fingertip, int actuator, int table_samples)
    : model_(std::move(model_ptr)), fingertip_(fingertip), actuator_(actuator) {
  const HandModel& model = *model_;
  if (fingertip < 0 || fingertip >= model.num_fingertips()) throw ModelError("FingerIk: fingertip index out of range");
  if (actuator < 0 || actuator >= model.num_actuators()) throw ModelError("FingerIk: actuator index out of range");
  if (table_samples < 3) throw ModelError("FingerIk: table_samples: expected >= 3");
  const Fingertip& tip = model.fingertips[fingertip];
  const std::vector<int> chain = chain_to(model, tip.link);
  const std::string ctx =
      model.actuation_path.string() + ": fingertip '" + tip.name + "', actuator '" + model.actuators[actuator].name + "'";
  size_t first = chain.size();
  for (size_t k = 0; k < chain.size(); ++k) {
    const Joint& j = model.joints[chain[k]];
    if (j.movable() && model.couplings[j.q_index].actuator == actuator) {
      first = std::min(first, k);
    } else if (j.movable() && model.couplings[j.q_index].actuator >= 0 && first < chain.size()) {
      throw ModelError(
          ctx + ": joint '" + j.name +
          "' below the actuator's first joint is driven by another actuator; expected a trailing single-actuator chain (use HandIk)");
    }
  }
  if (first == chain.size()) throw ModelError(ctx + ": the actuator moves no joint of this fingertip's chain");
  base_link_ = model.joints[chain[first]].parent_link;
  base_chain_.assign(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(first));
  sub_chain_.assign(chain.begin() + static_cast<std::ptrdiff_t>(first), chain.end());
  if (sub_chain_.size() > kMaxSubChain) throw ModelError(ctx + ": chain longer than " + std::to_string(kMaxSubChain) + " joints");
  a_min_ = model.actuators[actuator].min;
  a_max_ = model.actuators[actuator].max;
  step_ = (a_max_ - a_min_) / (table_samples - 1);
  tx_.resize(table_samples);
  ty_.resize(table_samples);
  tz_.resize(table_samples);
  for (int k = 0; k < table_samples; ++k) {
    Eigen::Vector3d p;
    tip_in_base(a_min_ + k * step_, p, nullptr);
    tx_[k] = p.x();
    ty_[k] = p.y();
    tz_[k] = p.z();
  }
}

void FingerIk::tip_in_base(double a, Eigen::Vector3d& p_SF, Eigen::Vector3d* dp_da) const {
  const HandModel& m = *model_;
  std::array<Eigen::Vector3d, kMaxSubChain> axis_S, origin_S;
  std::array<double, kMaxSubChain> slope;
  std::array<bool, kMaxSubChain> prismatic;
  Pose X_SL;  // current link in S
  int n = 0;
  for (int ji : sub_chain_) {
    const Joint& j = m.joints[ji];
    double q = 0.0;
    double s = 0.0;
    if (j.movable()) {
      const Coupling& c = m.couplings[j.q_index];
      q = evaluate_coupling(c, j, c.actuator == actuator_ ? a : c.held_value, &s);
      if (c.actuator != actuator_) s = 0.0;
    }
    X_SL = X_SL * joint_motion(j, q);
    if (j.movable() && s != 0.0) {
      axis_S[n] = X_SL.R * j.axis_J;
      origin_S[n] = X_SL.p;
      slope[n] = s;
      prismatic[n] = j.type == JointType::kPrismatic;
      ++n;
    }
  }
  p_SF = X_SL * m.fingertips[fingertip_].p_LF;
  if (dp_da) {
    dp_da->setZero();
    for (int k = 0; k < n; ++k) {
      // Revolute: ω × r; prismatic: the axis itself.
      if (prismatic[k]) *dp_da += slope[k] * axis_S[k];
      else *dp_da += slope[k] * axis_S[k].cross(p_SF - origin_S[k]);
    }
  }
}

double FingerIk::refine(const Eigen::Vector3d& t, double& x, double lo, double hi, double tol2, int max_iterations, int& iterations) const {
  Eigen::Vector3d p, d, pn, dn;
  tip_in_base(x, p, &d);
  double cost = (p - t).squaredNorm();
  for (int k = 0; k < max_iterations && cost > tol2; ++k, ++iterations) {
    const double dd = d.squaredNorm();
    if (!(dd > 1e-300)) break;  // flat here
    double delta = -(p - t).dot(d) / dd;
    bool improved = false;
    for (int halving = 0; halving < 30; ++halving) {
      const double xn = std::clamp(x + delta, lo, hi);
      tip_in_base(xn, pn, &dn);
      const double cn = (pn - t).squaredNorm();
      if (cn < cost) {
        // Converged (the nearest point of an unreachable target, or a reached one) once steps vanish.
        improved = std::abs(xn - x) > 1e-9 * (a_max_ - a_min_);
        x = xn;
        p = pn;
        d = dn;
        cost = cn;
        break;
      }
      delta *= 0.5;
    }
    // Let the bracket follow a minimum that sits just outside the table's cell.
    if (x <= lo && lo > a_min_) lo = std::max(a_min_, lo - step_);
    if (x >= hi && hi < a_max_) hi = std::min(a_max_, hi + step_);
    if (!improved) break;
  }
  return cost;
}

IkResult FingerIk::solve(const Eigen::Vector3d& p_BF_target, Eigen::Ref<Eigen::VectorXd> a, const IkOptions& options) const {
  IkResult result;
  if (!p_BF_target.allFinite() || !a.allFinite() || a.size() != model_->num_actuators()) return result;
  const HandModel& m = *model_;
  // X_BS from the actuators fixed above the sub-chain.
  Pose X_BS;
  for (int ji : base_chain_) {
    const Joint& j = m.joints[ji];
    X_BS = X_BS * joint_motion(j, j.movable() ? joint_value(m, j, a, nullptr) : 0.0);
  }
  const Eigen::Vector3d t = X_BS.R.transpose() * (p_BF_target - X_BS.p);

  // Global basin from the table.
  const int n = static_cast<int>(tx_.size());
  int best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double dx = tx_[k] - t.x(), dy = ty_[k] - t.y(), dz = tz_[k] - t.z();
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  const double x0 = a_min_ + best * step_;
  const double tol2 = options.tolerance_m * options.tolerance_m * 1e-4;
  int it = 0;
  double x = x0;
  double cost = refine(t, x, std::max(a_min_, x0 - step_), std::min(a_max_, x0 + step_), tol2, options.max_iterations, it);
  Eigen::Vector3d p_end, d_end;
  tip_in_base(x, p_end, &d_end);
  const bool flat = !(d_end.squaredNorm() > 1e-18);
  if (cost > options.tolerance_m * options.tolerance_m && (flat || x <= a_min_ || x >= a_max_)) {
    // Stalled: on a flat stretch (every joint of the chain at a limit, e.g. a Robotiq finger below ~6 or
    // above 240 counts) Gauss–Newton has no direction. Restart from the first table samples on either side
    // where the tip has moved, bracketing the end of the stretch.
    auto moved = [&](int k) { return std::abs(tx_[k] - tx_[best]) + std::abs(ty_[k] - ty_[best]) + std::abs(tz_[k] - tz_[best]) > 1e-12; };
    int k_lo = best - 1, k_hi = best + 1;
    while (k_lo >= 0 && !moved(k_lo)) --k_lo;
    while (k_hi < n && !moved(k_hi)) ++k_hi;
    const double starts[4] = {std::max(a_min_, x0 - step_), std::min(a_max_, x0 + step_), k_lo >= 0 ? a_min_ + k_lo * step_ : x0,
                              k_hi < n ? a_min_ + k_hi * step_ : x0};
    for (const double start : starts) {
      double xs = start;
      const double cs = refine(t, xs, std::max(a_min_, start - step_), std::min(a_max_, start + step_), tol2, options.max_iterations, it);
      if (cs < cost) {
        cost = cs;
        x = xs;
      }
    }
  }
  a[actuator_] = x;
  result.residual_m = std::sqrt(cost);
  result.iterations = it;
  result.status = result.residual_m <= options.tolerance_m ? IkStatus::kSolved : IkStatus::kUnreachable;
  return result;
}

// ------------------------------------------------------------------------------------------------
// HandIk

HandIk::HandIk(HandModelPtr model_ptr)
    : model_(std::move(model_ptr)),
      data_(*model_),
      lo_(model_->num_actuators()),
      hi_(model_->num_actuators()),
      a_try_(model_->num_actuators()),
      a_best_(model_->num_actuators()),
      x_(model_->num_actuators()),
      start_(model_->num_actuators()),
      step_(model_->num_actuators()),
      g_(model_->num_actuators()),
      r_(3 * model_->num_fingertips()),
      J_(3 * model_->num_fingertips(), model_->num_actuators()),
      H_(model_->num_actuators(), model_->num_actuators()),
      ldlt_(model_->num_actuators()),
      active_(model_->num_actuators(), 0) {
  const HandModel& model = *model_;
  for (int i = 0; i < model.num_actuators(); ++i) {
    lo_[i] = model.actuators[i].min;
    hi_[i] = model.actuators[i].max;
  }
}

double HandIk::evaluate(std::span<const IkTarget> targets, const Eigen::VectorXd& a, bool with_jacobian) {
  actuators_to_joints(*model_, a, data_);
  forward_kinematics(*model_, data_);
  if (with_jacobian) fingertip_jacobians(*model_, data_);
  double cost = 0.0;
  for (size_t k = 0; k < targets.size(); ++k) {
    const int f = targets[k].fingertip;
    const Eigen::Vector3d e = data_.p_BF[f] - targets[k].p_BF;
    r_.segment<3>(3 * static_cast<Eigen::Index>(k)) = e;
    cost += e.squaredNorm();
    if (with_jacobian) J_.middleRows<3>(3 * static_cast<Eigen::Index>(k)) = data_.J_a.middleRows<3>(3 * f);
  }
  return cost;
}

double HandIk::run(std::span<const IkTarget> targets, Eigen::VectorXd& a, const IkOptions& options, int& iterations) {
  const int na = model_->num_actuators();
  const Eigen::Index rows = 3 * static_cast<Eigen::Index>(targets.size());
  auto max_error = [&]() {
    double e = 0.0;
    for (Eigen::Index k = 0; k < rows; k += 3) e = std::max(e, r_.segment<3>(k).squaredNorm());
    return std::sqrt(e);
  };
  double cost = evaluate(targets, a, true);
  double lambda = 1e-3;
  for (int it = 0; it < options.max_iterations; ++it, ++iterations) {
    if (max_error() <= options.tolerance_m) break;
    const auto J = J_.topRows(rows);
    g_.noalias() = J.transpose() * r_.head(rows);
    H_.noalias() = J.transpose() * J;
    for (int i = 0; i < na; ++i) {
      const double span = hi_[i] - lo_[i];
      const bool at_lo = a[i] <= lo_[i] + 1e-12 * span && g_[i] > 0;
      const bool at_hi = a[i] >= hi_[i] - 1e-12 * span && g_[i] < 0;
      if (!active_[i] || at_lo || at_hi || !(H_(i, i) > 0)) {
        H_.row(i).setZero();
        H_.col(i).setZero();
        H_(i, i) = 1.0;
        g_[i] = 0.0;
      }
    }
    bool accepted = false;
    while (!accepted && lambda < 1e10) {
      for (int i = 0; i < na; ++i) H_(i, i) += lambda * H_(i, i);  // Marquardt: scale-invariant damping
      ldlt_.compute(H_);
      step_ = ldlt_.solve(g_);
      for (int i = 0; i < na; ++i) H_(i, i) /= (1.0 + lambda);
      a_try_ = (a - step_).cwiseMax(lo_).cwiseMin(hi_);
      // Keep the current J_/r_ if the step is rejected: evaluate into them only on a cheaper point.
      actuators_to_joints(*model_, a_try_, data_);
      forward_kinematics(*model_, data_);
      double c = 0.0;
      for (size_t k = 0; k < targets.size(); ++k) c += (data_.p_BF[targets[k].fingertip] - targets[k].p_BF).squaredNorm();
      if (c < cost) {
        a = a_try_;
        const double previous = cost;
        cost = evaluate(targets, a, true);
        lambda = std::max(lambda * 0.2, 1e-12);
        accepted = true;
        if (previous - cost < options.stall * previous) {  // stationary: the nearest reachable point
          evaluate(targets, a, false);
          return max_error();
        }
      } else {
        lambda *= 5.0;
      }
    }
    if (!accepted) break;
  }
  evaluate(targets, a, false);
  return max_error();
}

IkResult HandIk::solve(std::span<const IkTarget> targets, Eigen::Ref<Eigen::VectorXd> a, const IkOptions& options,
                       std::span<const bool> free) {
  IkResult result;
  const HandModel& m = *model_;
  const int na = m.num_actuators();
  if (a.size() != na || !a.allFinite() || targets.empty() || static_cast<int>(targets.size()) > m.num_fingertips()) return result;
  if (!free.empty() && static_cast<int>(free.size()) != na) return result;
  std::fill(active_.begin(), active_.end(), 0);
  for (const IkTarget& t : targets) {
    if (t.fingertip < 0 || t.fingertip >= m.num_fingertips() || !t.p_BF.allFinite()) return result;
    for (int ji : m.fingertips[t.fingertip].chain_joints) {
      const int ai = m.couplings[m.joints[ji].q_index].actuator;
      if (ai >= 0 && (free.empty() || free[ai])) active_[ai] = 1;
    }
  }
  start_ = a.cwiseMax(lo_).cwiseMin(hi_);
  a_best_ = start_;
  double best = std::numeric_limits<double>::infinity();
  int iterations = 0;
  // Starts: the caller's seed, then home, mid-range, and the quarter points (free actuators only).
  for (int s = 0; s < std::clamp(options.starts, 1, 5) && best > options.tolerance_m; ++s) {
    a_try_ = start_;
    for (int i = 0; i < na; ++i) {
      if (!active_[i]) continue;
      switch (s) {
        case 1: a_try_[i] = m.actuators[i].home; break;
        case 2: a_try_[i] = 0.5 * (lo_[i] + hi_[i]); break;
        case 3: a_try_[i] = lo_[i] + 0.25 * (hi_[i] - lo_[i]); break;
        case 4: a_try_[i] = lo_[i] + 0.75 * (hi_[i] - lo_[i]); break;
        default: break;
      }
    }
    x_ = a_try_;
    const double err = run(targets, x_, options, iterations);
    if (err < best) {
      best = err;
      a_best_ = x_;
    }
  }
  a = a_best_;
  result.residual_m = best;
  result.iterations = iterations;
  result.status = best <= options.tolerance_m ? IkStatus::kSolved : IkStatus::kUnreachable;
  return result;
}

// ------------------------------------------------------------------------------------------------

IkResult solve_ik(const HandModel& model, std::span<const IkTarget> targets, Eigen::Ref<Eigen::VectorXd> a, std::span<const bool> free,
                  const IkOptions& options) {
  std::vector<int> single;
  bool per_finger = !targets.empty();
  for (const IkTarget& t : targets) {
    if (t.fingertip < 0 || t.fingertip >= model.num_fingertips()) return {};
    std::vector<int> moving;
    for (int ai : model.actuators_moving(t.fingertip))
      if (free.empty() || free[ai]) moving.push_back(ai);
    if (moving.size() != 1 || std::find(single.begin(), single.end(), moving[0]) != single.end()) {
      per_finger = false;
      break;
    }
    single.push_back(moving[0]);
  }
  if (per_finger) {
    try {
      IkResult total{IkStatus::kSolved, 0.0, 0};
      for (size_t k = 0; k < targets.size(); ++k) {
        const FingerIk ik(model, targets[k].fingertip, single[k]);
        const IkResult r = ik.solve(targets[k].p_BF, a, options);
        if (r.status == IkStatus::kInvalidInput) return r;
        total.residual_m = std::max(total.residual_m, r.residual_m);
        total.iterations += r.iterations;
        if (r.status != IkStatus::kSolved) total.status = IkStatus::kUnreachable;
      }
      return total;
    } catch (const ModelError&) {
      // Not a trailing single-actuator chain: fall through to the whole-hand solver.
    }
  }
  HandIk ik(model);
  return ik.solve(targets, a, options, free);
}

}  // namespace telegrasp
