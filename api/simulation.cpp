#include <cmath>
#include <utility>

#include "engine/errors.hpp"
#include "engine/height_field.hpp"
#include "engine/step.hpp"
#include "engine/world.hpp"
#include "io/dem_gdal.hpp"
#include "io/mesh_import.hpp"
#include "io/soil_json.hpp"
#include "io/terrain_vdb.hpp"
#include "scm/scm.hpp"

namespace scm {

Simulation::Simulation(const Soil& soil, const TerrainOptions& t, const ModelOptions& options)
    : model_(std::make_unique<Model>()), world_(std::make_unique<World>()) {
  withSource("Simulation", "soil.", [&] { validateSoil(soil); });
  if (options.contact.sidewall && !(soil.unitWeight > 0))
    throwInput("Simulation", "soil.unit_weight", formatValue(soil.unitWeight),
               "sidewall bulldozing (options.contact.sidewall) needs the soil's unit weight (N/m^3, > 0)");
  Model& m = *model_;
  m.soil = soil;
  m.options = options;
  m.grid = withSource("Simulation", "terrain.", [&] { return gridOver(t.spacing, t.size, t.origin); });  // as the scene reader makes it
  if (t.dem.empty()) {
    if (!(std::abs(t.height) <= 1e5)) throwInput("Simulation", "terrain.height", formatValue(t.height), "within +-1e5 m");
    m.base = BaseSurface::flat(t.height);
  } else {
    io::GdalDemOptions o;
    o.offset = t.demOffset;
    o.zOffset = t.demZOffset;
    o.finestCell = t.spacing;
    m.base = BaseSurface::dem(io::readGdalDem(t.dem, o));
  }
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Soil Simulation::readSoil(const std::string& path) { return io::readSoilFile(path).soil; }

TriangleMesh Simulation::readMesh(const std::string& path, double scale) {
  io::MeshImportOptions o;
  o.scale = scale;
  return io::importMesh(path, o);
}

int Simulation::addBody(const std::string& name, TriangleMesh mesh, double mu, double vEps) {
  if (!(mu >= 0) || !std::isfinite(mu)) throwInput("Simulation", "bodies['" + name + "'].mu", formatValue(mu), "must be >= 0");
  if (!(vEps > 0) || !std::isfinite(vEps))
    throwInput("Simulation", "bodies['" + name + "'].v_eps", formatValue(vEps), "must be > 0 m/s");
  validateMesh(mesh, "body '" + name + "'");
  return int(scm::addBody(*model_, *world_, BodyModel(name, std::move(mesh), mu, vEps)));
}

int Simulation::addSoil(const std::string& label, const Soil& soil, double thickness, int over) {
  if (over < 0 || std::size_t(over) >= model_->soilMap.size())
    throwInput("Simulation", "soils['" + label + "'].over", std::to_string(over),
               "no such soil (" + std::to_string(model_->soilMap.size()) + " so far, 0 the simulation's own)");
  if (model_->options.contact.sidewall && !(soil.unitWeight > 0))
    throwInput("Simulation", "soils['" + label + "'].unit_weight", formatValue(soil.unitWeight),
               "sidewall bulldozing (options.contact.sidewall) needs the soil's unit weight (N/m^3, > 0)");
  MappedSoil s{label, soil, thickness, std::uint8_t(over)};
  return int(withSource("Simulation", "soils['" + label + "'].", [&] { return model_->soilMap.addSoil(s); }));
}

void Simulation::laySoil(int soil, const std::vector<Eigen::Vector2d>& polygon) {
  if (soil < 0 || std::size_t(soil) >= model_->soilMap.size())
    throwInput("Simulation", "laySoil.soil", std::to_string(soil),
               "no such soil (" + std::to_string(model_->soilMap.size()) + " so far, 0 the simulation's own)");
  SoilPolygon p;
  p.soil = std::uint8_t(soil);
  p.vertices = polygon;
  withSource("Simulation", "laySoil.", [&] { model_->soilMap.addPolygon(std::move(p)); });
}

int Simulation::soilAt(double x, double y) const { return model_->soilMap.at(x, y); }

const BodyState& Simulation::checked(int body) const {
  if (body < 0 || std::size_t(body) >= world_->bodies.size())
    throwInput("Simulation", "body", std::to_string(body),
               "no such body (" + std::to_string(world_->bodies.size()) + " added)");
  return world_->bodies[std::size_t(body)];
}

void Simulation::setPose(int body, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  checked(body);
  if (!position.allFinite() || !orientation.coeffs().allFinite() || orientation.norm() < 1e-12)
    throwInput("Simulation", "body " + std::to_string(body) + " pose", "non-finite or zero quaternion",
               "a pose must be finite");
  world_->bodies[std::size_t(body)].setPose(Pose{position, orientation.normalized()});
}

void Simulation::setTwist(int body, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular) {
  checked(body);
  if (!linear.allFinite() || !angular.allFinite())
    throwInput("Simulation", "body " + std::to_string(body) + " twist", "non-finite", "a twist must be finite");
  world_->bodies[std::size_t(body)].setTwist(Twist{linear, angular});
}

void Simulation::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throwInput("Simulation", "dt", formatValue(dt), "must be > 0 s");
  scm::step(*model_, *world_, dt);
}

BodyWrench Simulation::wrench(int body) const {
  checked(body);
  BodyWrench r;
  if (std::size_t(body) >= world_->contacts.size()) return r;  // no step yet
  const BodyContact& c = world_->contacts[std::size_t(body)];
  r.force = c.contact.total.force;
  r.moment = c.contact.total.moment;
  r.area = c.area;
  r.maxSinkage = c.maxSinkage;
  r.bstar = c.bstar;
  r.footprintNodes = c.footprintNodes;
  return r;
}

double Simulation::time() const { return world_->time; }

double Simulation::height(double x, double y) const {
  const GridSpec& g = model_->grid;
  const double fi = (x - g.x0) / g.spacing, fj = (y - g.y0) / g.spacing;
  if (!std::isfinite(fi) || !std::isfinite(fj)) throwInput("Simulation", "height", "non-finite x or y", "");
  const std::int64_t i = std::int64_t(std::floor(fi)), j = std::int64_t(std::floor(fj));
  const double a = fi - double(i), b = fj - double(j);
  auto node = [&](std::int64_t ii, std::int64_t jj) {
    return model_->base.height(g.x(ii), g.y(jj)) + HeightField::toMetres(world_->terrain.offset(ii, jj));
  };
  return (1 - b) * ((1 - a) * node(i, j) + a * node(i + 1, j)) + b * ((1 - a) * node(i, j + 1) + a * node(i + 1, j + 1));
}

void Simulation::exportVdb(const std::string& path) const { io::writeTerrainVdb(path, *model_, world_->terrain); }

const Model& Simulation::model() const { return *model_; }
const World& Simulation::world() const { return *world_; }

}  // namespace scm
