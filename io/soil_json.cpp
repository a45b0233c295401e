#include "io/soil_json.hpp"

#include <numbers>

#include "engine/errors.hpp"

namespace scm::io {

SoilRecord readSoil(const JsonNode& node) {
  constexpr double rad = std::numbers::pi / 180.0;
  SoilRecord r;
  Soil& s = r.soil;
  node.notes({"units", "description", "comment"});
  s.name = node.string("name", "");
  s.n = node.number("n");
  s.kc = node.number("kc");
  s.kphi = node.number("kphi");
  s.c = node.number("c");
  s.phi = node.number("phi") * rad;
  s.repose = node.number("repose", s.phi / rad) * rad;
  s.bMin = node.number("b_min", s.bMin);
  s.shearK = node.number("K", s.shearK);
  s.reloadK0 = node.number("reload_k0", 0.0);
  s.reloadAu = node.number("reload_au", 0.0);
  s.unitWeight = node.number("unit_weight", 0.0);
  r.source = node.string("source", "");
  r.confidence = node.string("confidence", "");
  withSource(node.file, node.path.empty() ? "" : node.path + ".", [&] { validateSoil(s); });
  return r;
}

SoilRecord readSoilFile(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throwInput(path, "soil", "", "a soil file must be a JSON object");
  KeyLog log;
  SoilRecord r = readSoil(JsonNode{j, path, "", &log});
  log.refuseUnknown(j, path);
  return r;
}

}  // namespace scm::io
