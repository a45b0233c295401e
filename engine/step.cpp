#include "engine/step.hpp"

namespace scm {

void step(const Model& m, World& w, double dt) {
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    detectFootprint(m, w, b);
    contactForces(m, w, b);
    displaceSoil(m, w, b);
  }
  erodeSoil(m, w);
  w.time += dt;
}

}  // namespace scm
