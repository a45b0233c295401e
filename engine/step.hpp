#pragma once
// One step (docs/model.md §7): kinematics, then for each body
//   detectFootprint -> contactForces -> planDisplacement (with deposition) -> commitDisplacement
// then erodeSoil over the union of the bodies' active regions; each stage takes the
// immutable Model and the mutable World explicitly. Bodies whose footprint windows overlap
// no other body's share no soil: their stages up to the commit run in parallel and they
// commit in body order. The others
// run one after another in body order, each seeing what those before it did.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/model.hpp"
#include "engine/world.hpp"

namespace scm {

// stage_kinematics.cpp, the first stage: every body's bounds and rays' frame from its pose.
void kinematics(const Model& m, World& w);

// stage_footprint.cpp. offsetBound [units]: at least the largest offset stored; the window
// is where the body reaches below the base's highest sample plus it (default: the terrain's).
kernels::Window footprintWindow(const Model& m, const World& w, std::size_t body, std::int32_t offsetBound);
// For callers outside step() (tests, benchmarks): runs the body's kinematics first.
void detectFootprint(const Model& m, World& w, std::size_t body);
// The same over a window footprintWindow gave for this pose and an offset bound.
void detectFootprintIn(const Model& m, World& w, std::size_t body, const kernels::Window& window);
void contactForces(const Model& m, World& w, std::size_t body);       // stage_contact.cpp
void planDisplacement(const Model& m, World& w, std::size_t body);    // stage_displacement.cpp
// stage_displacement.cpp. commitDisplacementFrom(body) stores what it can from the body's own
// thread (bodies whose windows share no patch of the terrain, no rut ledger, no compaction
// memory); commitDisplacement(body, true) then stores the rest, in body order.
void commitDisplacementFrom(World& w, std::size_t body);
void commitDisplacement(const Model& m, World& w, std::size_t body, bool fromBody = false);
// stage_erosion.cpp. beginErosionStep sizes erosion's per-body state (serial, before the
// bodies' stages); holdAndSeed(body) records what the body holds and the seeds it gives, from
// its own scratch after planDisplacement (bodies in parallel); erodeSoil relaxes the slopes,
// running holdAndSeed first for any body it has not run for this step.
void beginErosionStep(const Model& m, World& w);
void holdAndSeed(const Model& m, World& w, std::size_t body);
void erodeSoil(const Model& m, World& w);

// The kinematics stage for every body, then which bodies share no soil with any other this
// step: a body reads and writes only its footprint window (the deposit's border is inside its
// ring), so bodies whose windows (offsetBound as for footprintWindow; into `windows`) are
// disjoint from every other's are independent: 1 per body in `independent`. From the poses
// and the bound only, never the thread count. Bodies in parallel (with `affinity`, the
// partitioner their stages run with). With `later`: a body whose bounding sphere's window
// (w.bodyReach) meets no other body's is independent at once, and its kinematics and window
// are left to the caller (1 in `later`); the flags are the same either way.
void independentBodies(const Model& m, World& w, std::int32_t offsetBound, std::vector<kernels::Window>& windows,
                       std::vector<std::uint8_t>& independent, std::vector<std::uint8_t>* later = nullptr,
                       tbb::affinity_partitioner* affinity = nullptr);

// Runs the stages (kinematics first) for every body and advances w.time by dt [s]. Bodies are
// posed by the caller (a prescribed motion, a rig, the API) before the call.
void step(const Model& m, World& w, double dt);

}  // namespace scm
