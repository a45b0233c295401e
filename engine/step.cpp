#include <algorithm>
#include <chrono>

#include <tbb/parallel_for.h>

#include "engine/step.hpp"
#include "engine/terrain.hpp"

namespace scm {
namespace {

// A body's stages up to the commit over its footprint window, timed into its own scratch.
void bodyStages(const Model& m, World& w, std::size_t b, const kernels::Window& window) {
  StageTimes& t = w.scratch[b].timing;
  {
    const StageClock clock(t.footprint);
    detectFootprintIn(m, w, b, window);
  }
  {
    const StageClock clock(t.contact);
    contactForces(m, w, b);
  }
  const double deposition = t.deposition;  // planDisplacement times its deposition part itself
  {
    const StageClock clock(t.displacement);
    planDisplacement(m, w, b);
  }
  t.displacement -= t.deposition - deposition;
  {
    const StageClock clock(t.erosion);
    holdAndSeed(m, w, b);
  }
}

void commitTimed(const Model& m, World& w, std::size_t b) {
  const StageClock clock(w.scratch[b].timing.displacement);
  commitDisplacement(m, w, b);
}

}  // namespace

void independentBodies(const Model& m, World& w, std::int32_t offsetBound, std::vector<kernels::Window>& win,
                       std::vector<std::uint8_t>& independent, tbb::affinity_partitioner* affinity) {
  const std::size_t nb = w.bodies.size();
  independent.assign(nb, 1);
  win.resize(nb);
  // Each body's bounds follow its pose, then its window (the pose and the bound): in
  // parallel, ~0.6 + 1.8 us a wheel of the rover over a DEM base, on the thread that then runs
  // the body's stages (the bodies' affinity), which reads both. The bounds found on one
  // thread for all bodies cost the rover 3.5 us a step on 1 thread and 9 us on 2.
  auto pose = [&](std::size_t b) {
    kinematics(m.bodies[b], w.bodies[b]);
    win[b] = footprintWindow(m, w, b, offsetBound);
  };
  if (nb > 1) {
    auto each = [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) pose(b);
    };
    if (affinity) tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), each, *affinity);
    else tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), each);
  } else {
    for (std::size_t b = 0; b < nb; ++b) pose(b);
  }
  for (std::size_t a = 0; a < nb; ++a) {
    const kernels::Window& ra = win[a];
    if (ra.size() == 0) continue;
    for (std::size_t b = a + 1; b < nb; ++b) {
      const kernels::Window& rb = win[b];
      if (rb.size() == 0) continue;
      if (ra.i0 < rb.i0 + rb.nx && rb.i0 < ra.i0 + ra.nx && ra.j0 < rb.j0 + rb.ny && rb.j0 < ra.j0 + ra.ny)
        independent[a] = independent[b] = 0;
    }
  }
}

void step(const Model& m, World& w, double dt) {
  w.dt = dt;
  std::fill(w.ruts.refillStep.begin(), w.ruts.refillStep.end(), 0);
  std::fill(w.ruts.removedStep.begin(), w.ruts.removedStep.end(), 0);
  const std::size_t nb = w.bodies.size();
  for (BodyScratch& s : w.scratch) s.timing = StageTimes{};

  // Bodies that share no soil: planned in parallel against the terrain as the step found it
  // (one offset bound for all of them, so their windows do not depend on the order), then
  // committed in body order. The decision depends on the poses only, never on the thread
  // count, so the numbers are the same on any number of threads.
  beginErosionStep(m, w);
  const std::int32_t bound = w.terrain.maxOffsetBound();
  {
    const StageClock clock(w.timing.pose);  // the posed bodies' bounds, and where they meet the soil
    independentBodies(m, w, bound, w.bodyWindows, w.independent, &w.bodyAffinity.p);
  }
  w.parallelSet.clear();
  for (std::size_t b = 0; b < nb; ++b)
    if (w.independent[b]) w.parallelSet.push_back(b);
  const auto start = std::chrono::steady_clock::now();
  if (w.parallelSet.size() > 1) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, w.parallelSet.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          const std::size_t b = w.parallelSet[k];
                          bodyStages(m, w, b, w.bodyWindows[b]);
                        }
                      },
                      w.bodyAffinity.p);
  } else {
    for (std::size_t b : w.parallelSet) bodyStages(m, w, b, w.bodyWindows[b]);
  }
  for (std::size_t b : w.parallelSet) commitTimed(m, w, b);
  const double parallelWall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The rest, one after another, each seeing what those before it did.
  for (std::size_t b = 0; b < nb; ++b) {
    if (w.independent[b]) continue;
    bodyStages(m, w, b, footprintWindow(m, w, b, w.terrain.maxOffsetBound()));
    commitTimed(m, w, b);
  }

  // Stage times: the serial bodies' as measured; the parallel ones' wall time shared out in
  // proportion to their stages' thread time, so the stages add up to the wall time.
  StageTimes par, ser;
  for (std::size_t b = 0; b < nb; ++b) (w.independent[b] ? par : ser) += w.scratch[b].timing;
  const double parTotal = par.total();
  const double scale = w.parallelSet.size() > 1 && parTotal > 0 ? parallelWall / parTotal : 1.0;
  StageTimes& t = w.timing;
  t.footprint += ser.footprint + scale * par.footprint;
  t.contact += ser.contact + scale * par.contact;
  t.displacement += ser.displacement + scale * par.displacement;
  t.deposition += ser.deposition + scale * par.deposition;
  t.erosion += ser.erosion + scale * par.erosion;
  {
    const StageClock clock(t.erosion);
    erodeSoil(m, w);
  }
  w.time += dt;
  ++w.steps;
}

}  // namespace scm
