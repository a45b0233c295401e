#pragma once
// A prescribed-motion run: each body follows its trajectory (pose and twist at the end of
// every step), then the step runs. The generic scene for pressing, dragging or rolling a
// body without dynamics.
#include <functional>
#include <vector>

#include "engine/model.hpp"
#include "scenarios/motion.hpp"
#include "engine/world.hpp"

namespace scm {

struct PrescribedSample {
  double time = 0.0;  // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // body reference point [m]
  kernels::Wrench wrench;
  double sinkage = 0.0;     // largest h0 - zb [m]
  double area = 0.0;        // footprint area [m^2]
  double bstar = 0.0;       // of the largest patch [m]
  double displaced = 0.0;   // this step [m^3]
  double deposited = 0.0;   // this step [m^3]
  double rolling = 0.0;     // compaction + bulldozing resistance along -x, eqs (5)-(6) [N]
  double refillOnto = 0.0;        // soil added onto this body's rut this step [m^3] (trackRuts)
  double removedFromRuts = 0.0;   // soil this body removed from other bodies' ruts this step [m^3]
  std::size_t nodes = 0, patches = 0, clamped = 0, nonFinite = 0;
};

struct PrescribedResult {
  std::vector<std::vector<PrescribedSample>> series;  // per body, per step (keepSeries only)
  std::vector<int> erosionPasses;                // per step (keepSeries only)
  int erosionUnconvergedSteps = 0;
  int maxErosionPasses = 0;
};

// onStep(step index, time) runs after each step (snapshots, progress). onSamples(samples,
// erosion passes) gets each step's samples, one per body in body order, as they are made;
// with keepSeries false nothing is kept per step (memory flat over any run length: the
// caller streams what it needs).
PrescribedResult runPrescribed(const Model& m, World& w, const std::vector<Trajectory>& paths, double dt, int steps,
                     const std::function<void(std::size_t, double)>& onStep = {},
                     const std::function<void(const std::vector<PrescribedSample>&, int)>& onSamples = {},
                     bool keepSeries = true);

}  // namespace scm
