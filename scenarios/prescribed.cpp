#include "scenarios/prescribed.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/step.hpp"

namespace scm {

PrescribedResult runPrescribed(const Model& m, World& w, const std::vector<Trajectory>& paths, double dt, int steps,
                     const std::function<void(std::size_t, double)>& onStep,
                     const std::function<void(const std::vector<PrescribedSample>&, int)>& onSamples, bool keepSeries) {
  if (paths.size() != w.bodies.size()) throw std::invalid_argument("runPrescribed: one trajectory per body");
  PrescribedResult r;
  if (keepSeries) {
    r.series.resize(w.bodies.size());
    for (auto& s : r.series) s.reserve(std::size_t(steps));
    r.erosionPasses.reserve(std::size_t(steps));
  }
  std::vector<PrescribedSample> samples(w.bodies.size());
  for (int k = 0; k < steps; ++k) {
    const double t = w.time + dt;
    {
      const StageClock clock(w.timing.pose);
      for (std::size_t b = 0; b < w.bodies.size(); ++b) {
        w.bodies[b].setPose(paths[b].pose(t));
        w.bodies[b].setTwist(paths[b].twist(t));
      }
    }
    step(m, w, dt);
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      const BodyContact& c = w.contacts[b];
      PrescribedSample s;
      s.time = w.time;
      s.position = w.bodies[b].pose().position;
      s.wrench = c.contact.total;
      s.sinkage = c.maxSinkage;
      s.area = c.area;
      s.bstar = c.bstar;
      s.displaced = c.displacedVolume;
      s.deposited = c.depositedVolume;
      s.rolling = -(c.contact.sinkage.force.x() + c.contact.bulldozing.force.x());
      const double cell = m.grid.spacing * m.grid.spacing * HeightField::kUnit;
      s.refillOnto = double(w.ruts.refillStep[b]) * cell;
      s.removedFromRuts = double(w.ruts.removedStep[b]) * cell;
      s.nodes = c.footprintNodes;
      s.patches = c.patches;
      s.clamped = c.contact.clampedPatches;
      s.nonFinite = c.nonFinite;
      samples[b] = s;
      if (keepSeries) r.series[b].push_back(s);
    }
    if (onSamples) onSamples(samples, w.erosion.iterations);
    if (keepSeries) r.erosionPasses.push_back(w.erosion.iterations);
    r.maxErosionPasses = std::max(r.maxErosionPasses, w.erosion.iterations);
    r.erosionUnconvergedSteps += w.erosion.converged ? 0 : 1;
    if (onStep) onStep(std::size_t(k), w.time);
  }
  return r;
}

}  // namespace scm
