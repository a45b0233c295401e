#pragma once
// One step (spec §7): for each body, in a fixed order,
//   detectFootprint -> contactForces -> displaceSoil (with deposition)
// then erodeSoil over the union of the bodies' active regions; each stage takes the
// immutable Model and the mutable World explicitly.
#include <cstddef>

#include "engine/model.hpp"
#include "engine/world.hpp"

namespace scm {

void detectFootprint(const Model& m, World& w, std::size_t body);  // stage_footprint.cpp
void contactForces(const Model& m, World& w, std::size_t body);    // stage_contact.cpp
void displaceSoil(const Model& m, World& w, std::size_t body);     // stage_displacement.cpp
void erodeSoil(const Model& m, World& w);                          // stage_erosion.cpp

// Runs the stages for every body and advances w.time by dt [s]. Bodies are posed by the
// caller (a prescribed motion or a rig) before the call.
void step(const Model& m, World& w, double dt);

}  // namespace scm
