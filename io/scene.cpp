#include "io/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "engine/errors.hpp"
#include "engine/mesh_generators.hpp"
#include "io/dem.hpp"
#include "io/dem_gdal.hpp"
#include "io/mesh_import.hpp"
#include "io/soil_map_json.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string resolve(const std::string& sceneFile, const std::string& rel) {
  const fs::path p(rel);
  return p.is_absolute() ? rel : (fs::path(sceneFile).parent_path() / p).lexically_normal().string();
}

Eigen::Vector3d vec3(const JsonNode& n, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!n.has(key)) return fallback;
  const auto v = n.numbers(key, 3, 3);
  return {v[0], v[1], v[2]};
}

// An optional 3-vector whose components lie within +-limit (physical range; unit and why in `why`).
Eigen::Vector3d bounded(const JsonNode& n, const std::string& key, double limit, const std::string& why) {
  const Eigen::Vector3d v = vec3(n, key, Eigen::Vector3d::Zero());
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(v[k]) <= limit))
      throwInput(n.file, n.field(key) + "[" + std::to_string(k) + "]", formatValue(v[k]),
                 "must be within +-" + formatValue(limit) + " " + why);
  return v;
}

kernels::FootprintMethod footprintMethod(const JsonNode& n, const std::string& key, const std::string& text) {
  if (text == "columns") return kernels::FootprintMethod::Columns;
  if (text == "rays") return kernels::FootprintMethod::Rays;
  if (text == "subcell") return kernels::FootprintMethod::Subcell;
  throwInput(n.file, n.field(key), "\"" + text + "\"", "must be one of columns | rays | subcell");
}

// Generators throw std::invalid_argument on bad sizes; the scene reports the field.
template <class F>
TriangleMesh generated(const JsonNode& n, F make) {
  try {
    return make();
  } catch (const std::invalid_argument& e) {
    throwInput(n.file, n.path, n.string("type"), e.what());
  }
}

// A generated mesh of more triangles than this is refused before it is made: 2e7 triangles
// take ~4 GB with Embree's BVH, and a contact body needs far fewer (a 0.3 m probe meshed every
// 2.5 mm has ~60 000).
constexpr double kMaxGeneratedTriangles = 2e7;

