#pragma once
// The mutable half of a simulation (MuJoCo's mjData): the touched soil, the bodies' poses
// and twists, per-body scratch reused every step, and what the last step measured.
#include <tbb/partitioner.h>

#include <bit>
#include <string>
#include <vector>

#include "engine/base_tile_cache.hpp"
#include "engine/body_state.hpp"
#include "engine/height_field.hpp"
#include "engine/model.hpp"
#include "engine/timing.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/deposition.hpp"
#include "kernels/erosion.hpp"
#include "kernels/footprint.hpp"
#include "kernels/patches.hpp"
#include "kernels/sidewall.hpp"

namespace scm {

// What one step measured for one body.
struct BodyContact {
  kernels::ContactResult contact;    // resultant force and moment and their parts
  std::size_t footprintNodes = 0;
  std::size_t patches = 0;
  double area = 0.0;                 // sum over patches of A [m^2]
  double contour = 0.0;              // sum over patches of U [m]
  double bstar = 0.0;                // b* of the largest patch [m]
  double maxSinkage = 0.0;           // largest h0 - zb over the footprint [m]
  double displacedVolume = 0.0;      // soil lowered under the body this step [m^3]
  double depositedVolume = 0.0;      // soil put on its border nodes this step [m^3]
  std::uint8_t soil = 0;             // the soil (top soil index) under most of the footprint's area
  std::size_t nonFinite = 0;         // node forces that were NaN/inf and were zeroed
  std::size_t firstNonFinite = 0;    // global index hint of the first such node
};

// One soil's part of a body's footprint this step (the nodes whose top soil it is).
struct SoilShare {
  std::size_t nodes = 0;
  double area = 0.0;                                   // sum of a_i [m^2]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // sum of the node forces [N]
};

// Per-body buffers, sized on the first steps and reused (no allocation per step after).
struct BodyScratch {
  // Soil maps (Model::soilMap not uniform): each window node's top soil, this body's contact
  // parameters per soil, and what each soil's nodes carried this step.
  std::vector<std::uint8_t> nodeSoil;
  std::vector<double> soilCrossings;  // the map's fill scratch
  std::vector<kernels::ContactSoil> soils;
  std::vector<double> soilThickness;
  std::vector<std::uint8_t> soilBelow;
  std::vector<SoilShare> soilShares;
  // Compaction memory: each footprint node's consolidated level [m] and pressure [Pa] as the
  // step found them, and the modulus gamma (kc/b* + kphi) its pressure used.
  std::vector<double> memLevel, memPressure, memModulus;
  kernels::FootprintField field;
  kernels::PatchSet patches;
  std::vector<double> gamma, pressure;
  std::vector<Eigen::Vector3d> force;
  std::vector<Eigen::Vector3d> vertices, vertexNormals;  // columns method
  std::vector<std::int64_t> units;      // offsets h - h0 over the window [units]
  std::vector<std::int64_t> removed;    // units lowered per node this step
  std::vector<std::int64_t> deposit;    // units deposited per node this step
  std::vector<std::uint8_t> lowered;    // node lowered to the body this step
  std::vector<std::uint8_t> room;       // the body leaves room for deposit above the node
  std::vector<std::int64_t> capacity;   // how far deposit may raise the node [units] (room cap)
  std::vector<std::int64_t> depositOriginal;  // the deposit before the room cap [units]
  kernels::DepositionScratch deposition;
  // Janosi-Hanamoto shear displacement: this step's (window-indexed) and the last step's
  // with the window it was laid out in.
  std::vector<double> shearBefore, shearAfter, shearLast;
  kernels::Window shearWindow;
  kernels::TraceScratch trace;          // the traced sub-cell footprint's buffers
  // Sidewall bulldozing: this step's steep faces below the soil's highest, the ground-fixed
  // displacement they have pushed the soil beside them, and the kernel's buffers.
  std::vector<kernels::SidewallFace> sidewallFaces;
  kernels::SidewallState sidewall;
  kernels::SidewallScratch sidewallScratch;
  kernels::NodeRayHints rayHints;       // last step's hit triangle per node (node rays' fast path)
  std::uint64_t footprintSteps = 0;     // sub-cell footprints computed
  std::uint64_t footprintFallbacks = 0; // of those, the ones the trace left to the sampled lattice
  std::uint64_t nodeRaysWalked = 0;     // node rays the convex fast path settled (rays, subcell)
  std::uint64_t nodeRaysCast = 0;       // node rays cast with Embree
  std::uint64_t nodeRaysOutside = 0;    // nodes beyond the body's bounds (no ray)
  // The nodes the commit writes, as planned: window index, the new offset [units] and the
  // units deposited (the first depositChanges entries) or lowered (the rest).
  struct NodeChange {
    std::int32_t k;
    std::int32_t units;
    std::int64_t amount;
  };
  std::vector<NodeChange> changes;
  std::size_t depositChanges = 0;
  // A commit from the body's own thread (commitDisplacementFrom): the changes whose patch of
  // the terrain held no stored node yet, left to commitDisplacement, and the largest offset
  // it stored [units].
  std::vector<NodeChange> unstored;
  std::int32_t storedMax = 0;
  std::int64_t removedTotal = 0;        // units planned to be lowered this step (0: nothing to commit)
  bool depositGiven = false;            // the planned deposit holds all of it
  StageTimes timing;                    // this body's stages this step [s]
};

// The erosion pass's buffers (reused from step to step) and what its last step did.
struct ErosionState {
  kernels::ErosionSeeds seeds;                       // a step's seeds (all groups)
  std::vector<kernels::ErosionNode> carry;           // nodes the last step left unsettled (seeds of the next)
  // Per body: the nodes it holds (presses, or sits less than dz_limit above) over its window,
  // this step and the last (a node it lets go of is a seed).
  std::vector<std::vector<std::uint8_t>> held, heldLast;
  std::vector<kernels::Window> heldWindow, heldWindowLast;
  std::vector<kernels::Window> reach;                // per body: its last non-empty window grown by erosion_margin
  std::vector<std::vector<kernels::ErosionNode>> bodySeeds;  // per body: the seeds it gave this step
  std::vector<std::vector<std::uint8_t>> bodyRow;    // per body: one row of its window (scratch)
  std::vector<std::uint8_t> prepared;                // per body: holdAndSeed ran for this step
  // Bodies whose erosion domains cannot meet (their reach's tiles are more than one tile
  // apart) relax as separate problems, in parallel: per such group its own tiles, seeds and
  // read buffers.
  struct Change {
    std::int64_t i, j;     // global node
    std::int64_t units;    // added to its offset [units]
  };
  struct Group {
    kernels::ErosionScratch scratch;   // its tiles and seeds
    std::vector<std::int64_t> block;   // one tile's offsets as read [units]
    std::vector<double> baseRow;       // one row of a tile's base heights [m]
    std::vector<std::uint8_t> soilBlock;  // one tile's soils (a soil map)
    std::vector<double> soilCrossings;    // scratch for laying them
    BaseTileCache baseCache;           // base heights [units] of the tiles it loaded lately
    kernels::ErosionReport report;     // what its relaxation did this step
    std::vector<Change> changes;       // the nodes it changed this step, in tile order
    // Written back from its own thread (erodeSoil): the changes whose patch of the terrain held
    // no stored node yet (left to the write-back on one thread), the largest offset stored
    // [units] and the units its changes add up to.
    std::vector<Change> unstored;
    std::int32_t storedMax = 0;
    std::int64_t netUnits = 0;
  };
  std::vector<Group> groups;
  struct TileRect {
    std::int64_t ti0, tj0, ti1, tj1;  // tiles [ti0, ti1] x [tj0, tj1]
  };
  std::vector<TileRect> reachTiles;                   // per body: the tiles its reach covers
  std::vector<int> groupOf;                           // per body: its group (-1: no reach yet)
  std::vector<int> groupRoot;                         // union-find scratch for the groups
  std::vector<double> soilDzLimit, soilTolerance;     // a soil map's dz_limit and tolerance per soil [m]
  int iterations = 0;          // passes this step
  bool converged = true;       // nothing over the tolerance left this step
  double maxExcess = 0.0;      // largest remaining excess [m]
  double movedVolume = 0.0;    // volume transferred this step [m^3]
  std::int64_t netUnits = 0;   // change of the soil's total this step (0: exact)
  std::size_t tiles = 0;       // tiles loaded this step
  std::size_t tileSweeps = 0;  // tiles taking part this step, summed over its passes
  std::size_t nodeVisits = 0;  // nodes looked at this step, summed over its passes
  // The same summed over the run, for the summary (passes per step, where its time goes).
  struct Totals {
    std::uint64_t steps = 0;       // steps that ran erosion
    std::uint64_t passes = 0;      // passes (the largest group's each step)
    std::uint64_t tileSweeps = 0;  // tiles taking part, summed over passes
    std::uint64_t nodeVisits = 0;  // nodes looked at, summed over passes
    std::uint64_t capped = 0;      // steps that stopped at the pass cap
  } totals;
};

// Multi-pass bookkeeping: which body last lowered each node, the soil added (deposited or
// eroded) onto each node since it was last lowered, and so how much of what each body
// removes is such refill rather than soil no body had pressed before. Only kept when
// ModelOptions::deformation.trackRuts is on; the per-node state lives in two NodeGrids (the
// terrain's sparse layout), so it follows the touched area and costs nothing when off.
struct RutLedger {
  NodeGrid<std::int32_t> owner;    // node -> 1 + the body that last lowered it (0: none yet)
  NodeGrid<std::int64_t> pending;  // node -> units added since it was last lowered
  std::vector<std::int64_t> refillOnto;       // per body: net units added onto nodes it lowered last
  std::vector<std::int64_t> removedFromRuts;  // per body: units it removed that were refill
  std::vector<std::int64_t> refillStep, removedStep;  // the same, this step only

