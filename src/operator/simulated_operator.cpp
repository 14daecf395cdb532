#include "telegrasp/operator/simulated_operator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "telegrasp/model/loader.hpp"

namespace telegrasp {

// ---------------------------------------------------------------- Rng
namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& v : s_) v = splitmix(seed);
}
std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}
double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
double Rng::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  while (u <= 1e-300) u = uniform();
  const double v = uniform();
  const double r = std::sqrt(-2.0 * std::log(u));
  spare_ = r * std::sin(2.0 * std::numbers::pi * v);
  have_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * v);
}
int Rng::integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }

// ---------------------------------------------------------------- profiles
OperatorRanges evaluation_ranges() { return OperatorRanges{}; }

OperatorRanges training_ranges() {
  OperatorRanges r;
  r.hand_length_m[0] = 0.165;
  r.hand_length_m[1] = 0.210;
  r.close_s[0] = 0.40;
  r.close_s[1] = 0.80;
  r.open_s[0] = 0.40;
  r.open_s[1] = 0.80;
  r.amplitude[0] = 0.80;
  r.posture_sd_rad[1] = 0.07;
  r.timing_sd_s[1] = 0.020;
  r.co_motion[1] = 0.20;
  r.ring_coupling[0] = 0.20;
  r.ring_coupling[1] = 0.40;
  r.tremor_m[1] = 0.00015;
  r.noise_m[1] = 0.0003;
  r.rate_hz[0] = 120.0;
  r.rate_hz[1] = 500.0;
  r.jitter[1] = 0.20;
  r.drop[1] = 0.03;
  return r;
}

OperatorRanges stress_ranges() {
  OperatorRanges r;
  r.posture_sd_rad[1] = 0.10;
  r.timing_sd_s[1] = 0.030;
  r.co_motion[1] = 0.30;
  r.ring_coupling[1] = 0.50;
  return r;
}

OperatorProfile OperatorProfile::draw(std::uint64_t seed, const OperatorRanges& g) {
  Rng rng(seed * 0x2545F4914F6CDD1DULL + 17);
  auto u = [&](const double(&r)[2]) { return rng.uniform(r[0], r[1]); };
  OperatorProfile p;
  p.seed = seed;
  p.hand_length_m = u(g.hand_length_m);
  p.close_s = u(g.close_s);
  p.open_s = u(g.open_s);
  p.hold_s = u(g.hold_s);
  p.pause_s = u(g.pause_s);
  p.amplitude = u(g.amplitude);
  p.posture_sd_rad = u(g.posture_sd_rad);
  p.timing_sd_s = u(g.timing_sd_s);
  p.co_motion = u(g.co_motion);
  p.ring_coupling = u(g.ring_coupling);
  p.wiggle = u(g.wiggle);
  p.tremor_m = u(g.tremor_m);
  p.tremor_hz = rng.uniform(8.0, 12.0);
  p.noise_m = u(g.noise_m);
  // Rates: log-uniform, so 100 Hz and 1 kHz devices are equally represented.
  p.rate_hz = std::exp(rng.uniform(std::log(g.rate_hz[0]), std::log(g.rate_hz[1])));
  p.jitter = u(g.jitter);
  p.drop = u(g.drop);
  p.burst_per_s = u(g.burst_per_s);
  const Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  p.R_DW = q.normalized().toRotationMatrix();
  p.p_DW = Eigen::Vector3d(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15));
  return p;
}

