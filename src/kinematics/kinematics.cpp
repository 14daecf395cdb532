#include "telegrasp/kinematics/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

KinematicsData::KinematicsData(const HandModel& model)
    : q(model.default_joints()),
      dq_da(Eigen::VectorXd::Zero(model.num_q())),
      X_BL(model.links.size()),
      p_BF(model.fingertips.size(), Eigen::Vector3d::Zero()),
      J_q(Eigen::MatrixXd::Zero(3 * model.num_fingertips(), model.num_q())),
      J_a(Eigen::MatrixXd::Zero(3 * model.num_fingertips(), model.num_actuators())) {}

double evaluate_coupling(const Coupling& c, const Joint& joint, double a, double* dq_da) {
  double q = c.held_value;
  double slope = 0.0;
  if (c.actuator >= 0) {
    const auto& ak = c.a_knots;
    const auto& qk = c.q_knots;
    const size_t n = ak.size();
    // Outside the knots the joint is constant; at a knot the slope is the one on the inner side, so a
    // solver sitting exactly at an actuator limit still sees how the joint moves into the range.
    if (a < ak[0]) {
      q = qk[0];
    } else if (a > ak[n - 1]) {
      q = qk[n - 1];
    } else {
      size_t k = 1;
      while (k < n - 1 && a > ak[k]) ++k;  // ak[k-1] <= a <= ak[k]
      slope = (qk[k] - qk[k - 1]) / (ak[k] - ak[k - 1]);
      q = qk[k - 1] + slope * (a - ak[k - 1]);
    }
    if (q < joint.lower) {
      q = joint.lower;
      slope = 0.0;
    } else if (q > joint.upper) {
      q = joint.upper;
      slope = 0.0;
    }
  }
  if (dq_da) *dq_da = slope;
  return q;
}

void actuators_to_joints(const HandModel& model, const Eigen::Ref<const Eigen::VectorXd>& a, KinematicsData& data) {
  const int nq = model.num_q();
  for (int i = 0; i < nq; ++i) {
    const Coupling& c = model.couplings[i];
    data.q[i] = evaluate_coupling(c, model.joints[model.q_joint[i]], c.actuator >= 0 ? a[c.actuator] : 0.0, &data.dq_da[i]);
  }
}

Eigen::MatrixXd coupling_jacobian(const HandModel& model, const KinematicsData& data) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(model.num_q(), model.num_actuators());
  for (int i = 0; i < model.num_q(); ++i)
    if (model.couplings[i].actuator >= 0) C(i, model.couplings[i].actuator) = data.dq_da[i];
  return C;
}

namespace {

// R_PC = R_PJ · Rot(axis, θ), by column combinations for the unit axes.
inline void rotate_about_axis(const Joint& j, double theta, Eigen::Matrix3d& R) {
  const Eigen::Matrix3d& M = j.X_PJ.R;
  if (j.axis_index < 0) {
    R.noalias() = M * Eigen::AngleAxisd(theta, j.axis_J).toRotationMatrix();
    return;
  }
  const double t = j.axis_sign * theta;
  const double c = std::cos(t);
  const double s = std::sin(t);
  switch (j.axis_index) {
    case 0:
      R.col(0) = M.col(0);
      R.col(1) = c * M.col(1) + s * M.col(2);
      R.col(2) = c * M.col(2) - s * M.col(1);
      break;
    case 1:
      R.col(0) = c * M.col(0) - s * M.col(2);
      R.col(1) = M.col(1);
      R.col(2) = s * M.col(0) + c * M.col(2);
      break;
    default:
      R.col(0) = c * M.col(0) + s * M.col(1);
      R.col(1) = c * M.col(1) - s * M.col(0);
      R.col(2) = M.col(2);
      break;
  }
}

}  // namespace

Pose joint_motion(const Joint& j, double q) {
  Pose X_PC = j.X_PJ;
  if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
    rotate_about_axis(j, q, X_PC.R);
  } else if (j.type == JointType::kPrismatic) {
    X_PC.p += j.X_PJ.R * (j.axis_J * q);
  }
  return X_PC;
}

