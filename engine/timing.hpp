#pragma once
// Where a run's time goes: one steady clock per stage of the step, summed over the run.
// Reading the clock costs ~20 ns, so the dozen reads of a step stay well below 1 % of it.
// The names are the ones summary.json, `scm run` and bench/ use.
#include <chrono>
#include <cstdint>

namespace scm {

struct StageTimes {
  double pose = 0.0;          // the driver posing the bodies, the kinematics stage, the bodies' windows [s]
  double footprint = 0.0;     // heights gathered, rays, sub-cell areas [s]
  double contact = 0.0;       // patches, b*, centrality, pressure and forces [s]
  double displacement = 0.0;  // soil lowered to the bodies [s]
  double deposition = 0.0;    // displaced soil put on the border nodes [s]
  double erosion = 0.0;       // slopes relaxed to the angle of repose [s]
  double output = 0.0;        // series, snapshots and result files written [s]

  double total() const { return pose + footprint + contact + displacement + deposition + erosion + output; }
  StageTimes& operator+=(const StageTimes& o) {
    pose += o.pose, footprint += o.footprint, contact += o.contact, displacement += o.displacement;
    deposition += o.deposition, erosion += o.erosion, output += o.output;
    return *this;
  }
};

// Adds the time from its construction to its destruction to `sink` [s].
class StageClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StageClock(double& sink) : sink_(sink), start_(Clock::now()) {}
  ~StageClock() { sink_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  double& sink_;
  Clock::time_point start_;
};

// A run's timing as summary.json reports it: steps and simulated time summed over the cases
// of a run, the run's wall-clock time, and the stage times summed over cases and bodies.
struct RunTiming {
  std::uint64_t steps = 0;
  double simulatedSeconds = 0.0;  // [s]
  double wallSeconds = 0.0;       // [s]
  StageTimes stages;

  double realTimeFactor() const { return wallSeconds > 0 ? simulatedSeconds / wallSeconds : 0.0; }
};

}  // namespace scm
