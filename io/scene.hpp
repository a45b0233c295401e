#pragma once
// Scene files (datasets/scenes/*.json): which scenario runs, on which soil and terrain, with
// which bodies, and which parts of the model are switched on. docs/scenes.md has the schema.
#include <string>
#include <vector>

#include "engine/bevameter.hpp"
#include "engine/body.hpp"
#include "engine/model.hpp"
#include "io/soil_json.hpp"

namespace scm::io {

enum class Scenario { Bevameter, Press };

struct BodySpec {
  std::string name;
  TriangleMesh mesh;
  Pose pose;
  Twist twist;
  double mu = 0.0;     // [-], default tan(phi)
  double vEps = 0.005; // [m/s]
};

struct SceneSpec {
  std::string file, name;
  Scenario scenario = Scenario::Press;
  SoilRecord soil;
  std::string soilFile;  // empty when the soil is inline
  Model model;           // soil, grid, base surface and options
  BevameterSpec bevameter;
  std::vector<BodySpec> bodies;
  double dt = 0.01;      // [s]
  int steps = 0;
};

// Reads and validates a scene; relative paths inside resolve against the scene's folder.
SceneSpec readScene(const std::string& path);
ModelOptions readOptions(const JsonNode& node);  // the "options" object

}  // namespace scm::io
