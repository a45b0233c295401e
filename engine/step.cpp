#include <algorithm>
#include <chrono>

#include <tbb/parallel_for.h>

#include "engine/step.hpp"
#include "engine/terrain.hpp"
#include "kernels/parallel.hpp"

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

// A body independentBodies left for later: its bounds and window, from its own task.
void poseLater(const Model& m, World& w, std::size_t b, std::int32_t bound) {
  if (!w.windowLater[b]) return;
  const StageClock clock(w.scratch[b].timing.pose);
  kinematics(m.bodies[b], w.bodies[b]);
  w.bodyWindows[b] = footprintWindow(m, w, b, bound);
}

void commitTimed(const Model& m, World& w, std::size_t b, bool fromBody = false) {
  const StageClock clock(w.scratch[b].timing.displacement);
  commitDisplacement(m, w, b, fromBody);
}

// Whether the planned bodies commit from their own threads: each writes only its own
// window's nodes (disjoint from every other's), and nothing per node is written with the
// offsets (a rut ledger, compaction memory). The terrain is then the same as from commits in
// body order, and each body's leaves stay in the cache of the core that read them.
// On one thread the commit in body order is as cheap (no atomic flags), and the same.
bool commitsFromBodies(const Model& m, const World& w) {
  return !m.options.deformation.trackRuts && !m.options.deformation.compactionMemory && w.parallelSet.size() > 1 &&
         !kernels::serialOnly();
}

bool meet(const kernels::Window& a, const kernels::Window& b) {
  return a.size() > 0 && b.size() > 0 && a.i0 < b.i0 + b.nx && b.i0 < a.i0 + a.nx && a.j0 < b.j0 + b.ny &&
         b.j0 < a.j0 + a.ny;
}

}  // namespace

void independentBodies(const Model& m, World& w, std::int32_t offsetBound, std::vector<kernels::Window>& win,
                       std::vector<std::uint8_t>& independent, std::vector<std::uint8_t>* later,
                       tbb::affinity_partitioner* affinity) {
  const std::size_t nb = w.bodies.size();
  independent.assign(nb, 1);
  win.resize(nb);
  if (later) {
    // First each body's bounding sphere, with no turning and no cut: its window holds the
    // footprint window, so a body whose sphere window meets no other's is independent, and
    // its bounds and window can wait for its own task.
    std::vector<kernels::Window>& reach = w.bodyReach;
    reach.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const Pose& p = w.bodies[b].pose();
      const Eigen::Vector3d c = p.position + p.orientation * m.bodies[b].boundCentre();
      const double r = m.bodies[b].boundRadius();
      reach[b] = windowFor(m.grid, c.x() - r, c.y() - r, c.x() + r, c.y() + r, 1);
    }
    later->assign(nb, 1);
    for (std::size_t a = 0; a < nb; ++a)
      for (std::size_t b = a + 1; b < nb; ++b)
        if (meet(reach[a], reach[b])) (*later)[a] = (*later)[b] = 0;
  }
  auto now = [&](std::size_t b) { return !later || !(*later)[b]; };
  // The other bodies' bounds follow their poses, then their windows (the pose and the
  // bound): in parallel, ~0.6 + 1.8 us a wheel of the rover over a DEM base, on the thread
  // that then runs the body's stages (the bodies' affinity), which reads both.
  auto pose = [&](std::size_t b) {
    if (!now(b)) return;
    kinematics(m.bodies[b], w.bodies[b]);
    win[b] = footprintWindow(m, w, b, offsetBound);
  };
  std::size_t count = 0;
  for (std::size_t b = 0; b < nb; ++b) count += now(b) ? 1 : 0;
  if (count > 1) {
    auto each = [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) pose(b);
    };
    if (affinity) tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), each, *affinity);
    else tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), each);
  } else if (count == 1) {
    for (std::size_t b = 0; b < nb; ++b) pose(b);
  }
  // Exact windows where the spheres' windows meet (a pair with a body left for later cannot).
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = a + 1; b < nb; ++b)
      if (now(a) && now(b) && meet(win[a], win[b])) independent[a] = independent[b] = 0;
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
    independentBodies(m, w, bound, w.bodyWindows, w.independent, &w.windowLater, &w.bodyAffinity.p);
  }
  w.parallelSet.clear();
  for (std::size_t b = 0; b < nb; ++b)
    if (w.independent[b]) w.parallelSet.push_back(b);
  const bool fromBodies = commitsFromBodies(m, w);
  const auto start = std::chrono::steady_clock::now();
  if (w.parallelSet.size() > 1) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, w.parallelSet.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          const std::size_t b = w.parallelSet[k];
                          poseLater(m, w, b, bound);
                          bodyStages(m, w, b, w.bodyWindows[b]);
                          if (fromBodies) {
                            const StageClock clock(w.scratch[b].timing.displacement);
                            commitDisplacementFrom(w, b);
                          }
                        }
                      },
                      w.bodyAffinity.p);
  } else {
    for (std::size_t b : w.parallelSet) {
      poseLater(m, w, b, bound);
      bodyStages(m, w, b, w.bodyWindows[b]);
    }
  }
  for (std::size_t b : w.parallelSet) commitTimed(m, w, b, fromBodies);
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
  t.pose += ser.pose + scale * par.pose;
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
