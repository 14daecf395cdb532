#include "telegrasp/sim/sim_world.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "bullet_shapes.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

namespace {

constexpr double kStopImpulse = 100.0;  // N·s (N·m·s): a joint stop's impulse bound per step (Bullet's default; a hard stop)

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion bt_quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
btTransform bt_pose(const Pose& X) { return btTransform(bt_quat(X.R), bt(X.p)); }
Pose from_bt(const btTransform& T) {
  Pose X;
  const btQuaternion q = T.getRotation();
  X.R = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  X.p = eig(T.getOrigin());
  return X;
}

}  // namespace

namespace {
SimObject one_piece(const std::string& name, const CollisionShape& piece, double mass_kg) {
  SimObject o;
  o.name = name;
  o.mass_kg = mass_kg;
  o.pieces.push_back(piece);
  return o;
}
}  // namespace

SimObject make_sphere(const std::string& name, double radius_m, double mass_kg) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kSphere;
  s.radius = radius_m;
  return one_piece(name, s, mass_kg);
}
SimObject make_box(const std::string& name, const Eigen::Vector3d& size_m, double mass_kg) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kBox;
  s.box_size = size_m;
  return one_piece(name, s, mass_kg);
}
SimObject make_cylinder(const std::string& name, double radius_m, double length_m, double mass_kg) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kCylinder;
  s.radius = radius_m;
  s.length = length_m;
  return one_piece(name, s, mass_kg);
}

// ----------------------------------------------------------------------------------------------------

struct SimWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> hand;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // owns every shape (children included)
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<btMultiBodyJointMotor*> motors;  // per q index (null for none)
  std::vector<int> q_mb_link;                  // q index → multibody link index
  std::vector<Eigen::Vector3d> com_L;          // per hand link: centre of mass in the link frame
  Eigen::VectorXd torque_limit, q_target, a_cmd;
  double t = 0.0;

  struct Object {
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<btDefaultMotionState> motion;
    btCompoundShape* shape = nullptr;
    btTransform X_OP;  // principal (body) frame in the object frame
    Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
    double mass = 0.0;
    bool alive = false;
  };
  std::vector<Object> objects;
  std::vector<SimContact> contacts;
  Object& live(int id) {
    if (id < 0 || id >= static_cast<int>(objects.size()) || !objects[static_cast<size_t>(id)].alive)
      throw ModelError("sim: no object with id " + std::to_string(id));
    return objects[static_cast<size_t>(id)];
  }

  // Under-actuation per actuator: its joints in chain order, the stage (how many are blocked) and,
  // per blocked joint, the target it had when it blocked.
  struct Chain {
    std::vector<int> q;  // q indices, root first
    int stage = 0;
    std::vector<double> blocked_at;  // where joint k stopped
    double a_star = 0.0;             // free-motion actuator value of joint 0's block
    double dir = 1.0;                // +1/−1: the way the chain's joints flex as the actuator closes
    int stalled = 0;                 // consecutive steps the stage joint has lagged while stalled
  };
  std::vector<Chain> chains;  // per actuator (empty q: not under-actuated)

  // Non-back-drivable drives (the Robotiq's worm gear): per q index of an under-actuated chain, the
  // joint's limit constraint, whose opening-side bound becomes a ratchet at the joint's position once
  // the joint has stalled against a load; the ratchet follows further closing and is released when
  // the command opens the joint.
  struct Ratchet {
    btMultiBodyJointLimitConstraint* limit = nullptr;
    double lower = 0.0, upper = 0.0;  // the joint's own limits
    double dir = 1.0;
    int stalled = 0;
    bool engaged = false;
  };
  std::vector<Ratchet> ratchets;                         // per q index (limit null: not ratcheted)
  std::vector<btMultiBodyJointLimitConstraint*> limits;  // per q index (null: unlimited joint)
  std::vector<LinkInertia> inertia;                      // per hand link, as built
};

