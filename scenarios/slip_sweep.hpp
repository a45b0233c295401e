#pragma once
// A slip sweep on the single-wheel rig: one rig run per slip, in parallel over cases (each
// case is deterministic on its own), reduced to means and min-max bands over a steady
// window.
#include <functional>
#include <vector>

#include "engine/mesh.hpp"
#include "scenarios/rig.hpp"

namespace scm {

struct SweepPoint {
  double slip = 0.0;
  double drawbarPull = 0.0, drawbarPullMin = 0.0, drawbarPullMax = 0.0;  // [N]
  double torque = 0.0, torqueMin = 0.0, torqueMax = 0.0;                 // [N m]
  double sinkage = 0.0, sinkageMin = 0.0, sinkageMax = 0.0;              // [m]
  double verticalForce = 0.0, verticalForceMin = 0.0, verticalForceMax = 0.0;  // all wheels together [N]
  double measuredSlip = 0.0;    // the mean slip the wheels found over the window (eq. 14)
  double slipAngle = 0.0;       // the rig's slip angle [rad]
  double lateralForce = 0.0;    // mean soil force along the wheels' axle [N] (RigSample)
  double aligningMoment = 0.0;  // mean soil moment about the vertical through the axles [N m]
  double sidewallForce = 0.0;   // the side walls' part of lateralForce [N] (sidewall bulldozing)
  // Whether the window can be trusted: the share of its steps in which some wheel had no
  // vertical force (bouncing that a mean would hide), and the sinkage's trend (least-squares
  // slope over the window [m/s]: a wheel still sinking or rising is not steady).
  double contactLostShare = 0.0;
  double sinkageTrend = 0.0;
  // Mean pull over the second half of the steady window minus that over the first [N]: near
  // zero when the window is steady.
  double drawbarPullDrift = 0.0;
  std::size_t steadySteps = 0;         // samples in the steady window
  std::vector<RigWheelSample> wheels;  // per wheel: means over the steady window
  // b* of the wheels' largest patches, mean over the window and the wheels [m].
  double bstar() const {
    double sum = 0.0;
    for (const RigWheelSample& w : wheels) sum += w.bstar;
    return wheels.empty() ? 0.0 : sum / double(wheels.size());
  }
};

struct WheelSpec {
  TriangleMesh mesh;
  double mu = 0.5, vEps = 0.005;
  bool muOfSoil = false;  // tan(phi) of the soil pressed (BodyModel::muOfSoil)
};

// Called once per case when its run ends, from the thread that ran it (cases run in
// parallel: guard shared state), with the case's index in the sorted result, its slip and
// its world (the deformed terrain).
using SweepCaseDone = std::function<void(std::size_t, double, const World&)>;

// Called after every step of a case with the case's index and the step's sample, from the
// thread that runs the case. The sweep keeps no series itself (its memory stays flat over
// any run length): a caller that wants the series writes it as it comes.
using SweepSample = std::function<void(std::size_t, const RigSample&)>;

// The steady window's length in steps: the samples whose time (accumulated as the world
// does) is >= steadyFrom [s], so that its halves (for the drift) are known before the run.
std::size_t steadyWindowSteps(double dt, int steps, double steadyFrom);

// One case's means, bands, drift and trend over its steady window (samples with time >=
// steadyFrom), fed one step at a time: shared by the rig's sweep and the MuJoCo rover's.
class SweepAccumulator {
 public:
  SweepAccumulator(double slip, double slipAngle, std::size_t wheels, std::size_t windowSteps, double steadyFrom);
  void add(const RigSample& s, const std::vector<RigWheelSample>& wheels);
  // measuredSlip: the point's slip is the mean of the samples' (a wheel free to find it).
  SweepPoint finish(bool measuredSlip) const;

 private:
  SweepPoint p_;
  std::size_t windowSteps_;
  double steadyFrom_;
  double n_ = 0, measuredSlip_ = 0, lost_ = 0;
  double half_[2] = {0, 0}, halfCount_[2] = {0, 0};
  // The trend's sums, about the window's start (time) and the first sample (sinkage).
  double t0_ = 0, z0_ = 0, st_ = 0, sz_ = 0, stt_ = 0, stz_ = 0;
};

// The frame both sweeps share (the rig's and the MuJoCo rover's): the slips sorted, one case
// per slip in parallel (each deterministic on its own), each on its own World of a model that
// carries `wheels` copies of the wheel; progress in steps over all cases. runCase(c, slip,
// model, world, stepDone) runs case c and returns its point, calling stepDone(i) after its
// step i.
using SweepCaseRun =
    std::function<SweepPoint(std::size_t, double, const Model&, World&, const std::function<void(int)>&)>;
std::vector<SweepPoint> runSweepCases(const Model& m, const WheelSpec& wheel, std::size_t wheels,
                                      const std::vector<double>& slips, int steps,
                                      const std::function<void(std::size_t, std::size_t)>& progress,
                                      const SweepCaseRun& runCase);

// Runs every slip of `slips` (sorted ascending in the result) for `steps` steps of dt; the
// means and bands are over samples with time >= steadyFrom [s].
std::vector<SweepPoint> runSlipSweep(const Model& m, const WheelSpec& wheel, const RigSpec& rig,
                                     const std::vector<double>& slips, double dt, int steps, double steadyFrom,
                                     const std::function<void(std::size_t, std::size_t)>& progress = {},
                                     const SweepCaseDone& caseDone = {}, const SweepSample& onSample = {});

}  // namespace scm
