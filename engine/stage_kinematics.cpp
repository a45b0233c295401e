// The kinematics stage: the first of every step. Bodies are posed by whoever drives them
// (BodyState::setPose only stores the pose); here each body's bounds follow its pose.
#include "engine/body_state.hpp"
#include "engine/step.hpp"

namespace scm {

void kinematics(const BodyModel& model, BodyState& s) {
  const std::vector<BodyModel::Box>& local = model.clusterBoxes();
  s.boxes_.resize(local.size());
  s.centres_.resize(local.size());
  s.axes_.resize(local.size());
  const Eigen::Matrix3d R = s.pose_.orientation.toRotationMatrix();
  s.rotation_ = kernels::RayRotation(R);
  // Each cluster's box turned: centre moved, half-extent through |R| (the rotated box's bounds).
  const Eigen::Matrix3d A = R.cwiseAbs();
  s.lo_ = Eigen::Vector3d::Constant(1e300);
  s.hi_ = Eigen::Vector3d::Constant(-1e300);
  for (std::size_t c = 0; c < local.size(); ++c) {
    const Eigen::Vector3d centre = s.pose_.position + R * (0.5 * (local[c].lo + local[c].hi));
    const Eigen::Vector3d half = A * (0.5 * (local[c].hi - local[c].lo));
    s.boxes_[c] = {centre - half, centre + half};
    s.centres_[c] = centre;
    s.axes_[c] = R * (0.5 * (local[c].hi - local[c].lo)).asDiagonal();
    s.lo_ = s.lo_.cwiseMin(s.boxes_[c].lo);
    s.hi_ = s.hi_.cwiseMax(s.boxes_[c].hi);
  }
}

void kinematics(const Model& m, World& w) {
  for (std::size_t b = 0; b < w.bodies.size(); ++b) kinematics(m.bodies[b], w.bodies[b]);
}

void BodyState::clipBelow(std::size_t c, double z, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
  const BodyModel::Box& b = boxes_[c];
  if (b.hi.z() <= z) {  // all of it below
    lo = lo.cwiseMin(b.lo.head<2>());
    hi = hi.cwiseMax(b.hi.head<2>());
    return;
  }
  const Eigen::Vector3d& o = centres_[c];
  const Eigen::Matrix3d& A = axes_[c];
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k)
    corner[k] = o + A.col(0) * ((k & 1) ? 1.0 : -1.0) + A.col(1) * ((k & 2) ? 1.0 : -1.0) + A.col(2) * ((k & 4) ? 1.0 : -1.0);
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  };
  for (int k = 0; k < 8; ++k) {
    if (corner[k].z() <= z) add(corner[k]);
    for (int axis = 0; axis < 3; ++axis) {  // each edge once: from the corner with bit `axis` clear
      const int e = k | (1 << axis);
      if (e == k) continue;
      const double za = corner[k].z() - z, zb = corner[e].z() - z;
      if ((za < 0) != (zb < 0)) add(corner[k] + (za / (za - zb)) * (corner[e] - corner[k]));
    }
  }
}

kernels::RayFrame BodyState::rayFrame() const {
  kernels::RayFrame f;
  f.position = pose_.position;
  f.rotation = rotation_;
  f.zlo = lo_.z();
  f.zhi = hi_.z();
  f.xlo = lo_.x(), f.xhi = hi_.x();
  f.ylo = lo_.y(), f.yhi = hi_.y();
  return f;
}

void worldVertices(const BodyModel& model, const BodyState& s, std::vector<Eigen::Vector3d>& v,
                   std::vector<Eigen::Vector3d>& n) {
  const Eigen::Matrix3d R = s.pose().orientation.toRotationMatrix();
  const TriangleMesh& mesh = model.mesh();
  v.resize(mesh.vertices.size());
  n.resize(mesh.vertices.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    v[k] = s.pose().position + R * mesh.vertices[k];
    n[k] = R * model.vertexNormals()[k];
  }
}

}  // namespace scm
