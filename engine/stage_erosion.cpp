#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/step.hpp"

namespace scm {
namespace {

bool overlaps(const kernels::Window& a, const kernels::Window& b) {
  return a.i0 <= b.i0 + b.nx && b.i0 <= a.i0 + a.nx && a.j0 <= b.j0 + b.ny && b.j0 <= a.j0 + a.ny;
}

kernels::Window merged(const GridSpec& g, const kernels::Window& a, const kernels::Window& b) {
  kernels::Window w = a;
  w.i0 = std::min(a.i0, b.i0);
  w.j0 = std::min(a.j0, b.j0);
  w.nx = int(std::max(a.i0 + a.nx, b.i0 + b.nx) - w.i0);
  w.ny = int(std::max(a.j0 + a.ny, b.j0 + b.ny) - w.j0);
  w.x0 = g.x(w.i0);
  w.y0 = g.y(w.j0);
  return w;
}

// One region per body (its window grown by the margin), merged while any two overlap;
// sorted so that regions are processed in a fixed order.
void activeRegions(const Model& m, const World& w, std::vector<kernels::Window>& regions) {
  regions.clear();
  const int margin = int(std::ceil(m.options.soil.erosionMargin / m.grid.spacing));
  for (const BodyScratch& s : w.scratch) {
    const kernels::Window& b = s.field.win;
    if (b.size() == 0) continue;
    regions.push_back(windowFor(m.grid, b.x0, b.y0, b.x(b.nx - 1), b.y(b.ny - 1), margin));
  }
  for (bool again = true; again;) {
    again = false;
    for (std::size_t a = 0; a < regions.size() && !again; ++a)
      for (std::size_t c = a + 1; c < regions.size() && !again; ++c)
        if (overlaps(regions[a], regions[c])) {
          regions[a] = merged(m.grid, regions[a], regions[c]);
          regions.erase(regions.begin() + std::ptrdiff_t(c));
          again = true;
        }
  }
  std::sort(regions.begin(), regions.end(),
            [](const kernels::Window& a, const kernels::Window& b) { return std::tie(a.j0, a.i0) < std::tie(b.j0, b.i0); });
}

}  // namespace

// Spec §6, (12)-(13): the union of the active regions relaxes towards the angle of repose;
// nodes under a body are held by it and take no part.
void erodeSoil(const Model& m, World& w) {
  ErosionState& e = w.erosion;
  e.iterations = 0;
  e.converged = true;
  e.maxExcess = 0.0;
  e.movedVolume = 0.0;
  e.netUnits = 0;
  if (!m.options.deformation || !m.options.soil.erosion) return;
  activeRegions(m, w, e.regions);
  kernels::ErosionOptions opt;
  opt.dzLimit = m.grid.spacing * std::tan(m.soil.repose);
  opt.tolerance = m.options.soil.erosionTolerance * opt.dzLimit;
  opt.maxIterations = m.options.soil.erosionMaxIterations;
  const double cell = m.grid.spacing * m.grid.spacing;
  for (const kernels::Window& r : e.regions) {
    const std::size_t n = r.size();
    e.h0.resize(n);
    e.units.resize(n);
    e.frozen.assign(n, 0);
    w.soil.readWindow(r.i0, r.j0, r.nx, r.ny, e.units.data());
    for (int lj = 0; lj < r.ny; ++lj)
      for (int li = 0; li < r.nx; ++li) e.h0[r.index(li, lj)] = m.base.height(r.x(li), r.y(lj));
    // A node is held when a body presses it or sits less than dz_limit above it: soil
    // cannot flow into room the body occupies (behind a rolling wheel's lowest point the
    // gap is ~0, and refill there would be pressed again at once as a sliver of contact).
    for (const BodyScratch& s : w.scratch) {
      const kernels::Window& b = s.field.win;
      for (std::size_t k = 0; k < b.size() && k < s.field.inside.size(); ++k) {
        if (!s.field.inside[k] && !(s.field.zb[k] - s.field.h[k] < opt.dzLimit)) continue;
        const std::int64_t i = b.i0 + b.li(k) - r.i0, j = b.j0 + b.lj(k) - r.j0;
        if (i >= 0 && j >= 0 && i < r.nx && j < r.ny) e.frozen[r.index(int(i), int(j))] = 1;
      }
    }
    e.before = e.units;
    const kernels::ErosionReport rep = kernels::erode(r, e.units, e.h0, e.frozen, HeightField::kUnit, opt, e.scratch);
    for (std::size_t k = 0; k < n; ++k) {
      if (e.units[k] == e.before[k]) continue;
      e.netUnits += e.units[k] - e.before[k];
      if (m.options.soil.trackRuts) w.ruts.added(r.i0 + r.li(k), r.j0 + r.lj(k), e.units[k] - e.before[k]);
      w.soil.setOffset(r.i0 + r.li(k), r.j0 + r.lj(k), std::int32_t(e.units[k]));
    }
    e.iterations = std::max(e.iterations, rep.iterations);
    e.converged = e.converged && rep.converged;
    e.maxExcess = std::max(e.maxExcess, rep.maxExcess);
    e.movedVolume += double(rep.movedUnits) * HeightField::kUnit * cell;
  }
  w.erodedMovedTotal += e.movedVolume;
  w.erodedNetUnits += e.netUnits;
}

}  // namespace scm
