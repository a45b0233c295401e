#include "kernels/surface_mesh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace scm::kernels {

SurfaceMesh::SurfaceMesh(std::vector<Eigen::Vector3d> v, std::vector<std::array<std::uint32_t, 3>> t)
    : vertices(std::move(v)), triangles(std::move(t)) {
  // Weld by exact position: sort vertex ids by coordinates, one id per run of equal points.
  const std::size_t nv = vertices.size(), nt = triangles.size();
  std::vector<std::uint32_t> order(nv), weld(nv);
  for (std::uint32_t k = 0; k < nv; ++k) order[k] = k;
  auto key = [&](std::uint32_t k) { return std::make_tuple(vertices[k].x(), vertices[k].y(), vertices[k].z()); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const auto ka = key(a), kb = key(b);
    return ka < kb || (ka == kb && a < b);
  });
  for (std::size_t k = 0; k < nv; ++k)
    weld[order[k]] = k > 0 && key(order[k]) == key(order[k - 1]) ? weld[order[k - 1]] : order[k];
  corner.resize(nt);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) corner[f][std::size_t(c)] = weld[triangles[f][std::size_t(c)]];

  // Edges as (lower id, higher id, triangle, edge index), sorted: a manifold edge is a run of two.
  struct Edge {
    std::uint32_t a, b, tri;
    std::int8_t k;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * nt);
  for (std::uint32_t f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = corner[f][std::size_t(k)], b = corner[f][std::size_t((k + 1) % 3)];
      if (a == b) continue;  // a degenerate edge has no neighbour
      edges.push_back({std::min(a, b), std::max(a, b), f, std::int8_t(k)});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return std::tie(x.a, x.b, x.tri, x.k) < std::tie(y.a, y.b, y.tri, y.k); });
  neighbour.assign(nt, {-1, -1, -1});
  neighbourEdge.assign(nt, {-1, -1, -1});
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 2 && edges[i].tri != edges[i + 1].tri) {
      const Edge& x = edges[i];
      const Edge& y = edges[i + 1];
      neighbour[x.tri][std::size_t(x.k)] = std::int32_t(y.tri);
      neighbourEdge[x.tri][std::size_t(x.k)] = y.k;
      neighbour[y.tri][std::size_t(y.k)] = std::int32_t(x.tri);
      neighbourEdge[y.tri][std::size_t(y.k)] = x.k;
    }
    i = j;
  }
  checkConvex();
}

void SurfaceMesh::checkConvex() {
  convex = false;
  outward.clear();
  const std::size_t nv = vertices.size(), nt = triangles.size();
  if (nt == 0 || double(nv) * double(nt) > kConvexCheckLimit) return;
  Eigen::Vector3d lo = vertices[0], hi = vertices[0];
  for (const auto& v : vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double size = (hi - lo).norm();
  if (!(size > 0)) return;
  // A vertex counts as on the plane within 1e-9 of the mesh's size (rounding of generated
  // meshes); a triangle needs some vertex clearly behind it to have a side.
  const double eps = 1e-9 * size;
  std::vector<double> x(nv), y(nv), z(nv);
  for (std::size_t k = 0; k < nv; ++k) x[k] = vertices[k].x(), y[k] = vertices[k].y(), z[k] = vertices[k].z();
  std::vector<Eigen::Vector3d> out(nt, Eigen::Vector3d::Zero());
  const bool ok = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, nt, 64), true,
      [&](const tbb::blocked_range<std::size_t>& r, bool good) {
        for (std::size_t t = r.begin(); good && t != r.end(); ++t) {
          const Eigen::Vector3d& a = vertices[triangles[t][0]];
          Eigen::Vector3d n = (vertices[triangles[t][1]] - a).cross(vertices[triangles[t][2]] - a);
          const double len = n.norm();
          if (!(len > 1e-12 * size * size)) continue;  // degenerate: no plane, never a fast-path hit
          n /= len;
          const double c = n.dot(a);
          double above = -1e300, below = 1e300;
          for (std::size_t k = 0; k < nv; ++k) {
            const double s = n.x() * x[k] + n.y() * y[k] + n.z() * z[k] - c;
            above = std::max(above, s);
            below = std::min(below, s);
          }
          if (above <= eps && below < -eps) out[t] = n;
          else if (below >= -eps && above > eps) out[t] = -n;
          else good = false;  // vertices on both sides (or none off the plane)
        }
        return good;
      },
      [](bool a, bool b) { return a && b; });
  if (!ok) return;
  convex = true;
  outward = std::move(out);
}

}  // namespace scm::kernels