// The hand–object (and object–object) contact points of the dispatcher's manifolds, nearer than 0.5 mm;
// normal forces from the last solve (impulse / dt), or 0 when dt is 0 (detection without a step).
void SimWorld::collect_contacts(double dt) {
  Impl& I = *impl_;
  I.contacts.clear();
  const int nm = I.dispatcher.getNumManifolds();
  for (int k = 0; k < nm; ++k) {
    const btPersistentManifold* pm = I.dispatcher.getManifoldByIndexInternal(k);
    const btCollisionObject* A = pm->getBody0();
    const btCollisionObject* B = pm->getBody1();
    auto link_of = [](const btCollisionObject* o) {
      const auto* lc = btMultiBodyLinkCollider::upcast(o);
      return lc ? lc->m_link + 1 : -1;
    };
    auto object_of = [](const btCollisionObject* o) { return btRigidBody::upcast(o) ? o->getUserIndex() : -1; };
    const int la = link_of(A), lb = link_of(B), oa = object_of(A), ob = object_of(B);
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const btManifoldPoint& p = pm->getContactPoint(c);
      if (p.getDistance() > 0.0005) continue;
      SimContact sc;
      if (la >= 0 && ob >= 0) {
        sc.link = la, sc.object = ob, sc.p_W = eig(p.getPositionWorldOnB()), sc.n_W = -eig(p.m_normalWorldOnB);
      } else if (lb >= 0 && oa >= 0) {
        sc.link = lb, sc.object = oa, sc.p_W = eig(p.getPositionWorldOnA()), sc.n_W = eig(p.m_normalWorldOnB);
      } else {
        sc.link = -1, sc.object = oa >= 0 ? oa : ob, sc.p_W = eig(p.getPositionWorldOnB()), sc.n_W = eig(p.m_normalWorldOnB);
      }
      sc.normal_force_n = dt > 0 ? p.getAppliedImpulse() / dt : 0.0;
      I.contacts.push_back(sc);
    }
  }
}

