#include "engine/soil.hpp"

#include <cmath>
#include <numbers>

#include "engine/errors.hpp"
#include "kernels/bekker.hpp"

namespace scm {
namespace {

void finite(const std::string& parameter, double v) {
  if (!std::isfinite(v)) throwParameter(parameter, formatValue(v), "must be a finite number");
}

}  // namespace

void validateSoil(const Soil& s) {
  const double deg = 180.0 / std::numbers::pi;
  finite("n", s.n);
  finite("kc", s.kc);
  finite("kphi", s.kphi);
  finite("c", s.c);
  finite("phi", s.phi * deg);
  finite("repose", s.repose * deg);
  finite("b_min", s.bMin);
  finite("K", s.shearK);
  finite("reload_k0", s.reloadK0);
  finite("reload_au", s.reloadAu);
  finite("unit_weight", s.unitWeight);
  if (!(s.unitWeight >= 0.0 && s.unitWeight <= 3e4))
    throwParameter("unit_weight", formatValue(s.unitWeight),
                   "unit weight must be in [0, 3e4] N/m^3 (0: not given; 3e4: 3 t/m^3 under Earth's gravity, rock)");
  if (!(s.reloadK0 >= 0.0)) throwParameter("reload_k0", formatValue(s.reloadK0), "reloading stiffness k0 must be >= 0 Pa/m");
  if (!(s.reloadAu >= 0.0)) throwParameter("reload_au", formatValue(s.reloadAu), "reloading stiffness A_u must be >= 0 Pa/m^2");
  if (!(s.n > 0.0 && s.n <= 3.0)) throwParameter("n", formatValue(s.n), "sinkage exponent must be in (0, 3]");
  if (!(s.kphi > 0.0)) throwParameter("kphi", formatValue(s.kphi), "frictional modulus must be > 0");
  if (!(s.c >= 0.0)) throwParameter("c", formatValue(s.c), "cohesion must be >= 0 Pa");
  if (!(s.phi >= 0.0 && s.phi < std::numbers::pi / 2))
    throwParameter("phi", formatValue(s.phi * deg), "friction angle must be in [0, 90) degrees");
  if (!(s.repose >= 0.0 && s.repose < std::numbers::pi / 2))
    throwParameter("repose", formatValue(s.repose * deg), "angle of repose must be in [0, 90) degrees");
  if (!(s.bMin > 0.0)) throwParameter("b_min", formatValue(s.bMin), "smallest plate size must be > 0 m");
  if (!(s.shearK > 0.0)) throwParameter("K", formatValue(s.shearK), "shear modulus must be > 0 m");
  // Physical ranges beyond the signs. b* is never below b_min (docs/equations.md §4), and the modulus
  // kc / b + kphi is monotone in b, so it is positive for every reachable b* when it is at b_min.
  if (s.bMin > 1.0) throwParameter("b_min", formatValue(s.bMin), "smallest plate size must be <= 1 m");
  const double modulus = kernels::bekkerModulus(s.kc, s.kphi, s.bMin);  // eq (4) with gamma 1 [N/m^(n+2)]
  if (!(modulus > 0.0))
    throwParameter("kc", formatValue(s.kc),
               "the pressure modulus kc / b + kphi is " + formatValue(modulus) + " <= 0 at the smallest plate size b_min = " +
                   formatValue(s.bMin) + " m: no pressure for plates narrower than " + formatValue(-s.kc / s.kphi) + " m");
  // The pressure at 0.1 m sinkage beyond 1 GPa (the strength of rock) is no soil.
  const double p = kernels::bekkerPressure(modulus, 0.1, s.n);  // [Pa]
  if (!(p <= 1e9)) {
    const bool kcRules = std::abs(s.kc / s.bMin) > s.kphi;
    throwParameter((kcRules ? "kc" : "kphi"), formatValue(kcRules ? s.kc : s.kphi),
               "gives " + formatValue(p) + " Pa at 0.1 m sinkage (with b = b_min), beyond 1 GPa: not a soil");
  }
  if (!(s.c <= 1e7)) throwParameter("c", formatValue(s.c), "cohesion must be <= 1e7 Pa (10 MPa: soft rock)");
  if (!(s.shearK <= 1.0)) throwParameter("K", formatValue(s.shearK), "shear modulus must be <= 1 m");
}

}  // namespace scm
