#include <algorithm>
#include <cmath>

#include "kernels/footprint.hpp"
#include "kernels/marching_squares.hpp"

namespace scm::kernels {

void FootprintField::resize(const Window& w) {
  win = w;
  const std::size_t n = w.size();
  h.resize(n);
  h0.resize(n);
  zb.resize(n);
  normal.resize(n);
  prim.resize(n);
  inside.resize(n);
  area.resize(n);
  zcell.resize(n);
  ncell.resize(n);
  contour.resize(n);
  label.resize(n);
  if (scratch.size() < n) scratch.resize(n);
}

void wholeCellAreas(FootprintField& f) {
  const Window& w = f.win;
  const double cell = w.d * w.d;
  for (std::size_t n = 0; n < w.size(); ++n) {
    f.area[n] = f.inside[n] ? cell : 0.0;
    f.zcell[n] = f.zb[n];
    f.ncell[n] = f.normal[n];
    f.contour[n] = 0.0;
  }
  // Contour on the node grid: each cell has the four nodes as corners; the boundary
  // crosses an edge where the penetration h - zb changes sign, linearly interpolated
  // where both rays hit, at the midpoint where one missed (no penetration to interpolate).
  auto delta = [&](std::size_t n) { return f.h[n] - f.zb[n]; };
  for (int lj = 0; lj + 1 < w.ny; ++lj) {
    for (int li = 0; li + 1 < w.nx; ++li) {
      const std::size_t id[4] = {w.index(li, lj), w.index(li + 1, lj), w.index(li + 1, lj + 1),
                                 w.index(li, lj + 1)};
      bool in[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) count += in[k] = f.inside[id[k]];
      if (count == 0 || count == 4) continue;
      const Vec2 corner[4] = {{w.x(li), w.y(lj)}, {w.x(li + 1), w.y(lj)},
                              {w.x(li + 1), w.y(lj + 1)}, {w.x(li), w.y(lj + 1)}};
      Vec2 cross[4];
      bool allFinite = true;
      double centre = 0.0;
      for (int k = 0; k < 4; ++k) {
        const double dk = delta(id[k]);
        allFinite = allFinite && std::isfinite(dk);
        centre += 0.25 * dk;
        const int k1 = (k + 1) % 4;
        if (in[k] == in[k1]) continue;
        const double da = delta(id[k]), db = delta(id[k1]);
        double t = 0.5;
        if (std::isfinite(da) && std::isfinite(db) && da != db) t = std::clamp(da / (da - db), 0.0, 1.0);
        cross[k] = {corner[k].x + t * (corner[k1].x - corner[k].x),
                    corner[k].y + t * (corner[k1].y - corner[k].y)};
      }
      const bool centreIn = allFinite ? centre > 0.0 : true;
      const CellCut cut = cutCell(corner, in, cross, centreIn);
      for (int k = 0; k < 4; ++k)
        if (in[k]) {
          f.contour[id[k]] += cut.length;
          break;
        }
    }
  }
}

}  // namespace scm::kernels
