#include "io/soil_map_json.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "engine/errors.hpp"
#include "io/dem.hpp"
#include "io/dem_gdal.hpp"
#include "io/soil_json.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& sceneFile, const std::string& rel) {
  const fs::path p(rel);
  return p.is_absolute() ? rel : (fs::path(sceneFile).parent_path() / p).string();
}

// Adds the soils of "soils" in an order where every layer's "over" comes first.
class SoilReader {
 public:
  SoilReader(const JsonNode& soils, const std::string& sceneFile, Model& m) : n_(soils), scene_(sceneFile), m_(m) {
    index_["default"] = 0;
  }

  std::uint8_t add(const std::string& name, const std::string& field, int depth = 0) {
    if (auto it = index_.find(name); it != index_.end()) return it->second;
    if (!n_.j.contains(name))
      throwInput(n_.file, field, "\"" + name + "\"", "no such soil in soil_map.soils (nor \"default\", the scene's soil)");
    if (depth > int(SoilMap::kMaxSoils)) throwInput(n_.file, field, "\"" + name + "\"", "layers that lie over each other in a loop");
    n_.has(name);
    const nlohmann::json& v = n_.j.at(name);
    const std::string path = n_.field(name);
    MappedSoil s;
    s.label = name;
    const JsonNode node = n_.at(v, path);
    if (v.is_string()) {
      s.soil = readSoilFile(resolve(scene_, v.get<std::string>())).soil;
    } else if (v.is_object() && v.contains("over")) {
      // A layer: {"soil": file or object, "thickness": m, "over": name}.
      const std::string over = node.string("over");
      s.below = add(over, node.field("over"), depth + 1);
      s.thickness = node.positive("thickness");
      if (!node.has("soil")) throwInput(n_.file, node.field("soil"), "", "a layer needs its soil (a file path or an object)");
      const nlohmann::json& sv = v.at("soil");
      s.soil = sv.is_string() ? readSoilFile(resolve(scene_, sv.get<std::string>())).soil : readSoil(node.child("soil")).soil;
    } else if (v.is_object()) {
      s.soil = readSoil(node).soil;
    } else {
      throwInput(n_.file, path, v.dump(), "a soil is a file path, a soil object or a layer {soil, thickness, over}");
    }
    const std::uint8_t k = withSource(n_.file, path + ".", [&] { return m_.soilMap.addSoil(s); });
    index_[name] = k;
    return k;
  }

 private:
  const JsonNode& n_;
  std::string scene_;
  Model& m_;
  std::map<std::string, std::uint8_t> index_;
};

}  // namespace

void readSoilMap(const JsonNode& node, const std::string& sceneFile, Model& m) {
  m.soilMap = SoilMap{};
  const JsonNode soils = node.child("soils");
  if (!soils.j.is_object() || soils.j.empty())
    throwInput(node.file, soils.path, soils.j.dump(), "soils must name at least one soil");
  SoilReader reader(soils, sceneFile, m);
  for (auto it = soils.j.begin(); it != soils.j.end(); ++it) reader.add(it.key(), soils.field(it.key()));

  if (node.has("regions")) {
    const nlohmann::json& r = node.j.at("regions");
    if (!r.is_array()) throwInput(node.file, node.field("regions"), r.dump(), "a list of {soil, polygon}");
    for (std::size_t k = 0; k < r.size(); ++k) {
      const JsonNode reg = node.at(r[k], node.field("regions") + "[" + std::to_string(k) + "]");
      if (!reg.j.is_object()) throwInput(node.file, reg.path, reg.j.dump(), "a region is {soil, polygon}");
      SoilPolygon p;
      p.soil = reader.add(reg.string("soil"), reg.field("soil"));
      if (!reg.has("polygon") || !reg.j.at("polygon").is_array())
        throwInput(node.file, reg.field("polygon"), "", "a list of at least 3 [x, y] vertices [m]");
      const nlohmann::json& poly = reg.j.at("polygon");
      for (std::size_t v = 0; v < poly.size(); ++v) {
        const std::string f = reg.field("polygon") + "[" + std::to_string(v) + "]";
        if (!poly[v].is_array() || poly[v].size() != 2 || !poly[v][0].is_number() || !poly[v][1].is_number())
          throwInput(node.file, f, poly[v].dump(), "a vertex is [x, y] in metres");
        const Eigen::Vector2d xy(poly[v][0].get<double>(), poly[v][1].get<double>());
        if (!xy.allFinite() || xy.cwiseAbs().maxCoeff() > 1e7) throwInput(node.file, f, poly[v].dump(), "a vertex must be finite, within 1e7 m");
        p.vertices.push_back(xy);
      }
      withSource(node.file, reg.path + ".", [&] { m.soilMap.addPolygon(std::move(p)); });
    }
  }

  if (node.has("raster")) {
    // Labels on a DEM-like grid: an ESRI ASCII grid (.asc) or any raster GDAL reads, with its
    // georeferencing. Each value is an integer that "labels" names a soil for.
    const JsonNode ras = node.child("raster");
    const std::string file = resolve(node.file, ras.string("file"));
    const ElevationGrid g = fs::path(file).extension() == ".asc" ? readEsriAscii(file) : readGdalDem(file, GdalDemOptions{});
    const JsonNode labels = ras.child("labels");
    std::map<long, std::uint8_t> soilOfLabel;
    for (auto it = labels.j.begin(); it != labels.j.end(); ++it) {
      labels.has(it.key());
      char* end = nullptr;
      const long v = std::strtol(it.key().c_str(), &end, 10);
      if (it.key().empty() || *end != '\0') throwInput(node.file, labels.field(it.key()), "", "a label is an integer");
      if (!it.value().is_string()) throwInput(node.file, labels.field(it.key()), it.value().dump(), "names a soil of soil_map.soils");
      soilOfLabel[v] = reader.add(it.value().get<std::string>(), labels.field(it.key()));
    }
    SoilRaster r;
    r.nx = g.nx, r.ny = g.ny, r.x0 = g.x0, r.y0 = g.y0, r.cell = g.cell;
    r.soil.resize(g.z.size());
    for (std::size_t k = 0; k < g.z.size(); ++k) {
      const double z = g.z[k];
      const long v = std::lround(z);
      const std::string where = "row " + std::to_string(g.ny - int(k / std::size_t(g.nx))) + " col " + std::to_string(1 + int(k % std::size_t(g.nx)));
      if (!(std::abs(z - double(v)) < 1e-6)) throwInput(file, where, formatValue(z), "a soil label must be an integer");
      const auto it = soilOfLabel.find(v);
      if (it == soilOfLabel.end())
        throwInput(file, where, std::to_string(v), "label not listed in " + node.file + ": " + labels.path);
      r.soil[k] = it->second;
    }
    withSource(file, "", [&] { m.soilMap.setRaster(std::move(r)); });
  }
}

}  // namespace scm::io
