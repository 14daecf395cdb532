#include "telegrasp/sim/grasp_planner.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "telegrasp/model/grasp_taxonomy.hpp"

namespace telegrasp {

namespace {

// Points that span an object's pieces, in O.
std::vector<Eigen::Vector3d> sample_points(const SimObject& o) {
  std::vector<Eigen::Vector3d> pts;
  for (const CollisionShape& s : o.pieces) {
    auto add = [&](const Eigen::Vector3d& p_S) { pts.push_back(s.X_LS * p_S); };
    switch (s.kind) {
      case CollisionShape::Kind::kMesh:
        for (const Eigen::Vector3d& v : s.vertices_S) add(v);
        break;
      case CollisionShape::Kind::kBox:
        for (int k = 0; k < 8; ++k)
          add(0.5 * Eigen::Vector3d(k & 1 ? s.box_size.x() : -s.box_size.x(), k & 2 ? s.box_size.y() : -s.box_size.y(),
                                    k & 4 ? s.box_size.z() : -s.box_size.z()));
        break;
      case CollisionShape::Kind::kSphere:
        for (int i = 0; i < 3; ++i)
          for (double sg : {-1.0, 1.0}) add(sg * s.radius * Eigen::Vector3d::Unit(i));
        break;
      case CollisionShape::Kind::kCylinder:
      case CollisionShape::Kind::kCapsule: {
        const double h = 0.5 * s.length + (s.kind == CollisionShape::Kind::kCapsule ? s.radius : 0.0);
        for (int k = 0; k < 16; ++k) {
          const double a = 2.0 * M_PI * k / 16;
          for (double z : {-h, h}) add(Eigen::Vector3d(s.radius * std::cos(a), s.radius * std::sin(a), z));
        }
        break;
      }
    }
  }
  return pts;
}

SimObject reframed(const SimObject& o, const Pose& X_OP) {
  SimObject out = o;
  const Pose X_PO = X_OP.inverse();
  for (CollisionShape& s : out.pieces) s.X_LS = X_PO * s.X_LS;
  return out;
}

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

}  // namespace

const char* to_string(ShapeClass c) {
  switch (c) {
    case ShapeClass::kSphere: return "sphere";
    case ShapeClass::kDisk: return "disk";
    case ShapeClass::kLong: return "long";
    case ShapeClass::kBox: return "box";
  }
  return "box";
}

ObjectShape classify_object(const SimObject& object) {
  const std::vector<Eigen::Vector3d> pts = sample_points(object);
  if (pts.size() < 2) throw ModelError("object '" + object.name + "': no geometry to classify");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p / static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  // Eigenvalues ascending: column 0 the shortest spread, 2 the longest.
  Eigen::Matrix3d R = es.eigenvectors();
  if (R.determinant() < 0) R.col(0) = -R.col(0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : pts) {
    const Eigen::Vector3d q = R.transpose() * (p - mean);
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  Eigen::Vector3d ext = hi - lo;
  // Order by extent (PCA order can differ from extent order for hollow or uneven sampling).
  std::array<int, 3> idx{0, 1, 2};
  std::sort(idx.begin(), idx.end(), [&](int i, int j) { return ext[i] < ext[j]; });
  Eigen::Matrix3d Rs;
  for (int k = 0; k < 3; ++k) Rs.col(k) = R.col(idx[static_cast<size_t>(k)]);
  if (Rs.determinant() < 0) Rs.col(0) = -Rs.col(0);
  ObjectShape out;
  const Eigen::Vector3d centre_R = 0.5 * (lo + hi);
  out.X_OP.R = Rs;  // x shortest, y middle, z longest
  out.X_OP.p = mean + R * centre_R;
  const double a = ext[idx[2]], b = ext[idx[1]], c = ext[idx[0]];
  out.extents_m = Eigen::Vector3d(a, b, c);
  if (a < 1.25 * c) out.shape_class = ShapeClass::kSphere;
  else if (c < 0.5 * b && a < 1.25 * b) out.shape_class = ShapeClass::kDisk;
  else if (a > 1.6 * b) out.shape_class = ShapeClass::kLong;
  else out.shape_class = ShapeClass::kBox;
  return out;
}

std::vector<std::string> candidate_grasps(const HandModel& m, const ObjectShape& shape) {
  std::vector<std::string> names;
  switch (shape.shape_class) {
    case ShapeClass::kSphere: names = {"power_sphere", "precision_sphere"}; break;
    case ShapeClass::kDisk: names = {"power_disk", "precision_disk"}; break;
    case ShapeClass::kLong:
      names = {shape.extents_m[1] >= 0.045 ? "large_diameter" : "small_diameter", "medium_wrap", "prismatic_2_finger", "palmar_pinch"};
      break;
    case ShapeClass::kBox: names = {"medium_wrap", "palmar_pinch", "parallel_extension"}; break;
  }
  if (shape.extents_m[1] < 0.06) names.insert(names.end(), {"tip_pinch", "palmar_pinch"});  // thin enough to pinch
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(out.begin(), out.end(), n) != out.end()) continue;
    const GraspDefinition* g = find_grasp(n);
    if (g && m.find_mode(to_string(g->mode)) >= 0) out.push_back(n);
  }
  return out;
}

