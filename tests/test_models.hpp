#pragma once
// The soils and terrains most tests run on: the shipped soil files (datasets/soils/, never
// values typed again here) on flat grids.
#include <cstdint>
#include <string>

#include "engine/model.hpp"
#include "io/soil_json.hpp"

namespace scm::testing {

// A soil file of datasets/soils/ (e.g. "dry-sand.json").
inline Soil shippedSoil(const std::string& file) {
  return io::readSoilFile(std::string(SCM_SOURCE_DIR) + "/datasets/soils/" + file).soil;
}

// Dry sand (docs/equations.md §9): n 1.1, kc 990 N/m^(n+1), kphi 1528430 N/m^(n+2), c 1040 Pa, phi 28 deg
// (repose the same), Janosi-Hanamoto K 0.025 m.
inline Soil drySand() { return shippedSoil("dry-sand.json"); }

// DLR soil simulant A: n 0.63, kc 2370, kphi 63000, c 880 Pa, phi = repose 24.8 deg.
inline Soil dlrA() { return shippedSoil("dlr-a.json"); }

// DLR soil simulant D: n 1.8, kc -6.675e5 (negative), kphi 1.92e8, c 300 Pa, phi 30.4 deg.
inline Soil dlrD() { return shippedSoil("dlr-d.json"); }

// Dry sand on a flat terrain (h0 = 0) of spacing d [m], nx x ny nodes, node (0, 0) at (x0, y0) [m].
inline Model drySandTerrain(double d, std::int64_t nx, std::int64_t ny, double x0, double y0) {
  Model m;
  m.soil = drySand();
  m.grid.spacing = d;
  m.grid.nx = nx;
  m.grid.ny = ny;
  m.grid.x0 = x0;
  m.grid.y0 = y0;
  return m;
}

// DLR soil simulant A on a flat lx x ly terrain [m] centred on the origin.
inline Model dlrATerrain(double d, double lx, double ly) {
  Model m;
  m.soil = dlrA();
  m.grid.spacing = d;
  m.grid.nx = std::int64_t(lx / d) + 1;
  m.grid.ny = std::int64_t(ly / d) + 1;
  m.grid.x0 = -0.5 * lx;
  m.grid.y0 = -0.5 * ly;
  return m;
}

// The slowly rolling wheel of the rig's Bekker checks (docs/equations.md §8): dry sand on a 1.2 x 0.4 m
// terrain of spacing d [m] (x from -0.3 m), displacement only (no deposition or erosion), and
// with bekkerAssumptions uniform centrality, no friction and no bulldozing.
inline Model bekkerWheelTerrain(double d, bool bekkerAssumptions = true) {
  Model m = drySandTerrain(d, std::int64_t(1.2 / d) + 1, std::int64_t(0.4 / d) + 1, -0.3, -0.2);
  if (bekkerAssumptions) {
    m.options.centrality = kernels::Centrality::Uniform;
    m.options.contact.friction = false;
    m.options.contact.bulldozing = false;
  }
  m.options.deformation.deposition = false;
  m.options.deformation.erosion = false;
  return m;
}

}  // namespace scm::testing