SimWorld::SimWorld(HandModelPtr model_ptr, const SimOptions& options)
    : model_(std::move(model_ptr)), options_(options), impl_(std::make_unique<Impl>()) {
  const HandModel& model = *model_;
  Impl& I = *impl_;
  if (!(options.time_step_s > 0 && options.time_step_s <= 0.01))
    throw ModelError("sim options: time_step_s: expected in (0, 0.01] s, got " + std::to_string(options.time_step_s));
  if (options.solver_iterations < 1) throw ModelError("sim options: solver_iterations: expected >= 1");
  I.world = std::make_unique<btMultiBodyDynamicsWorld>(&I.dispatcher, &I.broadphase, &I.solver, &I.config);
  I.world->setGravity(bt(options.gravity_W));
  btContactSolverInfo& info = I.world->getSolverInfo();
  info.m_numIterations = options.solver_iterations;
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = -0.0002;
  info.m_erp2 = 0.2;

  const HandModel& m = model;
  const int nl = static_cast<int>(m.links.size());
  // Mass properties per link from its collision shapes (shared with the feedback's gravity term).
  I.inertia = collision_volume_inertia(m, options.link_density, 0.005);
  const std::vector<LinkInertia>& inertia = I.inertia;
  std::vector<double> mass(static_cast<size_t>(nl), 0.0);
  I.com_L.assign(static_cast<size_t>(nl), Eigen::Vector3d::Zero());
  for (int l = 0; l < nl; ++l) {
    mass[static_cast<size_t>(l)] = inertia[static_cast<size_t>(l)].mass_kg;
    I.com_L[static_cast<size_t>(l)] = inertia[static_cast<size_t>(l)].com_L;
  }
  // Compound collider per link, in the link's centre-of-mass frame (axes of the link frame).
  std::vector<btCompoundShape*> compound(static_cast<size_t>(nl), nullptr);
  for (const CollisionShape& s : m.collision) {
    const size_t l = static_cast<size_t>(s.link);
    if (!compound[l]) {
      auto c = std::make_unique<btCompoundShape>();
      compound[l] = c.get();
      I.shapes.push_back(std::move(c));
    }
    auto child = make_bt_shape(s, m.links[l].name);
    Pose X = s.X_LS;
    X.p -= I.com_L[l];
    compound[l]->addChildShape(bt_pose(X), child.get());
    I.shapes.push_back(std::move(child));
  }
  auto inertia_of = [&](int l) {
    btVector3 in(1e-6, 1e-6, 1e-6);
    if (compound[static_cast<size_t>(l)]) compound[static_cast<size_t>(l)]->calculateLocalInertia(mass[static_cast<size_t>(l)], in);
    return in;
  };
  I.hand = std::make_unique<btMultiBody>(nl - 1, 0.0, btVector3(0, 0, 0), true, false);
  I.hand->setBaseWorldTransform(bt_pose(options.X_WB * Pose{Eigen::Matrix3d::Identity(), I.com_L[0]}));
  I.q_mb_link.assign(static_cast<size_t>(m.num_q()), -1);
  for (int l = 1; l < nl; ++l) {
    const Joint& j = m.joints[static_cast<size_t>(m.links[static_cast<size_t>(l)].parent_joint)];
    const int parent = j.parent_link;
    if (parent >= l)
      throw ModelError(m.urdf_path.string() + ": links are not in topological order (link '" + m.links[static_cast<size_t>(l)].name + "')");
    const int i = l - 1;
    const btQuaternion rot = bt_quat(j.X_PJ.R.transpose());
    const btVector3 parent_com_to_pivot = bt(j.X_PJ.p - I.com_L[static_cast<size_t>(parent)]);
    const btVector3 pivot_to_com = bt(I.com_L[static_cast<size_t>(l)]);
    switch (j.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        I.hand->setupRevolute(i, mass[static_cast<size_t>(l)], inertia_of(l), parent - 1, rot, bt(j.axis_J), parent_com_to_pivot,
                              pivot_to_com, true);
        break;
      case JointType::kPrismatic:
        I.hand->setupPrismatic(i, mass[static_cast<size_t>(l)], inertia_of(l), parent - 1, rot, bt(j.axis_J), parent_com_to_pivot,
                               pivot_to_com, true);
        break;
      case JointType::kFixed:
        I.hand->setupFixed(i, mass[static_cast<size_t>(l)], inertia_of(l), parent - 1, rot, parent_com_to_pivot, pivot_to_com);
        break;
    }
    if (j.movable()) I.q_mb_link[static_cast<size_t>(j.q_index)] = i;
  }
  I.hand->finalizeMultiDof();
  I.hand->setHasSelfCollision(false);  // the supervisor keeps fingers apart; finger-finger contact is not simulated
  I.hand->setLinearDamping(0.0);
  I.hand->setAngularDamping(0.0);
  I.hand->setUseGyroTerm(false);
  I.world->addMultiBody(I.hand.get());
  // Colliders.
  auto add_collider = [&](int l) {
    if (!compound[static_cast<size_t>(l)]) return;
    auto c = std::make_unique<btMultiBodyLinkCollider>(I.hand.get(), l - 1);
    c->setCollisionShape(compound[static_cast<size_t>(l)]);
    c->setFriction(options.friction);
    c->setRestitution(options.restitution);
    if (options.friction_anchors) c->setCollisionFlags(c->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    I.world->addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (l == 0) I.hand->setBaseCollider(c.get());
    else I.hand->getLink(l - 1).m_collider = c.get();
    I.colliders.push_back(std::move(c));
  };
  for (int l = 0; l < nl; ++l) add_collider(l);

  // Torque limits: a finger's force limit at the end of each phalanx — the joint's torque limit is the
  // fingertip's max_force_n times the length of the phalanx it turns (to the next joint of the chain,
  // the last one to the fingertip pad). A contact near the joint can press harder, as on the real
  // fingers, but no phalanx exerts more than the finger's rated force at its end.
  const int nq = m.num_q();
  I.torque_limit = Eigen::VectorXd::Constant(nq, 0.0);
  KinematicsData d(m);
  update_kinematics(m, m.home_actuators(), d);
  for (int f = 0; f < m.num_fingertips(); ++f) {
    const Fingertip& tip = m.fingertips[static_cast<size_t>(f)];
    if (!(tip.max_force > 0)) continue;
    for (size_t k = 0; k < tip.chain_joints.size(); ++k) {
      const Joint& j = m.joints[static_cast<size_t>(tip.chain_joints[k])];
      const Eigen::Vector3d end = k + 1 < tip.chain_joints.size()
                                      ? d.X_BL[static_cast<size_t>(m.joints[static_cast<size_t>(tip.chain_joints[k + 1])].child_link)].p
                                      : d.p_BF[static_cast<size_t>(f)];
      const double lever = j.type == JointType::kPrismatic ? 1.0 : (end - d.X_BL[static_cast<size_t>(j.child_link)].p).norm();
      I.torque_limit[j.q_index] = std::max(I.torque_limit[j.q_index], tip.max_force * std::max(lever, 0.01));
    }
  }
  for (int qi = 0; qi < nq; ++qi) {
    const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])];
    if (I.torque_limit[qi] <= 0) I.torque_limit[qi] = j.max_effort > 0 ? j.max_effort : 1.0;
    I.torque_limit[qi] *= options.torque_scale;
  }
  // Motors and limits.
  I.motors.assign(static_cast<size_t>(nq), nullptr);
  I.limits.assign(static_cast<size_t>(nq), nullptr);
  std::vector<btMultiBodyJointLimitConstraint*>& limits = I.limits;
  for (int qi = 0; qi < nq; ++qi) {
    const int link = I.q_mb_link[static_cast<size_t>(qi)];
    const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])];
    auto motor = std::make_unique<btMultiBodyJointMotor>(I.hand.get(), link, 0.0, I.torque_limit[qi] * options.time_step_s);
    I.motors[static_cast<size_t>(qi)] = motor.get();
    I.world->addMultiBodyConstraint(motor.get());
    I.constraints.push_back(std::move(motor));
    if (std::isfinite(j.lower) && std::isfinite(j.upper)) {
      auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(I.hand.get(), link, j.lower, j.upper);
      limits[static_cast<size_t>(qi)] = lim.get();
      I.world->addMultiBodyConstraint(lim.get());
      I.constraints.push_back(std::move(lim));
    }
  }
  // Under-actuated chains.
  I.chains.resize(m.actuators.size());
  for (size_t a = 0; a < m.actuators.size(); ++a) {
    if (!m.actuators[a].underactuated) continue;
    for (int qi = 0; qi < nq; ++qi)
      if (m.couplings[static_cast<size_t>(qi)].actuator == static_cast<int>(a)) I.chains[a].q.push_back(qi);
    const size_t n = I.chains[a].q.size();
    I.chains[a].blocked_at.assign(n, 0.0);
    if (n > 0) {
      const Coupling& c = m.couplings[static_cast<size_t>(I.chains[a].q[0])];
      I.chains[a].dir = c.q_knots.back() >= c.q_knots.front() ? 1.0 : -1.0;
    }
  }
  I.ratchets.resize(static_cast<size_t>(nq));
  for (const Impl::Chain& ch : I.chains)
    for (int qi : ch.q) {
      Impl::Ratchet& r = I.ratchets[static_cast<size_t>(qi)];
      const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])];
      const Coupling& c = m.couplings[static_cast<size_t>(qi)];
      r.limit = limits[static_cast<size_t>(qi)];
      r.lower = j.lower, r.upper = j.upper;
      r.dir = c.q_knots.back() >= c.q_knots.front() ? 1.0 : -1.0;
    }
  I.q_target = Eigen::VectorXd::Zero(nq);
  reset_hand(m.home_actuators());
}

