#pragma once
// Analytic references printed beside scm's results (not part of the engine's model).
#include "engine/soil.hpp"

namespace scm::app {

// Bekker's static sinkage of a rigid wheel carried by its front arc, exact circular geometry
// (spec §8): the z0 with W = b \int_0^{x_f} (kc/b + kphi) z(x)^n dx, z(x) = z0 - (r - sqrt(r^2 - x^2)).
double bekkerExactSinkage(const Soil& soil, double weight, double radius, double width);

}  // namespace scm::app
