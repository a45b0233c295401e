#include "kernels/surface_mesh.hpp"

#include <algorithm>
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
}

}  // namespace scm::kernels