SimWorld::~SimWorld() {
  Impl& I = *impl_;
  for (auto& o : I.objects)
    if (o.alive) I.world->removeRigidBody(o.body.get());
  for (auto& c : I.constraints) I.world->removeMultiBodyConstraint(c.get());
  for (auto& c : I.colliders) I.world->removeCollisionObject(c.get());
  I.world->removeMultiBody(I.hand.get());
}

int SimWorld::add_object(const SimObject& object, const Pose& X_WO) {
  Impl& I = *impl_;
  const std::string where = "object '" + object.name + "'";
  if (object.pieces.empty()) throw ModelError(where + ": no collision pieces");
  // Bullet here is single precision: masses outside [1e-4, 1e4] kg lose meaning (1e-300 becomes a
  // static 0); 0 is a static object.
  if (!(object.mass_kg == 0.0 || (object.mass_kg >= 1e-4 && object.mass_kg <= 1e4)))
    throw ModelError(where + ": mass_kg: expected 0 (static) or 1e-4 .. 1e4 kg, got " + std::to_string(object.mass_kg));
  if (!X_WO.p.allFinite() || !X_WO.R.allFinite()) throw ModelError(where + ": pose is not finite");
  // Sizes: finite, > 0 and at most 10 m (a hand-held object, a table); piece poses finite.
  auto size_ok = [](double v) { return v > 0.0 && v <= 10.0; };
  for (size_t k = 0; k < object.pieces.size(); ++k) {
    const CollisionShape& s = object.pieces[k];
    const std::string piece = where + ": piece " + std::to_string(k);
    if (!s.X_LS.p.allFinite() || !s.X_LS.R.allFinite() || s.X_LS.p.norm() > 10.0)
      throw ModelError(piece + ": pose is not finite (or beyond 10 m)");
    switch (s.kind) {
      case CollisionShape::Kind::kBox:
        if (!size_ok(s.box_size.x()) || !size_ok(s.box_size.y()) || !size_ok(s.box_size.z()))
          throw ModelError(piece + ": box size: expected three edges in (0, 10] m");
        break;
      case CollisionShape::Kind::kSphere:
        if (!size_ok(s.radius)) throw ModelError(piece + ": sphere radius: expected (0, 10] m");
        break;
      case CollisionShape::Kind::kCylinder:
      case CollisionShape::Kind::kCapsule:
        if (!size_ok(s.radius) || !size_ok(s.length)) throw ModelError(piece + ": radius and length: expected (0, 10] m");
        break;
      case CollisionShape::Kind::kMesh:
        for (const Eigen::Vector3d& v : s.vertices_S)
          if (!v.allFinite() || v.norm() > 10.0) throw ModelError(piece + ": a vertex is not finite (or beyond 10 m)");
        break;
    }
  }
  auto compound = std::make_unique<btCompoundShape>();
  std::vector<btScalar> masses;
  double volume = 0.0;
  for (const CollisionShape& s : object.pieces) volume += shape_volume(s);
  for (const CollisionShape& s : object.pieces) {
    if (!s.X_LS.p.allFinite()) throw ModelError(where + ": a piece pose is not finite");
    auto child = make_bt_shape(s, where);
    compound->addChildShape(bt_pose(s.X_LS), child.get());
    masses.push_back(static_cast<btScalar>(volume > 0 ? std::max(object.mass_kg, 1e-3) * shape_volume(s) / volume : 1e-3));
    I.shapes.push_back(std::move(child));
  }
  Impl::Object o;
  btVector3 inertia(0, 0, 0);
  o.X_OP.setIdentity();
  if (object.mass_kg > 0) {
    compound->calculatePrincipalAxisTransform(masses.data(), o.X_OP, inertia);
    // Re-pose the pieces in the principal frame P.
    const btTransform X_PO = o.X_OP.inverse();
    for (int k = 0; k < compound->getNumChildShapes(); ++k) compound->updateChildTransform(k, X_PO * compound->getChildTransform(k), false);
    compound->recalculateLocalAabb();
    const double scale = object.mass_kg / std::accumulate(masses.begin(), masses.end(), 0.0);
    inertia *= static_cast<btScalar>(scale);
  }
  o.mass = object.mass_kg;
  o.shape = compound.get();
  o.motion = std::make_unique<btDefaultMotionState>(bt_pose(X_WO) * o.X_OP);
  btRigidBody::btRigidBodyConstructionInfo ci(object.mass_kg, o.motion.get(), compound.get(), inertia);
  ci.m_friction = object.friction >= 0 ? object.friction : options_.friction;
  ci.m_restitution = options_.restitution;
  o.body = std::make_unique<btRigidBody>(ci);
  o.body->setActivationState(DISABLE_DEACTIVATION);
  if (options_.friction_anchors) o.body->setCollisionFlags(o.body->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  o.body->setUserIndex(static_cast<int>(I.objects.size()));
  I.world->addRigidBody(o.body.get());
  o.alive = true;
  I.shapes.push_back(std::move(compound));
  I.objects.push_back(std::move(o));
  return static_cast<int>(I.objects.size()) - 1;
}

int SimWorld::add_table(double z_top_m) {
  SimObject table = make_box("table", Eigen::Vector3d(1.0, 1.0, 0.05), 0.0);
  Pose X;
  X.p = Eigen::Vector3d(0, 0, z_top_m - 0.025);
  return add_object(table, X);
}

void SimWorld::remove_object(int id) {
  auto& o = impl_->live(id);
  impl_->world->removeRigidBody(o.body.get());
  o.alive = false;
}

Pose SimWorld::object_pose(int id) const {
  const auto& o = impl_->live(id);
  return from_bt(o.body->getWorldTransform() * o.X_OP.inverse());
}

Eigen::Vector3d SimWorld::object_com(int id) const { return eig(impl_->live(id).body->getCenterOfMassPosition()); }

Eigen::Vector3d SimWorld::object_velocity(int id) const { return eig(impl_->live(id).body->getLinearVelocity()); }

void SimWorld::set_object_pose(int id, const Pose& X_WO) {
  auto& o = impl_->live(id);
  const btTransform T = bt_pose(X_WO) * o.X_OP;
  o.body->setWorldTransform(T);
  o.motion->setWorldTransform(T);
  o.body->setLinearVelocity(btVector3(0, 0, 0));
  o.body->setAngularVelocity(btVector3(0, 0, 0));
}

void SimWorld::set_object_force(int id, const Eigen::Vector3d& f_W) {
  impl_->live(id).force_W = f_W.allFinite() ? f_W : Eigen::Vector3d::Zero();
}

void SimWorld::set_object_guide(int id, bool x, bool y, bool z, bool rotate) {
  auto& o = impl_->live(id);
  o.body->setLinearFactor(btVector3(x ? 1 : 0, y ? 1 : 0, z ? 1 : 0));
  o.body->setAngularFactor(rotate ? 1.0 : 0.0);
}

double SimWorld::object_mass(int id) const { return impl_->live(id).mass; }

void SimWorld::set_object_mass(int id, double mass_kg) {
  auto& o = impl_->live(id);
  if (!(mass_kg >= 1e-4 && mass_kg <= 1e4) || o.mass <= 0)
    throw ModelError("sim: set_object_mass: expected a dynamic object and a mass in 1e-4 .. 1e4 kg");
  const btVector3 inv = o.body->getInvInertiaDiagLocal();
  btVector3 inertia(inv.x() > 0 ? 1 / inv.x() : 0, inv.y() > 0 ? 1 / inv.y() : 0, inv.z() > 0 ? 1 / inv.z() : 0);
  inertia *= static_cast<btScalar>(mass_kg / o.mass);
  o.body->setMassProps(mass_kg, inertia);
  o.body->setGravity(impl_->world->getGravity());
  o.mass = mass_kg;
}

void SimWorld::set_gravity(const Eigen::Vector3d& g_W) {
  impl_->world->setGravity(bt(g_W));
  for (auto& o : impl_->objects)
    if (o.alive && o.mass > 0) o.body->setGravity(bt(g_W));
}

void SimWorld::reset_hand(const Eigen::Ref<const Eigen::VectorXd>& a_in) {
  Impl& I = *impl_;
  const HandModel& m = *model_;
  Eigen::VectorXd a = m.home_actuators();
  for (int i = 0; i < a.size() && i < a_in.size(); ++i)
    if (std::isfinite(a_in[i]))
      a[i] = std::clamp(a_in[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  KinematicsData d(m);
  actuators_to_joints(m, a, d);
  for (int qi = 0; qi < m.num_q(); ++qi) {
    const int link = I.q_mb_link[static_cast<size_t>(qi)];
    I.hand->setJointPos(link, d.q[qi]);
    I.hand->setJointVel(link, 0.0);
    I.q_target[qi] = d.q[qi];
  }
  for (auto& c : I.chains) c.stage = c.stalled = 0;
  for (auto& r : I.ratchets) {
    if (!r.limit) continue;
    if (r.engaged) I.world->addMultiBodyConstraint(I.motors[static_cast<size_t>(&r - I.ratchets.data())]);
    r.engaged = false, r.stalled = 0;
    r.limit->setMaxAppliedImpulse(kStopImpulse);
    r.limit->setLowerBound(r.lower);
    r.limit->setUpperBound(r.upper);
  }
  I.a_cmd = a;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  I.hand->forwardKinematics(scratch_q, scratch_m);
  I.hand->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  command(a);
}

// Joint targets from the actuator command: the couplings, then for each under-actuated chain the
// travel of blocked joints handed on. Chain stage s: joints 0..s−1 are blocked (joint k at b_k). Let
// a* be the actuator value at which free motion puts joint 0 where it blocked. Once joint 0 is
// blocked, every later joint takes its free-motion value at a* plus only the closing part of its own
// free travel since (the Robotiq's distal joint stops counter-rotating). A blocked joint keeps
// pressing towards its target (its motor force-limited), and hands on what its target is ahead of
// where it stopped: joint s gets that carry. Joints beyond s get none. A blocked joint whose target
// falls back behind where it stopped is released (the actuator opened).
void SimWorld::command(const Eigen::Ref<const Eigen::VectorXd>& a_in) {
  Impl& I = *impl_;
  const HandModel& m = *model_;
  if (a_in.size() != m.num_actuators()) return;
  for (int i = 0; i < a_in.size(); ++i)
    if (std::isfinite(a_in[i]))
      I.a_cmd[i] = std::clamp(a_in[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  for (int qi = 0; qi < m.num_q(); ++qi) {
    const Coupling& c = m.couplings[static_cast<size_t>(qi)];
    const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])];
    I.q_target[qi] = evaluate_coupling(c, j, c.actuator >= 0 ? I.a_cmd[c.actuator] : 0.0, nullptr);
  }
  for (size_t ai = 0; ai < I.chains.size(); ++ai) {
    Impl::Chain& ch = I.chains[ai];
    if (ch.q.empty() || ch.stage == 0) continue;
    const double dir = ch.dir;
    auto free_at = [&](int qi, double av) {
      const Coupling& c = m.couplings[static_cast<size_t>(qi)];
      return evaluate_coupling(c, m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])], av, nullptr);
    };
    double carry = 0.0;
    for (int k = 0; k < static_cast<int>(ch.q.size()); ++k) {
      const int qi = ch.q[static_cast<size_t>(k)];
      const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])];
      double base = I.q_target[qi];  // free motion at a
      if (k > 0) {
        const double at = free_at(qi, ch.a_star);
        base = at + dir * std::max(0.0, dir * (base - at));
      }
      if (k < ch.stage) {
        const double u = base + carry;
        const double ahead = dir * (u - ch.blocked_at[static_cast<size_t>(k)]);
        if (ahead < 0.0) {  // the actuator opened: this joint and those after it are free again
          ch.stage = k;
          I.q_target[qi] = std::clamp(u, j.lower, j.upper);
          carry = 0.0;
          continue;
        }
        carry = dir * ahead;
        I.q_target[qi] = std::clamp(u, j.lower, j.upper);
      } else if (k == ch.stage) {
        I.q_target[qi] = std::clamp(base + carry, j.lower, j.upper);
        carry = 0.0;
      } else {
        I.q_target[qi] = std::clamp(base, j.lower, j.upper);
      }
    }
  }
  for (int qi = 0; qi < m.num_q(); ++qi) {
    I.motors[static_cast<size_t>(qi)]->setPositionTarget(I.q_target[qi], options_.motor_gain);
    I.motors[static_cast<size_t>(qi)]->setVelocityTarget(0.0, 1.0);
  }
}