std::string roughly(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

// note: what the count follows, when not the field itself ("meshed every 1e-09 m, the terrain spacing").
void checkTriangles(const JsonNode& n, const std::string& field, double triangles, const std::string& note = "") {
  if (!(triangles <= kMaxGeneratedTriangles))
    throwInput(n.file, n.field(field), formatValue(n.number(field)),
               "the mesh would have ~" + roughly(triangles) + " triangles" + note + ", more than 2e7 (~" +
                   roughly(triangles * 200e-9) + " GB): use a coarser mesh");
}

TriangleMesh readMesh(const JsonNode& n, double spacing, std::vector<std::string>& warnings, bool force) {
  const std::string type = n.choice("type", {"probe", "plate", "hemisphere", "wheel", "grouser_wheel", "file"}, "");
  TriangleMesh mesh;
  if (type == "probe") {
    const double dia = n.positive("diameter");
    const int rim = n.integer("rim_segments", 256, 3, 1 << 20);
    const double sp = n.positive("spacing", spacing);
    checkTriangles(n, n.has("spacing") ? "spacing" : "diameter", 4.0 * rim + 4.0 * std::pow(dia / sp + 2.0, 2),
                   n.has("spacing") ? "" : " (meshed every " + formatValue(sp) + " m, the terrain spacing)");
    mesh = generated(n, [&] { return makeProbe(dia, n.positive("height", 0.05), rim, sp); });
  } else if (type == "plate") {
    const auto size = n.numbers("size", 2, 2);
    const double sp = n.positive("spacing", spacing);
    if (!(size[0] > 0 && size[1] > 0))
      throwInput(n.file, n.field("size"), formatValue(std::min(size[0], size[1])), "plate sides must be > 0 m");
    if (!((size[0] / sp + 2.0) * (size[1] / sp + 2.0) * 4.0 <= kMaxGeneratedTriangles))
      throwInput(n.file, n.field("size"), formatValue(std::max(size[0], size[1])),
                 "the plate meshed every " + formatValue(sp) + " m would have more than 2e7 triangles: use a coarser mesh");
    mesh = generated(n, [&] { return makePlate(size[0], size[1], n.positive("height", 0.05), sp); });
  } else if (type == "hemisphere") {  // a foot: lowest point at the body's origin
    const double r = n.positive("radius");
    const int segs = n.integer("segments", 128, 3, 1 << 16);
    const int rings = n.integer("rings", 32, 1, 1 << 16);
    checkTriangles(n, n.has("segments") ? "segments" : "rings", 2.0 * segs * rings, "");
    mesh = generated(n, [&] { return makeHemisphere(r, segs, rings); });
  } else if (type == "wheel" || type == "grouser_wheel") {
    const double r = n.positive("radius"), b = n.positive("width");
    const int segs = n.integer("segments", 360, 3, 1 << 20);
    const int wsegs = n.integer("width_segments", std::max(1, int(std::min(std::ceil(b / spacing), 1e9))), 1, 1 << 16);
    const double grousers = type == "grouser_wheel" ? n.integer("grousers", 1, 1 << 12) : 0;
    checkTriangles(n, "segments", 2.0 * segs * (wsegs + 2.0) + 24.0 * grousers * (wsegs + 1.0));
    if (type == "wheel")
      mesh = generated(n, [&] { return makeWheel(r, b, segs, wsegs); });
    else
      mesh = generated(n, [&] {
        const double thickness = n.positive("grouser_thickness");  // [m]
        // Thinner grousers alias between the vertical rays (docs/equations.md §3): a warning, not an error.
        if (thickness < 2 * spacing)
          warnings.push_back(n.file + ": field '" + n.field("grouser_thickness") + "' = " + formatValue(thickness) +
                             ": thinner than 2 grid spacings (" + formatValue(2 * spacing) +
                             " m); grousers alias between the vertical rays (docs/equations.md §3)");
        return makeGrouserWheel(r, b, segs, wsegs, n.integer("grousers", 1, 1 << 12), n.positive("grouser_height"),
                                thickness);
      });
  } else {
    MeshImportOptions opt;
    opt.scale = n.positive("scale", 1.0);
    opt.up = parseUpAxis(n.string("up_axis", "z"), n.file);
    const std::string file = n.string("path");
    if (file.empty()) throwInput(n.file, n.field("path"), "\"\"", "names no mesh file");
    // assimp reads ~1e5-1e6 triangles a second and merges vertices on top: a file above
    // 200 MB (a 4e6-triangle binary STL) is a long import for a contact body.
    std::error_code ec;
    const auto bytes = fs::file_size(resolve(n.file, file), ec);
    if (!ec && bytes > 200u * 1000u * 1000u && !force)
      throwInput(n.file, n.field("path"), file,
                 "the mesh file is " + std::to_string(bytes / 1000000u) +
                     " MB: a long import for a contact body (decimate it), or pass --force to read it anyway");
    return importMesh(resolve(n.file, file), opt);
  }
  validateMesh(mesh, n.file + " (" + n.path + ")");
  return mesh;
}

void readTerrain(const JsonNode& t, Model& m) {
  const double spacing = t.positive("spacing");
  const auto size = t.numbers("size", 2, 2);  // [m]
  const auto origin = t.has("origin") ? t.numbers("origin", 2, 2) : std::vector<double>{0.0, 0.0};
  m.grid = withSource(t.file, "terrain.", [&] { return gridOver(spacing, {size[0], size[1]}, {origin[0], origin[1]}); });
  if (!t.has("base")) {
    m.base = BaseSurface::flat(0.0);
    return;
  }
  const JsonNode b = t.child("base");
  const std::string type = b.choice("type", {"flat", "esri_ascii", "png16", "rolling", "gdal"}, "flat");
  if (type == "flat") {
    m.base = BaseSurface::flat(b.number("z", 0.0));
  } else if (type == "rolling") {
    // Generated over the whole terrain (plus one sample), docs/scenes.md.
    RollingDemOptions o;
    o.cell = b.positive("cell");
    const double lx = double(m.grid.nx - 1) * m.grid.spacing, ly = double(m.grid.ny - 1) * m.grid.spacing;
    if (lx / o.cell > 1e4 || ly / o.cell > 1e4)
      throwInput(b.file, b.field("cell"), formatValue(o.cell), "more than 10^4 samples per side; use a coarser cell");
    o.x0 = m.grid.x0;
    o.y0 = m.grid.y0;
    o.nx = int(std::ceil(lx / o.cell)) + 2;
    o.ny = int(std::ceil(ly / o.cell)) + 2;
    o.amplitude = b.number("amplitude");
    if (o.amplitude < 0) throwInput(b.file, b.field("amplitude"), formatValue(o.amplitude), "must be >= 0 m");
    o.wavelength = b.positive("wavelength");
    o.components = b.integer("components", 4, 1, 64);
    o.seed = std::uint64_t(b.integer("seed", 1, 0, 1 << 30));
    m.base = BaseSurface::dem(makeRollingDem(o));
  } else if (type == "gdal") {
    // Any raster GDAL reads, with its georeferencing (docs/scenes.md "Base surface").
    GdalDemOptions o;
    o.band = int(b.integer("band", 1, 1, 1 << 16));
    if (b.has("window")) {
      const auto w = b.numbers("window", 4, 4);
      o.window = std::array<double, 4>{w[0], w[1], w[2], w[3]};
    }
    if (b.has("offset")) {
      const auto off = b.numbers("offset", 2, 2);
      o.offset = {off[0], off[1]};
    }
    o.zOffset = b.number("z_offset", 0.0);
    o.zScale = b.positive("z_scale", 1.0);
    o.finestCell = m.grid.spacing;  // finer rasters are averaged to about the soil grid
    m.base = BaseSurface::dem(readGdalDem(resolve(b.file, b.string("file")), o));
  } else if (type == "esri_ascii") {
    m.base = BaseSurface::dem(readEsriAscii(resolve(b.file, b.string("file"))));
  } else {
    PngDemOptions o;
    o.cell = b.positive("cell");
    const auto org = b.has("origin") ? b.numbers("origin", 2, 2) : std::vector<double>{0.0, 0.0};
    o.x0 = org[0];
    o.y0 = org[1];
    const auto zr = b.numbers("z_range", 2, 2);
    for (int k = 0; k < 2; ++k)
      if (!(std::abs(zr[std::size_t(k)]) <= 1e5))
        throwInput(b.file, b.field("z_range") + "[" + std::to_string(k) + "]", formatValue(zr[std::size_t(k)]),
                   "base heights must be within +-1e5 m");
    o.zmin = zr[0];
    o.zmax = zr[1];
    m.base = BaseSurface::dem(readPng16(resolve(b.file, b.string("file")), o));
  }
}

void readBevameter(const JsonNode& n, BevameterSpec& s) {
  s.diameters = n.numbers("diameters", 2, 16);
  s.resolutions = n.numbers("resolutions", 1, 16);
  for (std::size_t i = 0; i < s.diameters.size(); ++i)
    if (!(s.diameters[i] > 0)) throwInput(n.file, n.field("diameters"), formatValue(s.diameters[i]), "must be > 0 m");
  for (std::size_t i = 0; i < s.resolutions.size(); ++i)
    if (!(s.resolutions[i] > 0)) throwInput(n.file, n.field("resolutions"), formatValue(s.resolutions[i]), "must be > 0 m");
  s.methods.clear();
  for (const auto& m : n.strings("methods")) s.methods.push_back(footprintMethod(n, "methods", m));
  s.probes.clear();
  for (const auto& p : n.strings("probes")) {
    if (p == "fine") s.probes.push_back(ProbeMesh::Fine);
    else if (p == "paper") s.probes.push_back(ProbeMesh::Paper);
    else throwInput(n.file, n.field("probes"), "\"" + p + "\"", "must be one of fine | paper");
  }
  s.fineRimSegments = n.integer("fine_rim_segments", s.fineRimSegments, 256, 1 << 16);
  s.probeHeight = n.positive("probe_height", s.probeHeight);
  s.maxSinkage = n.positive("max_sinkage", s.maxSinkage);
  s.sinkageStep = n.positive("sinkage_step", s.sinkageStep);
  s.fitMinSinkage = n.positive("fit_min_sinkage", s.fitMinSinkage);
  if (s.sinkageStep > s.maxSinkage)
    throwInput(n.file, n.field("sinkage_step"), formatValue(s.sinkageStep), "must not exceed max_sinkage");
  if (s.fitMinSinkage >= s.maxSinkage)
    throwInput(n.file, n.field("fit_min_sinkage"), formatValue(s.fitMinSinkage), "must be below max_sinkage");
  if (n.has("centre_offset")) {
    const auto o = n.numbers("centre_offset", 2, 2);
    s.offsetX = o[0];
    s.offsetY = o[1];
  }
}

Eigen::Quaterniond rpyDegrees(const Eigen::Vector3d& deg) {
  const Eigen::Vector3d r = deg * kDeg;  // roll, pitch, yaw, applied z * y * x
  return Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX());
}

