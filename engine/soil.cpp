#include "engine/soil.hpp"

#include <cmath>
#include <numbers>

#include "engine/errors.hpp"

namespace scm {
namespace {

void finite(const std::string& where, const char* field, double v) {
  if (!std::isfinite(v)) throwInput(where, field, formatValue(v), "must be a finite number");
}

}  // namespace

void validateSoil(const Soil& s, const std::string& where) {
  const double deg = 180.0 / std::numbers::pi;
  finite(where, "n", s.n);
  finite(where, "kc", s.kc);
  finite(where, "kphi", s.kphi);
  finite(where, "c", s.c);
  finite(where, "phi", s.phi * deg);
  finite(where, "repose", s.repose * deg);
  finite(where, "b_min", s.bMin);
  finite(where, "K", s.shearK);
  if (!(s.n > 0.0 && s.n <= 3.0)) throwInput(where, "n", formatValue(s.n), "sinkage exponent must be in (0, 3]");
  if (!(s.kphi > 0.0)) throwInput(where, "kphi", formatValue(s.kphi), "frictional modulus must be > 0");
  if (!(s.c >= 0.0)) throwInput(where, "c", formatValue(s.c), "cohesion must be >= 0 Pa");
  if (!(s.phi >= 0.0 && s.phi < std::numbers::pi / 2))
    throwInput(where, "phi", formatValue(s.phi * deg), "friction angle must be in [0, 90) degrees");
  if (!(s.repose >= 0.0 && s.repose < std::numbers::pi / 2))
    throwInput(where, "repose", formatValue(s.repose * deg), "angle of repose must be in [0, 90) degrees");
  if (!(s.bMin > 0.0)) throwInput(where, "b_min", formatValue(s.bMin), "smallest plate size must be > 0 m");
  if (!(s.shearK > 0.0)) throwInput(where, "K", formatValue(s.shearK), "shear modulus must be > 0 m");
}

}  // namespace scm