void forward_kinematics(const HandModel& model, KinematicsData& data) {
  data.X_BL[0] = Pose::Identity();
  const size_t nj = model.joints.size();
  Eigen::Matrix3d R_PC;
  for (size_t k = 0; k < nj; ++k) {
    const Joint& j = model.joints[k];
    const Pose& X_BP = data.X_BL[j.parent_link];
    Pose& X_BC = data.X_BL[k + 1];
    switch (j.type) {
      case JointType::kFixed:
        X_BC.R.noalias() = X_BP.R * j.X_PJ.R;
        X_BC.p.noalias() = X_BP.R * j.X_PJ.p;
        X_BC.p += X_BP.p;
        break;
      case JointType::kRevolute:
      case JointType::kContinuous:
        rotate_about_axis(j, data.q[j.q_index], R_PC);
        X_BC.R.noalias() = X_BP.R * R_PC;
        X_BC.p.noalias() = X_BP.R * j.X_PJ.p;
        X_BC.p += X_BP.p;
        break;
      case JointType::kPrismatic: {
        X_BC.R.noalias() = X_BP.R * j.X_PJ.R;
        const Eigen::Vector3d p_PC = j.X_PJ.p + j.X_PJ.R * (j.axis_J * data.q[j.q_index]);
        X_BC.p.noalias() = X_BP.R * p_PC;
        X_BC.p += X_BP.p;
        break;
      }
    }
  }
  for (size_t f = 0; f < model.fingertips.size(); ++f) {
    const Fingertip& tip = model.fingertips[f];
    const Pose& X_BL = data.X_BL[tip.link];
    data.p_BF[f].noalias() = X_BL.R * tip.p_LF;
    data.p_BF[f] += X_BL.p;
  }
}

void fingertip_jacobians(const HandModel& model, KinematicsData& data) {
  data.J_a.setZero();
  for (size_t f = 0; f < model.fingertips.size(); ++f) {
    const Fingertip& tip = model.fingertips[f];
    const Eigen::Vector3d& p_BF = data.p_BF[f];
    const int row = 3 * static_cast<int>(f);
    for (int ji : tip.chain_joints) {
      const Joint& j = model.joints[ji];
      const Pose& X_BC = data.X_BL[j.child_link];
      const Eigen::Vector3d axis_B =
          j.axis_index >= 0 ? Eigen::Vector3d(j.axis_sign * X_BC.R.col(j.axis_index)) : Eigen::Vector3d(X_BC.R * j.axis_J);
      Eigen::Vector3d col;
      if (j.type == JointType::kPrismatic) {
        col = axis_B;
      } else {
        col = axis_B.cross(p_BF - X_BC.p);
      }
      data.J_q.block<3, 1>(row, j.q_index) = col;
      const int a = model.couplings[j.q_index].actuator;
      if (a >= 0) data.J_a.block<3, 1>(row, a) += data.dq_da[j.q_index] * col;
    }
  }
}

void gravity_generalized_forces(const HandModel& model, const KinematicsData& data, const std::vector<LinkInertia>& inertia,
                                const Eigen::Vector3d& g_B, Eigen::VectorXd& G) {
  G.setZero();
  const size_t nl = std::min(inertia.size(), model.links.size());
  for (size_t l = 1; l < nl; ++l) {
    const double m = inertia[l].mass_kg;
    if (!(m > 0)) continue;
    const Eigen::Vector3d p_B = data.X_BL[l] * inertia[l].com_L;
    const Eigen::Vector3d w_B = -m * g_B;  // −m g: ∂V_g/∂q = Jᵀ(−m g)
    // Up the tree from the link: each movable joint contributes its column of J_l.
    for (int li = static_cast<int>(l); li > 0;) {
      const Link& link = model.links[static_cast<size_t>(li)];
      const Joint& j = model.joints[static_cast<size_t>(link.parent_joint)];
      if (j.movable()) {
        const Pose& X_BC = data.X_BL[static_cast<size_t>(j.child_link)];
        const Eigen::Vector3d axis_B = X_BC.R * j.axis_J;
        const Eigen::Vector3d col = j.type == JointType::kPrismatic ? axis_B : axis_B.cross(p_B - X_BC.p);
        G[j.q_index] += col.dot(w_B);
      }
      li = link.parent_link;
    }
  }
}

}  // namespace telegrasp
