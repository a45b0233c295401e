#pragma once
// A rigid contact body's surface (docs/equations.md §2): a triangle mesh in the body frame [m].
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;                 // body frame [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  // vertex indices

  Eigen::Vector3d lower() const;  // axis-aligned bounds in the body frame [m]
  Eigen::Vector3d upper() const;
  std::vector<Eigen::Vector3d> vertexNormals() const;  // area-weighted, unit
  std::vector<Eigen::Vector3d> faceNormals() const;    // per triangle, unit, by its winding (0: degenerate)
  double signedVolume() const;  // [m^3]: > 0 for a closed mesh wound outward
};

// Rejects an empty mesh, a non-finite vertex, an out-of-range index, or a mesh whose every
// triangle is degenerate; drops degenerate triangles otherwise. Returns how many it dropped.
std::size_t validateMesh(TriangleMesh& mesh, const std::string& where);

}  // namespace scm
