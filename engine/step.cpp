#include <algorithm>

#include "engine/step.hpp"

namespace scm {

void step(const Model& m, World& w, double dt) {
  w.dt = dt;
  std::fill(w.ruts.refillStep.begin(), w.ruts.refillStep.end(), 0);
  std::fill(w.ruts.removedStep.begin(), w.ruts.removedStep.end(), 0);
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    detectFootprint(m, w, b);
    contactForces(m, w, b);
    displaceSoil(m, w, b);
  }
  erodeSoil(m, w);
  w.time += dt;
}

}  // namespace scm
