#pragma once
// A contact body's triangle mesh with its edge adjacency, built once per mesh: what the
// traced footprint (footprint_traced.cpp) walks to follow the footprint's contour from
// triangle to triangle without casting rays.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace scm::kernels {

struct SurfaceMesh {
  std::vector<Eigen::Vector3d> vertices;                 // body frame [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  // vertex indices
  // Across edge k of triangle t (from vertex k to vertex (k+1)%3): the neighbouring
  // triangle and its edge index there; -1 for an open border or a non-manifold edge.
  // Vertices at the same position count as one (meshes need not be welded).
  std::vector<std::array<std::int32_t, 3>> neighbour;
  std::vector<std::array<std::int8_t, 3>> neighbourEdge;
  // A vertex id shared by all vertices at one position, per triangle corner.
  std::vector<std::array<std::uint32_t, 3>> corner;
  // Convex position: every vertex lies on or behind every non-degenerate triangle's plane,
  // so all triangles lie on the boundary of one convex body. Then an upward ray that crosses
  // a down-facing triangle meets the body there first (the node rays' fast path,
  // footprint_rays.cpp). `outward`: per triangle, the unit normal pointing away from the
  // vertices (zero for a degenerate triangle); both are empty/false for a mesh too large to
  // check (kConvexCheckLimit vertex-triangle pairs) or not in convex position.
  bool convex = false;
  std::vector<Eigen::Vector3d> outward;
  static constexpr double kConvexCheckLimit = 5e7;  // vertex-triangle pairs checked at most

  SurfaceMesh() = default;
  SurfaceMesh(std::vector<Eigen::Vector3d> vertices, std::vector<std::array<std::uint32_t, 3>> triangles);

 private:
  void checkConvex();
};

}  // namespace scm::kernels
