#include "telegrasp/sim/hold.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"

namespace telegrasp {

namespace {

// Support of a collision shape posed at X_HS along the unit direction d_H: max over the shape of p·d.
double shape_support(const CollisionShape& s, const Pose& X_HS, const Eigen::Vector3d& d_H) {
  const Eigen::Vector3d d_S = X_HS.R.transpose() * d_H;
  const double c = X_HS.p.dot(d_H);
  switch (s.kind) {
    case CollisionShape::Kind::kBox: return c + 0.5 * s.box_size.dot(d_S.cwiseAbs());
    case CollisionShape::Kind::kSphere: return c + s.radius;
    case CollisionShape::Kind::kCylinder:
      return c + s.radius * std::sqrt(std::max(0.0, 1.0 - d_S.z() * d_S.z())) + 0.5 * s.length * std::abs(d_S.z());
    case CollisionShape::Kind::kCapsule: return c + s.radius + 0.5 * s.length * std::abs(d_S.z());
    case CollisionShape::Kind::kMesh: {
      double best = -1e300;
      for (const Eigen::Vector3d& v : s.vertices_S) best = std::max(best, v.dot(d_S));
      return c + best;
    }
  }
  return c;
}

double angle_between(const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1) { return Eigen::AngleAxisd(R0.transpose() * R1).angle(); }

bool finite_vector(const Eigen::VectorXd& v) { return v.allFinite(); }

}  // namespace

std::vector<int> finger_of_links(const HandModel& m) {
  std::vector<int> out(m.links.size(), -1);
  for (int f = 0; f < m.num_fingertips(); ++f)
    for (int ji : m.fingertips[static_cast<size_t>(f)].chain_joints) {
      // Every link below a chain joint up to the fingertip's link belongs to the finger.
      const int child = m.joints[static_cast<size_t>(ji)].child_link;
      if (out[static_cast<size_t>(child)] < 0) out[static_cast<size_t>(child)] = f;
    }
  // Links hanging off a finger link by fixed joints (pads, tips) belong to that finger too.
  for (size_t l = 1; l < m.links.size(); ++l) {
    if (out[l] >= 0) continue;
    const int pj = m.links[l].parent_joint;
    if (pj < 0) continue;
    const int parent = m.joints[static_cast<size_t>(pj)].parent_link;
    if (!m.joints[static_cast<size_t>(pj)].movable() && out[static_cast<size_t>(parent)] >= 0) out[l] = out[static_cast<size_t>(parent)];
  }
  return out;
}

double object_support(const SimObject& object, const Eigen::Vector3d& d_O) {
  double best = -1e300;
  for (const CollisionShape& s : object.pieces) best = std::max(best, shape_support(s, s.X_LS, d_O));
  return best;
}

Eigen::Vector3d grasp_approach(const HandModel& m, const Eigen::VectorXd& a_closed) {
  if (m.palm.declared) return m.palm.n_B;
  KinematicsData d(m);
  update_kinematics(m, a_closed, d);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : d.p_BF) c += p;
  c /= static_cast<double>(std::max<size_t>(1, d.p_BF.size()));
  const Eigen::Vector3d n = c - d.X_BL[0].p;
  if (n.norm() < 1e-9) return Eigen::Vector3d::UnitZ();
  return n.normalized();
}

