#pragma once
// When a wheel-rig result cannot be trusted: one warning line per finding on standard error,
// each beginning `scm: warning:` and naming the scene file, the case and the figure.
#include <string>
#include <vector>

#include "scenarios/slip_sweep.hpp"
#include "io/scene.hpp"

namespace scm::app {

// Thresholds (docs/model.md, "Whether a result can be trusted").
struct TrustLimits {
  double forceSwing = 0.5;   // vertical force max - min over the window, as a share of the load [-]
  double trend = 0.01;       // sinkage change over the window by its trend, as a share of the mean sinkage [-]
  double drift = 0.05;       // pull's half-window drift, as a share of the pull (or of 5 % of the load) [-]
};

// Returns the number of warnings printed. load: the whole carriage's W [N]. On a DEM base (a
// traverse: the window follows the ground) only the contact and validity checks apply.
int warnUntrustedCases(const std::string& file, const io::SceneSpec& scene, const std::vector<SweepPoint>& sweep,
                       double load, const TrustLimits& limits = {});

}  // namespace scm::app
