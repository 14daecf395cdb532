#include "telegrasp/mapping/mapper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "telegrasp/geometry/min_sphere.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/operator/operator_csv.hpp"

namespace telegrasp {

// ------------------------------------------------------------------------------------------ base
Mapper::Mapper(HandModelPtr hand_ptr, const MapperOptions& options)
    : hand_(std::move(hand_ptr)), options_(options), guard_(options.guard), scratch_(hand_->num_actuators()) {
  const HandModel& hand = *hand_;
  const int basic = hand.find_mode("basic");
  if (basic < 0)
    throw ModelError(hand.actuation_path.string() +
                     ": modes: the mappers need a mode named 'basic' (and use pinch, "
                     "scissor, ring when present)");
  mode_index_.fill(basic);
  for (ControlMode m : {ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing}) {
    const int i = hand.find_mode(to_string(m));
    mode_index_[static_cast<size_t>(m)] = i >= 0 ? i : basic;
  }
  options_.calibration.validate("mapper calibration");
}

double Mapper::travel(int hm) const {
  const Mode& mode = hand_->modes[static_cast<size_t>(hm)];
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < hand_->num_actuators(); ++i) {
    const double c = mode.closing[i];
    if (std::abs(c) < 1e-12) continue;
    const Actuator& act = hand_->actuators[static_cast<size_t>(i)];
    t = std::min(t, c > 0 ? (act.max - mode.ready[i]) / c : (act.min - mode.ready[i]) / c);
  }
  return std::isfinite(t) ? std::max(t, 0.0) : 0.0;
}

MapResult Mapper::map(const OperatorSample& sample, const IntentState& intent, Eigen::Ref<Eigen::VectorXd> a) {
  MapResult r;
  if (a.size() != hand_->num_actuators()) {  // a caller bug: never write past the vector
    r.held = true;
    r.wrong_size = true;
    return r;
  }
  r.fault = guard_.check(sample);
  if (r.fault != SampleFault::kNone) {
    r.held = true;
    return r;
  }
  const ControlMode mode = intent.mode == ControlMode::kHalt ? intent.grasp_mode : intent.mode;
  const double closure = std::isfinite(intent.closure) ? std::clamp(intent.closure, 0.0, 1.0) : 0.0;
  scratch_ = a;
  MapResult c = compute(sample, mode, closure, scratch_);
  if (c.held) return c;
  for (int i = 0; i < hand_->num_actuators(); ++i) {
    const Actuator& act = hand_->actuators[static_cast<size_t>(i)];
    if (!std::isfinite(scratch_[i])) {
      c.held = true;  // never let a non-finite value out: keep the previous command
      return c;
    }
    const double v = std::clamp(scratch_[i], act.min, act.max);
    if (v != scratch_[i]) c.clamped = true;
    scratch_[i] = v;
  }
  a = scratch_;
  return c;
}

namespace {

// ------------------------------------------------------------------------------- contact sphere
class ContactSphereMapper final : public Mapper {
 public:
  ContactSphereMapper(HandModelPtr hand_ptr, const MapperOptions& options)
      : Mapper(std::move(hand_ptr), options), data_(*hand_), hand_ik_(hand_) {
    for (ControlMode cm : {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing}) setup(cm);
  }
  std::string_view name() const override { return "contact_sphere"; }

 private:
  struct ModeMap {
    bool lateral = false;  // Scissor: closure along the closing direction
    double travel = 0.0;
    Eigen::VectorXd ready;
    std::vector<char> free;            // actuators the mode moves
    std::vector<int> tips;             // hand fingertips driven
    std::vector<int> source;           // operator finger for each tip's distance
    std::vector<Eigen::Vector3d> u_G;  // unit direction from the hand's sphere centre
    std::vector<double> rho_G;         // hand distance at the ready pose (m)
    Eigen::Vector3d c_G = Eigen::Vector3d::Zero();
    double scale_thumb = 1.0, scale_fingers = 1.0;
    std::vector<int> finger_ik;  // index into finger_iks_ per tip, or −1 (then HandIk)
    bool use_hand_ik = false;
    std::vector<IkTarget> targets;
    std::unique_ptr<bool[]> mask;                  // free as bool[na], for HandIk
    std::array<char, kNumOperatorFingers> uses{};  // operator fingers in the contact sphere
  };