Eigen::Vector3d grasp_closing_axis(const HandModel& m, const Eigen::VectorXd& a_open, const Eigen::VectorXd& a_closed) {
  KinematicsData d0(m), d1(m);
  update_kinematics(m, a_open, d0);
  update_kinematics(m, a_closed, d1);
  const Eigen::Vector3d n = grasp_approach(m, a_closed);
  // Principal axis of the fingertips' closing motion perpendicular to the approach: the fingers move
  // towards each other along it (the axis of opposition).
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (size_t f = 0; f < d0.p_BF.size(); ++f) {
    const Eigen::Vector3d v = P * (d1.p_BF[f] - d0.p_BF[f]);
    C += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Vector3d axis = P * es.eigenvectors().col(2);
  if (axis.norm() < 1e-9) axis = n.unitOrthogonal();
  return axis.normalized();
}

Eigen::VectorXd closing_command(const HandModel& m, const Eigen::VectorXd& a_open, const Eigen::VectorXd& a_closed) {
  const Eigen::VectorXd d = a_closed - a_open;
  double t = 1.0;
  bool any = false;
  double t_max = 1e300;
  for (int i = 0; i < d.size(); ++i) {
    if (std::abs(d[i]) < 1e-12) continue;
    any = true;
    const Actuator& act = m.actuators[static_cast<size_t>(i)];
    const double lim = d[i] > 0 ? act.max : act.min;
    t_max = std::min(t_max, (lim - a_open[i]) / d[i]);
  }
  if (any) t = std::max(1.0, t_max);
  Eigen::VectorXd a = a_open + t * d;
  for (int i = 0; i < a.size(); ++i)
    a[i] = std::clamp(a[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  return a;
}

HoldCase make_hold_case(const HandModel& m, const std::string& grasp, const SimObject& object) {
  const GraspPose* pose = nullptr;
  for (const GraspPose& g : m.grasp_poses)
    if (g.grasp == grasp) pose = &g;
  const GraspDefinition* def = find_grasp(grasp);
  GraspPose from_mode;
  if (!pose) {
    // No pose for this grasp in the actuation file: the grasp's mode, from its ready configuration
    // half-way along its closing direction.
    if (!def) {
      std::string known;
      for (const GraspDefinition& g : grasp_table()) known += (known.empty() ? "" : ", ") + std::string(g.name);
      throw ModelError(m.name + ": unknown grasp '" + grasp + "' (expected one of: " + known + ")");
    }
    const int mi = m.find_mode(to_string(def->mode));
    if (mi < 0)
      throw ModelError(m.name + ": grasp '" + grasp + "' needs mode '" + to_string(def->mode) + "', which this hand does not have");
    const Mode& mode = m.modes[static_cast<size_t>(mi)];
    from_mode.grasp = grasp;
    from_mode.open = mode.ready;
    const Eigen::VectorXd full = closing_command(m, mode.ready, mode.ready + mode.closing);
    from_mode.closed = mode.ready + 0.5 * (full - mode.ready);
    pose = &from_mode;
  }
  const bool power = def ? def->type == GraspType::kPower : true;
  HoldCase c;
  c.grasp = grasp;
  c.object = object;
  c.a_open = pose->open;
  c.a_close = closing_command(m, pose->open, pose->closed);
  const Eigen::Vector3d n = grasp_approach(m, pose->closed);
  const Eigen::Vector3d x = grasp_closing_axis(m, pose->open, pose->closed);
  const Eigen::Vector3d z = n.cross(x).normalized();  // the object's symmetry axis
  c.approach_H = n;
  // Object frame: z along the symmetry axis, x along the approach.
  c.X_HO.R.col(0) = n;
  c.X_HO.R.col(1) = z.cross(n);
  c.X_HO.R.col(2) = z;
  // Start with the object's back at the palm point (or the base origin); the clearance search below
  // moves it out until it clears the palm and the open fingers. The object's extent towards the palm
  // is its support along −x of O (−n in H).
  const double palm = m.palm.declared ? m.palm.p_B.dot(n) : 0.0;
  const double back = object_support(object, -Eigen::Vector3d::UnitX());
  const double clear = 0.002;
  // Where the fingertips this grasp moves (> 5 mm from open to closed) meet at its closed pose.
  KinematicsData dc(m), dopen(m);
  update_kinematics(m, pose->closed, dc);
  update_kinematics(m, pose->open, dopen);
  // The two opposing groups (virtual fingers) split along the closing axis; the object goes half-way
  // between their centroids, so a thumb opposing two fingers does not pull it towards the fingers.
  std::vector<Eigen::Vector3d> moving;
  for (size_t f = 0; f < dc.p_BF.size(); ++f)
    if ((dc.p_BF[f] - dopen.p_BF[f]).norm() > 0.005) moving.push_back(dc.p_BF[f]);
  if (moving.empty()) moving = dc.p_BF;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : moving) mean += p / static_cast<double>(moving.size());
  Eigen::Vector3d side[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int count[2] = {0, 0};
  for (const auto& p : moving) {
    const int k = (p - mean).dot(x) >= 0.0 ? 1 : 0;
    side[k] += p, ++count[k];
  }
  const Eigen::Vector3d tips = count[0] > 0 && count[1] > 0 ? (0.5 * (side[0] / count[0] + side[1] / count[1])).eval() : mean;
  // The approach axis: for power grasps through the declared palm point (else the tips' centroid);
  // precision grasps hold the object between the fingertips, so through their centroid.
  const Eigen::Vector3d through = power && m.palm.declared ? m.palm.p_B : tips;
  const Eigen::Vector3d lateral = through - through.dot(n) * n;
  double along = power ? palm + back : std::max(tips.dot(n), palm + back);
  c.X_HO.p = lateral + along * n;
  // Out along the approach until the object is clear of the open hand (a finger, the SVH's thumb, may
  // sit in front of the palm), 2 mm at a time, at most 20 cm; also shifted along its own axis by up to
  // ±3 cm: the placement nearest the palm wins (then the smallest shift).
  SimOptions so;
  so.gravity_W.setZero();
  SimWorld sim(m, so);
  sim.reset_hand(c.a_open);
  const Pose start = c.X_HO;
  const int id = sim.add_object(c.object, start);
  // Coarse to fine: 1 cm steps find the first clear placement, then 2 mm steps back from it find the
  // nearest (a placement between two clear ones is taken as clear).
  auto touches = [&](double along_m, double shift) {
    Pose X = start;
    X.p += along_m * n + shift * z;
    sim.set_object_pose(id, X);
    return sim.object_touches_hand(id);
  };
  double best = 1e9;
  for (double shift : {0.0, 0.01, -0.01, 0.02, -0.02, 0.03, -0.03}) {
    double coarse = -1.0;
    for (double s = 0.0; s <= 0.2 + 1e-9 && s < best; s += 0.01)
      if (!touches(s, shift)) {
        coarse = s;
        break;
      }
    if (coarse < 0.0) continue;
    double fine = coarse;
    for (double s = coarse - clear; s > coarse - 0.01 + 1e-9 && s >= 0.0; s -= clear) {
      if (touches(s, shift)) break;
      fine = s;
    }
    if (fine < best) {
      best = fine;
      c.X_HO = start;
      c.X_HO.p += (fine + clear) * n + shift * z;  // 2 mm clear
    }
  }
  if (!(best < 1e9))
    throw ModelError(m.name + ": grasp '" + grasp + "': no placement of object '" + object.name +
                     "' within 20 cm of the palm clears the open hand");
  return c;
}

HoldReport evaluate_hold(const HandModel& m, const HoldCase& c, const HoldOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int na = m.num_actuators();
  if (c.a_open.size() != na || c.a_close.size() != na)
    throw ModelError("hold '" + c.grasp + "': a_open and a_close need " + std::to_string(na) + " actuator values");
  if (!finite_vector(c.a_open) || !finite_vector(c.a_close) || !c.X_HO.p.allFinite() || !c.X_HO.R.allFinite() || !c.approach_H.allFinite())
    throw ModelError("hold '" + c.grasp + "': non-finite configuration or pose");
  if (c.object.pieces.empty()) throw ModelError("hold '" + c.grasp + "': the object has no collision pieces");
  if (!(c.object.mass_kg >= 1e-4 && c.object.mass_kg <= 1e4))
    throw ModelError("hold '" + c.grasp + "': the object needs a mass in 1e-4 .. 1e4 kg");
  if (!(o.phase_s > 0 && o.phase_s <= 60) || !(o.turn_s >= 0 && o.turn_s <= 10) || !(o.settle_max_s >= 0 && o.settle_max_s <= 10) ||
      !(o.load_doubling_s > 0 && o.load_doubling_s <= 60) || !(o.load_max_n > 0 && o.load_max_n <= 1e5) ||
      !(o.g_mps2 > 0 && o.g_mps2 <= 100) || !(o.slip_limit_m > 0 && o.slip_limit_m <= 1) ||
      !(o.rotation_limit_rad > 0 && o.rotation_limit_rad <= M_PI) || !(o.shake_accel_mps2 >= 0 && o.shake_accel_mps2 <= 1000) ||
      !(o.shake_hz > 0 && o.shake_hz <= 100))
    throw ModelError(
        "hold options: expected phase_s in (0, 60], turn_s and settle_max_s in [0, 10], load_doubling_s in (0, 60], "
        "load_max_n in (0, 1e5], g_mps2 in (0, 100], slip_limit_m in (0, 1], rotation_limit_rad in (0, pi], "
        "shake_accel_mps2 in [0, 1000], shake_hz in (0, 100]");
  if (!(o.sim.X_WB.p.isZero(0.0) && o.sim.X_WB.R.isIdentity(1e-12)))
    throw ModelError("hold options: sim.X_WB must be the identity (the hold works in the hand's base frame)");
  if (!(c.approach_H.norm() > 1e-9)) throw ModelError("hold '" + c.grasp + "': approach_H is zero");
  const Eigen::Vector3d n = c.approach_H.normalized();
  const std::vector<int> finger = finger_of_links(m);
  const int nf = m.num_fingertips();

  HoldReport R;
  for (const Fingertip& f : m.fingertips) R.finger_names.push_back(f.name);
  R.finger_names.push_back("palm");
  R.contacts_per_finger.assign(static_cast<size_t>(nf + 1), 0);

  const double dt = o.sim.time_step_s;
  std::vector<double> link_force(m.links.size(), 0.0);
  auto observe = [&](const SimWorld& sim, int obj) {
    std::fill(link_force.begin(), link_force.end(), 0.0);
    for (const SimContact& k : sim.contacts())
      if (k.object == obj && k.link >= 0) link_force[static_cast<size_t>(k.link)] += std::max(0.0, k.normal_force_n);
    for (double f : link_force) R.max_contact_force_n = std::max(R.max_contact_force_n, f);
  };

  // Close in a fresh world; returns null when the grasp did not close on the object.
  struct Closed {
    std::unique_ptr<SimWorld> sim;
    int obj = -1;
  };
  auto close = [&](bool record) -> Closed {
    Closed out;
    out.sim = std::make_unique<SimWorld>(m, o.sim);
    SimWorld& sim = *out.sim;
    sim.set_gravity(Eigen::Vector3d::Zero());
    sim.reset_hand(c.a_open);
    out.obj = sim.add_object(c.object, c.X_HO);
    const Eigen::Vector3d com0 = sim.object_com(out.obj);
    double ramp_s = 0.0;
    for (int i = 0; i < na; ++i) {
      const double v = m.actuators[static_cast<size_t>(i)].max_speed;
      if (v > 0) ramp_s = std::max(ramp_s, std::abs(c.a_close[i] - c.a_open[i]) / v);
    }
    const int n_ramp = std::max(1, static_cast<int>(std::ceil(ramp_s / dt)));
    if (o.fix_object_while_closing) sim.set_object_guide(out.obj, false, false, false, false);
    for (int k = 1; k <= n_ramp; ++k) {
      sim.command(c.a_open + (c.a_close - c.a_open) * (static_cast<double>(k) / n_ramp));
      sim.step();
      observe(sim, out.obj);
    }
    Eigen::VectorXd q, qd;
    const int need = std::max(1, static_cast<int>(std::lround(0.05 / dt)));
    auto settle = [&] {
      int still = 0;
      for (int k = 0; k * dt < o.settle_max_s && still < need; ++k) {
        sim.step();
        observe(sim, out.obj);
        sim.joint_state(q, qd);
        const bool quiet = (qd.size() == 0 || qd.cwiseAbs().maxCoeff() < 0.05) && sim.object_velocity(out.obj).norm() < 0.002;
        still = quiet ? still + 1 : 0;
      }
    };
    settle();
    if (o.fix_object_while_closing) {
      sim.set_object_guide(out.obj, true, true, true, true);  // released into the fingers
      settle();
    }
    std::vector<int> touching(static_cast<size_t>(nf + 1), 0);
    std::vector<char> seen(m.links.size(), 0);
    for (const SimContact& k : sim.contacts()) {
      if (k.object != out.obj || k.link < 0 || seen[static_cast<size_t>(k.link)]) continue;
      seen[static_cast<size_t>(k.link)] = 1;
      const int f = finger[static_cast<size_t>(k.link)];
      ++touching[static_cast<size_t>(f >= 0 ? f : nf)];
    }
    int groups = 0;
    for (int t : touching) groups += t > 0;
    const double moved = (sim.object_com(out.obj) - com0).norm();
    if (record) {
      R.contacts_per_finger = touching;
      sim.joint_state(q, qd);
      R.q_settled = q;
    }
    R.sim_time_s += sim.time_s();
    if (groups < 2 || moved > 0.03) {
      if (record)
        R.reason = groups < 2 ? "the grasp did not close on the object (" + std::to_string(groups) + " of fingers/palm touching)"
                              : "the object was pushed " + std::to_string(moved * 1e3) + " mm away while closing";
      out.sim.reset();
    }
    return out;
  };

  Closed first = close(true);
  R.grasped = static_cast<bool>(first.sim);
  if (!R.grasped) {
    R.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return R;
  }
  const double g = o.g_mps2;
  const double mass = c.object.mass_kg;
  bool lost = false;
  auto run_phase = [&](SimWorld& sim, int obj, const std::string& name, const Eigen::Vector3d& g_from, const Eigen::Vector3d& g_to,
                       auto&& extra_force) {
    HoldPhase ph;
    ph.name = name;
    const double t_start = sim.time_s();
    // Slip and rotation from where the object was before the turn (sliding during a turn counts).
    const Eigen::Vector3d com0 = sim.object_com(obj);
    const Eigen::Matrix3d R0 = sim.object_pose(obj).R;
    auto measure = [&] {
      const Eigen::Vector3d com = sim.object_com(obj);
      const Eigen::Matrix3d Rc = sim.object_pose(obj).R;
      if (!com.allFinite() || !Rc.allFinite()) {  // the simulation blew up: never "held"
        ph.slip_m = ph.rotation_rad = std::numeric_limits<double>::infinity();
        return;
      }
      ph.slip_m = std::max(ph.slip_m, (com - com0).norm());
      ph.rotation_rad = std::max(ph.rotation_rad, angle_between(R0, Rc));
    };
    const int n_turn = static_cast<int>(std::lround(o.turn_s / dt));
    for (int k = 1; k <= n_turn && !(ph.slip_m > 0.05); ++k) {
      sim.set_gravity(g_from + (g_to - g_from) * (static_cast<double>(k) / n_turn));
      sim.step();
      observe(sim, obj);
      measure();
    }
    sim.set_gravity(g_to);
    const int steps = static_cast<int>(std::lround(o.phase_s / dt));
    for (int k = 0; k < steps && !(ph.slip_m > 0.05); ++k) {  // > 5 cm: dropped, no point simulating the fall
      sim.set_object_force(obj, extra_force(k * dt));
      sim.step();
      observe(sim, obj);
      measure();
    }
    sim.set_object_force(obj, Eigen::Vector3d::Zero());
    ph.held = ph.slip_m < o.slip_limit_m && ph.rotation_rad < o.rotation_limit_rad;
    lost = lost || !(ph.slip_m <= 0.05);
    R.sim_time_s += sim.time_s() - t_start;
    R.phases.push_back(ph);
  };
  auto no_force = [](double) { return Eigen::Vector3d::Zero().eval(); };
  {
    SimWorld& sim = *first.sim;
    const int obj = first.obj;
    Eigen::Vector3d g_prev = Eigen::Vector3d::Zero();
    if (o.gravity_test) {
      const char* names[6] = {"gravity +x", "gravity +y", "gravity +z", "gravity -x", "gravity -y", "gravity -z"};
      const Eigen::Vector3d dirs[6] = {Eigen::Vector3d::UnitX(),  Eigen::Vector3d::UnitY(),  Eigen::Vector3d::UnitZ(),
                                       -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()};
      for (int k = 0; k < 6 && !lost; ++k) {
        run_phase(sim, obj, names[k], g_prev, g * dirs[k], no_force);
        g_prev = g * dirs[k];
      }
    }
    if (o.shake_test && !lost) {
      const double w = 2.0 * M_PI * o.shake_hz;
      const double per_axis = o.phase_s / 3.0;
      auto shake = [&](double t) {
        const int axis = std::min(2, static_cast<int>(t / per_axis));
        Eigen::Vector3d a = Eigen::Vector3d::Zero();
        a[axis] = o.shake_accel_mps2 * std::sin(w * (t - axis * per_axis));
        return (-mass * a).eval();
      };
      run_phase(sim, obj, "shake", g_prev, g * n, shake);
    }
  }
  first.sim.reset();
  R.held = !lost && !R.phases.empty();
  for (const HoldPhase& ph : R.phases) {
    R.held = R.held && ph.held;
    R.slip_m = std::max(R.slip_m, ph.slip_m);
    R.rotation_rad = std::max(R.rotation_rad, ph.rotation_rad);
    if (!ph.held && R.reason.empty())
      R.reason = ph.name + ": slip " + std::to_string(ph.slip_m * 1e3) + " mm, rotation " + std::to_string(ph.rotation_rad * 180.0 / M_PI) +
                 " deg";
  }
  if (lost && R.reason.empty()) R.reason = "the object was dropped";

  if (o.load_test) {
    Closed again = close(false);
    if (again.sim) {
      SimWorld& sim = *again.sim;
      const int obj = again.obj;
      const double t_start = sim.time_s();
      const double W = mass * g;
      // Gravity alone first: the sag under the object's own weight is not a slip.
      const int n_sag = static_cast<int>(std::lround(0.3 / dt));
      for (int k = 1; k <= n_sag; ++k) {
        sim.set_gravity(g * n * std::min(1.0, k / (0.5 * n_sag)));
        sim.step();
        observe(sim, obj);
      }
      const Eigen::Vector3d com0 = sim.object_com(obj);
      const Eigen::Matrix3d R0 = sim.object_pose(obj).R;
      double onset_load = -1.0;
      double t = 0.0, at_cap_s = 0.0;
      for (;;) {
        const double F = std::min(o.load_max_n, W * (std::exp2(t / o.load_doubling_s) - 1.0));
        sim.set_object_force(obj, F * n);
        sim.step();
        observe(sim, obj);
        t += dt;
        const Eigen::Vector3d cnow = sim.object_com(obj);
        const Eigen::Matrix3d Rnow = sim.object_pose(obj).R;
        const bool finite = cnow.allFinite() && Rnow.allFinite();
        const double slip = finite ? (cnow - com0).norm() : std::numeric_limits<double>::infinity();
        const double rot = finite ? angle_between(R0, Rnow) : std::numeric_limits<double>::infinity();
        if (onset_load < 0 && (slip > 0.001 || rot > o.rotation_limit_rad)) onset_load = W + F;
        if (slip > o.slip_limit_m || rot > o.rotation_limit_rad) break;
        if (F >= o.load_max_n) {
          at_cap_s += dt;
          if (at_cap_s > 0.25) break;
        }
      }
      if (onset_load < 0) {
        R.payload_at_cap = true;
        onset_load = W + o.load_max_n;
      }
      R.max_payload_kg = onset_load / g;
      R.sim_time_s += sim.time_s() - t_start;
    }
  }
  R.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return R;
}

}  // namespace telegrasp
