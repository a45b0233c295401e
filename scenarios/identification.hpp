#pragma once
// Bekker parameter identification from plate tests (docs/equations.md §8, the paper's Tab. 2): with the
// plates' nominal geometry p = F/(pi r^2) and b = r, fit ln p = ln K_b + n ln z jointly
// over all plates (one ln K per plate, one n), then K_b = kc/b + kphi.
#include <vector>

namespace scm {

struct PlateCurve {
  double b = 0.0;              // plate size: the radius [m]
  std::vector<double> z;       // sinkage [m], > 0
  std::vector<double> p;       // mean pressure F/(pi r^2) [Pa], > 0
};

struct BekkerFit {
  double n = 0.0, kc = 0.0, kphi = 0.0;
  std::vector<double> K;  // fitted K_b per plate [N/m^(n+2)]
};

// Needs at least two plates of different size; points with z or p <= 0 are skipped.
BekkerFit identifyBekker(const std::vector<PlateCurve>& plates);

}  // namespace scm
