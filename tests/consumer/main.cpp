// Presses a probe into DLR-A through the installed library and checks the force against
// the ideal Bekker curve: exit 0 only if the installed headers, libraries and
// dependencies all work together.
#include <cmath>
#include <cstdio>

#include "scenarios/bevameter.hpp"

int main() {
  scm::Soil soil;
  soil.n = 0.63;
  soil.kc = 2370;
  soil.kphi = 63000;
  soil.c = 880;
  soil.phi = 24.8 * 3.141592653589793 / 180;
  soil.repose = soil.phi;
  scm::validateSoil(soil);
  scm::BevameterSpec spec;
  spec.maxSinkage = 0.02;
  spec.sinkageStep = 0.01;
  const scm::BevameterCase c =
      scm::runProbeCase(soil, scm::ModelOptions{}, spec, 0.15, 0.01, scm::kernels::FootprintMethod::Subcell,
                        scm::ProbeMesh::Fine);
  const double err = c.force.back() / c.ideal.back() - 1;
  std::printf("consumer: F = %.3f N at z = %.3f m, ideal %.3f N, error %.2e\n", c.force.back(), c.sinkage.back(),
              c.ideal.back(), err);
  return std::abs(err) < 0.01 ? 0 : 1;
}