void SimWorld::step(int steps) {
  Impl& I = *impl_;
  const HandModel& m = *model_;
  const double dt = options_.time_step_s;
  for (int s = 0; s < steps; ++s) {
    for (auto& o : I.objects)
      if (o.alive && o.mass > 0 && !o.force_W.isZero()) o.body->applyCentralForce(bt(o.force_W));
    // A ratcheted joint presses with its motor's full torque (a saturated motor is a constant torque;
    // applying it directly saves the motor's constraint row).
    for (size_t qi = 0; qi < I.ratchets.size(); ++qi)
      if (I.ratchets[qi].engaged)
        I.hand->addJointTorque(I.q_mb_link[qi], I.ratchets[qi].dir * I.torque_limit[static_cast<Eigen::Index>(qi)]);
    I.world->stepSimulation(dt, 0, dt);
    I.t += dt;
    // Under-actuation: a joint that lags its target while stalled is blocked; the next joint takes over.
    bool changed = false;
    for (size_t ai = 0; ai < I.chains.size(); ++ai) {
      Impl::Chain& ch = I.chains[ai];
      if (ch.q.empty() || ch.stage >= static_cast<int>(ch.q.size()) - 1) continue;
      const int qi = ch.q[static_cast<size_t>(ch.stage)];
      const int link = I.q_mb_link[static_cast<size_t>(qi)];
      const double q = I.hand->getJointPos(link), qd = I.hand->getJointVel(link);
      const double target = I.q_target[qi];
      const double lag = (target - q) * ch.dir;
      if (lag > options_.block_error_rad && std::abs(qd) < 0.2) ++ch.stalled;
      else ch.stalled = 0;
      if (ch.stalled * dt < 0.02) continue;  // stalled for 20 ms: blocked (not merely accelerating)
      ch.stalled = 0;
      const size_t k = static_cast<size_t>(ch.stage);
      ch.blocked_at[k] = q;
      if (k == 0) {
        // a*: where free motion puts joint 0 at q (the couplings are monotone; a flat stretch keeps a).
        const Coupling& c = m.couplings[static_cast<size_t>(qi)];
        ch.a_star = I.a_cmd[static_cast<Eigen::Index>(ai)];
        for (size_t n = 1; n < c.a_knots.size(); ++n) {
          const double q0 = c.q_knots[n - 1], q1 = c.q_knots[n];
          if ((q - q0) * (q - q1) <= 0.0 && q1 != q0) {
            ch.a_star = c.a_knots[n - 1] + (q - q0) / (q1 - q0) * (c.a_knots[n] - c.a_knots[n - 1]);
            break;
          }
        }
      }
      ++ch.stage;
      changed = true;
    }
    if (changed) command(I.a_cmd);
    // Ratchets: a joint that has lagged its target while stalled for 20 ms cannot be pushed back open
    // (by more than 2 mrad); it may close further; it opens again when its target opens past it.
    for (size_t qi = 0; qi < I.ratchets.size(); ++qi) {
      Impl::Ratchet& r = I.ratchets[qi];
      if (!r.limit) continue;
      const int link = I.q_mb_link[qi];
      const double q = I.hand->getJointPos(link), qd = I.hand->getJointVel(link);
      const double lag = (I.q_target[static_cast<Eigen::Index>(qi)] - q) * r.dir;
      if (r.engaged) {
        if (lag < 0.0) {
          r.engaged = false;
          I.world->addMultiBodyConstraint(I.motors[qi]);
          r.limit->setMaxAppliedImpulse(kStopImpulse);
          r.limit->setLowerBound(r.lower);
          r.limit->setUpperBound(r.upper);
          continue;
        }
        if (r.dir > 0) r.limit->setLowerBound(std::clamp(std::max<double>(r.limit->getLowerBound(), q - 0.002), r.lower, r.upper));
        else r.limit->setUpperBound(std::clamp(std::min<double>(r.limit->getUpperBound(), q + 0.002), r.lower, r.upper));
        continue;
      }
      if (lag > options_.block_error_rad && std::abs(qd) < 0.2) ++r.stalled;
      else r.stalled = 0;
      if (r.stalled * dt < 0.02) continue;
      r.engaged = true;
      I.world->removeMultiBodyConstraint(I.motors[qi]);
      r.stalled = 0;
      if (options_.backdrive_torque_factor > 0)
        r.limit->setMaxAppliedImpulse(options_.backdrive_torque_factor * I.torque_limit[static_cast<Eigen::Index>(qi)] * dt);
      if (r.dir > 0) r.limit->setLowerBound(std::clamp(q - 0.002, r.lower, r.upper));
      else r.limit->setUpperBound(std::clamp(q + 0.002, r.lower, r.upper));
    }
    for (auto& o : I.objects)
      if (o.alive) o.body->clearForces();
  }
  collect_contacts(dt);
}