  void setup(ControlMode cm) {
    const HandModel& h = *hand_;
    const int hm = hand_mode(cm);
    const Mode& mode = h.modes[static_cast<size_t>(hm)];
    ModeMap& mm = maps_[static_cast<size_t>(cm)];
    mm.ready = mode.ready;
    for (int i = 0; i < h.num_actuators(); ++i)
      mm.ready[i] = std::clamp(mm.ready[i], h.actuators[static_cast<size_t>(i)].min, h.actuators[static_cast<size_t>(i)].max);
    mm.free.assign(static_cast<size_t>(h.num_actuators()), 0);
    for (int i = 0; i < h.num_actuators(); ++i) mm.free[static_cast<size_t>(i)] = std::abs(mode.closing[i]) > 1e-12;
    if (cm == ControlMode::kScissor) {
      mm.lateral = true;
      mm.travel = travel(hm);
      return;
    }
    // Which fingertips the mode moves: Jacobian a little way along the closing direction (at ready a joint
    // may sit on its limit, e.g. the Robotiq joint_1 below ~6 counts, where nothing moves).
    Eigen::VectorXd probe = mm.ready + 0.05 * travel(hm) * mode.closing;
    update_kinematics(h, probe, data_);
    std::vector<char> moved_by_mode(static_cast<size_t>(h.num_fingertips()), 0);
    for (int tip = 0; tip < h.num_fingertips(); ++tip)
      for (int i = 0; i < h.num_actuators(); ++i)
        if (mm.free[static_cast<size_t>(i)] && data_.J_a.block(3 * tip, i, 3, 1).norm() > 1e-9) moved_by_mode[static_cast<size_t>(tip)] = 1;
    update_kinematics(h, mm.ready, data_);
    // Operator fingers in use: Basic thumb/index/middle (+ ring/pinky on hands that have them),
    // Pinch the same with index and middle merged, Ring thumb and middle.
    std::vector<int> fingers;
    if (cm == ControlMode::kRing) fingers = {kThumb, kMiddle};
    else fingers = {kThumb, kIndex, kMiddle, kRingFinger, kPinky};
    for (int f : fingers) {
      const int tip = h.operator_fingertips[static_cast<size_t>(f)];
      if (tip < 0) continue;
      if (!moved_by_mode[static_cast<size_t>(tip)]) continue;  // e.g. Ring: finger B is parked
      mm.tips.push_back(tip);
      mm.source.push_back(f);
      mm.uses[static_cast<size_t>(f)] = 1;
    }
    if (mm.tips.empty())
      throw ModelError(h.actuation_path.string() + ": mode '" + mode.name +
                       "': its closing direction moves no fingertip mapped to an operator finger (operator_fingers)");
    std::vector<Eigen::Vector3d> pts;
    for (int tip : mm.tips) pts.push_back(data_.p_BF[static_cast<size_t>(tip)]);
    const Sphere s = min_enclosing_sphere(pts);
    mm.c_G = s.center;
    for (const Eigen::Vector3d& p : pts) {
      const Eigen::Vector3d d = p - s.center;
      mm.rho_G.push_back(d.norm());
      mm.u_G.push_back(d.norm() > 1e-9 ? Eigen::Vector3d(d / d.norm()) : Eigen::Vector3d::UnitZ());
    }
    // Scale factors: hand distance at the open (ready) pose over the operator's open-hand distance.
    const OperatorCalibration& cal = options_.calibration;
    double rho_h_thumb, rho_h_fingers;
    if (cm == ControlMode::kRing) {
      rho_h_thumb = rho_h_fingers = 0.5 * cal.d[3].hi;  // two-point sphere: half of d3
    } else if (cm == ControlMode::kPinch) {
      rho_h_thumb = rho_h_fingers = 0.5 * cal.d[0].hi;  // thumb against index+middle as one: half of d0
    } else {
      rho_h_thumb = cal.rho_open[kThumb];
      double sum = 0;
      int n = 0;
      for (size_t k = 0; k < mm.source.size(); ++k)
        if (mm.source[k] != kThumb) sum += cal.rho_open[static_cast<size_t>(mm.source[k])], ++n;
      rho_h_fingers = n > 0 ? sum / n : cal.rho_open[kIndex];
    }
    double g_thumb = 0, g_fingers = 0;
    int n_f = 0;
    for (size_t k = 0; k < mm.tips.size(); ++k) {
      if (mm.source[k] == kThumb) g_thumb = mm.rho_G[k];
      else g_fingers += mm.rho_G[k], ++n_f;
    }
    mm.scale_thumb = g_thumb > 0 ? g_thumb / rho_h_thumb : 1.0;
    mm.scale_fingers = n_f > 0 ? (g_fingers / n_f) / rho_h_fingers : 1.0;
    // IK: one FingerIk per fingertip when each is moved by exactly one free actuator of its own.
    bool per_finger = true;
    std::vector<int> owner;
    for (int tip : mm.tips) {
      int count = 0, act = -1;
      for (int i : h.actuators_moving(tip))
        if (mm.free[static_cast<size_t>(i)]) ++count, act = i;
      if (count != 1 || std::find(owner.begin(), owner.end(), act) != owner.end()) per_finger = false;
      owner.push_back(act);
    }
    mm.use_hand_ik = !per_finger;
    if (per_finger) {
      for (size_t k = 0; k < mm.tips.size(); ++k) {
        finger_iks_.push_back(std::make_unique<FingerIk>(hand_, mm.tips[k], owner[k]));
        mm.finger_ik.push_back(static_cast<int>(finger_iks_.size()) - 1);
      }
    }
    mm.targets.resize(mm.tips.size());
    mm.mask = std::make_unique<bool[]>(static_cast<size_t>(h.num_actuators()));
    for (int i = 0; i < h.num_actuators(); ++i) mm.mask[static_cast<size_t>(i)] = mm.free[static_cast<size_t>(i)] != 0;
  }

