// Fits oriented boxes around a hand's upstream collision meshes, for the bundled URDFs' <collision>
// elements: per link, one box or the mesh cut into 2–3 slabs along its longest axis, each slab's
// smallest box found over PCA axes refined by rotations about each axis; every box is inflated by
// 0.2 mm. Prints URDF <collision> elements and the volume over the convex-hull-free bound (the
// per-link vertex AABB volume) so the choice can be judged. Run:
//   fit_collision_boxes robotiq_3f|schunk_svh [link ...]
#include <urdf_model/model.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <iostream>

#include "support/reference_models.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/model/loader.hpp"

using namespace telegrasp;

struct Box {
  Eigen::Matrix3d R;  // columns: box axes in the link frame
  Eigen::Vector3d c;  // centre in the link frame
  Eigen::Vector3d size;
  double volume() const { return size.prod(); }
};

Box fit_axes(const std::vector<Eigen::Vector3d>& v, const Eigen::Matrix3d& R) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& p : v) {
    const Eigen::Vector3d q = R.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return {R, R * (0.5 * (lo + hi)), hi - lo};
}

Box best_box(const std::vector<Eigen::Vector3d>& v) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : v) mean += p;
  mean /= static_cast<double>(v.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : v) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  std::vector<Eigen::Matrix3d> starts{es.eigenvectors(), Eigen::Matrix3d::Identity()};
  Box best = fit_axes(v, Eigen::Matrix3d::Identity());
  for (Eigen::Matrix3d R : starts) {
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    for (int pass = 0; pass < 3; ++pass)
      for (int axis = 0; axis < 3; ++axis) {
        Eigen::Matrix3d bestR = R;
        double bestV = fit_axes(v, R).volume();
        for (int k = 1; k < 60; ++k) {
          const double ang = (k - 30) * (M_PI / 2) / 60.0;
          const Eigen::Matrix3d Rk = R * Eigen::AngleAxisd(ang, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
          const double vol = fit_axes(v, Rk).volume();
          if (vol < bestV) bestV = vol, bestR = Rk;
        }
        R = bestR;
      }
    const Box b = fit_axes(v, R);
    if (b.volume() < best.volume()) best = b;
  }
  return best;
}

