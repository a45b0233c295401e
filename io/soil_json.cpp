#include "io/soil_json.hpp"

#include <numbers>

namespace scm::io {

SoilRecord readSoil(const JsonNode& node) {
  constexpr double rad = std::numbers::pi / 180.0;
  SoilRecord r;
  Soil& s = r.soil;
  s.name = node.string("name", "");
  s.n = node.number("n");
  s.kc = node.number("kc");
  s.kphi = node.number("kphi");
  s.c = node.number("c");
  s.phi = node.number("phi") * rad;
  s.repose = node.number("repose", s.phi / rad) * rad;
  s.bMin = node.number("b_min", s.bMin);
  s.shearK = node.number("K", s.shearK);
  r.source = node.string("source", "");
  r.confidence = node.string("confidence", "");
  validateSoil(s, node.file, node.path.empty() ? "" : node.path + ".");
  return r;
}

SoilRecord readSoilFile(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  return readSoil(JsonNode{j, path, ""});
}

}  // namespace scm::io
