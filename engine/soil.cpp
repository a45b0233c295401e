#include "engine/soil.hpp"

#include <cmath>
#include <numbers>

#include "engine/errors.hpp"

namespace scm {
namespace {

void finite(const std::string& where, const std::string& field, double v) {
  if (!std::isfinite(v)) throwInput(where, field, formatValue(v), "must be a finite number");
}

}  // namespace

void validateSoil(const Soil& s, const std::string& where, const std::string& pre) {
  const double deg = 180.0 / std::numbers::pi;
  finite(where, pre + "n", s.n);
  finite(where, pre + "kc", s.kc);
  finite(where, pre + "kphi", s.kphi);
  finite(where, pre + "c", s.c);
  finite(where, pre + "phi", s.phi * deg);
  finite(where, pre + "repose", s.repose * deg);
  finite(where, pre + "b_min", s.bMin);
  finite(where, pre + "K", s.shearK);
  if (!(s.n > 0.0 && s.n <= 3.0)) throwInput(where, pre + "n", formatValue(s.n), "sinkage exponent must be in (0, 3]");
  if (!(s.kphi > 0.0)) throwInput(where, pre + "kphi", formatValue(s.kphi), "frictional modulus must be > 0");
  if (!(s.c >= 0.0)) throwInput(where, pre + "c", formatValue(s.c), "cohesion must be >= 0 Pa");
  if (!(s.phi >= 0.0 && s.phi < std::numbers::pi / 2))
    throwInput(where, pre + "phi", formatValue(s.phi * deg), "friction angle must be in [0, 90) degrees");
  if (!(s.repose >= 0.0 && s.repose < std::numbers::pi / 2))
    throwInput(where, pre + "repose", formatValue(s.repose * deg), "angle of repose must be in [0, 90) degrees");
  if (!(s.bMin > 0.0)) throwInput(where, pre + "b_min", formatValue(s.bMin), "smallest plate size must be > 0 m");
  if (!(s.shearK > 0.0)) throwInput(where, pre + "K", formatValue(s.shearK), "shear modulus must be > 0 m");
}

}  // namespace scm