std::vector<Box> fit_slabs(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& tris, int slabs) {
  const Box whole = best_box(v);
  if (slabs == 1) return {whole};
  int axis = 0;
  whole.size.maxCoeff(&axis);
  const Eigen::Vector3d u = whole.R.col(axis);
  double lo = 1e9, hi = -1e9;
  for (const auto& p : v) lo = std::min(lo, u.dot(p)), hi = std::max(hi, u.dot(p));
  std::vector<Box> out;
  for (int s = 0; s < slabs; ++s) {
    const double a = lo + (hi - lo) * s / slabs, b = lo + (hi - lo) * (s + 1) / slabs;
    std::vector<Eigen::Vector3d> part;
    for (const auto& p : v) {
      const double t = u.dot(p);
      if (t >= a - 1e-9 && t <= b + 1e-9) part.push_back(p);
    }
    // Close the slab: where a triangle edge crosses a cut plane, the crossing point is on the surface.
    for (const auto& tri : tris)
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d& p = v[static_cast<size_t>(tri[static_cast<size_t>(e)])];
        const Eigen::Vector3d& q = v[static_cast<size_t>(tri[static_cast<size_t>((e + 1) % 3)])];
        const double tp = u.dot(p), tq = u.dot(q);
        for (double cut : {a, b})
          if ((tp - cut) * (tq - cut) < 0) part.push_back(p + (cut - tp) / (tq - tp) * (q - p));
      }
    out.push_back(best_box(part));
  }
  return out;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fit_collision_boxes robotiq_3f|schunk_svh [link ...]\n";
    return 2;
  }
  const std::string robot = argv[1];
  const double penalty = std::getenv("FIT_PENALTY") ? std::atof(std::getenv("FIT_PENALTY")) : 0.08;
  const auto shared = test::shared_dir();
  if (shared.empty()) {
    std::cerr << "../shared is absent\n";
    return 2;
  }
  const HandModel m = test::bundled(robot);
  urdf::ModelInterfaceSharedPtr ref;
  std::filesystem::path root;
  std::string package;
  if (robot == "robotiq_3f") {
    ref = test::reference_robotiq(shared);
    root = shared / "reference/robots/ros-industrial_robotiq/robotiq_3f_gripper_visualization";
    package = "robotiq_3f_gripper_visualization";
  } else {
    ref = test::reference_svh(shared);
    root = shared / "reference/robots/SCHUNK-SE-Co-KG_schunk_svh_ros_driver/schunk_svh_description";
    package = "schunk_svh_description";
  }
  for (const auto& link_m : m.links) {
    if (argc > 2) {
      bool wanted = false;
      for (int i = 2; i < argc; ++i) wanted |= link_m.name == argv[i];
      if (!wanted) continue;
    }
    const auto link = ref->getLink(link_m.name);
    if (!link || link->collision_array.empty()) continue;
    std::vector<Eigen::Vector3d> v;
    std::vector<std::array<int, 3>> tris;
    for (const auto& col : link->collision_array) {
      const auto* mesh = dynamic_cast<const urdf::Mesh*>(col->geometry.get());
      if (!mesh) continue;
      std::vector<Eigen::Vector3d> mv;
      std::vector<std::array<int, 3>> t;
      load_mesh_file(root / mesh->filename.substr(std::string("package://").size() + package.size() + 1),
                     Eigen::Vector3d(mesh->scale.x, mesh->scale.y, mesh->scale.z), mv, t);
      const auto& o = col->origin;
      const Eigen::Quaterniond q(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
      const int base = static_cast<int>(v.size());
      for (const auto& p : mv) v.push_back(q * p + Eigen::Vector3d(o.position.x, o.position.y, o.position.z));
      for (const auto& tri : t) tris.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
    }
    const double aabb = fit_axes(v, Eigen::Matrix3d::Identity()).volume();
    std::vector<Box> best;
    double best_score = 1e18;
    for (int slabs = 1; slabs <= 4; ++slabs) {
      const auto boxes = fit_slabs(v, tris, slabs);
      double vol = 0;
      for (const auto& b : boxes) vol += b.volume();
      const double score = vol * (1.0 + penalty * (slabs - 1));
      std::fprintf(stderr, "%s slabs %d volume %.3g\n", link_m.name.c_str(), slabs, vol);
      if (score < best_score) best_score = score, best = boxes;
    }
    double vol = 0;
    for (const auto& b : best) vol += b.volume();
    std::printf("    <!-- %s: %zu box(es), volume %.3g m^3 = %.2f x its vertex AABB -->\n", link_m.name.c_str(), best.size(), vol,
                vol / aabb);
    for (const Box& b : best) {
      const Eigen::Vector3d rpy = b.R.eulerAngles(2, 1, 0);  // yaw, pitch, roll
      const Eigen::Matrix3d check =
          (Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
      if ((check - b.R).norm() > 1e-9) std::fprintf(stderr, "rpy round trip failed for %s\n", link_m.name.c_str());
      const Eigen::Vector3d size = b.size + Eigen::Vector3d::Constant(0.0004);  // 0.2 mm each side
      std::printf(
          "    <collision name=\"box\">\n      <origin xyz=\"%.5f %.5f %.5f\" rpy=\"%.5f %.5f %.5f\"/>\n"
          "      <geometry><box size=\"%.5f %.5f %.5f\"/></geometry>\n    </collision>\n",
          b.c.x(), b.c.y(), b.c.z(), rpy[2], rpy[1], rpy[0], size.x(), size.y(), size.z());
    }
  }
  return 0;
}