// ---------------------------------------------------------------- postures
namespace {

enum Group { kThumbGroup = 0, kIndexGroup = 1, kMiddleGroup = 2 };  // ring and little follow middle

struct Posture {
  std::vector<std::pair<const char*, double>> values;
};

// Open pre-grasp hand: thumb abducted out of the palm and opposed, fingers slightly flexed, side by side.
const Posture kOpen{{{"thumb_cmc_abduction", 0.6},
                     {"thumb_cmc_flexion", 0.25},
                     {"thumb_mcp", 0.1},
                     {"thumb_ip", 0.1},
                     {"index_abduction", 0.05},
                     {"index_mcp", 0.15},
                     {"index_pip", 0.2},
                     {"index_dip", 0.1},
                     {"middle_mcp", 0.15},
                     {"middle_pip", 0.2},
                     {"middle_dip", 0.1},
                     {"ring_abduction", -0.05},
                     {"ring_mcp", 0.15},
                     {"ring_pip", 0.2},
                     {"ring_dip", 0.1},
                     {"little_abduction", -0.12},
                     {"little_mcp", 0.15},
                     {"little_pip", 0.2},
                     {"little_dip", 0.1}}};
const Posture kThumbClosed{{{"thumb_cmc_abduction", 0.75}, {"thumb_cmc_flexion", 0.65}, {"thumb_mcp", 0.45}, {"thumb_ip", 0.35}}};
const Posture kBasicFingers{{{"index_mcp", 0.9},
                             {"index_pip", 0.9},
                             {"index_dip", 0.5},
                             {"middle_mcp", 0.9},
                             {"middle_pip", 0.9},
                             {"middle_dip", 0.5},
                             {"ring_mcp", 0.9},
                             {"ring_pip", 0.9},
                             {"ring_dip", 0.5},
                             {"little_mcp", 0.9},
                             {"little_pip", 0.9},
                             {"little_dip", 0.5}}};
const Posture kPinchFingers{{{"index_abduction", -0.2},
                             {"index_mcp", 0.7},
                             {"index_pip", 0.7},
                             {"index_dip", 0.3},
                             {"middle_abduction", 0.2},
                             {"middle_mcp", 0.7},
                             {"middle_pip", 0.7},
                             {"middle_dip", 0.3},
                             {"ring_mcp", 0.7},
                             {"ring_pip", 0.7},
                             {"ring_dip", 0.3},
                             {"little_mcp", 0.7},
                             {"little_pip", 0.7},
                             {"little_dip", 0.3}}};
// In Ring the thumb aims at the middle finger: further across the palm than in Basic.
const Posture kThumbToMiddle{{{"thumb_cmc_abduction", 0.75}, {"thumb_cmc_flexion", 0.85}, {"thumb_mcp", 0.45}, {"thumb_ip", 0.35}}};
const Posture kIndexOut{{{"index_abduction", 0.2}, {"index_mcp", -0.15}, {"index_pip", 0.0}, {"index_dip", 0.0}}};
const Posture kScissorFingers{{{"index_abduction", -0.08}, {"middle_abduction", 0.08}}};
const Posture kRingFingers{{{"middle_mcp", 0.8},
                            {"middle_pip", 0.8},
                            {"middle_dip", 0.4},
                            {"ring_mcp", 0.9},
                            {"ring_pip", 0.9},
                            {"ring_dip", 0.5},
                            {"little_mcp", 0.9},
                            {"little_pip", 0.9},
                            {"little_dip", 0.5}}};

void apply(const HandModel& m, const Posture& p, Eigen::VectorXd& q) {
  for (const auto& [name, v] : p.values) {
    const int i = m.find_actuator(name);
    if (i < 0) throw std::logic_error(std::string("simulated operator: human hand has no joint ") + name);
    q[i] = v;
  }
}

int group_of(const std::string& actuator) {
  if (actuator.rfind("thumb", 0) == 0) return kThumbGroup;
  if (actuator.rfind("index", 0) == 0) return kIndexGroup;
  return kMiddleGroup;
}

// Minimum-jerk profile s(τ) on [0, 1].
double min_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}
constexpr double kOnsetTau = 0.0594;  // s'(τ) = 5 % of its peak (1.875)

}  // namespace

