// Rigid transforms as a rotation matrix and a translation, composed without 4x4 products.
//
// Notation (Drake's monogram notation): X_AB is the pose of frame B in frame A; p_AB is the position of
// B's origin in A, expressed in A; R_AB rotates vectors from B to A. X_AC = X_AB * X_BC.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace telegrasp {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< R_AB, orthonormal.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< p_AB in metres, expressed in A.

  static Pose Identity() { return {}; }

  /// X_AC = X_AB * X_BC.
  Pose operator*(const Pose& X_BC) const {
    Pose X_AC;
    X_AC.R.noalias() = R * X_BC.R;
    X_AC.p.noalias() = R * X_BC.p;
    X_AC.p += p;
    return X_AC;
  }
  /// p_A = X_AB * p_B.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_B) const { return R * p_B + p; }

  Pose inverse() const {
    Pose X_BA;
    X_BA.R = R.transpose();
    X_BA.p.noalias() = -(X_BA.R * p);
    return X_BA;
  }

  /// Unit quaternion of R with w >= 0.
  Eigen::Quaterniond quaternion() const {
    Eigen::Quaterniond q(R);
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;
    return q;
  }
};

/// URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz(y) Ry(p) Rx(r).
inline Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace telegrasp