// "motion": constant (the default, from velocity / angular_velocity), a driven wheel at a
// slip, or keyframes.
Trajectory readMotion(const JsonNode& n, BodySpec& body) {
  const std::string type = n.choice("type", {"constant", "wheel", "keyframes"}, "");
  if (type == "constant") return body.path;
  if (type == "wheel") {
    const double r = n.positive("radius"), v = n.number("speed"), s = n.number("slip");
    if (!(s < 1.0) || s < -1.0) throwInput(n.file, n.field("slip"), formatValue(s), "slip must be in [-1, 1)");
    body.twist.linear = Eigen::Vector3d(v, 0, 0);
    body.twist.angular = Eigen::Vector3d(0, drivenWheelOmega(r, v, s), 0);
    if (!n.has("height")) return Trajectory::constant(body.pose, body.twist.linear, body.twist.angular);
    // Lowered from its start to a prescribed axle height while rolling.
    const Trajectory t = Trajectory::lowered(body.pose, body.twist.linear, body.twist.angular, n.number("height"),
                                             n.positive("descent_speed", 0.05));
    body.twist = t.twist(0.0);
    return t;
  }
  if (!n.has("keys") || !n.j.at("keys").is_array() || n.j.at("keys").empty())
    throwInput(n.file, n.field("keys"), "", "keyframes need a non-empty list of keys");
  const JsonNode list = n.at(n.j.at("keys"), n.field("keys"));
  std::vector<Keyframe> keys;
  for (std::size_t i = 0; i < n.j.at("keys").size(); ++i) {
    const JsonNode k = list.element(i);
    Keyframe f;
    f.time = k.number("t");
    if (!keys.empty() && !(f.time > keys.back().time))
      throwInput(n.file, k.field("t"), formatValue(f.time), "keyframe times must increase");
    f.position = vec3(k, "position", body.pose.position);
    f.orientation = k.has("orientation_deg") ? rpyDegrees(vec3(k, "orientation_deg", Eigen::Vector3d::Zero()))
                                             : body.pose.orientation;
    keys.push_back(f);
  }
  Trajectory t = Trajectory::keyframes(keys);
  body.pose = t.pose(0.0);
  body.twist = t.twist(0.0);
  return t;
}