  void added(std::int64_t i, std::int64_t j, std::int64_t units);  // deposition or erosion
  void lowered(std::size_t body, std::int64_t i, std::int64_t j, std::int64_t units);
  std::uint64_t memoryBytes() const { return owner.memoryBytes() + pending.memoryBytes(); }
};

// Compaction memory (ModelOptions::deformation.compactionMemory): per node the consolidated
// level h_c as an offset from the base [units] (0 where no body pressed below the base: the
// undisturbed surface), and the largest pressure it carried there [Pa] (a double's bits, so
// that the contact finds exactly what the displacement kept). Sparse: only nodes a body
// lowered hold a value.
struct CompactionMemory {
  NodeGrid<std::int32_t> level;
  NodeGrid<std::int64_t> pressure;
  double pressureAt(std::int64_t i, std::int64_t j) const { return std::bit_cast<double>(pressure.get(i, j)); }
  void setPressure(std::int64_t i, std::int64_t j, double p) { pressure.set(i, j, std::bit_cast<std::int64_t>(p)); }
  std::uint64_t memoryBytes() const { return level.memoryBytes() + pressure.memoryBytes(); }
};

struct World {
  HeightField terrain;                // the soil's height field: offsets from the base surface
  std::vector<BodyState> bodies;      // one per Model::bodies entry: pose, twist, derived bounds
  std::vector<BodyScratch> scratch;   // one per body
  std::vector<BodyContact> contacts;  // one per body, from the last step
  double time = 0.0;                  // [s]
  double dt = 0.0;                    // the current step [s]
  ErosionState erosion;
  RutLedger ruts;
  CompactionMemory compaction;
  double displacedTotal = 0.0;        // [m^3] over all steps
  double depositedTotal = 0.0;        // [m^3] over all steps
  double erodedMovedTotal = 0.0;      // [m^3] moved by erosion over all steps
  std::int64_t erodedNetUnits = 0;    // net change of soil by erosion over all steps (exactly 0)
  std::uint64_t steps = 0;            // steps run
  StageTimes timing;                  // wall time per stage, summed over the steps [s]
  std::vector<std::uint8_t> independent;  // per body: shares no soil with another this step
  std::vector<std::size_t> parallelSet;   // those bodies, in body order
  std::vector<kernels::Window> bodyWindows;  // per body: its footprint window as the step found it
  // Per body: the window of its bounding sphere (holds its footprint window), and 1 when its
  // kinematics and footprint window are left to its own parallel task (no other body's sphere
  // window meets its own).
  std::vector<kernels::Window> bodyReach;
  std::vector<std::uint8_t> windowLater;
  // Which thread ran which body (or erosion group) last step: the next step gives it the same
  // one, so a body's buffers stay in that core's cache instead of moving between cores.
  struct Affinity {  // a partitioner that a moved or copied World starts afresh
    tbb::affinity_partitioner p;
    Affinity() = default;
    Affinity(const Affinity&) {}
    Affinity& operator=(const Affinity&) { return *this; }
  };
  Affinity bodyAffinity, erosionAffinity;
};

// Adds a body: its model to m.bodies, its state (posed at the origin, kinematics done) and
// per-body buffers to w. Returns its index. Used while a simulation is assembled, before
// its first step.
std::size_t addBody(Model& m, World& w, BodyModel body);

// A fresh World for a Model that holds its bodies already (MuJoCo's mj_makeData): one state per
// body, posed at the origin, and its buffers. Many Worlds can share one Model (a sweep's cases).
World makeWorld(const Model& m);

}  // namespace scm
