// Compaction memory (issue 12, docs/model.md "Compaction memory"): each node's consolidated level
// and the pressure it carried there; soil above that level is loose, soil below it reloads
// along Wong's unloading-reloading line before it yields again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"
#include "kernels/bekker.hpp"
#include "kernels/contact_forces.hpp"
#include "test_models.hpp"

namespace {

using scm::testing::shippedSoil;

TEST(Compaction, ConsolidatedPressureReloadsThenYieldsAndLooseSoilIsSoft) {
  const double M = 6.0e6, n = 0.8, au = 5.0e9;  // modulus [N/m^(n+2)], A_u [Pa/m^2]
  double ku;
  // Never pressed, no loose soil: Bekker's law from the undisturbed surface.
  EXPECT_DOUBLE_EQ(scm::kernels::consolidatedPressure(M, n, 0, au, -0.01, 0.0, 0.0, 0.0, 0.0, ku), M * std::pow(0.01, n));
  // Pressed to 20 mm with pc; touched again: reloads along k_u d, k_u = A_u 0.02.
  const double pc = M * std::pow(0.02, n), hc = -0.02;
  const double p1 = scm::kernels::consolidatedPressure(M, n, 0, au, hc - 0.001, hc, 0.0, hc, pc, ku);
  EXPECT_NEAR(ku, au * 0.02, 1e-9 * ku);
  EXPECT_NEAR(p1, ku * 0.001, 1e-12 * pc);
  EXPECT_LT(p1, pc);
  // Stiffer than virgin loading at the same pressure (the virgin slope there n p / z).
  EXPECT_GT(ku, n * pc / 0.02);
  // Past pc it yields on along the virgin curve, continuous at pc.
  const double de = pc / ku;
  const double at = scm::kernels::consolidatedPressure(M, n, 0, au, hc - de, hc, 0.0, hc, pc, ku);
  EXPECT_NEAR(at, pc, 1e-9 * pc);
  const double past = scm::kernels::consolidatedPressure(M, n, 0, au, hc - de - 0.005, hc, 0.0, hc, pc, ku);
  EXPECT_NEAR(past, M * std::pow(0.025, n), 1e-9 * pc);
  // 5 mm of loose soil on the consolidated level: pressed 3 mm it carries its own virgin
  // pressure from its top, far less than soil at that depth below the undisturbed surface
  // gives without memory (Bekker's law with z = h0 - zc = 18 mm).
  const double loose = scm::kernels::consolidatedPressure(M, n, 0, au, hc + 0.002, hc + 0.005, 0.0, hc, pc, ku);
  EXPECT_DOUBLE_EQ(loose, M * std::pow(0.003, n));
  EXPECT_LT(loose, 0.3 * M * std::pow(0.018, n));
}

// A 0.1 m square plate pressed into LETE sand to 20 mm, lifted to 10 mm and pressed again to
// 30 mm, 0.1 mm per step; the vertical force at each step against the plate's depth.
struct Press {
  std::vector<int> depth;  // [0.1 mm]
  std::vector<int> phase;  // 0 loading, 1 unloading, 2 reloading
  std::vector<double> force;
  std::uint64_t touched = 0;
};
constexpr int kFirst = 200, kLifted = 100, kSecond = 300;  // [0.1 mm]

Press press(bool memory) {
  scm::Model m = scm::testing::drySandTerrain(0.005, 81, 81, -0.2, -0.2);
  m.soil = shippedSoil("lete-sand.json");
  m.soil.reloadAu = 5.0e9;  // [Pa/m^2]: a rebound of about a tenth of the sinkage at 20 mm
  m.options.centrality = scm::kernels::Centrality::Uniform;
  m.options.contact.friction = false;
  m.options.contact.bulldozing = false;
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  m.options.deformation.compactionMemory = memory;
  scm::World w;
  scm::addBody(m, w, scm::BodyModel("plate", scm::makePlate(0.1, 0.1, 0.02, 0.005), 0.5, 0.005));
  Press out;
  for (int k = 1; k <= kFirst; ++k) out.depth.push_back(k), out.phase.push_back(0);
  for (int k = kFirst - 1; k >= kLifted; --k) out.depth.push_back(k), out.phase.push_back(1);
  for (int k = kLifted + 1; k <= kSecond; ++k) out.depth.push_back(k), out.phase.push_back(2);
  for (int z : out.depth) {
    scm::Pose p;
    p.position = {0.0013, 0.0007, -1e-4 * z};  // off the nodes, as the bevameter's probes
    w.bodies[0].setPose(p);
    scm::step(m, w, 0.01);
    out.force.push_back(w.contacts[0].contact.total.force.z());
  }
  out.touched = w.compaction.level.touchedNodes();
  return out;
}

TEST(Compaction, APlateLoadedUnloadedAndReloadedFollowsAHysteresisLoop) {
  const Press with = press(true), without = press(false);
  // Per phase, the force at each depth [0.1 mm].
  std::vector<std::vector<double>> F(3, std::vector<double>(kSecond + 1, -1.0)), F0 = F;
  for (std::size_t k = 0; k < with.depth.size(); ++k) {
    F[std::size_t(with.phase[k])][std::size_t(with.depth[k])] = with.force[k];
    F0[std::size_t(with.phase[k])][std::size_t(with.depth[k])] = without.force[k];
  }
  const double F1 = F[0][kFirst];  // the first load's largest force
  // Loading: the virgin curve, as without memory (to the 10 nm height unit).
  for (int z = 1; z <= kFirst; ++z) EXPECT_NEAR(F[0][z], F0[0][z], 1e-5 * F1) << "depth " << z;
  // Unloading: without memory the force drops to 0 at once; with it the soil springs back
  // along the reloading line: the force falls as the plate rises, below the loading curve
  // (the loop).
  for (int z = kFirst - 1; z >= kLifted; --z) {
    EXPECT_EQ(F0[1][z], 0.0) << "depth " << z;
    EXPECT_LE(F[1][z], (z + 1 < kFirst ? F[1][z + 1] : F1) + 1e-9) << "depth " << z;
    if (F[1][z] > 0) {
      EXPECT_LT(F[1][z], F[0][z]) << "depth " << z;
    }
  }
  const double Fmid = F[1][kFirst - 10];  // 1 mm up
  EXPECT_GT(Fmid, 0.05 * F1);
  EXPECT_LT(Fmid, 0.95 * F1);
  // Reloading: the same line back up (no further sinkage: the soil is where the unloading
  // left it) until it exceeds its old load, then the virgin curve on.
  for (int z = kLifted + 1; z < kFirst; ++z) {
    EXPECT_NEAR(F[2][z], F[1][z], 0.01 * F1) << "depth " << z;
    EXPECT_LE(F[2][z], F1 * 1.001) << "depth " << z;
  }
  const double Fback = F[2][kFirst], F30 = F[2][kSecond], F30virgin = F0[2][kSecond];
  std::printf("plate 0.1 m on LETE sand: %.1f N at 20 mm; lifted 1 mm %.1f N; back at 20 mm %.1f N; at 30 mm %.1f N "
              "(without memory %.1f N)\n", F1, Fmid, Fback, F30, F30virgin);
  EXPECT_NEAR(Fback, F1, 0.01 * F1);
  EXPECT_NEAR(F30, F30virgin, 0.01 * F30virgin);
  EXPECT_GT(with.touched, 0u);
}

}  // namespace
