#include <cmath>
#include "engine/body_model.hpp"

#include <algorithm>

namespace scm {
namespace {

std::shared_ptr<const kernels::RayCaster> buildCaster(const TriangleMesh& m) {
  std::vector<float> v;
  v.reserve(m.vertices.size() * 3);
  for (const auto& p : m.vertices)
    for (int k = 0; k < 3; ++k) v.push_back(float(p[k]));
  std::vector<std::uint32_t> t;
  t.reserve(m.triangles.size() * 3);
  for (const auto& tri : m.triangles) t.insert(t.end(), tri.begin(), tri.end());
  return std::make_shared<const kernels::RayCaster>(v, t);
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

BodyModel::BodyModel(std::string name, TriangleMesh mesh, double mu, double vEps)
    : name_(std::move(name)), mesh_(std::move(mesh)), mu_(mu), vEps_(vEps) {
  vertexNormals_ = mesh_.vertexNormals();
  caster_ = buildCaster(mesh_);
  surface_ = kernels::SurfaceMesh(mesh_.vertices, mesh_.triangles);
  const Eigen::Vector3d lo = mesh_.lower(), extent = (mesh_.upper() - lo).cwiseMax(1e-300);
  boundCentre_ = 0.5 * (lo + mesh_.upper());
  for (const Eigen::Vector3d& v : mesh_.vertices) boundRadius_ = std::max(boundRadius_, (v - boundCentre_).norm());
  boundRadius_ = boundRadius_ * (1.0 + 1e-12) + 1e-12;  // rounding of the turn and the sum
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
  clusterTriangles_.resize(nt);
  for (std::size_t k = 0; k < nt; ++k) clusterTriangles_[k] = keyed[k].second;
  clusterBegin_.clear();
  for (std::size_t c = 0; c <= count; ++c) clusterBegin_.push_back(std::uint32_t(c * nt / count));
  // Outward face normals: the winding's, turned round when the mesh's signed volume says it
  // winds inward.
  faceNormals_ = mesh_.faceNormals();
  if (mesh_.signedVolume() < 0)
    for (Eigen::Vector3d& n : faceNormals_) n = -n;
  clusterNormals_.resize(nt);
  for (std::size_t k = 0; k < nt; ++k) clusterNormals_[k] = faceNormals_[clusterTriangles_[k]].cast<float>();
  // Per cluster: its box, and the cone round the mean of its normals that holds them all.
  clusterCones_.assign(count, NormalCone{});
  for (std::size_t c = 0; c < count; ++c) {
    Box b{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = clusterBegin_[c]; k < clusterBegin_[c + 1]; ++k) {
      const std::uint32_t t = clusterTriangles_[k];
      for (auto v : mesh_.triangles[t]) {
        b.lo = b.lo.cwiseMin(mesh_.vertices[v]);
        b.hi = b.hi.cwiseMax(mesh_.vertices[v]);
      }
      sum += faceNormals_[t];
    }
    clusterBoxes_.push_back(b);
    if (!(sum.norm() > 1e-9)) continue;  // normals that cancel: no cone narrower than everything
    NormalCone& cone = clusterCones_[c];
    cone.axis = sum.normalized();
    cone.halfAngle = 0.0;
    for (std::size_t k = clusterBegin_[c]; k < clusterBegin_[c + 1]; ++k)
      cone.halfAngle = std::max(cone.halfAngle, std::acos(std::clamp(cone.axis.dot(faceNormals_[clusterTriangles_[k]]), -1.0, 1.0)));
    cone.halfAngle += 1e-9;  // rounding
  }
}

double BodyModel::muOn(const Soil& s) const { return muOfSoil_ ? std::tan(s.phi) : mu_; }

}  // namespace scm