struct SimulatedOperator::Trial {
  ControlMode mode;
  double t0;                      // closing starts (nominal)
  double hold_end;                // opening starts (nominal)
  std::array<double, 3> delay{};  // per group
  std::array<double, 3> close_T{}, open_T{};
  Eigen::VectorXd open, closed;  // postures (rad)
  double wiggle_f = 1.0, wiggle_phase = 0.0, opened = 0.0, pause_end = 0.0;
};

SimulatedOperator::SimulatedOperator(const HandModel& human_hand, const OperatorProfile& profile, std::span<const ControlMode> script)
    : profile_(profile) {
  if (human_hand.num_actuators() != kNumGloveJoints || human_hand.find_fingertip("thumb") < 0)
    throw std::invalid_argument("simulated operator: expects the bundled human_hand model");
  LoadOptions lo;
  lo.hand_length = profile.hand_length_m;
  lo.load_meshes = false;
  hand_ = std::make_unique<HandModel>(load_robot(human_hand.actuation_path.string(), std::nullopt, lo));
  data_ = std::make_unique<KinematicsData>(*hand_);
  const char* tips[kNumOperatorFingers] = {"thumb", "index", "middle", "ring", "little"};
  for (int f = 0; f < kNumOperatorFingers; ++f) tip_index_[static_cast<size_t>(f)] = hand_->find_fingertip(tips[f]);

  Rng rng(profile.seed * 0x9E3779B97F4A7C15ULL + 3);
  const HandModel& m = *hand_;
  const int na = m.num_actuators();
  person_offset_ = Eigen::VectorXd::Zero(na);
  for (int i = 0; i < na; ++i) person_offset_[i] = profile.posture_sd_rad * rng.normal();
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    tremor_dir_[static_cast<size_t>(f)] = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    tremor_phase_[static_cast<size_t>(f)] = rng.uniform(0, 2 * std::numbers::pi);
  }
  Eigen::VectorXd open_base = Eigen::VectorXd::Zero(na);
  apply(m, kOpen, open_base);
  auto clamp_q = [&](Eigen::VectorXd& q) {
    for (int i = 0; i < na; ++i) q[i] = std::clamp(q[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  };

  double t = profile.pause_s * rng.uniform(0.8, 1.2) + 0.3;
  for (ControlMode mode : script) {
    Trial tr;
    tr.mode = mode;
    tr.t0 = t;
    // Every gesture starts from and returns to the operator's open hand (no pre-shaping between
    // trials, so the pauses hold no motion that is itself a gesture).
    tr.open = open_base + person_offset_;
    for (int i = 0; i < na; ++i) tr.open[i] += 0.02 * rng.normal();
    clamp_q(tr.open);
    Eigen::VectorXd closed = tr.open;
    const double k = profile.co_motion * rng.uniform(0.5, 1.0);
    switch (mode) {
      case ControlMode::kBasic:
        apply(m, kThumbClosed, closed);
        apply(m, kBasicFingers, closed);
        closed[m.find_actuator("index_abduction")] -= 0.10 * k;
        closed[m.find_actuator("middle_abduction")] += 0.10 * k;
        break;
      case ControlMode::kPinch:
        apply(m, kThumbClosed, closed);
        apply(m, kPinchFingers, closed);
        break;
      case ControlMode::kScissor: {
        apply(m, kScissorFingers, closed);
        Eigen::VectorXd thumb = tr.open;
        apply(m, kThumbClosed, thumb);
        for (int i = 0; i < na; ++i)
          if (group_of(m.actuators[static_cast<size_t>(i)].name) == kThumbGroup) closed[i] = tr.open[i] + k * (thumb[i] - tr.open[i]);
        break;
      }
      case ControlMode::kRing: {
        const double ring_k = std::clamp(profile.ring_coupling * rng.uniform(0.8, 1.2), 0.0, 1.0);
        apply(m, kThumbToMiddle, closed);
        apply(m, kRingFingers, closed);
        // The index stays out: it straightens and leans away from the middle (d2 steady), except for
        // the part of the middle's flexion it cannot help following (ring_k).
        apply(m, kIndexOut, closed);
        for (const char* j : {"index_mcp", "index_pip", "index_dip"}) {
          const int i = m.find_actuator(j);
          const int mid = m.find_actuator(std::string("middle") + (j + 5));
          closed[i] += ring_k * (closed[mid] - tr.open[mid]);
        }
        break;
      }
      case ControlMode::kHalt: break;
    }
    // Person offsets apply to the closed posture too; per-trial variation on top. In Pinch and Scissor
    // index and middle end pressed against each other: contact, not a joint target, sets their
    // abduction, so it gets neither (only a small per-trial spread).
    const int ia = m.find_actuator("index_abduction"), ma = m.find_actuator("middle_abduction");
    const bool contact = mode == ControlMode::kPinch || mode == ControlMode::kScissor;
    for (int i = 0; i < na; ++i) {
      if (closed[i] == tr.open[i]) continue;
      if (contact && (i == ia || i == ma)) closed[i] += 0.015 * rng.normal();
      else closed[i] += person_offset_[i] + 0.04 * rng.normal();
    }
    clamp_q(closed);
    const double amp = profile.amplitude * rng.uniform(0.92, 1.0);
    tr.closed = tr.open + amp * (closed - tr.open);
    const double Tc = profile.close_s * rng.uniform(0.85, 1.15);
    const double To = profile.open_s * rng.uniform(0.85, 1.15);
    double first_onset = 1e9, last_closed = 0.0;
    for (int g = 0; g < 3; ++g) {
      tr.delay[static_cast<size_t>(g)] =
          std::clamp(profile.timing_sd_s * rng.normal(), -2.5 * profile.timing_sd_s, 2.5 * profile.timing_sd_s);
      tr.close_T[static_cast<size_t>(g)] = Tc * rng.uniform(0.9, 1.1);
      tr.open_T[static_cast<size_t>(g)] = To * rng.uniform(0.9, 1.1);
      first_onset = std::min(first_onset, t + tr.delay[static_cast<size_t>(g)] + kOnsetTau * tr.close_T[static_cast<size_t>(g)]);
      last_closed = std::max(last_closed, t + tr.delay[static_cast<size_t>(g)] + tr.close_T[static_cast<size_t>(g)]);
    }
    const double hold = profile.hold_s * rng.uniform(0.8, 1.2);
    tr.hold_end = last_closed + hold;
    double opened = 0.0, first_open = 1e9;
    for (int g = 0; g < 3; ++g) {
      first_open = std::min(first_open, tr.hold_end + tr.delay[static_cast<size_t>(g)]);
      opened = std::max(opened, tr.hold_end + tr.delay[static_cast<size_t>(g)] + tr.open_T[static_cast<size_t>(g)]);
    }
    tr.wiggle_f = rng.uniform(0.5, 2.0);
    tr.wiggle_phase = rng.uniform(0, 2 * std::numbers::pi);
    tr.opened = opened;
    tr.pause_end = opened + profile.pause_s * rng.uniform(0.7, 1.3);
    labels_.push_back({mode, t + *std::min_element(tr.delay.begin(), tr.delay.end()), first_onset, last_closed, first_open, opened});
    trials_.push_back(tr);
    t = tr.pause_end;
  }
  duration_ = t + 0.3;
}

SimulatedOperator::~SimulatedOperator() = default;
SimulatedOperator::SimulatedOperator(SimulatedOperator&&) noexcept = default;

void SimulatedOperator::hand_at(double t, Eigen::Ref<Eigen::VectorXd> q, std::array<Eigen::Vector3d, kNumOperatorFingers>& p_D) {
  const HandModel& m = *hand_;
  const int na = m.num_actuators();
  // The trial whose span [previous pause end, pause_end) contains t.
  size_t k = 0;
  while (k + 1 < trials_.size() && t >= trials_[k].pause_end) ++k;
  if (trials_.empty()) {
    Eigen::VectorXd open = Eigen::VectorXd::Zero(na);
    apply(m, kOpen, open);
    q = open + person_offset_;
  } else {
    const Trial& tr = trials_[k];
    const Trial* next = k + 1 < trials_.size() ? &trials_[k + 1] : nullptr;
    for (int i = 0; i < na; ++i) {
      const int g = group_of(m.actuators[static_cast<size_t>(i)].name);
      const double d = tr.delay[static_cast<size_t>(g)];
      const double close = min_jerk((t - tr.t0 - d) / tr.close_T[static_cast<size_t>(g)]);
      const double open = min_jerk((t - tr.hold_end - d) / tr.open_T[static_cast<size_t>(g)]);
      double held = tr.closed[i];
      // Hold-still wobble: the closure breathes by a few percent while held.
      if (close >= 1.0 && open <= 0.0)
        held -= profile_.wiggle * 0.5 * (1.0 + std::sin(2 * std::numbers::pi * tr.wiggle_f * t + tr.wiggle_phase)) *
                (tr.closed[i] - tr.open[i]);
      const double target = next ? next->open[i] : tr.open[i];
      q[i] = tr.open[i] + close * (held - tr.open[i]);
      q[i] += open * (target - q[i]);
    }
  }
  actuators_to_joints(m, q, *data_);
  forward_kinematics(m, *data_);
  const double w = 2 * std::numbers::pi;
  const Eigen::Vector3d drift_axis = profile_.R_DW.col(2);
  const Eigen::Matrix3d R = profile_.R_DW * Eigen::AngleAxisd(0.15 * std::sin(w * 0.13 * t), Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d p = profile_.p_DW + 0.03 * std::sin(w * 0.2 * t) * drift_axis;
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    const Eigen::Vector3d& p_B = data_->p_BF[static_cast<size_t>(tip_index_[static_cast<size_t>(f)])];
    p_D[static_cast<size_t>(f)] = p + R * p_B;
  }
}

std::vector<OperatorSample> SimulatedOperator::generate() {
  Rng rng(profile_.seed * 0xD1B54A32D192ED03ULL + 11);
  std::vector<OperatorSample> out;
  out.reserve(static_cast<size_t>(duration_ * profile_.rate_hz) + 16);
  const double dt = 1.0 / profile_.rate_hz;
  Eigen::VectorXd q(hand_->num_actuators());
  std::array<Eigen::Vector3d, kNumOperatorFingers> p;
  double burst_until = -1.0;
  const double w = 2 * std::numbers::pi * profile_.tremor_hz;
  for (double t = rng.uniform(0.0, dt); t < duration_; t += dt * (1.0 + profile_.jitter * rng.uniform(-1.0, 1.0))) {
    if (t < burst_until) continue;
    if (rng.uniform() < profile_.burst_per_s * dt) {
      burst_until = t + rng.uniform(0.010, 0.030);
      continue;
    }
    if (rng.uniform() < profile_.drop) continue;
    hand_at(t, q, p);
    OperatorSample s;
    s.t = t;
    for (int f = 0; f < kNumOperatorFingers; ++f) {
      const double tremor = profile_.tremor_m * std::sin(w * t + tremor_phase_[static_cast<size_t>(f)]);
      const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
      s.set(f, p[static_cast<size_t>(f)] + tremor * tremor_dir_[static_cast<size_t>(f)] + profile_.noise_m * noise);
    }
    s.has_glove = true;
    for (int i = 0; i < kNumGloveJoints; ++i) s.glove_q[static_cast<size_t>(i)] = q[i] + 0.01 * rng.normal();
    out.push_back(s);
  }
  return out;
}

std::vector<ControlMode> SimulatedOperator::balanced_script(int n, Rng& rng) {
  std::vector<ControlMode> s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<ControlMode>(1 + i % kNumGraspModes));
  for (int i = n - 1; i > 0; --i) std::swap(s[static_cast<size_t>(i)], s[static_cast<size_t>(rng.integer(0, i))]);
  return s;
}

}  // namespace telegrasp
