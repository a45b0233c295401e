#include "engine/terrain.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"

namespace scm {

namespace {
void checkSpacing(double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0.0))
    throwParameter("spacing", formatValue(spacing), "grid spacing must be a finite number > 0 m");
}
}  // namespace

GridSpec gridOver(double spacing, const std::array<double, 2>& size, const std::array<double, 2>& origin) {
  GridSpec g;
  g.spacing = spacing;
  g.x0 = origin[0];
  g.y0 = origin[1];
  checkSpacing(spacing);  // first: the counts below divide by it
  for (std::size_t k = 0; k < 2; ++k)
    if (!(size[k] > 0) || !(size[k] / spacing <= double(1 << 30)))
      throwParameter("size[" + std::to_string(k) + "]", formatValue(size[k]),
                 "terrain size must be > 0 m and at most 2^30 grid spacings");
  g.nx = std::int64_t(std::floor(size[0] / spacing + 1e-9)) + 1;
  g.ny = std::int64_t(std::floor(size[1] / spacing + 1e-9)) + 1;
  validateGrid(g);
  return g;
}

void validateGrid(const GridSpec& g) {
  checkSpacing(g.spacing);
  if (!std::isfinite(g.x0)) throwParameter("origin[0]", formatValue(g.x0), "must be finite");
  if (!std::isfinite(g.y0)) throwParameter("origin[1]", formatValue(g.y0), "must be finite");
  const std::int64_t limit = std::int64_t(1) << 30;  // VDB coordinates are 32-bit
  if (g.nx < 2 || g.ny < 2 || g.nx > limit || g.ny > limit)
    throwParameter("size", std::to_string(g.nx) + " x " + std::to_string(g.ny) + " nodes",
               "terrain must have between 2 and 2^30 nodes per side");
}

kernels::Window windowFor(const GridSpec& g, double xlo, double ylo, double xhi, double yhi, int margin) {
  kernels::Window w;
  w.d = g.spacing;
  const std::int64_t ilo = std::max<std::int64_t>(0, std::int64_t(std::floor((xlo - g.x0) / g.spacing)) - margin);
  const std::int64_t jlo = std::max<std::int64_t>(0, std::int64_t(std::floor((ylo - g.y0) / g.spacing)) - margin);
  const std::int64_t ihi = std::min<std::int64_t>(g.nx - 1, std::int64_t(std::ceil((xhi - g.x0) / g.spacing)) + margin);
  const std::int64_t jhi = std::min<std::int64_t>(g.ny - 1, std::int64_t(std::ceil((yhi - g.y0) / g.spacing)) + margin);
  if (ihi < ilo || jhi < jlo) return w;
  w.i0 = ilo;
  w.j0 = jlo;
  w.nx = int(ihi - ilo + 1);
  w.ny = int(jhi - jlo + 1);
  w.x0 = g.x(ilo);
  w.y0 = g.y(jlo);
  return w;
}

void gatherHeights(const GridSpec& g, const BaseSurface& base, const HeightField& field, const kernels::Window& w,
                   std::vector<std::int64_t>& units, std::vector<double>& h, std::vector<double>& h0) {
  units.resize(w.size());
  field.readWindow(w.i0, w.j0, w.nx, w.ny, units.data());
  for (int lj = 0; lj < w.ny; ++lj) {
    const std::size_t row = w.index(0, lj);
    base.heightRow(w.x0, w.d, 0, w.nx, w.y(lj), h0.data() + row);
    for (int li = 0; li < w.nx; ++li) h[row + li] = h0[row + li] + HeightField::toMetres(std::int32_t(units[row + li]));
  }
}

}  // namespace scm
