#include "scenarios/slip_sweep.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <mutex>

namespace scm {

std::vector<SweepPoint> runSlipSweep(const Model& m, const WheelSpec& wheel, const RigSpec& rig,
                                     const std::vector<double>& slips, double dt, int steps, double steadyFrom,
                                     const std::function<void(std::size_t, std::size_t)>& progress,
                                     const SweepCaseDone& caseDone, const SweepSample& onSample) {
  std::vector<double> sorted = slips;
  std::sort(sorted.begin(), sorted.end());
  std::vector<SweepPoint> out(sorted.size());
  // The steady window's length, from the same time accumulation the world does, so that
  // its halves (for the drift) are known before the run.
  std::size_t windowSteps = 0;
  double clock = 0.0;
  for (int k = 0; k < steps; ++k) windowSteps += (clock += dt) >= steadyFrom;
  // Progress in steps over all cases, reported every kReport steps of a case.
  constexpr int kReport = 256;
  const std::size_t totalSteps = sorted.size() * std::size_t(std::max(steps, 0));
  std::atomic<std::size_t> done{0};
  std::mutex report;
  // One model with the rig's wheels for all cases; each case its own World.
  Model mw = m;
  mw.bodies.clear();
  for (std::size_t k = 0; k < rig.wheelOffsets.size(); ++k) {
    mw.bodies.emplace_back("wheel", wheel.mesh, wheel.mu, wheel.vEps);
    mw.bodies.back().setMuOfSoil(wheel.muOfSoil);
  }
  tbb::parallel_for(std::size_t(0), sorted.size(), [&](std::size_t c) {
    World w = makeWorld(mw);
    RigSpec r = rig;
    r.slip = sorted[c];
    SweepPoint& p = out[c];
    p.slip = r.slip;
    p.slipAngle = r.slipAngle;
    p.wheels.assign(rig.wheelOffsets.size(), {});
    RigRun run(mw, w, r, dt);
    std::vector<RigWheelSample> wheels;
    double n = 0, measuredSlip = 0;
    double half[2] = {0, 0}, halfCount[2] = {0, 0};
    p.drawbarPullMin = p.torqueMin = p.sinkageMin = p.verticalForceMin = 1e300;
    p.drawbarPullMax = p.torqueMax = p.sinkageMax = p.verticalForceMax = -1e300;
    double lost = 0;
    // The trend's sums, about the window's start (time) and the first sample (sinkage).
    double t0 = 0, z0 = 0, st = 0, sz = 0, stt = 0, stz = 0;
    for (int i = 0; i < steps; ++i) {
      const RigSample s = run.step(&wheels);
      if (onSample) onSample(c, s);
      if ((i + 1) % kReport == 0 || i + 1 == steps) {
        const std::size_t d = done += std::size_t((i + 1) % kReport == 0 ? kReport : (i + 1) % kReport);
        if (progress) {
          std::lock_guard<std::mutex> lock(report);
          progress(d, totalSteps);
        }
      }
      if (s.time < steadyFrom) continue;
      for (std::size_t k = 0; k < wheels.size(); ++k) p.wheels[k] += wheels[k];
      // Steadiness: the second half of the window against the first.
      const int h = n < 0.5 * double(windowSteps) ? 0 : 1;
      half[h] += s.drawbarPull;
      halfCount[h] += 1;
      n += 1;
      measuredSlip += s.slip;
      p.drawbarPull += s.drawbarPull;
      p.torque += s.torque;
      p.sinkage += s.sinkage;
      p.verticalForce += s.verticalForce;
      p.lateralForce += s.lateralForce;
      p.aligningMoment += s.aligningMoment;
      p.drawbarPullMin = std::min(p.drawbarPullMin, s.drawbarPull);
      p.drawbarPullMax = std::max(p.drawbarPullMax, s.drawbarPull);
      p.torqueMin = std::min(p.torqueMin, s.torque);
      p.torqueMax = std::max(p.torqueMax, s.torque);
      p.sinkageMin = std::min(p.sinkageMin, s.sinkage);
      p.sinkageMax = std::max(p.sinkageMax, s.sinkage);
      p.verticalForceMin = std::min(p.verticalForceMin, s.verticalForce);
      p.verticalForceMax = std::max(p.verticalForceMax, s.verticalForce);
      bool contact = true;
      for (const RigWheelSample& wk : wheels) contact = contact && wk.verticalForce > 0.0;
      lost += contact ? 0.0 : 1.0;
      if (n == 1) t0 = s.time, z0 = s.sinkage;
      const double tt = s.time - t0, zz = s.sinkage - z0;
      st += tt, sz += zz, stt += tt * tt, stz += tt * zz;
    }
    if (caseDone) caseDone(c, r.slip, w);
    p.steadySteps = std::size_t(n);
    if (halfCount[0] > 0 && halfCount[1] > 0) p.drawbarPullDrift = half[1] / halfCount[1] - half[0] / halfCount[0];
    if (n > 1) {
      const double var = stt - st * st / n;
      p.sinkageTrend = var > 0.0 ? (stz - st * sz / n) / var : 0.0;
    }
    if (n > 0) {
      p.contactLostShare = lost / n;
      for (auto& wheel : p.wheels) wheel *= 1.0 / n;
      p.drawbarPull /= n;
      p.torque /= n;
      p.sinkage /= n;
      p.verticalForce /= n;
      p.lateralForce /= n;
      p.aligningMoment /= n;
      if (rig.spin != RigSpin::Prescribed) p.slip = measuredSlip / n;  // the slip the wheel found
    }
  });
  return out;
}

}  // namespace scm