// "rig": the single-wheel test rig and its slips.
// The rig drives its wheel (its speed, slip and load) and places it: a body pose or twist that
// it would otherwise ignore is either used or refused. orientation_deg turns the mesh into the
// rig's wheel frame (axle along y, x forward); position gives the default start_x and start_z;
// the wheel's radius and width default to the generated wheel mesh's.
// What the wheel's body entry tells the rig reader: a generated wheel's radius and width [m]
// (0: another mesh) and whether a position was given.
struct RigWheelFacts {
  double meshRadius = 0.0, meshWidth = 0.0;
  bool positionGiven = false;
};

RigWheelFacts readRigWheel(const JsonNode& b, BodySpec& wheel) {
  RigWheelFacts facts;
  for (const char* driven : {"velocity", "angular_velocity", "motion"})
    if (b.has(driven))
      throwInput(b.file, b.field(driven), "", "a wheel rig drives its wheel (rig.speed, rig.slip or rig.slips): remove it");
  facts.positionGiven = b.has("position");
  if (wheel.pose.position.y() != 0.0)
    throwInput(b.file, b.field("position") + "[1]", formatValue(wheel.pose.position.y()),
               "the rig's axle is at y = 0 (a carriage's wheels are placed with rig.wheels)");
  const Eigen::Matrix3d R = wheel.pose.orientation.toRotationMatrix();
  if (!R.isIdentity(0.0))
    for (auto& v : wheel.mesh.vertices) v = R * v;
  wheel.pose.orientation = Eigen::Quaterniond::Identity();
  wheel.path = Trajectory::constant(wheel.pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const JsonNode mesh = b.child("mesh");
  const std::string type = mesh.j.value("type", "");
  facts.meshRadius = type == "wheel" || type == "grouser_wheel" ? mesh.j.value("radius", 0.0) : 0.0;
  facts.meshWidth = type == "wheel" || type == "grouser_wheel" ? mesh.j.value("width", 0.0) : 0.0;
  return facts;
}

void readRig(const JsonNode& n, const RigWheelFacts& facts, WheelRigScene& s) {
  RigSpec& r = s.rig;
  r.mass = n.positive("mass");
  if (n.has("gravity") && n.j.at("gravity").is_string()) {
    const std::string g = n.choice("gravity", {"earth", "mars", "moon"}, "earth");
    r.gravity = g == "earth" ? 9.81 : g == "mars" ? 3.71 : 1.62;
  } else {
    r.gravity = n.positive("gravity", 9.81);
  }
  // A generated wheel states its radius and width once, in its mesh; another mesh needs them here.
  r.radius = facts.meshRadius > 0 && !n.has("radius") ? facts.meshRadius : n.positive("radius");
  s.wheelWidth = facts.meshWidth > 0 && !n.has("width") ? facts.meshWidth : n.positive("width");
  r.width = s.wheelWidth;
  r.speed = n.positive("speed");
  r.rampTime = n.positive("ramp_time", r.rampTime);
  r.zeta = n.number("zeta", r.zeta);
  if (r.zeta < 0) throwInput(n.file, n.field("zeta"), formatValue(r.zeta), "damping ratio must be >= 0");
  r.startX = n.number("start_x", s.wheel.pose.position.x());
  r.startZ = n.number("start_z", facts.positionGiven ? s.wheel.pose.position.z() : r.radius);
  if (n.has("wheels")) {  // a multi-wheel carriage (tethered rover): axle (x, y) offsets [m]
    const nlohmann::json& list = n.j.at("wheels");
    if (!list.is_array() || list.empty())
      throwInput(n.file, n.field("wheels"), "", "must be a non-empty list of [x, y] axle offsets");
    r.wheelOffsets.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const nlohmann::json holder{{"xy", list[i]}};  // JsonNode keeps a reference: name it
      const JsonNode e{holder, n.file, n.field("wheels") + "[" + std::to_string(i) + "]"};
      const auto xy = e.numbers("xy", 2, 2);
      r.wheelOffsets.emplace_back(xy[0], xy[1]);
    }
  }
  if (n.has("phases")) {  // per wheel initial turn about the axle [deg]
    const auto phases = n.numbers("phases", r.wheelOffsets.size(), r.wheelOffsets.size());
    r.wheelPhases.clear();
    for (double deg : phases) r.wheelPhases.push_back(deg * std::numbers::pi / 180.0);
  }
  const std::string spin = n.choice("spin", {"prescribed", "towed", "torque"}, "prescribed");
  r.spin = spin == "prescribed" ? RigSpin::Prescribed : spin == "towed" ? RigSpin::Towed : RigSpin::Torque;
  if (r.spin == RigSpin::Torque) r.driveTorque = n.number("torque");
  r.inertia = n.positive("inertia", r.inertia);
  s.slips = n.has("slips") ? n.numbers("slips", 1, 1000) : std::vector<double>{n.number("slip", 0.0)};
  for (std::size_t i = 0; i < s.slips.size(); ++i)
    if (!(s.slips[i] >= -1.0 && s.slips[i] < 1.0))
      throwInput(n.file, n.field("slips") + "[" + std::to_string(i) + "]", formatValue(s.slips[i]), "slip must be in [-1, 1)");
  // Slip angle [rad] (the wheel's heading against its travel, +z), one, or a steering sweep.
  auto angle = [&](const std::string& field, double a) {
    if (!(std::abs(a) < 0.5 * std::numbers::pi))
      throwInput(n.file, field, formatValue(a), "a slip angle is in radians, in (-pi/2, pi/2)");
    return a;
  };
  r.slipAngle = angle(n.field("slip_angle"), n.number("slip_angle", 0.0));
  if (n.has("slip_angles")) {
    if (n.has("slip_angle"))
      throwInput(n.file, n.field("slip_angle"), formatValue(r.slipAngle), "give slip_angle or slip_angles, not both");
    s.slipAngles = n.numbers("slip_angles", 1, 1000);
    for (std::size_t i = 0; i < s.slipAngles.size(); ++i)
      angle(n.field("slip_angles") + "[" + std::to_string(i) + "]", s.slipAngles[i]);
    if (s.slips.size() != 1)
      throwInput(n.file, n.field("slips"), std::to_string(s.slips.size()) + " slips",
                 "a steering sweep (rig.slip_angles) runs at one slip: give rig.slip");
  }
  s.steadyFrom = n.number("steady_from", 0.75 * s.dt * s.steps);
  const double end = s.dt * s.steps;  // [s]
  if (!(s.steadyFrom >= 0.0 && s.steadyFrom < end - 0.5 * s.dt))
    throwInput(n.file, n.field("steady_from"), formatValue(s.steadyFrom),
               "the steady window must start in [0, " + formatValue(end) + ") s, before the run ends (no step to average)");
}

