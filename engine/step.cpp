#include <algorithm>

#include "engine/step.hpp"

namespace scm {

void step(const Model& m, World& w, double dt) {
  w.dt = dt;
  std::fill(w.ruts.refillStep.begin(), w.ruts.refillStep.end(), 0);
  std::fill(w.ruts.removedStep.begin(), w.ruts.removedStep.end(), 0);
  StageTimes& t = w.timing;
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    {
      const StageClock clock(t.footprint);
      detectFootprint(m, w, b);
    }
    {
      const StageClock clock(t.contact);
      contactForces(m, w, b);
    }
    const double deposition = t.deposition;  // displaceSoil times its deposition part itself
    {
      const StageClock clock(t.displacement);
      displaceSoil(m, w, b);
    }
    t.displacement -= t.deposition - deposition;
  }
  {
    const StageClock clock(t.erosion);
    erodeSoil(m, w);
  }
  w.time += dt;
  ++w.steps;
}

}  // namespace scm
