#include "engine/body.hpp"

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

}  // namespace

Body::Body(std::string name, TriangleMesh mesh, double mu, double vEps)
    : name_(std::move(name)), mesh_(std::move(mesh)), mu_(mu), vEps_(vEps) {
  localNormals_ = mesh_.vertexNormals();
  caster_ = buildCaster(mesh_);
  setPose(Pose{});
}

void Body::setPose(const Pose& p) {
  pose_ = p;
  pose_.orientation.normalize();
  const Eigen::Matrix3d R = pose_.orientation.toRotationMatrix();
  caster_->setRotation(R);
  // Bounds of the rotated local box corners.
  const Eigen::Vector3d l = mesh_.lower(), u = mesh_.upper();
  lo_ = Eigen::Vector3d::Constant(1e300);
  hi_ = Eigen::Vector3d::Constant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? u.x() : l.x(), (c & 2) ? u.y() : l.y(), (c & 4) ? u.z() : l.z());
    const Eigen::Vector3d w = pose_.position + R * corner;
    lo_ = lo_.cwiseMin(w);
    hi_ = hi_.cwiseMax(w);
  }
}

kernels::RayFrame Body::rayFrame() const {
  kernels::RayFrame f;
  f.position = pose_.position;
  f.zlo = lo_.z();
  f.zhi = hi_.z();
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