// "mujoco": the rover's multibody part (the rig block gives what it shares with the tethered rover).
void readMujocoRover(const JsonNode& root, MujocoRoverScene& s) {
  const JsonNode rigNode = root.child("rig");
  for (const char* rigOnly : {"spin", "torque", "inertia", "slip_angle", "slip_angles"})
    if (rigNode.has(rigOnly))
      throwInput(rigNode.file, rigNode.field(rigOnly), "", "the MuJoCo rover's wheels are speed-driven and steered by mujoco.turn_radius: remove it");
  MujocoRoverSpec& r = s.rover;
  r.rig = s.base.rig;
  const auto& o = r.rig.wheelOffsets;
  std::size_t right = 0, left = 0;
  for (const auto& v : o) (v.y() > 0 ? left : right) += v.y() != 0.0;
  if (o.size() != 6 || right != 3 || left != 3)
    throwInput(rigNode.file, rigNode.field("wheels"), std::to_string(o.size()) + " wheels (" + std::to_string(right) +
                                                          " with y < 0, " + std::to_string(left) + " with y > 0)",
               "a rocker-bogie rover has six wheels, three a side");
  for (int side = 0; side < 2; ++side) {
    std::vector<double> xs;
    for (const auto& v : o)
      if ((v.y() > 0) == (side == 1)) xs.push_back(v.x());
    std::sort(xs.begin(), xs.end());
    if (!(xs[1] - xs[0] > 0.5 * r.rig.radius && xs[2] - xs[1] > 0.5 * r.rig.radius))
      throwInput(rigNode.file, rigNode.field("wheels"), formatValue(xs[1] - xs[0]) + " m",
                 "a side's three axles must lie apart along x (more than half a radius)");
  }
  static const nlohmann::json none = nlohmann::json::object();
  const JsonNode n = root.has("mujoco") ? root.child("mujoco") : root.at(none, "mujoco");
  const std::string drive = n.choice("drive", {"tethered", "free"}, "tethered");
  r.drive = drive == "tethered" ? RoverDrive::Tethered : RoverDrive::Free;
  r.turnRadius = n.number("turn_radius", 0.0);
  if (r.turnRadius != 0.0) {
    if (r.drive == RoverDrive::Tethered)
      throwInput(n.file, n.field("turn_radius"), formatValue(r.turnRadius), "a tethered rover drives straight: use drive \"free\"");
    double reach = 0.0;
    for (const auto& v : o) reach = std::max(reach, std::abs(v.y()));
    if (!(std::abs(r.turnRadius) > reach + r.rig.width) || !(std::abs(r.turnRadius) <= 1e4))
      throwInput(n.file, n.field("turn_radius"), formatValue(r.turnRadius),
                 "|turn radius| must exceed the wheels' half track plus a wheel width (" + formatValue(reach + r.rig.width) +
                     " m) and be at most 1e4 m (0: straight)");
  }
  r.startY = n.number("start_y", 0.0);
  r.startYaw = n.number("start_yaw_deg", 0.0) * std::numbers::pi / 180.0;
  if (!(std::abs(r.startY) <= 1e5)) throwInput(n.file, n.field("start_y"), formatValue(r.startY), "within +-1e5 m");
  if (r.drive == RoverDrive::Tethered && (r.startY != 0.0 || r.startYaw != 0.0))
    throwInput(n.file, n.field(r.startY != 0.0 ? "start_y" : "start_yaw_deg"), "", "a tethered rover starts on the x axis heading +x");
  r.wheelMass = n.positive("wheel_mass", r.wheelMass);
  r.bogieMass = n.positive("bogie_mass", r.bogieMass);
  r.rockerMass = n.positive("rocker_mass", r.rockerMass);
  const double chassis = r.chassisMass();
  if (!(chassis > 0.05 * r.rig.mass))
    throwInput(n.file, n.field("wheel_mass"), formatValue(r.wheelMass),
               "six wheels, two bogies and two rockers leave the chassis " + formatValue(chassis) + " kg of rig.mass " +
                   formatValue(r.rig.mass) + " kg (it needs at least 5 %)");
  r.chassisHeight = n.number("chassis_height", r.chassisHeight);
  if (!(r.chassisHeight >= 0 && r.chassisHeight <= 10))
    throwInput(n.file, n.field("chassis_height"), formatValue(r.chassisHeight), "must be in [0, 10] m above the axles");
  r.loadOffset = n.number("load_offset", r.loadOffset);
  if (!(std::abs(r.loadOffset) <= 0.5 * r.rig.radius))
    throwInput(n.file, n.field("load_offset"), formatValue(r.loadOffset), "must be within half a wheel radius of the axle (m)");
  r.spinGain = n.positive("spin_gain", r.spinGain);
  r.tetherGain = n.positive("tether_gain", r.tetherGain);
  r.steerGain = n.positive("steer_gain", r.steerGain);
  s.mjcf = n.boolean("write_mjcf", true);
}

}  // namespace

