#pragma once
// The immutable half of a simulation (MuJoCo's mjModel): soil, grid, base surface and the
// switches that choose which parts of the model a scene pays for (spec §7).
#include "engine/base_surface.hpp"
#include "engine/soil.hpp"
#include "engine/terrain.hpp"
#include "kernels/centrality.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/footprint.hpp"

namespace scm {

struct ModelOptions {
  kernels::FootprintMethod footprint = kernels::FootprintMethod::Subcell;
  kernels::SubcellOptions subcell;
  kernels::Centrality centrality = kernels::Centrality::Paper;
  kernels::ContactSwitches contact;  // pressure direction, bulldozing, friction
  bool deformation = true;           // lower the soil to the body (spec §6)
};

struct Model {
  Soil soil;
  GridSpec grid;
  BaseSurface base = BaseSurface::flat(0.0);
  ModelOptions options;
};

// Contact parameters of one body on this soil (spec §1: mu defaults to tan phi).
kernels::ContactSoil contactSoil(const Soil& soil, double mu, double vEps);

}  // namespace scm
