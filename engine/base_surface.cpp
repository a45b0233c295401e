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

void BaseSurface::heightRow(double x0, double dx, std::int64_t i0, int n, double y, double* out) const {
  if (grid_.z.empty()) {
    std::fill(out, out + n, flatZ_);
    return;
  }
  const ElevationGrid& g = grid_;
  const double v = std::clamp((y - g.y0) / g.cell, 0.0, double(g.ny - 1));
  const int j = std::min(int(v), std::max(g.ny - 2, 0));
  const double fv = g.ny > 1 ? v - j : 0.0;
  const int j1 = std::min(j + 1, g.ny - 1);
  const double* r0 = g.z.data() + std::size_t(j) * std::size_t(g.nx);
  const double* r1 = g.z.data() + std::size_t(j1) * std::size_t(g.nx);
  // Along the row the surface is linear inside each DEM cell: its two ends once per cell.
  const double inv = 1.0 / g.cell;
  int cell = -1;
  double za = 0.0, dz = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = x0 + double(i0 + k) * dx;
    const double u = std::clamp((x - g.x0) * inv, 0.0, double(g.nx - 1));
    const int i = std::min(int(u), std::max(g.nx - 2, 0));
    if (i != cell) {
      const int i1 = std::min(i + 1, g.nx - 1);
      cell = i;
      za = (1 - fv) * r0[i] + fv * r1[i];
      dz = (1 - fv) * r0[i1] + fv * r1[i1] - za;
    }
    out[k] = za + (g.nx > 1 ? u - i : 0.0) * dz;
  }
}

double BaseSurface::maxOver(double xlo, double ylo, double xhi, double yhi) const {
  if (grid_.z.empty()) return flatZ_;
  const ElevationGrid& g = grid_;
  // Bilinear in each DEM cell, so over each piece of the rectangle within one cell its
  // highest is at a corner of the piece: the rectangle's corners, where its sides cross the
  // DEM's grid lines, and the DEM samples inside it. The exact highest, not a cell's.
  double z = std::max({height(xlo, ylo), height(xhi, ylo), height(xlo, yhi), height(xhi, yhi)});
  const double u0 = (xlo - g.x0) / g.cell, u1 = (xhi - g.x0) / g.cell;
  const double v0 = (ylo - g.y0) / g.cell, v1 = (yhi - g.y0) / g.cell;
  const int i0 = std::max(0, int(std::ceil(u0))), i1 = std::min(g.nx - 1, int(std::floor(u1)));
  const int j0 = std::max(0, int(std::ceil(v0))), j1 = std::min(g.ny - 1, int(std::floor(v1)));
  for (int i = i0; i <= i1; ++i) {
    const double x = g.x0 + i * g.cell;
    z = std::max({z, height(x, ylo), height(x, yhi)});
  }
  for (int j = j0; j <= j1; ++j) {
    const double y = g.y0 + j * g.cell;
    z = std::max({z, height(xlo, y), height(xhi, y)});
    for (int i = i0; i <= i1; ++i) z = std::max(z, g.z[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)]);
  }
  return z;
}

}  // namespace scm
