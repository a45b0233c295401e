#include "engine/body.hpp"

#include <algorithm>

namespace scm {
namespace {

std::unique_ptr<kernels::RayCaster> buildCaster(const TriangleMesh& m) {
  std::vector<float> v;
  v.reserve(m.vertices.size() * 3);
  for (const auto& p : m.vertices)
    for (int k = 0; k < 3; ++k) v.push_back(float(p[k]));
  std::vector<std::uint32_t> t;
  t.reserve(m.triangles.size() * 3);
  for (const auto& tri : m.triangles) t.insert(t.end(), tri.begin(), tri.end());
  return std::make_unique<kernels::RayCaster>(v, t);
}

// Triangles sorted by the Morton code of their centroid in the mesh's box and cut into
// equal runs: spatially compact clusters, each with its own box.
constexpr std::size_t kClusters = 64;

std::uint32_t spread3(std::uint32_t v) {  // 10 bits -> every third bit
  v = (v | (v << 16)) & 0x030000FFu;
  v = (v | (v << 8)) & 0x0300F00Fu;
  v = (v | (v << 4)) & 0x030C30C3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

Body::Body(std::string name, TriangleMesh mesh, double mu, double vEps)
    : name_(std::move(name)), mesh_(std::move(mesh)), mu_(mu), vEps_(vEps) {
  localNormals_ = mesh_.vertexNormals();
  caster_ = buildCaster(mesh_);
  surface_ = kernels::SurfaceMesh(mesh_.vertices, mesh_.triangles);
  const Eigen::Vector3d lo = mesh_.lower(), extent = (mesh_.upper() - lo).cwiseMax(1e-300);
  const std::size_t nt = mesh_.triangles.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : mesh_.triangles[t]) c += mesh_.vertices[v];
    const Eigen::Vector3d u = ((c / 3.0 - lo).cwiseQuotient(extent) * 1023.0).cwiseMax(0.0).cwiseMin(1023.0);
    keyed[t] = {spread3(std::uint32_t(u.x())) | (spread3(std::uint32_t(u.y())) << 1) | (spread3(std::uint32_t(u.z())) << 2),
                std::uint32_t(t)};
  }
  std::sort(keyed.begin(), keyed.end());
  const std::size_t count = std::min(kClusters, nt);
  for (std::size_t c = 0; c < count; ++c) {
    Box b{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
    for (std::size_t k = c * nt / count; k < (c + 1) * nt / count; ++k)
      for (auto v : mesh_.triangles[keyed[k].second]) {
        b.lo = b.lo.cwiseMin(mesh_.vertices[v]);
        b.hi = b.hi.cwiseMax(mesh_.vertices[v]);
      }
    localBoxes_.push_back(b);
  }
  worldBoxes_.resize(localBoxes_.size());
  worldCentres_.resize(localBoxes_.size());
  worldAxes_.resize(localBoxes_.size());
  setPose(Pose{});
}

void Body::setPose(const Pose& p) {
  pose_ = p;
  pose_.orientation.normalize();
  const Eigen::Matrix3d R = pose_.orientation.toRotationMatrix();
  caster_->setRotation(R);
  // Each cluster's box turned: centre moved, half-extent through |R| (the rotated box's bounds).
  const Eigen::Matrix3d A = R.cwiseAbs();
  lo_ = Eigen::Vector3d::Constant(1e300);
  hi_ = Eigen::Vector3d::Constant(-1e300);
  for (std::size_t c = 0; c < localBoxes_.size(); ++c) {
    const Eigen::Vector3d centre = pose_.position + R * (0.5 * (localBoxes_[c].lo + localBoxes_[c].hi));
    const Eigen::Vector3d half = A * (0.5 * (localBoxes_[c].hi - localBoxes_[c].lo));
    worldBoxes_[c] = {centre - half, centre + half};
    worldCentres_[c] = centre;
    worldAxes_[c] = R * (0.5 * (localBoxes_[c].hi - localBoxes_[c].lo)).asDiagonal();
    lo_ = lo_.cwiseMin(worldBoxes_[c].lo);
    hi_ = hi_.cwiseMax(worldBoxes_[c].hi);
  }
}

void Body::clipBelow(std::size_t c, double z, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
  const Box& b = worldBoxes_[c];
  if (b.hi.z() <= z) {  // all of it below
    lo = lo.cwiseMin(b.lo.head<2>());
    hi = hi.cwiseMax(b.hi.head<2>());
    return;
  }
  const Eigen::Vector3d& o = worldCentres_[c];
  const Eigen::Matrix3d& A = worldAxes_[c];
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

kernels::RayFrame Body::rayFrame() const {
  kernels::RayFrame f;
  f.position = pose_.position;
  f.zlo = lo_.z();
  f.zhi = hi_.z();
  f.xlo = lo_.x(), f.xhi = hi_.x();
  f.ylo = lo_.y(), f.yhi = hi_.y();
  return f;
}

void Body::worldVertices(std::vector<Eigen::Vector3d>& v, std::vector<Eigen::Vector3d>& n) const {
  const Eigen::Matrix3d R = pose_.orientation.toRotationMatrix();
  v.resize(mesh_.vertices.size());
  n.resize(mesh_.vertices.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    v[k] = pose_.position + R * mesh_.vertices[k];
    n[k] = R * localNormals_[k];
  }
}

}  // namespace scm
