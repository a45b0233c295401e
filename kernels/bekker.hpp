#pragma once
// Bekker's pressure-sinkage law, the one place scm writes it (the paper's eq (1); eq (4) scales
// it by the centrality gamma): p = (kc / b + kphi) z^n, with z the sinkage below the undisturbed
// surface [m], b the plate's (or patch's, b*) characteristic size [m], n [-] the exponent,
// kc [N/m^(n+1)] and kphi [N/m^(n+2)] the cohesive and frictional moduli (docs/model.md §4).
#include <cmath>

namespace scm::kernels {

// kc / b + kphi [N/m^(n+2)].
inline double bekkerModulus(double kc, double kphi, double b) { return kc / b + kphi; }

// modulus z^n for a sinkage z > 0, else 0 [Pa] (modulus from bekkerModulus, times gamma or a
// plate area where the caller needs a weighted pressure or a force).
inline double bekkerPressure(double modulus, double z, double n) { return z > 0.0 ? modulus * std::pow(z, n) : 0.0; }

}  // namespace scm::kernels
