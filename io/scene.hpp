#pragma once
// Scene files (datasets/scenes/*.json): which scenario runs, on which soil and terrain, with
// which bodies, and which parts of the model are switched on. docs/scenes.md has the schema.
#include <string>
#include <vector>

#include "scenarios/bevameter.hpp"
#include "engine/body_state.hpp"
#include "engine/model.hpp"
#include "scenarios/motion.hpp"
#include "scenarios/rig.hpp"
#include "io/soil_json.hpp"

namespace scm::io {

enum class Scenario { Bevameter, Prescribed, WheelRig };

struct BodySpec {
  std::string name;
  TriangleMesh mesh;
  Pose pose;      // at t = 0
  Twist twist;    // at t = 0
  Trajectory path = Trajectory::constant(Pose{}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  double mu = 0.0;     // [-], default tan(phi)
  double vEps = 0.005; // [m/s]
};

struct SceneSpec {
  std::string file, name;
  Scenario scenario = Scenario::Prescribed;
  SoilRecord soil;
  std::string soilFile;  // empty when the soil is inline
  Model model;           // soil, grid, base surface and options
  BevameterSpec bevameter;
  std::vector<BodySpec> bodies;
  double dt = 0.01;      // [s]
  int steps = 0;
  // Single-wheel rig (scenario wheel_rig): the wheel is bodies[0].
  RigSpec rig;
  std::vector<double> slips;   // one rig run per slip
  double rigSteadyFrom = 0.0;  // [s] start of the steady window
  double wheelWidth = 0.0;     // [m] for the Bekker reference in the summary
  double rigMeshRadius = 0.0, rigMeshWidth = 0.0;  // [m] of a generated wheel mesh (0: another mesh)
  bool rigPositionGiven = false;  // the wheel's position gives start_x and start_z
  // Outputs of a press scene.
  std::vector<double> snapshotTimes;  // [s] terrain snapshots (VDB, PNG) besides the final one
  bool vdb = true, png = true, levelSet = false;
  int seriesEvery = 1;       // rig_series.csv: every n-th step
  double steadyFrom = -1.0;  // [s] start of the steady window for means (default: half the run)
  std::vector<double> steadyX;  // [x_a, x_b] [m]: the steady window is where each body is in this stretch
  // Valid but doubtful settings, one line each naming the file, the field and the value.
  std::vector<std::string> warnings;
};

// Reads and validates a scene; relative paths inside resolve against the scene's folder.
// force: read what is only slow (a mesh file above 200 MB) instead of refusing it.
SceneSpec readScene(const std::string& path, bool force = false);
ModelOptions readOptions(const JsonNode& node);  // the "options" object

}  // namespace scm::io
