#include "engine/slip_sweep.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <mutex>

namespace scm {

std::vector<SweepPoint> runSlipSweep(const Model& m, const WheelSpec& wheel, const RigSpec& rig,
                                     const std::vector<double>& slips, double dt, int steps, double steadyFrom,
                                     const std::function<void(std::size_t, std::size_t)>& progress,
                                     const SweepCaseDone& caseDone) {
  std::vector<double> sorted = slips;
  std::sort(sorted.begin(), sorted.end());
  std::vector<SweepPoint> out(sorted.size());
  std::atomic<std::size_t> done{0};
  std::mutex report;
  tbb::parallel_for(std::size_t(0), sorted.size(), [&](std::size_t c) {
    World w;
    for (std::size_t k = 0; k < rig.wheelOffsets.size(); ++k) w.addBody(Body("wheel", wheel.mesh, wheel.mu, wheel.vEps));
    RigSpec r = rig;
    r.slip = sorted[c];
    SweepPoint& p = out[c];
    p.slip = r.slip;
    std::vector<std::vector<RigWheelSample>> perWheel;
    p.series = runRig(m, w, r, dt, steps, {}, &perWheel);
    if (caseDone) caseDone(c, r.slip, w);
    p.wheels.assign(perWheel.size(), {});
    for (std::size_t k = 0; k < perWheel.size(); ++k) {
      double count = 0;
      for (std::size_t i = 0; i < perWheel[k].size(); ++i)
        if (p.series[i].time >= steadyFrom) {
          p.wheels[k] += perWheel[k][i];
          ++count;
        }
      if (count > 0) p.wheels[k] *= 1.0 / count;
    }
    double n = 0, measuredSlip = 0;
    p.drawbarPullMin = p.torqueMin = p.sinkageMin = 1e300;
    p.drawbarPullMax = p.torqueMax = p.sinkageMax = -1e300;
    for (const RigSample& s : p.series) {
      if (s.time < steadyFrom) continue;
      n += 1;
      measuredSlip += s.slip;
      p.drawbarPull += s.drawbarPull;
      p.torque += s.torque;
      p.sinkage += s.sinkage;
      p.verticalForce += s.verticalForce;
      p.drawbarPullMin = std::min(p.drawbarPullMin, s.drawbarPull);
      p.drawbarPullMax = std::max(p.drawbarPullMax, s.drawbarPull);
      p.torqueMin = std::min(p.torqueMin, s.torque);
      p.torqueMax = std::max(p.torqueMax, s.torque);
      p.sinkageMin = std::min(p.sinkageMin, s.sinkage);
      p.sinkageMax = std::max(p.sinkageMax, s.sinkage);
    }
    // Steadiness: the second half of the window against the first.
    double half[2] = {0, 0}, halfCount[2] = {0, 0}, seen = 0;
    for (const RigSample& s : p.series) {
      if (s.time < steadyFrom) continue;
      const int h = seen++ < 0.5 * n ? 0 : 1;
      half[h] += s.drawbarPull;
      halfCount[h] += 1;
    }
    if (halfCount[0] > 0 && halfCount[1] > 0) p.drawbarPullDrift = half[1] / halfCount[1] - half[0] / halfCount[0];
    if (n > 0) {
      p.drawbarPull /= n;
      p.torque /= n;
      p.sinkage /= n;
      p.verticalForce /= n;
      if (rig.spin != RigSpin::Prescribed) p.slip = measuredSlip / n;  // the slip the wheel found
    }
    const std::size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(report);
      progress(d, sorted.size());
    }
  });
  return out;
}

}  // namespace scm
