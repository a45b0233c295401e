#pragma once
// A prescribed-motion run: every body moves with its constant twist (position += v dt,
// orientation rotated by omega dt) and the step runs after each move. The generic scene
// for pressing, dragging or rolling a body without dynamics.
#include <functional>
#include <vector>

#include "engine/model.hpp"
#include "engine/world.hpp"

namespace scm {

struct PressSample {
  double time = 0.0;  // [s]
  kernels::Wrench wrench;
  double sinkage = 0.0;     // largest h0 - zb [m]
  double area = 0.0;        // footprint area [m^2]
  double bstar = 0.0;       // of the largest patch [m]
  double displaced = 0.0;   // this step [m^3]
  std::size_t nodes = 0, patches = 0, clamped = 0, nonFinite = 0;
};

struct PressResult {
  std::vector<std::vector<PressSample>> series;  // per body, per step
};

PressResult runPress(const Model& m, World& w, double dt, int steps,
                     const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace scm
