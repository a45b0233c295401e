// The node rays' fast path (kernels/footprint_rays.cpp, issue 8): on a mesh in convex
// position a node's upward ray is met with last step's triangle, walking across edges, and
// only what that cannot settle goes to Embree. It must give what Embree gives for every
// node, whatever the hints hold (last step's, stale, or nonsense), and it must actually
// settle most nodes of a rolling wheel; meshes that are not convex never take it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/body_state.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/step.hpp"
#include "engine/terrain.hpp"
#include "engine/world.hpp"

namespace scm {
namespace {

TEST(NodeRayWalk, ConvexPositionOfGeneratedMeshes) {
  EXPECT_TRUE(kernels::SurfaceMesh(makeWheel(0.15, 0.1, 360, 1).vertices, makeWheel(0.15, 0.1, 360, 1).triangles).convex);
  const TriangleMesh probe = makeProbe(0.2, 0.05, 256, 0.01);
  EXPECT_TRUE(kernels::SurfaceMesh(probe.vertices, probe.triangles).convex);
  const TriangleMesh plate = makePlate(0.3, 0.2, 0.02, 0.01);
  EXPECT_TRUE(kernels::SurfaceMesh(plate.vertices, plate.triangles).convex);
  const TriangleMesh grousers = makeGrouserWheel(0.15, 0.1, 360, 1, 12, 0.01, 0.005);
  const kernels::SurfaceMesh g(grousers.vertices, grousers.triangles);
  EXPECT_FALSE(g.convex);
  EXPECT_TRUE(g.outward.empty());
}

// Every node's ray over the body's whole box, Embree only, against the fast path with the
// given hints: the same triangle (or, on a shared edge, the same height), the same height to
// float rounding, the same inside flag unless the soil is within rounding of the body.
void expectSameAsEmbree(const World& w, const Model& m, const kernels::NodeRayHints& hints, kernels::NodeRayReport* rep,
                        const char* what, int pose) {
  const BodyModel& body = m.bodies[0];
  const Eigen::Vector3d lo = w.bodies[0].worldLower(), hi = w.bodies[0].worldUpper();
  kernels::FootprintField ref, fast;
  ref.resize(windowFor(m.grid, lo.x(), lo.y(), hi.x(), hi.y(), 1));
  fast.resize(ref.win);
  std::vector<std::int64_t> units;
  gatherHeights(m.grid, m.base, w.terrain, ref.win, units, ref.h, ref.h0);
  fast.h = ref.h, fast.h0 = ref.h0;
  const kernels::NodeRayReport none = kernels::castNodeRays(body.caster(), w.bodies[0].rayFrame(), ref);
  EXPECT_EQ(none.walked, 0u);
  *rep = kernels::castNodeRays(body.caster(), w.bodies[0].rayFrame(), fast, &body.surface(), &hints);
  EXPECT_EQ(rep->walked + rep->cast + rep->outside, ref.win.size());
  for (std::size_t n = 0; n < ref.win.size(); ++n) {
    ASSERT_EQ(ref.prim[n] >= 0, fast.prim[n] >= 0) << what << " pose " << pose << " node " << n;
    if (ref.prim[n] < 0) continue;
    // Embree's distance is a float over ~0.3 m from a float origin (a few 1e-8 m each way),
    // the error growing with the surface's slope there; the walk's is in double.
    const Eigen::Vector3d& nr = ref.normal[n];
    const double slope = std::hypot(nr.x(), nr.y()) / std::max(std::abs(nr.z()), 1e-3);
    const double tol = 1e-7 * (1.0 + slope);
    EXPECT_NEAR(ref.zb[n], fast.zb[n], tol) << what << " pose " << pose << " node " << n;
    if (std::abs(ref.zb[n] - ref.h[n]) > tol) {
      EXPECT_EQ(ref.inside[n], fast.inside[n]) << what << " pose " << pose;
    }
    if (ref.prim[n] == fast.prim[n]) {  // else an edge shared by both: the height agrees, the normal need not
      EXPECT_LT((ref.normal[n] - fast.normal[n]).norm(), 1e-12);
    }
  }
}

// A rigid 1 m x 1 m grid around the origin at spacing d [m].
Model squareGrid(double d) {
  Model m;
  m.grid.spacing = d;
  m.grid.x0 = m.grid.y0 = -0.5;
  m.grid.nx = m.grid.ny = std::int64_t(std::llround(1.0 / d)) + 1;
  m.options.deformation.enabled = false;
  return m;
}

TEST(NodeRayWalk, SameAsEmbreeForAnyHintsOnARollingWheel) {
  Model m = squareGrid(0.005);
  World w;
  addBody(m, w, BodyModel("wheel", makeWheel(0.15, 0.1, 360, 1), 0.5, 0.005));
  ASSERT_TRUE(m.bodies[0].surface().convex);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int32_t> anyTriangle(-1, std::int32_t(m.bodies[0].mesh().triangles.size()) - 1);
  kernels::NodeRayHints last;  // the last pose's triangles, as the footprint stage keeps them
  std::size_t walked = 0, nodes = 0;
  for (int k = 0; k < 40; ++k) {
    Pose p;
    // Small steps (a rolling wheel: 0.4 mm and 3 mrad per step) with an odd offset and a
    // slight turn; every tenth pose jumps (a new case of a sweep).
    const double x = -0.1 + 0.0004 * k + (k % 10 == 9 ? 0.137 : 0.0), z = 0.15 - 0.02;
    p.position = {x, 0.0013 * (k % 3), z};
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.003 * k, Eigen::Vector3d::UnitY())) *
                    Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * (k % 4), Eigen::Vector3d::UnitZ()));
    w.bodies[0].setPose(p);
    kinematics(m.bodies[0], w.bodies[0]);  // the bounds for this pose (step() would do it)
    kernels::NodeRayReport rep;
    expectSameAsEmbree(w, m, last, &rep, "last pose's hints", k);
    if (k > 0 && k % 10 != 9) walked += rep.walked, nodes += rep.walked + rep.cast + rep.outside;
    // Nonsense hints: random triangles (or none) everywhere.
    kernels::NodeRayHints junk = last;
    for (auto& t : junk.prim) t = anyTriangle(rng);
    kernels::NodeRayReport ignored;
    if (!junk.prim.empty()) expectSameAsEmbree(w, m, junk, &ignored, "random hints", k);
    // This pose's triangles, laid out as the next pose will look them up.
    const Eigen::Vector3d lo = w.bodies[0].worldLower(), hi = w.bodies[0].worldUpper();
    kernels::FootprintField f;
    f.resize(windowFor(m.grid, lo.x(), lo.y(), hi.x(), hi.y(), 1));
    std::vector<std::int64_t> units;
    gatherHeights(m.grid, m.base, w.terrain, f.win, units, f.h, f.h0);
    kernels::castNodeRays(m.bodies[0].caster(), w.bodies[0].rayFrame(), f);
    last.win = f.win;
    last.prim = f.prim;
  }
  // Over the box most rays miss the wheel (its upper half's nodes hit too); of all nodes, the
  // share the walk settled after a small step is at least the share under the wheel's lower
  // half that is not near an edge.
  ASSERT_GT(nodes, 0u);
  EXPECT_GT(double(walked) / double(nodes), 0.5) << walked << " of " << nodes;
}

TEST(NodeRayWalk, NonConvexMeshesAlwaysUseEmbree) {
  Model m = squareGrid(0.01);
  World w;
  addBody(m, w, BodyModel("grousers", makeGrouserWheel(0.15, 0.1, 360, 1, 12, 0.01, 0.005), 0.5, 0.005));
  Pose p;
  p.position = {0.0, 0.0, 0.13};
  w.bodies[0].setPose(p);
  detectFootprint(m, w, 0);
  detectFootprint(m, w, 0);  // the second with hints from the first
  EXPECT_EQ(w.scratch[0].nodeRaysWalked, 0u);
  EXPECT_GT(w.scratch[0].nodeRaysCast, 0u);
}

}  // namespace
}  // namespace scm
