#pragma once
// series.csv of a prescribed-motion run, written as the run goes so memory stays flat over
// any run length: each step's rows stream into a hidden part file, finish() moves it under
// its final name (a run that fails first leaves no half-written series.csv). What the
// summary needs is accumulated step by step: per body the last sample, the largest sinkage,
// the displaced total, the non-finite node forces, and the steady-window sums of the
// multi-pass `wheels` summary.
#include <cstdio>
#include <string>
#include <vector>

#include "scenarios/prescribed.hpp"
#include "io/scene.hpp"

namespace scm::io {

class PrescribedSeriesWriter {
 public:
  struct BodyStats {
    PrescribedSample last;
    double maxSinkage = 0.0, displaced = 0.0;  // [m], [m^3]
    std::size_t nonFinite = 0;
    // Sums over the steady window: displaced, refill ahead (added onto the rut of the body
    // before), rolling resistance, sinkage, refill this body displaced.
    double steadyDisplaced = 0.0, steadyRefill = 0.0, steadyRolling = 0.0, steadySinkage = 0.0, steadyFromRuts = 0.0;
    std::size_t steadySteps = 0;
  };

  PrescribedSeriesWriter(const std::string& dir, const SceneSpec& scene, std::vector<std::string> bodyNames);
  ~PrescribedSeriesWriter();
  PrescribedSeriesWriter(const PrescribedSeriesWriter&) = delete;
  PrescribedSeriesWriter& operator=(const PrescribedSeriesWriter&) = delete;

  // One step: a sample per body, in body order, and the step's erosion passes.
  void add(const std::vector<PrescribedSample>& samples, int erosionPasses);
  std::string finish();  // returns the path of series.csv

  const std::vector<BodyStats>& stats() const { return stats_; }
  int maxErosionPasses() const { return maxPasses_; }
  double steadyFrom() const { return t0_; }

 private:
  std::string dir_, part_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> names_;
  std::vector<BodyStats> stats_;
  std::vector<double> steadyX_;
  double t0_ = 0.0;
  int maxPasses_ = 0;
};

}  // namespace scm::io