double SimWorld::joint_torque(int qi) const {
  Impl& I = *impl_;
  if (qi < 0 || qi >= model_->num_q()) throw ModelError("sim: joint_torque: q index " + std::to_string(qi) + " out of range");
  const double dt = options_.time_step_s;
  const size_t i = static_cast<size_t>(qi);
  double impulse = 0.0;
  if (I.ratchets[i].engaged) impulse += I.ratchets[i].dir * I.torque_limit[qi] * dt;
  else impulse += I.motors[i]->getAppliedImpulse(0);
  if (I.limits[i])
    for (int r = 0; r < I.limits[i]->getNumRows(); ++r) impulse += I.limits[i]->getAppliedImpulse(r);
  return impulse / dt;
}

const std::vector<LinkInertia>& SimWorld::link_inertia() const { return impl_->inertia; }

double SimWorld::link_pair_distance(int link_a, int link_b, double max_m) {
  Impl& I = *impl_;
  const int nl = static_cast<int>(model_->links.size());
  if (link_a < 0 || link_b < 0 || link_a >= nl || link_b >= nl) throw ModelError("sim: link index out of range");
  auto collider = [&](int l) -> btCollisionObject* { return l == 0 ? I.hand->getBaseCollider() : I.hand->getLink(l - 1).m_collider; };
  btCollisionObject* a = collider(link_a);
  btCollisionObject* b = collider(link_b);
  if (!a || !b) return std::numeric_limits<double>::infinity();
  struct Closest : btCollisionWorld::ContactResultCallback {
    double d = std::numeric_limits<double>::infinity();
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int, const btCollisionObjectWrapper*, int,
                             int) override {
      d = std::min<double>(d, cp.getDistance());
      return 0;
    }
  } cb;
  cb.m_closestDistanceThreshold = static_cast<btScalar>(max_m);
  I.world->contactPairTest(a, b, cb);
  return cb.d;
}

