#include "engine/base_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

double BaseSurface::maxOver(double xlo, double ylo, double xhi, double yhi) const {
  if (grid_.z.empty()) return flatZ_;
  const ElevationGrid& g = grid_;
  auto index = [](double c, int n) { return std::clamp(int(std::floor(c)), 0, n - 1); };
  const int i0 = index((xlo - g.x0) / g.cell, g.nx), i1 = std::min(index((xhi - g.x0) / g.cell, g.nx) + 1, g.nx - 1);
  const int j0 = index((ylo - g.y0) / g.cell, g.ny), j1 = std::min(index((yhi - g.y0) / g.cell, g.ny) + 1, g.ny - 1);
  double z = -std::numeric_limits<double>::infinity();
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) z = std::max(z, g.z[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)]);
  return z;
}

}  // namespace scm