  MapResult compute(const OperatorSample& s, ControlMode cm, double closure, Eigen::Ref<Eigen::VectorXd> a) override {
    MapResult r;
    ModeMap& mm = maps_[static_cast<size_t>(cm)];
    const HandModel& h = *hand_;
    // Actuators the mode does not move sit at its ready value.
    for (int i = 0; i < h.num_actuators(); ++i)
      if (!mm.free[static_cast<size_t>(i)]) a[i] = mm.ready[i];
    if (mm.lateral) {
      const Mode& mode = h.modes[static_cast<size_t>(hand_mode(cm))];
      for (int i = 0; i < h.num_actuators(); ++i)
        if (mm.free[static_cast<size_t>(i)]) a[i] = mm.ready[i] + closure * mm.travel * mode.closing[i];
      return r;
    }
    // The operator's contact sphere over the fingers in use (Pinch: index and middle as one).
    std::array<Eigen::Vector3d, kNumOperatorFingers> pts;
    std::array<int, kNumOperatorFingers> which{};
    int n = 0;
    auto add = [&](int f, const Eigen::Vector3d& p) {
      which[static_cast<size_t>(n)] = f;
      pts[static_cast<size_t>(n++)] = p;
    };
    if (cm == ControlMode::kRing) {
      add(kThumb, s.p_D[kThumb]);
      add(kMiddle, s.p_D[kMiddle]);
    } else if (cm == ControlMode::kPinch) {
      add(kThumb, s.p_D[kThumb]);
      add(kIndex, 0.5 * (s.p_D[kIndex] + s.p_D[kMiddle]));
    } else {
      // The operator fingers this hand maps (thumb, index, middle; ring and pinky on a 5-finger hand
      // when the device has them).
      for (int f = 0; f < kNumOperatorFingers; ++f)
        if (s.has(f) && mm.uses[static_cast<size_t>(f)]) add(f, s.p_D[static_cast<size_t>(f)]);
    }
    const Sphere sphere = min_enclosing_sphere(std::span<const Eigen::Vector3d>(pts.data(), static_cast<size_t>(n)));
    auto rho_of = [&](int f) {
      // Distance of operator finger f from the sphere centre; Pinch's merged finger stands for index
      // and middle, and fingers the operator device lacks (3-finger master, 5-finger hand) follow the middle.
      int g = f;
      if (cm == ControlMode::kPinch && g != kThumb) g = kIndex;
      for (int k = 0; k < n; ++k)
        if (which[static_cast<size_t>(k)] == g) return (pts[static_cast<size_t>(k)] - sphere.center).norm();
      for (int k = 0; k < n; ++k)
        if (which[static_cast<size_t>(k)] == kMiddle) return (pts[static_cast<size_t>(k)] - sphere.center).norm();
      return sphere.radius;
    };
    for (size_t k = 0; k < mm.tips.size(); ++k) {
      const int f = mm.source[k];
      const double scale = f == kThumb ? mm.scale_thumb : mm.scale_fingers;
      const double rho = std::min(scale * rho_of(f), 1.5 * mm.rho_G[k]);
      mm.targets[k].fingertip = mm.tips[k];
      mm.targets[k].p_BF = mm.c_G + rho * mm.u_G[k];
    }
    if (!mm.use_hand_ik) {
      for (size_t k = 0; k < mm.tips.size(); ++k) {
        const IkResult ik = finger_iks_[static_cast<size_t>(mm.finger_ik[k])]->solve(mm.targets[k].p_BF, a, options_.ik);
        if (ik.status == IkStatus::kInvalidInput) {
          r.held = true;
          return r;
        }
        r.unreachable |= ik.status == IkStatus::kUnreachable;
        r.residual_m = std::max(r.residual_m, ik.residual_m);
      }
    } else {
      const IkResult ik =
          hand_ik_.solve(mm.targets, a, options_.ik, std::span<const bool>(mm.mask.get(), static_cast<size_t>(h.num_actuators())));
      if (ik.status == IkStatus::kInvalidInput) {
        r.held = true;
        return r;
      }
      r.unreachable = ik.status == IkStatus::kUnreachable;
      r.residual_m = ik.residual_m;
    }
    (void)closure;
    return r;
  }

