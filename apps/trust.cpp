#include "apps/trust.hpp"

#include <cmath>
#include <cstdio>

namespace scm::app {

int warnUntrustedCases(const std::string& file, const io::SceneSpec& scene, const std::vector<SweepPoint>& sweep,
                       double load, const TrustLimits& limits) {
  int count = 0;
  const double window = double(scene.wheelRig().steps) * scene.wheelRig().dt - scene.wheelRig().steadyFrom;  // [s]
  auto warn = [&](const SweepPoint& p, const char* what) {
    if (scene.wheelRig().slipAngles.empty())
      std::fprintf(stderr, "scm: warning: %s: slip %.3f: %s\n", file.c_str(), p.slip, what);
    else
      std::fprintf(stderr, "scm: warning: %s: slip %.3f, slip angle %.4f rad: %s\n", file.c_str(), p.slip,
                   p.slipAngle, what);
    ++count;
  };
  // On a DEM the window is a route, not a steady state: its force, sinkage and pull follow the
  // ground, so only the checks that hold anywhere (contact, validity) apply there.
  const bool steadyTest = scene.model.base.isFlat();
  char line[512];
  for (const SweepPoint& p : sweep) {
    if (p.steadySteps == 0) continue;
    if (p.contactLostShare > 0.0) {
      std::snprintf(line, sizeof line,
                    "a wheel had no contact in %.1f %% of the steady window's steps (from %g s): its means hide "
                    "bouncing (a smaller dt or a finer carriage step steadies it)",
                    100.0 * p.contactLostShare, scene.wheelRig().steadyFrom);
      warn(p, line);
    }
    if (steadyTest && p.verticalForceMax - p.verticalForceMin > limits.forceSwing * load) {
      std::snprintf(line, sizeof line,
                    "the vertical force swings between %.4g and %.4g N over the steady window, more than %.0f %% of the "
                    "load %.4g N",
                    p.verticalForceMin, p.verticalForceMax, 100.0 * limits.forceSwing, load);
      warn(p, line);
    }
    if (steadyTest && window > 0.0 && std::abs(p.sinkageTrend) * window > limits.trend * std::abs(p.sinkage)) {
      std::snprintf(line, sizeof line,
                    "the sinkage still %s by %.3g mm/s (%.2f %% of it over the steady window from %g s): not steady; "
                    "lengthen 'duration' or move 'rig.steady_from'",
                    p.sinkageTrend > 0.0 ? "grows" : "falls", 1e3 * std::abs(p.sinkageTrend),
                    100.0 * std::abs(p.sinkageTrend) * window / std::max(std::abs(p.sinkage), 1e-300),
                    scene.wheelRig().steadyFrom);
      warn(p, line);
    }
    if (steadyTest && std::abs(p.drawbarPullDrift) > limits.drift * std::max(std::abs(p.drawbarPull), 0.05 * load)) {
      std::snprintf(line, sizeof line,
                    "the drawbar pull drifts by %.3g N across the steady window (from %g s); lengthen 'duration' or "
                    "move 'rig.steady_from'",
                    p.drawbarPullDrift, scene.wheelRig().steadyFrom);
      warn(p, line);
    }
    if (p.sinkageMax > scene.wheelRig().rig.radius) {
      std::snprintf(line, sizeof line,
                    "the wheel sinks %.1f mm, deeper than its radius %.1f mm: outside the model's validity (Bekker's "
                    "pressure-sinkage law and a footprint on the wheel's lower half); a lighter load or a wider wheel",
                    1e3 * p.sinkageMax, 1e3 * scene.wheelRig().rig.radius);
      warn(p, line);
    }
  }
  return count;
}

}  // namespace scm::app