ModelOptions readOptions(const JsonNode& o) {
  ModelOptions opt;
  opt.footprint = footprintMethod(o, "footprint", o.string("footprint", "subcell"));
  opt.subcell.traced = o.boolean("subcell_traced", opt.subcell.traced);
  opt.subcell.samples = o.integer("subcell_samples", opt.subcell.samples, 1, 16);
  opt.subcell.bisections = o.integer("subcell_bisections", opt.subcell.bisections, 0, 30);
  opt.subcell.sagitta = o.positive("subcell_sagitta", opt.subcell.sagitta);
  if (!(opt.subcell.sagitta >= 1e-6 && opt.subcell.sagitta <= 0.1))
    throwInput(o.file, o.field("subcell_sagitta"), formatValue(opt.subcell.sagitta),
               "must be in [1e-6, 0.1] (the traced contour's largest departure from the soil's curve, in grid spacings)");
  opt.centrality = o.choice("centrality", {"paper", "uniform"}, "paper") == "paper" ? kernels::Centrality::Paper
                                                                                  : kernels::Centrality::Uniform;
  opt.contact.direction = o.choice("pressure_direction", {"normal", "vertical"}, "normal") == "normal"
                              ? kernels::PressureDirection::Normal
                              : kernels::PressureDirection::Vertical;
  opt.contact.bulldozing = o.boolean("bulldozing", true);
  opt.contact.sidewall = o.boolean("sidewall_bulldozing", false);
  opt.contact.friction = o.boolean("friction", true);
  opt.contact.frictionModel = o.choice("friction_model", {"coulomb", "janosi"}, "coulomb") == "coulomb"
                                  ? kernels::FrictionModel::Coulomb
                                  : kernels::FrictionModel::JanosiHanamoto;
  opt.deformation.enabled = o.boolean("deformation", true);
  opt.deformation.deposition = o.boolean("deposition", true);
  opt.deformation.exponent = o.integer("deposition_exponent", 3, 1, 5);
  if (opt.deformation.exponent % 2 == 0)
    throwInput(o.file, o.field("deposition_exponent"), std::to_string(opt.deformation.exponent), "must be 1, 3 or 5");
  opt.deformation.depositionRoomCap = o.boolean("deposition_room_cap", opt.deformation.depositionRoomCap);
  opt.deformation.erosion = o.boolean("erosion", true);
  opt.deformation.erosionMaxIterations = o.integer("erosion_max_iterations", opt.deformation.erosionMaxIterations, 0, 1000000);
  opt.deformation.erosionTolerance = o.positive("erosion_tolerance", opt.deformation.erosionTolerance);
  opt.deformation.erosionMargin = o.number("erosion_margin", opt.deformation.erosionMargin);
  opt.deformation.erosionTile = o.integer("erosion_tile", opt.deformation.erosionTile, 2, 64);
  if (opt.deformation.erosionTile % 2 != 0)
    throwInput(o.file, o.field("erosion_tile"), std::to_string(opt.deformation.erosionTile), "must be even");
  opt.deformation.trackRuts = o.boolean("track_ruts", false);
  opt.deformation.compactionMemory = o.boolean("compaction_memory", false);
  if (opt.deformation.erosionMargin < 0)
    throwInput(o.file, o.field("erosion_margin"), formatValue(opt.deformation.erosionMargin), "must be >= 0 m");
  return opt;
}

