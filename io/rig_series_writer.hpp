#pragma once
// rig_series.csv written as a sweep runs, so memory stays flat over any run length: each
// case streams its rows (every `every`-th step) into a hidden part file of its own, and
// finish() joins the parts in case order under the final name. A run that fails before
// finish() leaves neither the parts nor a half-written rig_series.csv.
#include <cstdio>
#include <string>
#include <vector>

#include "scenarios/rig.hpp"

namespace scm::io {

class RigSeriesWriter {
 public:
  // soilLabels: the soil map's labels by index (the `soil` column); empty: "default".
  RigSeriesWriter(const std::string& dir, const std::vector<double>& caseSlips, int every,
                  std::vector<std::string> soilLabels = {});
  ~RigSeriesWriter();
  RigSeriesWriter(const RigSeriesWriter&) = delete;
  RigSeriesWriter& operator=(const RigSeriesWriter&) = delete;

  // One step of case c. Each case must be fed from one thread at a time (the sweep runs a
  // case on one thread); different cases may be fed concurrently.
  void add(std::size_t c, const RigSample& s);
  std::string finish();  // returns the path of rig_series.csv

 private:
  struct Part {
    std::string path;
    std::FILE* file = nullptr;
    double slip = 0.0;
    std::size_t step = 0;
  };
  std::string dir_;
  int every_;
  std::vector<std::string> labels_;
  std::vector<Part> parts_;
  void close();
};

}  // namespace scm::io
