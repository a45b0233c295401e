#include "scenarios/slip_sweep.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <mutex>

namespace scm {

std::size_t steadyWindowSteps(double dt, int steps, double steadyFrom) {
  std::size_t windowSteps = 0;
  double clock = 0.0;
  for (int k = 0; k < steps; ++k) windowSteps += (clock += dt) >= steadyFrom;
  return windowSteps;
}

SweepAccumulator::SweepAccumulator(double slip, double slipAngle, std::size_t wheels, std::size_t windowSteps,
                                   double steadyFrom)
    : windowSteps_(windowSteps), steadyFrom_(steadyFrom) {
  p_.slip = slip;
  p_.slipAngle = slipAngle;
  p_.wheels.assign(wheels, {});
  p_.drawbarPullMin = p_.torqueMin = p_.sinkageMin = p_.verticalForceMin = 1e300;
  p_.drawbarPullMax = p_.torqueMax = p_.sinkageMax = p_.verticalForceMax = -1e300;
}

void SweepAccumulator::add(const RigSample& s, const std::vector<RigWheelSample>& wheels) {
  SweepPoint& p = p_;
  if (s.time < steadyFrom_) return;
  for (std::size_t k = 0; k < wheels.size() && k < p.wheels.size(); ++k) p.wheels[k] += wheels[k];
  // Steadiness: the second half of the window against the first.
  const int h = n_ < 0.5 * double(windowSteps_) ? 0 : 1;
  half_[h] += s.drawbarPull;
  halfCount_[h] += 1;
  n_ += 1;
  measuredSlip_ += s.slip;
  p.drawbarPull += s.drawbarPull;
  p.torque += s.torque;
  p.sinkage += s.sinkage;
  p.verticalForce += s.verticalForce;
  p.lateralForce += s.lateralForce;
  p.aligningMoment += s.aligningMoment;
  p.sidewallForce += s.sidewallForce;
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
  lost_ += contact ? 0.0 : 1.0;
  if (n_ == 1) t0_ = s.time, z0_ = s.sinkage;
  const double tt = s.time - t0_, zz = s.sinkage - z0_;
  st_ += tt, sz_ += zz, stt_ += tt * tt, stz_ += tt * zz;
}

SweepPoint SweepAccumulator::finish(bool measuredSlip) const {
  SweepPoint p = p_;
  const double n = n_;
  p.steadySteps = std::size_t(n);
  if (halfCount_[0] > 0 && halfCount_[1] > 0) p.drawbarPullDrift = half_[1] / halfCount_[1] - half_[0] / halfCount_[0];
  if (n > 1) {
    const double var = stt_ - st_ * st_ / n;
    p.sinkageTrend = var > 0.0 ? (stz_ - st_ * sz_ / n) / var : 0.0;
  }
  if (n > 0) {
    p.contactLostShare = lost_ / n;
    for (auto& wheel : p.wheels) wheel *= 1.0 / n;
    p.drawbarPull /= n;
    p.torque /= n;
    p.sinkage /= n;
    p.verticalForce /= n;
    p.lateralForce /= n;
    p.aligningMoment /= n;
    p.sidewallForce /= n;
    p.measuredSlip = measuredSlip_ / n;
    if (measuredSlip) p.slip = p.measuredSlip;  // the slip the wheel found
  } else {
    p.drawbarPullMin = p.drawbarPullMax = p.torqueMin = p.torqueMax = 0.0;
    p.sinkageMin = p.sinkageMax = p.verticalForceMin = p.verticalForceMax = 0.0;
  }
  return p;
}

std::vector<SweepPoint> runSweepCases(const Model& m, const WheelSpec& wheel, std::size_t wheels,
                                      const std::vector<double>& slips, int steps,
                                      const std::function<void(std::size_t, std::size_t)>& progress,
                                      const SweepCaseRun& runCase) {
  std::vector<double> sorted = slips;
  std::sort(sorted.begin(), sorted.end());
  std::vector<SweepPoint> out(sorted.size());
  // Progress in steps over all cases, reported every kReport steps of a case.
  constexpr int kReport = 256;
  const std::size_t totalSteps = sorted.size() * std::size_t(std::max(steps, 0));
  std::atomic<std::size_t> done{0};
  std::mutex report;
  // One model with the wheels for all cases; each case its own World.
  Model mw = m;
  mw.bodies.clear();
  for (std::size_t k = 0; k < wheels; ++k) {
    mw.bodies.emplace_back("wheel", wheel.mesh, wheel.mu, wheel.vEps);
    mw.bodies.back().setMuOfSoil(wheel.muOfSoil);
  }
  tbb::parallel_for(std::size_t(0), sorted.size(), [&](std::size_t c) {
    World w = makeWorld(mw);
    auto stepDone = [&](int i) {
      if ((i + 1) % kReport != 0 && i + 1 != steps) return;
      const std::size_t d = done += std::size_t((i + 1) % kReport == 0 ? kReport : (i + 1) % kReport);
      if (progress) {
        std::lock_guard<std::mutex> lock(report);
        progress(d, totalSteps);
      }
    };
    out[c] = runCase(c, sorted[c], mw, w, stepDone);
  });
  return out;
}

std::vector<SweepPoint> runSlipSweep(const Model& m, const WheelSpec& wheel, const RigSpec& rig,
                                     const std::vector<double>& slips, double dt, int steps, double steadyFrom,
                                     const std::function<void(std::size_t, std::size_t)>& progress,
                                     const SweepCaseDone& caseDone, const SweepSample& onSample) {
  const std::size_t windowSteps = steadyWindowSteps(dt, steps, steadyFrom);
  return runSweepCases(m, wheel, rig.wheelOffsets.size(), slips, steps, progress,
                       [&](std::size_t c, double slip, const Model& mw, World& w, const std::function<void(int)>& stepDone) {
                         RigSpec r = rig;
                         r.slip = slip;
                         RigRun run(mw, w, r, dt);
                         SweepAccumulator acc(r.slip, r.slipAngle, rig.wheelOffsets.size(), windowSteps, steadyFrom);
                         std::vector<RigWheelSample> wheels;
                         for (int i = 0; i < steps; ++i) {
                           const RigSample s = run.step(&wheels);
                           if (onSample) onSample(c, s);
                           stepDone(i);
                           acc.add(s, wheels);
                         }
                         if (caseDone) caseDone(c, r.slip, w);
                         return acc.finish(rig.spin != RigSpin::Prescribed);
                       });
}

}  // namespace scm
