// The paper's verification (docs/equations.md §8): bevameter force-sinkage curves and Bekker parameter
// identification with the subcell footprint and the fine probe, at every resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "scenarios/bevameter.hpp"
#include "io/soil_json.hpp"

namespace {

scm::Soil dlrA() { return scm::io::readSoilFile(std::string(SCM_SOURCE_DIR) + "/datasets/soils/dlr-a.json").soil; }

}  // namespace

TEST(Bevameter, IdealCurveMatchesTheSpecReferenceValues) {
  const scm::Soil s = dlrA();
  // docs/equations.md §8: z = 0.01/0.02/0.05/0.10 m -> 91.9/142.2/253.2/391.9 N (D = 0.15 m).
  EXPECT_NEAR(scm::idealProbeForce(s, 0.15, 0.01), 91.9, 0.1);
  EXPECT_NEAR(scm::idealProbeForce(s, 0.15, 0.10), 391.9, 0.1);
  EXPECT_NEAR(scm::idealProbeForce(s, 0.30, 0.05), 843.7, 0.1);
  EXPECT_NEAR(scm::idealProbeForce(s, 0.30, 0.10), 1305.7, 0.1);
}

TEST(Bevameter, SubcellFineProbeWithinOnePercentAtEveryResolution) {
  const scm::Soil soil = dlrA();
  scm::BevameterSpec spec;
  spec.methods = {scm::kernels::FootprintMethod::Subcell};
  spec.probes = {scm::ProbeMesh::Fine};
  spec.sinkageStep = 0.0025;  // coarser sampling than the scene: the bar holds at every step
  const scm::BevameterResult r = scm::runBevameter(soil, scm::ModelOptions{}, spec);
  ASSERT_EQ(r.cases.size(), 6u);
  for (const auto& c : r.cases) {
    std::cout << "D " << c.diameter << " d " << c.resolution << " max force error " << c.maxForceError << "\n";
    EXPECT_LT(c.maxForceError, 0.01) << "D " << c.diameter << " d " << c.resolution;
  }
  ASSERT_EQ(r.identification.size(), 3u);
  for (const auto& id : r.identification) {
    const auto& f = id.identified;
    std::cout << "d " << id.resolution << " n " << f.n << " kc " << f.kc << " kphi " << f.kphi << "\n";
    EXPECT_NEAR(f.n / soil.n, 1.0, 0.01) << id.resolution;
    EXPECT_NEAR(f.kc / soil.kc, 1.0, 0.01) << id.resolution;
    EXPECT_NEAR(f.kphi / soil.kphi, 1.0, 0.01) << id.resolution;
  }
}
