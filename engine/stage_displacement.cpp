#include "engine/step.hpp"

namespace scm {

// Spec §6, displacement only: every node whose centre is under the body and below the
// soil is lowered to the body. A node's height stands for its whole dual cell, so the
// removed volume is dz d^2 (one quadrature, §6). Where the soil goes is deposition.
void displaceSoil(const Model& m, World& w, std::size_t b) {
  BodyScratch& s = w.scratch[b];
  BodyContact& out = w.contacts[b];
  if (!m.options.deformation) return;
  const kernels::Window& win = s.field.win;
  const double cell = win.d * win.d;
  for (std::size_t n = 0; n < win.size(); ++n) {
    if (!s.field.inside[n]) continue;
    const double zb = s.field.zb[n];
    const std::int32_t units = HeightField::toUnits(zb - s.field.h0[n]);
    const double hNew = s.field.h0[n] + HeightField::toMetres(units);
    out.displacedVolume += (s.field.h[n] - hNew) * cell;
    s.field.h[n] = hNew;
    w.soil.setOffset(win.i0 + win.li(n), win.j0 + win.lj(n), units);
  }
  w.displacedTotal += out.displacedVolume;
}

}  // namespace scm
