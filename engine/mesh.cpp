#include "engine/mesh.hpp"

#include <cmath>
#include <limits>

#include "engine/errors.hpp"

namespace scm {

Eigen::Vector3d TriangleMesh::lower() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::upper() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

std::vector<Eigen::Vector3d> TriangleMesh::vertexNormals() const {
  std::vector<Eigen::Vector3d> n(vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    const Eigen::Vector3d fn = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (auto v : t) n[v] += fn;  // |fn| = twice the area: area weighting
  }
  for (auto& v : n) {
    const double len = v.norm();
    v = len > 0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d(0, 0, -1);
  }
  return n;
}

std::vector<Eigen::Vector3d> TriangleMesh::faceNormals() const {
  std::vector<Eigen::Vector3d> n(triangles.size());
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    const Eigen::Vector3d fn = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    const double len = fn.norm();
    n[k] = len > 0 ? Eigen::Vector3d(fn / len) : Eigen::Vector3d::Zero();
  }
  return n;
}

double TriangleMesh::signedVolume() const {
  double six = 0.0;  // sum of a . (b x c): six times the volume
  for (const auto& t : triangles) six += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return six / 6.0;
}

std::size_t validateMesh(TriangleMesh& mesh, const std::string& where) {
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throwInput(where, "mesh", std::to_string(mesh.triangles.size()) + " triangles", "mesh is empty");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.vertices[i][k]))
        throwInput(where, "vertices[" + std::to_string(i) + "]", formatValue(mesh.vertices[i][k]),
                   "vertex coordinate is not finite");
  const Eigen::Vector3d extent = mesh.upper() - mesh.lower();
  const double scale = extent.norm();
  const double tiny = 1e-14 * scale * scale;  // twice-area below which a triangle is degenerate
  std::vector<std::array<std::uint32_t, 3>> kept;
  kept.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (auto v : tri)
      if (v >= mesh.vertices.size())
        throwInput(where, "triangles[" + std::to_string(t) + "]", std::to_string(v), "vertex index out of range");
    const double twice = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                             .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                             .norm();
    if (twice > tiny) kept.push_back(tri);
  }
  if (kept.empty())
    throwInput(where, "triangles", std::to_string(mesh.triangles.size()), "every triangle is degenerate (zero area)");
  const std::size_t dropped = mesh.triangles.size() - kept.size();
  mesh.triangles.swap(kept);
  return dropped;
}

}  // namespace scm
