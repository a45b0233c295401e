#pragma once
// scm's C++ API: soft soil under bodies that another program moves. Create a terrain (flat or
// a DEM, a soil), add bodies (a mesh: generated, or a file assimp reads), then each step set
// every body's pose and twist, call step(dt) and read back each body's wrench from the soil.
// The engine underneath (engine/, kernels/) is the same one `scm run` drives; this header is
// the part kept stable for programs that embed it. Units SI: m, N, N m, s, rad.
//
//   scm::Simulation sim(scm::Simulation::readSoil("dry-sand.json"), {.spacing = 0.005, ...});
//   const int wheel = sim.addBody("wheel", scm::makeWheel(0.15, 0.1, 360, 20));
//   for (...) { sim.setPose(wheel, p, q); sim.setTwist(wheel, v, w); sim.step(dt); sim.wrench(wheel).force; }
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "engine/mesh.hpp"
#include "engine/mesh_generators.hpp"
#include "engine/model.hpp"
#include "engine/soil.hpp"

namespace scm {

struct Model;
struct World;

struct TerrainOptions {
  double spacing = 0.01;                   // grid spacing d [m]
  std::array<double, 2> size{1.0, 1.0};    // extent along x and y [m]
  std::array<double, 2> origin{0.0, 0.0};  // world position of node (0, 0) [m]
  double height = 0.0;                     // a flat base surface's height [m] (no `dem`)
  std::string dem{};                       // a raster GDAL reads (GeoTIFF, PDS, ...): the base surface
  std::array<double, 2> demOffset{0.0, 0.0};  // world = the raster's frame + this [m]
  double demZOffset = 0.0;                    // world height = raster value + this [m]
};

// What the soil does to one body over the last step.
struct BodyWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on the body [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about the body's reference point (its pose's position) [N m]
  double area = 0.0;            // footprint area [m^2]
  double maxSinkage = 0.0;      // deepest point below the undisturbed surface [m]
  double bstar = 0.0;           // the largest patch's b* (eq (2)) [m]
  std::size_t footprintNodes = 0;
};

class Simulation {
 public:
  // Throws scm::InputError for a soil outside its physical range or a bad terrain (the
  // message names the field and the value) and for a DEM GDAL cannot read.
  Simulation(const Soil& soil, const TerrainOptions& terrain, const ModelOptions& options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  static Soil readSoil(const std::string& path);  // a soil file as in datasets/soils/
  // A mesh file (.obj, .stl, .ply, .gltf, .glb) in metres x scale, z up.
  static TriangleMesh readMesh(const std::string& path, double scale = 1.0);

  // mu: body-soil friction coefficient [-]; vEps: its regularisation speed [m/s]. Returns the
  // body's index. The mesh's own frame is the body frame; its pose starts at the origin.
  int addBody(const std::string& name, TriangleMesh mesh, double mu = 0.5, double vEps = 0.01);
  void setPose(int body, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
  void setTwist(int body, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular);

  // Soil maps (docs/model.md, "Soil maps"): a named soil, optionally a layer `thickness` [m]
  // thick over soil `over` (0: the simulation's own soil); returns its index (1, 2, ...).
  // laySoil lays soil `soil` (0: the simulation's own) over a polygon of world x, y [m]; later
  // polygons lie over earlier ones. InputError for a soil out of range, an unknown index, a
  // polygon of fewer than 3 vertices or a non-finite vertex.
  int addSoil(const std::string& label, const Soil& soil, double thickness = 0.0, int over = 0);
  void laySoil(int soil, const std::vector<Eigen::Vector2d>& polygon);
  int soilAt(double x, double y) const;  // the soil index there

  void step(double dt);  // [s]: footprints, forces, displacement, deposition, erosion
  BodyWrench wrench(int body) const;

  double time() const;                       // simulated time [s]
  double height(double x, double y) const;   // the soil surface now, bilinear between nodes [m]
  void exportVdb(const std::string& path) const;  // the terrain as an OpenVDB height grid

  const Model& model() const;  // the engine's types, for what this API does not cover
  const World& world() const;

 private:
  std::unique_ptr<Model> model_;
  std::unique_ptr<World> world_;
  const class BodyState& checked(int body) const;
};

}  // namespace scm