const std::vector<SimContact>& SimWorld::detect_contacts() {
  impl_->world->performDiscreteCollisionDetection();
  collect_contacts(0.0);
  return impl_->contacts;
}

double SimWorld::time_s() const { return impl_->t; }

void SimWorld::joint_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  const Impl& I = *impl_;
  const int nq = model_->num_q();
  q.resize(nq);
  qd.resize(nq);
  for (int qi = 0; qi < nq; ++qi) {
    q[qi] = I.hand->getJointPos(I.q_mb_link[static_cast<size_t>(qi)]);
    qd[qi] = I.hand->getJointVel(I.q_mb_link[static_cast<size_t>(qi)]);
  }
}

const Eigen::VectorXd& SimWorld::joint_targets() const { return impl_->q_target; }

Pose SimWorld::link_pose(int link) const {
  const Impl& I = *impl_;
  if (link < 0 || link >= static_cast<int>(model_->links.size())) throw ModelError("sim: link index out of range");
  const btVector3 origin_com = bt(-I.com_L[static_cast<size_t>(link)]);  // the link origin in its COM frame
  if (link == 0) return from_bt(I.hand->getBaseWorldTransform() * btTransform(btQuaternion::getIdentity(), origin_com));
  Pose X;
  const btMatrix3x3 R = I.hand->localFrameToWorld(link - 1, btMatrix3x3::getIdentity());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.R(r, c) = R[r][c];
  X.p = eig(I.hand->localPosToWorld(link - 1, origin_com));
  return X;
}

bool SimWorld::object_touches_hand(int id, double depth_m) {
  Impl& I = *impl_;
  const btCollisionObject* body = I.live(id).body.get();
  I.world->performDiscreteCollisionDetection();
  const int nm = I.dispatcher.getNumManifolds();
  for (int k = 0; k < nm; ++k) {
    const btPersistentManifold* pm = I.dispatcher.getManifoldByIndexInternal(k);
    const btCollisionObject* A = pm->getBody0();
    const btCollisionObject* B = pm->getBody1();
    const btCollisionObject* other = A == body ? B : (B == body ? A : nullptr);
    if (!other || !btMultiBodyLinkCollider::upcast(other)) continue;
    for (int c = 0; c < pm->getNumContacts(); ++c)
      if (pm->getContactPoint(c).getDistance() < -depth_m) return true;
  }
  return false;
}

const std::vector<SimContact>& SimWorld::contacts() const { return impl_->contacts; }

double SimWorld::joint_torque_limit(int qi) const {
  if (qi < 0 || qi >= model_->num_q()) throw ModelError("sim: joint index " + std::to_string(qi) + " out of range");
  return impl_->torque_limit[qi];
}

}  // namespace telegrasp