SceneSpec readScene(const std::string& path, bool force) {
  const nlohmann::json j = readJsonFile(path);
  KeyLog log;  // strict: a key no reader asked about is refused at the end
  const JsonNode root{j, path, "", &log};
  if (!j.is_object()) throwInput(path, "scene", "", "a scene must be a JSON object");
  root.notes({"description", "comment"});
  SceneSpec s;
  s.file = path;
  s.name = root.string("name", fs::path(path).stem().string());
  const std::string scenario = root.choice("scenario", {"bevameter", "press", "wheel_rig", "mujoco_rover"}, "");
  const Scenario kind = scenario == "bevameter"      ? Scenario::Bevameter
                        : scenario == "press"        ? Scenario::Prescribed
                        : scenario == "mujoco_rover" ? Scenario::MujocoRover
                                                     : Scenario::WheelRig;

  if (!root.has("soil")) throwInput(path, "soil", "", "required soil (a file path or an object) is missing");
  if (j.at("soil").is_string()) {
    s.soilFile = resolve(path, j.at("soil").get<std::string>());
    s.soil = readSoilFile(s.soilFile);
  } else {
    s.soil = readSoil(root.child("soil"));
  }
  s.model.soil = s.soil.soil;
  s.model.options = root.has("options") ? readOptions(root.child("options")) : ModelOptions{};

  if (kind == Scenario::Bevameter) {
    BevameterScene bev;
    readBevameter(root.child("bevameter"), bev.spec);
    s.run = std::move(bev);
    log.refuseUnknown(j, path);
    return s;
  }
  readTerrain(root.child("terrain"), s.model);
  if (root.has("soil_map")) readSoilMap(root.child("soil_map"), path, s.model);
  if (s.model.options.contact.sidewall)
    for (std::size_t k = 0; k < std::max<std::size_t>(1, s.model.soilMap.size()); ++k) {
      const Soil& soil = soilOf(s.model, k);
      if (!(soil.unitWeight > 0))
        throwInput(path, "options.sidewall_bulldozing", "true",
                   "sidewall bulldozing needs the soil's unit_weight (N/m^3, > 0); " +
                       (soil.name.empty() ? std::string(k == 0 ? "the scene's soil" : "a mapped soil") : "soil '" + soil.name + "'") +
                       (k == 0 && !s.soilFile.empty() ? " (" + s.soilFile + ")" : "") + " has none");
    }
  // What press and wheel_rig scenes share (read as a press scene; a rig takes its one body).
  PrescribedScene ps;
  int seriesEvery = 1;
  ps.dt = root.positive("dt");
  if (root.has("duration")) {
    const double T = root.positive("duration");
    if (T / ps.dt > 1e8) throwInput(path, "duration", formatValue(T), "more than 1e8 steps");
    ps.steps = std::max(1, int(std::lround(T / ps.dt)));
  } else {
    ps.steps = root.integer("steps", 1, 100000000);
  }
  if (root.has("outputs")) {
    const JsonNode o = root.child("outputs");
    if (o.has("snapshots")) ps.snapshotTimes = o.numbers("snapshots", 0, 1000);
    s.vdb = o.boolean("vdb", true);
    s.png = o.boolean("png", true);
    s.levelSet = o.boolean("level_set", false);
    seriesEvery = o.integer("series_every", 1, 1, 1 << 30);
    ps.steadyFrom = o.number("steady_from", -1.0);
    if (o.has("steady_from") && !(ps.steadyFrom >= 0.0 && ps.steadyFrom < ps.dt * ps.steps - 0.5 * ps.dt))
      throwInput(path, o.field("steady_from"), formatValue(ps.steadyFrom),
                 "the steady window must start in [0, " + formatValue(ps.dt * ps.steps) + ") s, before the run ends");
    if (o.has("steady_x")) {
      ps.steadyX = o.numbers("steady_x", 2, 2);
      if (!(ps.steadyX[1] > ps.steadyX[0]))
        throwInput(path, o.field("steady_x"), formatValue(ps.steadyX[1]), "needs x_b > x_a");
    }
  }
  if (!root.has("bodies") || !j.at("bodies").is_array() || j.at("bodies").empty())
    throwInput(path, "bodies", "", "a press scene needs a non-empty list of bodies");
  const JsonNode list = root.at(j.at("bodies"), "bodies");
  for (std::size_t i = 0; i < j.at("bodies").size(); ++i) {
    const JsonNode b = list.element(i);
    if (!b.j.is_object()) throwInput(path, b.path, "", "a body must be a JSON object");
    BodySpec body;
    body.name = b.string("name", "body" + std::to_string(i));
    body.mesh = readMesh(b.child("mesh"), s.model.grid.spacing, s.warnings, force);
    body.pose.position = bounded(b, "position", 1e5, "m: beyond 100 km the 10 nm height resolution is lost");
    body.pose.orientation = rpyDegrees(vec3(b, "orientation_deg", Eigen::Vector3d::Zero()));
    body.twist.linear = bounded(b, "velocity", 1e3, "m/s");
    body.twist.angular = bounded(b, "angular_velocity", 1e4, "rad/s");
    body.path = Trajectory::constant(body.pose, body.twist.linear, body.twist.angular);
    if (b.has("motion")) {
      const JsonNode motion = b.child("motion");
      body.path = readMotion(motion, body);
      const double start = motion.number("start_time", 0.0);
      if (start < 0) throwInput(path, motion.field("start_time"), formatValue(start), "must be >= 0 s");
      if (start > 0) {
        body.path = body.path.delayed(start);
        body.twist = Twist{};
      }
    }
    body.muOfSoil = !b.has("mu");
    body.mu = b.number("mu", std::tan(s.model.soil.phi));
    if (body.mu < 0) throwInput(path, b.field("mu"), formatValue(body.mu), "friction coefficient must be >= 0");
    body.vEps = b.positive("v_eps", 0.005);
    ps.bodies.push_back(std::move(body));
  }
  if (kind == Scenario::WheelRig || kind == Scenario::MujocoRover) {
    if (ps.bodies.size() != 1) throwInput(path, "bodies", std::to_string(ps.bodies.size()), "a wheel rig carries exactly one body");
    WheelRigScene rig;
    rig.wheel = std::move(ps.bodies[0]);
    rig.dt = ps.dt;
    rig.steps = ps.steps;
    rig.seriesEvery = seriesEvery;
    const RigWheelFacts facts = readRigWheel(list.element(0), rig.wheel);
    readRig(root.child("rig"), facts, rig);
    if (kind == Scenario::MujocoRover) {
      MujocoRoverScene rover;
      rover.base = std::move(rig);
      readMujocoRover(root, rover);
      s.run = std::move(rover);
    } else {
      s.run = std::move(rig);
    }
  } else {
    s.run = std::move(ps);
  }
  log.refuseUnknown(j, path);
  return s;
}

}  // namespace scm::io
