#include "apps/references.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/bekker.hpp"

namespace scm::app {

double bekkerExactSinkage(const Soil& s, double W, double r, double b, double plate) {
  auto load = [&](double z0) {
    const double xf = std::sqrt(std::max(0.0, r * r - (r - z0) * (r - z0)));
    const int n = 4000;  // midpoint rule
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double x = (k + 0.5) * xf / n;
      sum += kernels::bekkerPressure(1.0, z0 - (r - std::sqrt(r * r - x * x)), s.n);  // z^n: eq (1) per unit modulus
    }
    return b * kernels::bekkerModulus(s.kc, s.kphi, plate) * sum * xf / n;
  };
  double lo = 0.0, hi = r;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (load(mid) < W ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace scm::app
