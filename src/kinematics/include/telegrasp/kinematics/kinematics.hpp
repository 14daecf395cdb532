// Forward kinematics, fingertip Jacobians and the actuator → joint coupling.
//
// Model/Data split: HandModel is const; KinematicsData is the workspace, sized once by its constructor.
// None of the functions below allocates or throws; they assume inputs of the sizes documented.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct KinematicsData {
  explicit KinematicsData(const HandModel& model);

  Eigen::VectorXd q;                  ///< joint positions (rad / m), dim model.num_q()
  Eigen::VectorXd dq_da;              ///< ∂q_i/∂a_{actuator(i)} of each joint's coupling (0 for held/clamped), dim num_q()
  std::vector<Pose> X_BL;             ///< pose of every link in the base frame B, dim links.size()
  std::vector<Eigen::Vector3d> p_BF;  ///< fingertip positions in B (m), dim num_fingertips()
  Eigen::MatrixXd J_q;                ///< 3·nf × nq: rows 3f..3f+2 are ∂p_BF[f]/∂q
  Eigen::MatrixXd J_a;                ///< 3·nf × na: rows 3f..3f+2 are ∂p_BF[f]/∂a = J_q · ∂q/∂a
};

/// Value and slope of one coupling at actuator value a (see Coupling); clamps to the joint's limits.
/// Returns q; writes dq/da (0 where the knot table is flat or the joint sits at its limit).
double evaluate_coupling(const Coupling& c, const Joint& joint, double a, double* dq_da);

/// q = coupling(a) for every joint, and its Jacobian diagonal into data.q / data.dq_da.
/// a: actuator values, dim num_actuators(), in the actuation file's units. Values outside an
/// actuator's [min, max] are used as given (clamp first if they may be out of range).
void actuators_to_joints(const HandModel& model, const Eigen::Ref<const Eigen::VectorXd>& a, KinematicsData& data);

/// Dense coupling Jacobian ∂q/∂a (nq × na) from data.dq_da, for analysis and tests (not for the tick).
Eigen::MatrixXd coupling_jacobian(const HandModel& model, const KinematicsData& data);

/// Poses of every link (data.X_BL) and fingertip positions (data.p_BF) from data.q.
void forward_kinematics(const HandModel& model, KinematicsData& data);

/// Positional fingertip Jacobians data.J_q and data.J_a at the configuration of the last
/// forward_kinematics() call; J_a uses data.dq_da from the last actuators_to_joints() call.
void fingertip_jacobians(const HandModel& model, KinematicsData& data);

/// All of the above from actuator values: coupling, FK, Jacobians.
inline void update_kinematics(const HandModel& model, const Eigen::Ref<const Eigen::VectorXd>& a, KinematicsData& data) {
  actuators_to_joints(model, a, data);
  forward_kinematics(model, data);
  fingertip_jacobians(model, data);
}

/// The gravity term of seed eqs. 12–13: G(q) = ∂V_g/∂q with V_g = −Σ_l m_l p_l(q)·g (p_l the centre
/// of mass of link l in B), i.e. G = −Σ_l m_l J_lᵀ g, J_l the positional Jacobian of p_l. N·m per
/// revolute joint, N per prismatic one, HandModel q order. At rest the joints carry
/// τ = G(q) − J_cᵀ λ (eq. 12; λ the contact forces on the fingers). g_B: gravity in the base frame
/// (m/s²; the hand's mounting turns it). Uses data.X_BL (call forward_kinematics first); inertia has one
/// entry per link (a short list counts as massless links); G must have size num_q(). Allocation-free.
void gravity_generalized_forces(const HandModel& model, const KinematicsData& data, const std::vector<LinkInertia>& inertia,
                                const Eigen::Vector3d& g_B, Eigen::VectorXd& G);

/// Pose of the child frame of joint j relative to its parent link at joint position q: X_PC.
Pose joint_motion(const Joint& j, double q);

}  // namespace telegrasp
