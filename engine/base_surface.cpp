#include "engine/base_surface.hpp"

#include <algorithm>
#include <cmath>

namespace scm {

BaseSurface BaseSurface::flat(double z) {
  BaseSurface s;
  s.flatZ_ = z;
  return s;
}

BaseSurface BaseSurface::dem(ElevationGrid grid) {
  BaseSurface s;
  s.grid_ = std::move(grid);
  return s;
}

double BaseSurface::height(double x, double y) const {
  if (grid_.z.empty()) return flatZ_;
  const ElevationGrid& g = grid_;
  const double u = std::clamp((x - g.x0) / g.cell, 0.0, double(g.nx - 1));
  const double v = std::clamp((y - g.y0) / g.cell, 0.0, double(g.ny - 1));
  const int i = std::min(int(u), std::max(g.nx - 2, 0));
  const int j = std::min(int(v), std::max(g.ny - 2, 0));
  const double fu = g.nx > 1 ? u - i : 0.0, fv = g.ny > 1 ? v - j : 0.0;
  const int i1 = std::min(i + 1, g.nx - 1), j1 = std::min(j + 1, g.ny - 1);
  auto at = [&](int a, int b) { return g.z[std::size_t(b) * std::size_t(g.nx) + std::size_t(a)]; };
  return (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i1, j)) + fv * ((1 - fu) * at(i, j1) + fu * at(i1, j1));
}

}  // namespace scm
