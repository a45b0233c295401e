#pragma once
// Soil parameters (spec §1, Tab. 1). Angles are radians in code, degrees in files.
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
};

// Throws InputError naming `where`, the field and the value for anything outside its
// physical range: n <= 0 or > 3, phi outside [0, 90 deg), c < 0, kphi <= 0, NaN.
// fieldPrefix (e.g. "soil.") is put before each field name, for soils inline in a scene.
void validateSoil(const Soil& s, const std::string& where, const std::string& fieldPrefix = "");

}  // namespace scm
