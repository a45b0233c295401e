#pragma once
// Analytic references printed beside scm's results (not part of the engine's model).
#include "engine/soil.hpp"

namespace scm::app {

// Bekker's static sinkage of a rigid wheel carried by its front arc, exact circular geometry
// (docs/equations.md §8): the z0 with W = b \int_0^{x_f} (kc/b_p + kphi) z(x)^n dx, z(x) = z0 - (r - sqrt(r^2 - x^2)),
// b the wheel's width and b_p the plate size of Bekker's modulus: the width (Bekker's own
// choice), or the b* = 2A/U the model uses (docs/equations.md §4, eq (2)), to compare like with like.
double bekkerExactSinkage(const Soil& soil, double weight, double radius, double width, double plate);
inline double bekkerExactSinkage(const Soil& soil, double weight, double radius, double width) {
  return bekkerExactSinkage(soil, weight, radius, width, width);
}

}  // namespace scm::app