// Friction cones as 4-sided pyramids while scoring (the hull of 8-sided ones costs several times more; the ranking
// is what matters here).
constexpr int kPlanningConeEdges = 4;
// Epsilons below this are round-off of a lower-dimensional (flat) wrench set, not force closure.
constexpr double kClosureEpsilon = 1e-9;

GraspPlanOptions::GraspPlanOptions() {
  validation.phase_s = 0.5;
  validation.turn_s = 0.1;
  validation.settle_max_s = 0.5;
  validation.load_test = false;
}

GraspPlan plan_grasp(const HandModel& m, const SimObject& object, const GraspPlanOptions& o) {
  if (o.candidates < 1 || o.validate < 0) throw ModelError("grasp plan options: candidates >= 1 and validate >= 0 expected");
  if (!(object.mass_kg > 0)) throw ModelError("object '" + object.name + "': grasp planning needs a mass > 0 kg");
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  GraspPlan plan;
  plan.shape = classify_object(object);
  const SimObject obj_P = reframed(object, plan.shape.X_OP);
  std::vector<std::string> grasps = o.grasps.empty() ? candidate_grasps(m, plan.shape) : o.grasps;
  for (const std::string& g : grasps) {
    const GraspDefinition* def = find_grasp(g);
    if (!def) throw ModelError("grasp plan options: unknown grasp '" + g + "'");
  }
  // Only the grasps whose mode the hand has.
  grasps.erase(
      std::remove_if(grasps.begin(), grasps.end(), [&](const std::string& g) { return m.find_mode(to_string(find_grasp(g)->mode)) < 0; }),
      grasps.end());
  if (grasps.empty()) {
    plan.reason = "no taxonomy grasp of this hand fits a " + std::string(to_string(plan.shape.shape_class));
    return plan;
  }
  // Links moved by each actuator.
  const int na = m.num_actuators();
  std::vector<std::vector<char>> moves(m.links.size(), std::vector<char>(static_cast<size_t>(na), 0));
  for (size_t l = 1; l < m.links.size(); ++l) {
    for (int cur = static_cast<int>(l); cur > 0; cur = m.links[static_cast<size_t>(cur)].parent_link) {
      const Joint& j = m.joints[static_cast<size_t>(m.links[static_cast<size_t>(cur)].parent_joint)];
      if (j.movable() && m.couplings[static_cast<size_t>(j.q_index)].actuator >= 0)
        moves[l][static_cast<size_t>(m.couplings[static_cast<size_t>(j.q_index)].actuator)] = 1;
    }
  }
  const std::vector<int> finger = finger_of_links(m);

  // Placements.
  struct Sample {
    size_t grasp;
    double off, shift, turn;
  };
  std::vector<HoldCase> bases;
  for (const std::string& g : grasps) bases.push_back(make_hold_case(m, g, obj_P));
  std::vector<Sample> all;
  for (size_t g = 0; g < grasps.size(); ++g)
    for (double off : {0.0, 0.005, 0.01, 0.015, 0.02})
      for (double shift : {0.0, 0.01, -0.01})
        for (double turn : {0.0, M_PI / 6, M_PI / 3, M_PI / 2}) all.push_back({g, off, shift, turn});
  std::mt19937 rng(o.seed);
  std::shuffle(all.begin(), all.end(), rng);
  // Keep every grasp's unperturbed placement, then fill up to the budget.
  std::stable_partition(all.begin(), all.end(), [](const Sample& s) { return s.off == 0.0 && s.shift == 0.0 && s.turn == 0.0; });
  if (static_cast<int>(all.size()) > o.candidates) all.resize(static_cast<size_t>(o.candidates));

  SimOptions so;
  so.gravity_W.setZero();
  SimWorld sim(m, so);
  const int id = sim.add_object(obj_P, bases[0].X_HO);
  const std::vector<Eigen::Vector3d> pts = sample_points(obj_P);
  for (const Sample& s : all) {
    const HoldCase& base = bases[s.grasp];
    GraspCandidate cand;
    cand.grasp = grasps[s.grasp];
    cand.hold = base;
    cand.unperturbed = s.off == 0.0 && s.shift == 0.0 && s.turn == 0.0;
    const Eigen::Vector3d n = base.approach_H;
    cand.hold.X_HO.p += s.off * n + s.shift * base.X_HO.R.col(2);
    cand.hold.X_HO.R = about(n, s.turn) * base.X_HO.R;
    cand.X_OH = plan.shape.X_OP * cand.hold.X_HO.inverse();
    sim.reset_hand(base.a_open);
    sim.set_object_pose(id, cand.hold.X_HO);
    if (sim.object_touches_hand(id)) {
      plan.ranked.push_back(std::move(cand));  // epsilon 0: the open hand already hits the object
      continue;
    }
    // Kinematic closing.
    Eigen::VectorXd a = base.a_open;
    const Eigen::VectorXd d = base.a_close - base.a_open;
    std::vector<char> frozen(static_cast<size_t>(na), 0);
    for (int i = 0; i < na; ++i) frozen[static_cast<size_t>(i)] = std::abs(d[i]) < 1e-12;
    constexpr int kSteps = 20;  // 5 % of the travel per step; a finger stops at its first touching step
    for (int step = 1; step <= kSteps; ++step) {
      bool any = false;
      Eigen::VectorXd next = a;
      for (int i = 0; i < na; ++i)
        if (!frozen[static_cast<size_t>(i)]) next[i] = base.a_open[i] + d[i] * step / static_cast<double>(kSteps), any = true;
      if (!any) break;
      sim.reset_hand(next);
      const std::vector<SimContact>& cs = sim.detect_contacts();
      a = next;
      for (const SimContact& c : cs)
        if (c.object == id && c.link >= 0)
          for (int i = 0; i < na; ++i)
            if (moves[static_cast<size_t>(c.link)][static_cast<size_t>(i)]) frozen[static_cast<size_t>(i)] = 1;
    }
    sim.reset_hand(a);
    std::vector<GraspContact> gc;
    std::vector<char> groups(static_cast<size_t>(m.num_fingertips() + 1), 0);
    for (const SimContact& c : sim.detect_contacts()) {
      if (c.object != id || c.link < 0) continue;
      // Points within 5 mm of one already taken (a face contact's manifold corners) add little to the
      // wrench space and much to the hull's cost.
      bool near = false;
      for (const GraspContact& g : gc) near = near || ((g.p - c.p_W).norm() < 0.005 && g.n.dot(c.n_W) > 0.95);
      if (near) continue;
      gc.push_back({c.p_W, c.n_W});
      const int f = finger[static_cast<size_t>(c.link)];
      groups[static_cast<size_t>(f >= 0 ? f : m.num_fingertips())] = 1;
    }
    cand.a_contact = a;
    cand.contacts = static_cast<int>(gc.size());
    for (char g : groups) cand.touching_groups += g;
    const Eigen::Vector3d com = sim.object_com(id);
    double rho = 0.0;
    for (const Eigen::Vector3d& p : pts) rho = std::max(rho, (cand.hold.X_HO * p - com).norm());
    const double mu = object.friction >= 0 ? object.friction : so.friction;
    cand.epsilon = cand.touching_groups >= 2 ? ferrari_canny_epsilon(gc, com, rho, mu, kPlanningConeEdges) : 0.0;
    if (cand.epsilon < kClosureEpsilon) cand.epsilon = 0.0;  // qhull round-off on a flat wrench set is no closure
    plan.ranked.push_back(std::move(cand));
  }
  std::stable_sort(plan.ranked.begin(), plan.ranked.end(),
                   [](const GraspCandidate& x, const GraspCandidate& y) { return x.epsilon > y.epsilon; });
  const auto t1 = clock::now();
  plan.scoring_wall_s = std::chrono::duration<double>(t1 - t0).count();

  // Validation order: the best candidate of each grasp first (the metric alone does not tell a wrap
  // from a pinch that slips), then the rest by epsilon; candidates without force closure are skipped.
  std::vector<size_t> order;
  std::vector<std::string> seen;
  for (size_t k = 0; k < plan.ranked.size(); ++k)
    if (plan.ranked[k].epsilon > 0 && std::find(seen.begin(), seen.end(), plan.ranked[k].grasp) == seen.end()) {
      seen.push_back(plan.ranked[k].grasp);
      order.push_back(k);
    }
  // Then each grasp's unperturbed placement (the hold case's own) if its closing touched with two or
  // more of fingers/palm, even at epsilon 0: the kinematic closing (each finger frozen at its first
  // touch) can miss a closure the dynamic closing finds. Then the rest by epsilon.
  for (size_t k = 0; k < plan.ranked.size(); ++k)
    if (plan.ranked[k].unperturbed && plan.ranked[k].touching_groups >= 2 && std::find(order.begin(), order.end(), k) == order.end())
      order.push_back(k);
  for (size_t k = 0; k < plan.ranked.size(); ++k)
    if (plan.ranked[k].epsilon > 0 && std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
  if (static_cast<int>(order.size()) > o.validate) order.resize(static_cast<size_t>(o.validate));
  std::stable_sort(order.begin(), order.end());  // report in ranked order
  int best_held = -1;
  for (size_t k : order) {
    plan.validated.push_back(evaluate_hold(m, plan.ranked[k].hold, o.validation));
    plan.validated_index.push_back(static_cast<int>(k));
    if (best_held < 0 && plan.validated.back().held) best_held = static_cast<int>(plan.validated.size()) - 1;
  }
  plan.validation_wall_s = std::chrono::duration<double>(clock::now() - t1).count();
  if (best_held >= 0) {
    plan.found = true;
    plan.best = plan.ranked[static_cast<size_t>(plan.validated_index[static_cast<size_t>(best_held)])];
    plan.best_report = plan.validated[static_cast<size_t>(best_held)];
  } else {
    // Nothing held: the first validated candidate with its own report, else the best by epsilon.
    if (!plan.validated.empty()) {
      plan.best = plan.ranked[static_cast<size_t>(plan.validated_index.front())];
      plan.best_report = plan.validated.front();
      plan.reason = "none of the " + std::to_string(plan.validated.size()) + " validated candidates held";
    } else {
      plan.best = plan.ranked.front();
      plan.reason = o.validate == 0 ? "no candidate validated (validate = 0)" : "no candidate reaches force closure (epsilon 0)";
    }
  }
  return plan;
}

}  // namespace telegrasp
