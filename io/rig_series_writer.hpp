#pragma once
// rig_series.csv written as a sweep runs, so memory stays flat over any run length: each
// case streams its rows (every `every`-th step) into a hidden part file of its own, and
// finish() joins the parts in case order under the final name. A run that fails before
// finish() leaves neither the parts nor a half-written rig_series.csv.
#include <cstdio>
#include <string>
#include <vector>

#include "scenarios/mujoco_rover.hpp"
#include "scenarios/rig.hpp"

namespace scm::io {

// The streaming: one hidden part file per case, joined in case order under `name` with
// `header` as the first line by finish().
class CaseSeriesWriter {
 public:
  CaseSeriesWriter(const std::string& dir, const char* name, const char* header, const std::vector<double>& caseSlips,
                   int every);
  ~CaseSeriesWriter();
  CaseSeriesWriter(const CaseSeriesWriter&) = delete;
  CaseSeriesWriter& operator=(const CaseSeriesWriter&) = delete;
  std::string finish();  // returns the path of the joined file

 protected:
  // Whether case c's current step is one to write (every `every`-th); counts the step.
  bool due(std::size_t c);
  double slipOf(std::size_t c) const { return parts_[c].slip; }
  std::FILE* fileOf(std::size_t c) const { return parts_[c].file; }

 private:
  struct Part {
    std::string path;
    std::FILE* file = nullptr;
    double slip = 0.0;
    std::size_t step = 0;
  };
  std::string dir_;
  const char* name_;
  const char* header_;
  int every_;
  std::vector<Part> parts_;
  void close();
};

class RigSeriesWriter : public CaseSeriesWriter {
 public:
  // soilLabels: the soil map's labels by index (the `soil` column); empty: "default".
  RigSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every,
                  std::vector<std::string> soilLabels = {});
  // One step of case c. Each case must be fed from one thread at a time (the sweep runs a
  // case on one thread); different cases may be fed concurrently.
  void add(std::size_t c, const RigSample& s);

 private:
  std::vector<std::string> labels_;
};

// rover_series.csv: the MuJoCo rover's chassis and each wheel's load, sinkage, forces,
// steering and spin, per step (every `every`-th), as RigSeriesWriter streams rig_series.csv.
class RoverSeriesWriter : public CaseSeriesWriter {
 public:
  RoverSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every);
  void add(std::size_t c, const RoverState& s, const std::vector<RigWheelSample>& wheels);
};

}  // namespace scm::io
