#pragma once
// Soil files (datasets/soils/*.json): n, kc [N/m^(n+1)], kphi [N/m^(n+2)], c [Pa], phi [deg],
// optional repose [deg] (default phi), b_min [m], K [m], reload_k0 [Pa/m] and reload_au
// [Pa/m^2] (compaction memory's reloading); plus source and confidence.
#include <string>

#include "engine/soil.hpp"
#include "io/json_fields.hpp"

namespace scm::io {

struct SoilRecord {
  Soil soil;
  std::string source, confidence;
};

SoilRecord readSoil(const JsonNode& node);       // validated; errors name node.file
SoilRecord readSoilFile(const std::string& path);

}  // namespace scm::io
