#pragma once
// Soil parameters (docs/equations.md §1, Tab. 1). Angles are radians in code, degrees in files.
#include <string>

namespace scm {

struct Soil {
  std::string name;
  double n = 1.0;        // sinkage exponent [-], (0, 3]
  double kc = 0.0;       // cohesive modulus [N/m^(n+1)] (may be negative: DLR-D)
  double kphi = 0.0;     // frictional modulus [N/m^(n+2)], > 0
  double c = 0.0;        // cohesion [Pa], >= 0
  double phi = 0.0;      // internal friction angle [rad], [0, 90 deg)
  double repose = 0.0;   // angle of repose [rad], default phi
  double bMin = 0.02;    // smallest plate size for Bekker's law [m], > 0
  double shearK = 0.01;  // Janosi-Hanamoto shear modulus K [m] (extension only), > 0
  // Unloading and reloading (compaction memory, docs/model.md): Wong's repetitive-loading
  // stiffness k_u = k0 + A_u z_u, z_u the sinkage the soil was pressed to. Both 0: rigid
  // reloading (the soil answers at its old pressure as soon as it is touched again).
  double reloadK0 = 0.0;  // k0 [Pa/m], >= 0
  double reloadAu = 0.0;  // A_u [Pa/m^2], >= 0
  // Unit weight gamma = rho g [N/m^3], [0, 3e4]: the weight in Hegedus' passive pressure on
  // near-vertical faces (sidewall bulldozing, docs/model.md). 0: not given (a scene that
  // switches sidewall bulldozing on refuses such a soil).
  double unitWeight = 0.0;
};

// Throws ParameterError naming the parameter (n, kc, kphi, c, phi, repose, b_min, K) and its
// value for anything outside its physical range: n <= 0 or > 3, phi outside [0, 90 deg), c < 0,
// kphi <= 0, NaN, ... (the reader of a soil file adds the file with withSource).
void validateSoil(const Soil& s);

}  // namespace scm
