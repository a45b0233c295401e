#pragma once
// Erosion to the angle of repose (spec §6, eqs (12)-(13), Olsen's thermal erosion) on a
// dense region gathered from the sparse grid: a node whose largest downhill difference to
// a 4-neighbour exceeds dz_limit = d tan(repose) sends half the excess to the neighbours
// below the limit, in proportion to their differences. Jacobi (double-buffered): every
// transfer is computed from the previous iterate as an integer outflow per direction, then
// each node gathers its neighbours' outflows; equal and opposite, race-free, exact.
#include <cstdint>
#include <vector>

#include "kernels/window.hpp"

namespace scm::kernels {

struct ErosionOptions {
  double dzLimit = 0.0;       // d tan(repose) [m]
  double tolerance = 0.0;     // converged when no excess exceeds this [m]
  int maxIterations = 100;    // per call (per step); what is left carries over
};

struct ErosionScratch {
  std::vector<std::int32_t> out;  // 4 outflows per node [units]: +x, -x, +y, -y
};

struct ErosionReport {
  int iterations = 0;           // passes run
  bool converged = false;
  double maxExcess = 0.0;       // largest remaining excess over dz_limit [m]
  std::int64_t movedUnits = 0;  // total units transferred (each transfer counted once)
};

// units[n]: height offset h - h0 in units of `unit` [m]; h0[n]: base height [m];
// frozen[n] != 0: node held by a body (neither gives nor receives). Region edges are closed.
ErosionReport erode(const Window& w, std::vector<std::int64_t>& units, const std::vector<double>& h0,
                    const std::vector<std::uint8_t>& frozen, double unit, const ErosionOptions& opt,
                    ErosionScratch& scratch);

}  // namespace scm::kernels
