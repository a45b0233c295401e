#include <tbb/parallel_for.h>

#include <algorithm>

#include "engine/step.hpp"
#include "engine/terrain.hpp"

namespace scm {
namespace {

// True when no two bodies can touch the same soil this step: their footprint windows (bounds
// plus one node, what detectFootprint reads and displaceSoil writes) widened by one more node
// are disjoint.
bool bodiesApart(const Model& m, const World& w) {
  const std::size_t n = w.bodies.size();
  if (n < 2) return false;
  std::vector<kernels::Window> wins(n);
  for (std::size_t b = 0; b < n; ++b) {
    const Eigen::Vector3d lo = w.bodies[b].worldLower(), hi = w.bodies[b].worldUpper();
    wins[b] = windowFor(m.grid, lo.x(), lo.y(), hi.x(), hi.y(), 2);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const kernels::Window &p = wins[a], &q = wins[b];
      if (p.size() == 0 || q.size() == 0) continue;
      const bool apartX = p.i0 + p.nx <= q.i0 || q.i0 + q.nx <= p.i0;
      const bool apartY = p.j0 + p.ny <= q.j0 || q.j0 + q.ny <= p.j0;
      if (!apartX && !apartY) return false;
    }
  return true;
}

}  // namespace

void step(const Model& m, World& w, double dt) {
  w.dt = dt;
  std::fill(w.ruts.refillStep.begin(), w.ruts.refillStep.end(), 0);
  std::fill(w.ruts.removedStep.begin(), w.ruts.removedStep.end(), 0);
  if (bodiesApart(m, w)) {
    // Spec §7: bodies whose footprints are far apart run in parallel (each writes only its own
    // scratch and contact, and no other body's soil), then their soil updates, in body order.
    tbb::parallel_for(std::size_t(0), w.bodies.size(), [&](std::size_t b) {
      detectFootprint(m, w, b);
      contactForces(m, w, b);
    });
    for (std::size_t b = 0; b < w.bodies.size(); ++b) displaceSoil(m, w, b);
  } else {
    // Bodies sharing soil are resolved in a fixed order: each sees what the ones before it did.
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      detectFootprint(m, w, b);
      contactForces(m, w, b);
      displaceSoil(m, w, b);
    }
  }
  erodeSoil(m, w);
  w.time += dt;
}

}  // namespace scm
