#pragma once
// The immutable half of a simulation (MuJoCo's mjModel): soil, grid, base surface, the
// bodies' meshes and friction, and the switches that choose which parts of the model a scene pays for (docs/equations.md §7).
#include <vector>

#include "engine/base_surface.hpp"
#include "engine/body_model.hpp"
#include "engine/soil.hpp"
#include "engine/soil_map.hpp"
#include "engine/terrain.hpp"
#include "kernels/centrality.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/footprint.hpp"

namespace scm {

// How the soil deforms under the bodies (docs/model.md §6): lowered to them, and where the
// displaced soil goes. Each part is a switch: off costs nothing.
struct DeformationOptions {
  bool enabled = true;           // lower the soil to the body; false: a rigid terrain (forces only)
  bool deposition = true;        // eqs (8)-(11): displaced soil onto the border nodes
  int exponent = 3;              // m of cos^m alpha (1, 3 or 5)
  // A border node takes deposit only up to the room the body leaves above it (its underside
  // less d tan(repose)); the rest goes to border nodes with room (docs/model.md, "Deposit
  // no higher than the room"). Off: the paper's rule, which lets one step fill a node past
  // it, so the drawbar pull grows with dt.
  bool depositionRoomCap = true;
  bool erosion = true;           // eqs (12)-(13): slopes relax to the angle of repose
  int erosionMaxIterations = 50; // passes per step; what is left carries over
  double erosionTolerance = 0.01;  // converged when no excess exceeds this fraction of dz_limit
  double erosionMargin = 0.05;     // how far beyond a body's window erosion may reach [m]
  int erosionTile = 16;             // nodes per side of erosion's tiles (even, 2..64)
  bool trackRuts = false;          // remember which body last lowered each node (multi-pass)
  // Compaction memory (docs/model.md): each node's consolidated level and the pressure it
  // carried there; soil added above it is loose, soil below reloads (the soil's reload_k0,
  // reload_au) before it yields again. Off: Bekker's law from the undisturbed surface.
  bool compactionMemory = false;
};

struct ModelOptions {
  kernels::FootprintMethod footprint = kernels::FootprintMethod::Subcell;
  kernels::SubcellOptions subcell;
  kernels::Centrality centrality = kernels::Centrality::Paper;
  kernels::ContactSwitches contact;  // pressure direction, bulldozing, friction
  DeformationOptions deformation;    // lowering, deposition and erosion
};

struct Model {
  Soil soil;        // the soil everywhere the map lays no other (soil index 0)
  SoilMap soilMap;  // soils laid by polygons and a raster, and layers (docs/model.md, "Soil maps")
  GridSpec grid;
  BaseSurface base = BaseSurface::flat(0.0);
  ModelOptions options;
  std::vector<BodyModel> bodies;  // mesh, BVH and friction of each body (World::bodies: where it is)
};

// Soil k of the model: 0 its own soil, else the map's.
inline const Soil& soilOf(const Model& m, std::size_t k) { return k == 0 ? m.soil : m.soilMap[k].soil; }

// Contact parameters of one body on this soil (docs/equations.md §1: mu defaults to tan phi).
kernels::ContactSoil contactSoil(const Soil& soil, double mu, double vEps);

}  // namespace scm