  KinematicsData data_;
  HandIk hand_ik_;
  std::array<ModeMap, 5> maps_;
  std::vector<std::unique_ptr<FingerIk>> finger_iks_;
};

// ------------------------------------------------------------------------------------ joint
class JointMapper final : public Mapper {
 public:
  JointMapper(HandModelPtr hand_ptr, const MapperOptions& options) : Mapper(std::move(hand_ptr), options) {
    const HandModel& hand = *hand_;
    if (hand.joint_mapping.empty())
      throw ModelError(hand.actuation_path.string() + ": no joint_mapping table; the joint mapper needs one (schema: robots/README.md)");
    const auto glove = glove_joint_names();
    for (const JointMapEntry& e : hand.joint_mapping) {
      Entry en{e.actuator, {}, e.offset};
      for (const auto& [name, gain] : e.from) {
        int j = -1;
        for (size_t k = 0; k < glove.size(); ++k)
          if (name == glove[k]) j = static_cast<int>(k);
        if (j < 0)
          throw ModelError(hand.actuation_path.string() + ": joint_mapping: '" + name +
                           "' is not a human_hand joint (thumb_cmc_abduction ... little_dip)");
        en.terms.emplace_back(j, gain);
      }
      entries_.push_back(std::move(en));
    }
  }
  std::string_view name() const override { return "joint"; }

 private:
  struct Entry {
    int actuator;
    std::vector<std::pair<int, double>> terms;
    double offset;
  };
  MapResult compute(const OperatorSample& s, ControlMode, double, Eigen::Ref<Eigen::VectorXd> a) override {
    MapResult r;
    if (!s.has_glove) {
      r.held = true;
      r.no_glove = true;
      return r;
    }
    for (const Entry& e : entries_) {
      double v = e.offset;
      for (const auto& [j, g] : e.terms) v += g * s.glove_q[static_cast<size_t>(j)];
      a[e.actuator] = v;
    }
    return r;
  }
  std::vector<Entry> entries_;
};

// ------------------------------------------------------------------------------------- pose
class PoseMapper final : public Mapper {
 public:
  PoseMapper(HandModelPtr hand_ptr, const MapperOptions& options) : Mapper(std::move(hand_ptr), options) {
    const HandModel& hand = *hand_;
    for (const GraspPose& p : hand.grasp_poses)
      if (!find_grasp(p.grasp)) throw ModelError(p.where + ".grasp: unknown grasp '" + p.grasp + "' (seed 001 Table 1 names)");
    const GraspDefinition* chosen = nullptr;
    if (!options.grasp.empty()) {
      chosen = find_grasp(options.grasp);
      if (!chosen) {
        std::string names;
        for (const auto& g : grasp_table()) names += (names.empty() ? "" : ", ") + std::string(g.name);
        throw std::invalid_argument("grasp '" + options.grasp + "': unknown; expected one of " + names);
      }
    }
    for (ControlMode cm : {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing}) {
      const GraspDefinition& g = chosen ? *chosen : default_grasp(cm);
      Pose& p = poses_[static_cast<size_t>(cm)];
      p.grasp = std::string(g.name);
      const GraspPose* gp = nullptr;
      for (const GraspPose& q : hand.grasp_poses)
        if (q.grasp == g.name) gp = &q;
      if (gp) {
        p.open = gp->open;
        p.closed = gp->closed;
      } else {
        const int hm = hand_mode(chosen ? g.mode : cm);
        const Mode& mode = hand.modes[static_cast<size_t>(hm)];
        p.open = mode.ready;
        p.closed = mode.ready + travel(hm) * mode.closing;
      }
    }
  }
  std::string_view name() const override { return "pose"; }

 private:
  struct Pose {
    std::string grasp;
    Eigen::VectorXd open, closed;
  };
  MapResult compute(const OperatorSample&, ControlMode cm, double closure, Eigen::Ref<Eigen::VectorXd> a) override {
    const Pose& p = poses_[static_cast<size_t>(cm)];
    a = p.open + closure * (p.closed - p.open);
    return {};
  }
  std::array<Pose, 5> poses_;
};

}  // namespace

std::vector<std::string> mapper_names() { return {"contact_sphere", "joint", "pose"}; }

std::unique_ptr<Mapper> make_mapper(std::string_view name, HandModelPtr hand, const MapperOptions& options) {
  if (name == "contact_sphere") return std::make_unique<ContactSphereMapper>(hand, options);
  if (name == "joint") return std::make_unique<JointMapper>(hand, options);
  if (name == "pose") return std::make_unique<PoseMapper>(hand, options);
  throw std::invalid_argument("mapper '" + std::string(name) + "': unknown; expected contact_sphere, joint or pose");
}

}  // namespace telegrasp
