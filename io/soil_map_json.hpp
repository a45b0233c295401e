#pragma once
// A scene's "soil_map" (docs/scenes.md, "Soil maps"): named soils (a soil file, an inline
// soil, or a layer of one over another), polygons that lay them and a label raster.
#include <string>

#include "engine/model.hpp"
#include "io/json_fields.hpp"

namespace scm::io {

// Reads node into m.soilMap (m.soil is the soil "default" stands for). Relative paths
// resolve against `sceneFile`'s folder. Errors name the file, the field and the value.
void readSoilMap(const JsonNode& node, const std::string& sceneFile, Model& m);

}  // namespace scm::io
