#pragma once
// Scene files (datasets/scenes/*.json): which scenario runs, on which soil and terrain, with
// which bodies, and which parts of the model are switched on. docs/scenes.md has the schema.
#include <string>
#include <variant>
#include <vector>

#include "scenarios/bevameter.hpp"
#include "engine/body_state.hpp"
#include "engine/model.hpp"
#include "scenarios/motion.hpp"
#include "scenarios/mujoco_rover.hpp"
#include "scenarios/rig.hpp"
#include "io/soil_json.hpp"

namespace scm::io {

// SceneSpec::run's alternatives, in order.
enum class Scenario { Bevameter, Prescribed, WheelRig, MujocoRover };

struct BodySpec {
  std::string name;
  TriangleMesh mesh;
  Pose pose;      // at t = 0
  Twist twist;    // at t = 0
  Trajectory path = Trajectory::constant(Pose{}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  double mu = 0.0;     // [-], default tan(phi)
  bool muOfSoil = false;  // no mu given: tan(phi) of the soil pressed (a soil map's soils)
  double vEps = 0.005; // [m/s]
};

// bevameter: the probes, grids and methods of the verification (no terrain, no bodies).
struct BevameterScene {
  BevameterSpec spec;
};

// press: bodies following prescribed motions over the terrain.
struct PrescribedScene {
  std::vector<BodySpec> bodies;
  double dt = 0.01;  // [s]
  int steps = 0;
  std::vector<double> snapshotTimes;  // [s] terrain snapshots (VDB, PNG) besides the final one
  double steadyFrom = -1.0;           // [s] start of the steady window for means (default: half the run)
  std::vector<double> steadyX;        // [x_a, x_b] [m]: the steady window is where each body is in this stretch
};

// wheel_rig: one wheel (or a carriage of them) on the rig, one run per slip.
struct WheelRigScene {
  BodySpec wheel;    // its mesh turned into the rig's frame (axle along y)
  double dt = 0.01;  // [s]
  int steps = 0;
  RigSpec rig;
  std::vector<double> slips;  // one rig run per slip
  // A steering sweep: one rig run per slip angle [rad] at the one slip (empty: a slip sweep).
  std::vector<double> slipAngles;
  double steadyFrom = 0.0;    // [s] start of the steady window
  double wheelWidth = 0.0;    // [m] for the Bekker reference in the summary
  int seriesEvery = 1;        // rig_series.csv: every n-th step
};

// mujoco_rover: the six-wheel rocker-bogie rover in MuJoCo on the wheel_rig scene's rig
// (its wheel, mass, speed, slips, wheel positions, steady window), one run per slip.
struct MujocoRoverScene {
  WheelRigScene base;
  MujocoRoverSpec rover;  // rover.rig is base.rig
  bool mjcf = true;       // write the generated rover.xml into the output folder
};

struct SceneSpec {
  std::string file, name;
  SoilRecord soil;
  std::string soilFile;  // empty when the soil is inline
  Model model;           // soil, grid, base surface and options (bodies: added by the run)
  // One of these, in the order of Scenario.
  std::variant<BevameterScene, PrescribedScene, WheelRigScene, MujocoRoverScene> run;
  bool vdb = true, png = true, levelSet = false;  // terrain outputs
  // Valid but doubtful settings, one line each naming the file, the field and the value.
  std::vector<std::string> warnings;

  Scenario scenario() const { return Scenario(run.index()); }
  const BevameterScene& bevameter() const { return std::get<BevameterScene>(run); }
  const PrescribedScene& prescribed() const { return std::get<PrescribedScene>(run); }
  // A wheel rig's, or the rig part of a MuJoCo rover's.
  const WheelRigScene& wheelRig() const {
    if (const auto* r = std::get_if<MujocoRoverScene>(&run)) return r->base;
    return std::get<WheelRigScene>(run);
  }
  const MujocoRoverScene& mujocoRover() const { return std::get<MujocoRoverScene>(run); }
};

// Reads and validates a scene; relative paths inside resolve against the scene's folder.
// force: read what is only slow (a mesh file above 200 MB) instead of refusing it.
SceneSpec readScene(const std::string& path, bool force = false);
ModelOptions readOptions(const JsonNode& node);  // the "options" object

}  // namespace scm::io
