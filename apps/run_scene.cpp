#include "apps/run_scene.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <numbers>

#include "apps/progress.hpp"
#include "apps/references.hpp"
#include "apps/trust.hpp"
#include "apps/work_estimate.hpp"
#include "scenarios/bevameter.hpp"
#include "engine/errors.hpp"
#include "scenarios/prescribed.hpp"
#include "scenarios/slip_sweep.hpp"
#include "engine/timing.hpp"
#include "io/output_folder.hpp"
#include "io/outputs.hpp"
#include "io/rig_series_writer.hpp"
#include "io/scene.hpp"
#include "io/terrain_image.hpp"
#include "io/terrain_vdb.hpp"
#include "scenarios/mujoco_rover.hpp"
#ifdef SCM_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace scm::app {

namespace fs = std::filesystem;

namespace {

// printf to the run's report stream; nothing where it is null.
void say(std::FILE* report, const char* format, ...) __attribute__((format(printf, 2, 3)));
void say(std::FILE* report, const char* format, ...) {
  if (!report) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(report, format, args);
  va_end(args);
}

// Plots are drawn from the CSV by a matplotlib script; a machine without matplotlib
// still gets every result file, and the summary says the plot is missing.
std::string drawPlot(const std::string& script, const std::string& dir) {
  for (const char* base : {SCM_SCRIPTS_DIR, SCM_INSTALLED_SCRIPTS_DIR}) {
    const fs::path p = fs::path(base) / script;
    if (!fs::exists(p)) continue;
    const std::string cmd = "/usr/bin/python3 '" + p.string() + "' '" + dir + "' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return "ok";
    return "failed (is python3-matplotlib installed?)";
  }
  return "script not found";
}

// The process's peak resident set (VmHWM in /proc/self/status) [bytes]; 0 where unknown.
std::uint64_t peakRssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::uint64_t(std::stoull(line.substr(6))) * 1024u;  // kB
  return 0;
}

// Where the run's time went, as shares of the stage times' sum.
void printTiming(std::FILE* report, const scm::RunTiming& t) {
  const scm::StageTimes& s = t.stages;
  const double total = std::max(s.total(), 1e-300);
  say(report, "timing: %llu steps, %.3g s wall, %.3g s simulated, real-time factor %.3g\n", (unsigned long long)t.steps,
      t.wallSeconds, t.simulatedSeconds, t.realTimeFactor());
  say(report,
      "stages: pose %.1f%%, footprint %.1f%%, contact %.1f%%, displacement %.1f%%, deposition %.1f%%, "
      "erosion %.1f%%, output %.1f%% (of %.3g s)\n",
      100 * s.pose / total, 100 * s.footprint / total, 100 * s.contact / total, 100 * s.displacement / total,
      100 * s.deposition / total, 100 * s.erosion / total, 100 * s.output / total, s.total());
}

// What every scenario's runner reads and fills: the scene, the output folder, the options,
// and the run's timing, summary and peak memory.
struct SceneRun {
  const std::string& scenePath;
  const std::string& out;
  scm::io::SceneSpec& scene;
  const RunOptions& opt;
  scm::RunTiming& timing;
  nlohmann::json& summary;
  std::uint64_t& runPeak;  // peak RSS before the final terrain export [bytes]
};

// bevameter: the probes' force curves and the identified soil parameters.
void runBevameterScene(SceneRun& run) {
  auto& [scenePath, out, scene, opt, timing, summary, runPeak] = run;
  std::FILE* const report = opt.report;
  Progress bar("bevameter", opt.progress);
  const scm::BevameterResult r =
      scm::runBevameter(scene.model.soil, scene.model.options, scene.bevameter().spec, std::ref(bar));
  bar.finish();
  for (const auto& c : r.cases) {
    timing.steps += c.steps;
    timing.simulatedSeconds += double(c.steps);  // quasi-static: dt = 1 s per sinkage step
    timing.stages += c.timing;
  }
  {
    const scm::StageClock clock(timing.stages.output);
    summary = scm::io::writeBevameterOutputs(out, scene, r);
  }
  if (opt.plot) {
    summary["files"]["plot"] = "bevameter.png";
    summary["plot"] = drawPlot("plot_bevameter.py", out);
  }
  say(report, "%-8s %-6s %-7s %9s %9s %9s   (identified vs applied n %.3g kc %.6g kphi %.6g)\n", "method", "probe",
      "d [m]", "n err", "kc err", "kphi err", scene.model.soil.n, scene.model.soil.kc, scene.model.soil.kphi);
  for (const auto& id : r.identification)
    say(report, "%-8s %-6s %-7.4g %+8.3f%% %+8.3f%% %+8.3f%%\n", scm::methodName(id.method), scm::probeName(id.probe),
        id.resolution, 100 * (id.identified.n / scene.model.soil.n - 1),
        100 * (id.identified.kc / scene.model.soil.kc - 1), 100 * (id.identified.kphi / scene.model.soil.kphi - 1));
  for (auto& [m, e] : summary["max_force_error"].items())
    say(report, "max force error (fine probe, z >= %g m) %-8s %.4f%%\n", scene.bevameter().spec.fitMinSinkage, m.c_str(),
        100 * e.get<double>());
}

// A terrain as terrain_TAG.vdb / .png in out (as the scene asks), their names in t.
void writeTerrainFiles(const std::string& out, const scm::io::SceneSpec& scene, const scm::HeightField& terrain,
                      const std::string& tag, nlohmann::json& t) {
  if (scene.vdb) {
    scm::io::TerrainVdbOptions o;
    o.levelSet = scene.levelSet;
    scm::io::writeTerrainVdb((fs::path(out) / ("terrain_" + tag + ".vdb")).string(), scene.model, terrain, o);
    t["vdb"] = "terrain_" + tag + ".vdb";
  }
  if (scene.png) {
    scm::io::writeTerrainPng((fs::path(out) / ("terrain_" + tag + ".png")).string(), scene.model, terrain);
    t["png"] = "terrain_" + tag + ".png";
  }
}

// Per case, Bekker's sinkage for a wheel's load [N] with the case's own plate size b* (0: no contact).
std::vector<double> bekkerPerCase(const scm::io::SceneSpec& scene, const std::vector<scm::SweepPoint>& sweep,
                                  double perWheel) {
  const scm::io::WheelRigScene& rs = scene.wheelRig();
  std::vector<double> out;
  for (const auto& p : sweep)
    out.push_back(p.bstar() > 0.0
                      ? bekkerExactSinkage(scene.model.soil, perWheel, rs.rig.radius, rs.wheelWidth, p.bstar())
                      : 0.0);
  return out;
}

// What a sweep gathers from its cases' worlds as each case ends (cases run in parallel):
// timing, footprint and erosion counters, terrain sizes, and the case's terrain files.
struct CaseWorlds {
  SceneRun& run;
  std::mutex written;
  std::vector<nlohmann::json> terrains;
  std::uint64_t touchedNodes = 0, terrainBytes = 0;  // over the cases
  std::uint64_t subcellSteps = 0, subcellFallbacks = 0, raysWalked = 0, raysCast = 0, raysOutside = 0;
  scm::ErosionState::Totals erosion;  // over the cases

  CaseWorlds(SceneRun& r, std::size_t cases) : run(r), terrains(cases) {}
  void done(std::size_t c, double slip, const scm::World& world) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "slip%.3f", slip);
    nlohmann::json t = {{"slip", slip}};
    std::lock_guard<std::mutex> lock(written);
    run.timing.steps += world.steps;
    run.timing.simulatedSeconds += world.time;
    run.timing.stages += world.timing;
    for (const auto& b : world.scratch) {
      subcellSteps += b.footprintSteps;
      subcellFallbacks += b.footprintFallbacks;
      raysWalked += b.nodeRaysWalked;
      raysCast += b.nodeRaysCast;
      raysOutside += b.nodeRaysOutside;
    }
    const scm::ErosionState::Totals& e = world.erosion.totals;
    erosion.steps += e.steps, erosion.passes += e.passes, erosion.tileSweeps += e.tileSweeps;
    erosion.nodeVisits += e.nodeVisits, erosion.capped += e.capped;
    run.runPeak = std::max(run.runPeak, peakRssBytes());  // before the export's own buffers
    t["touched_nodes"] = world.terrain.touchedNodes();
    t["bytes"] = world.terrain.memoryBytes();
    touchedNodes += world.terrain.touchedNodes();
    terrainBytes += world.terrain.memoryBytes();
    const scm::StageClock clock(run.timing.stages.output);
    writeTerrainFiles(run.out, run.scene, world.terrain, tag, t);
    terrains[c] = t;
  }
  void summarise(nlohmann::json& summary) const {
    summary["terrains"] = terrains;
    summary["terrain"] = {
        {"touched_nodes", touchedNodes},
        {"bytes", terrainBytes},
        {"bytes_per_touched_node", touchedNodes > 0 ? double(terrainBytes) / double(touchedNodes) : 0.0},
        {"cases", terrains.size()}};
    summary["footprint"] = {{"subcell_footprints", subcellSteps},
                            {"sampled_fallbacks", subcellFallbacks},
                            {"node_rays_walked", raysWalked},
                            {"node_rays_cast", raysCast},
                            {"node_rays_outside", raysOutside}};
    summary["erosion"] = scm::io::erosionSummary(erosion);
  }
};

// wheel_rig with rig.slip_angles: one rig run per slip angle (in parallel) at the one slip;
// steer_sweep.csv and the summary's "steer_sweep", each case's terrain.
void runSteerScene(SceneRun& run) {
  auto& [scenePath, out, scene, opt, timing, summary, runPeak] = run;
  std::FILE* const report = opt.report;
  const scm::io::WheelRigScene& rs = scene.wheelRig();
  Progress bar("steering sweep", opt.progress);
  scm::WheelSpec wheel{rs.wheel.mesh, rs.wheel.mu, rs.wheel.vEps, rs.wheel.muOfSoil};
  std::vector<double> angles = rs.slipAngles;
  std::sort(angles.begin(), angles.end());
  std::vector<scm::SweepPoint> points(angles.size());
  std::vector<nlohmann::json> terrains(angles.size());
  std::mutex shared;
  std::uint64_t touchedNodes = 0, terrainBytes = 0;
  std::size_t stepsDone = 0;  // over the cases, under `shared`
  const std::size_t totalSteps = angles.size() * std::size_t(std::max(rs.steps, 0));
  tbb::parallel_for(std::size_t(0), angles.size(), [&](std::size_t c) {
    scm::RigSpec rig = rs.rig;
    rig.slipAngle = angles[c];
    auto done = [&](std::size_t, double, const scm::World& world) {
      char tag[40];
      std::snprintf(tag, sizeof tag, "slip_angle%+.4f", angles[c]);
      nlohmann::json t = {{"slip_angle", angles[c]}};
      std::lock_guard<std::mutex> lock(shared);
      timing.steps += world.steps;
      timing.simulatedSeconds += world.time;
      timing.stages += world.timing;
      runPeak = std::max(runPeak, peakRssBytes());
      touchedNodes += world.terrain.touchedNodes();
      terrainBytes += world.terrain.memoryBytes();
      const scm::StageClock clock(timing.stages.output);
      writeTerrainFiles(out, scene, world.terrain, tag, t);
      terrains[c] = t;
    };
    points[c] = scm::runSlipSweep(scene.model, wheel, rig, rs.slips, rs.dt, rs.steps, rs.steadyFrom, {}, done)[0];
    std::lock_guard<std::mutex> lock(shared);
    stepsDone += std::size_t(std::max(rs.steps, 0));
    bar(stepsDone, totalSteps);
  });
  bar.finish();
  const double W = rs.rig.mass * rs.rig.gravity;  // [N]
  {
    const scm::StageClock clock(timing.stages.output);
    summary = scm::io::writeSteerOutputs(out, scene, points);
  }
  summary["terrains"] = terrains;
  summary["terrain"] = {
      {"touched_nodes", touchedNodes},
      {"bytes", terrainBytes},
      {"bytes_per_touched_node", touchedNodes > 0 ? double(terrainBytes) / double(touchedNodes) : 0.0},
      {"cases", angles.size()}};
  say(report, "%-16s %14s %18s %14s %12s\n", "slip angle [deg]", "lateral [N]", "aligning [N m]", "sinkage [mm]",
      "pull [N]");
  for (const auto& p : points)
    say(report, "%-16.2f %14.3f %18.4f %14.3f %12.3f\n", p.slipAngle * 180.0 / std::numbers::pi, p.lateralForce,
        p.aligningMoment, 1e3 * p.sinkage, p.drawbarPull);
  warnUntrustedCases(scenePath, scene, points, W);
}

// wheel_rig: one rig run per slip (in parallel), the sweep's table, series and terrains.
void runRigScene(SceneRun& run) {
  auto& [scenePath, out, scene, opt, timing, summary, runPeak] = run;
  std::FILE* const report = opt.report;
  const scm::io::WheelRigScene& rs = scene.wheelRig();
  if (!rs.slipAngles.empty()) return runSteerScene(run);
  Progress bar("slip sweep", opt.progress);
  scm::WheelSpec wheel{rs.wheel.mesh, rs.wheel.mu, rs.wheel.vEps, rs.wheel.muOfSoil};
  CaseWorlds worlds(run, rs.slips.size());
  auto terrain = [&](std::size_t c, double slip, const scm::World& world) { worlds.done(c, slip, world); };
  std::vector<double> caseSlips = rs.slips;  // the sweep's case order
  std::sort(caseSlips.begin(), caseSlips.end());
  const scm::SoilMap& soilMap = scene.model.soilMap;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < soilMap.size(); ++k) labels.push_back(soilMap[k].label);
  scm::io::RigSeriesWriter series(out, caseSlips, rs.seriesEvery, labels);
  std::vector<scm::StageTimes> seriesTime(caseSlips.size());  // per case: no shared sum across threads
  // A soil map: per case and soil, the steps after the load's ramp with that soil under most
  // of the footprint, their sinkage and vertical force, and the steps spanning two soils.
  struct SoilTally {
    std::size_t steps = 0, spanning = 0;
    double sinkage = 0.0, verticalForce = 0.0, otherShare = 0.0;
  };
  std::vector<std::vector<SoilTally>> tallies(caseSlips.size(), std::vector<SoilTally>(soilMap.size()));
  auto sample = [&](std::size_t c, const scm::RigSample& s) {
    const scm::StageClock clock(seriesTime[c].output);
    series.add(c, s);
    if (!soilMap.uniform() && s.time > rs.rig.rampTime) {
      SoilTally& t = tallies[c][std::size_t(s.soil)];
      ++t.steps;
      t.spanning += s.otherSoilShare > 0.0;
      t.sinkage += s.sinkage, t.verticalForce += s.verticalForce, t.otherShare += s.otherSoilShare;
    }
  };
  const auto sweep = scm::runSlipSweep(scene.model, wheel, rs.rig, rs.slips, rs.dt, rs.steps,
                                       rs.steadyFrom, std::ref(bar), terrain, sample);
  for (const auto& t : seriesTime) timing.stages += t;
  bar.finish();
  const double W = rs.rig.mass * rs.rig.gravity;  // [N]
  const double perWheel = W / double(rs.rig.wheelOffsets.size());
  {
    const scm::StageClock clock(timing.stages.output);
    summary = scm::io::writeRigOutputs(out, scene, sweep, bekkerPerCase(scene, sweep, perWheel));
    series.finish();
  }
  worlds.summarise(summary);
  if (!soilMap.uniform()) {
    // Per case (in slip order), per soil of the map.
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t c = 0; c < caseSlips.size(); ++c) {
      nlohmann::json soils = nlohmann::json::array();
      for (std::size_t k = 0; k < soilMap.size(); ++k) {
        const SoilTally& t = tallies[c][k];
        const double n = double(std::max<std::size_t>(t.steps, 1));
        soils.push_back({{"soil", labels[k]},
                         {"name", scm::soilOf(scene.model, k).name},
                         {"steps", t.steps},
                         {"steps_spanning_two_soils", t.spanning},
                         {"mean_sinkage", t.sinkage / n},
                         {"mean_vertical_force", t.verticalForce / n},
                         {"mean_other_soil_force_share", t.otherShare / n}});
      }
      cases.push_back({{"slip", caseSlips[c]}, {"soils", soils}});
    }
    summary["soil_map"] = cases;
  }
  summary["bekker_exact"] = bekkerExactSinkage(scene.model.soil, perWheel, rs.rig.radius, rs.wheelWidth);
  // Beside it, the same with the run's own plate size b* (the model's, eq (2)): mean over the cases.
  double bstar = 0.0;
  for (const auto& p : sweep) bstar += p.bstar() / double(sweep.size());
  summary["bstar"] = bstar;
  summary["bekker_exact_bstar"] =
      bstar > 0.0 ? bekkerExactSinkage(scene.model.soil, perWheel, rs.rig.radius, rs.wheelWidth, bstar) : 0.0;
  say(report, "%-8s %12s %12s %12s %12s\n", "slip", "pull [N]", "torque [Nm]", "sinkage [mm]", "drift [N]");
  for (const auto& p : sweep)
    say(report, "%-8.3f %12.3f %12.4f %12.3f %12.3f\n", p.slip, p.drawbarPull, p.torque, 1e3 * p.sinkage,
        p.drawbarPullDrift);
  warnUntrustedCases(scenePath, scene, sweep, W);
  say(report,
      "Bekker sinkage (exact geometry, load per wheel %.1f N): %.3f mm with b = the width %.3f m, %.3f mm "
      "with the run's b* %.4f m\n",
      perWheel, 1e3 * summary["bekker_exact"].get<double>(), rs.wheelWidth,
      1e3 * summary["bekker_exact_bstar"].get<double>(), bstar);
  if (opt.plot && sweep.size() > 1) {
    summary["files"]["plot"] = "sweep.png";
    summary["plot"] = drawPlot("plot_slip_sweep.py", out);
  }
}

// mujoco_rover: the rocker-bogie rover in MuJoCo on the soil, one run per slip (in parallel):
// the sweep as the tethered rover's (sweep.csv, sweep_wheels.csv, summary "sweep"),
// rig_series.csv, rover_series.csv, the generated rover.xml and each case's terrain.
void runMujocoRoverScene(SceneRun& run) {
#ifndef SCM_HAVE_MUJOCO
  scm::throwInput(run.scenePath, "scenario", "mujoco_rover",
                  "this scm was built without MuJoCo: apt install libmujoco-dev and rebuild (scripts/setup.sh does both)");
#else
  auto& [scenePath, out, scene, opt, timing, summary, runPeak] = run;
  std::FILE* const report = opt.report;
  const scm::io::MujocoRoverScene& ms = scene.mujocoRover();
  const scm::io::WheelRigScene& rs = ms.base;
  Progress bar("mujoco rover", opt.progress);
  scm::WheelSpec wheel{rs.wheel.mesh, rs.wheel.mu, rs.wheel.vEps, rs.wheel.muOfSoil};
  CaseWorlds worlds(run, rs.slips.size());
  auto terrain = [&](std::size_t c, double slip, const scm::World& world) { worlds.done(c, slip, world); };
  std::vector<double> caseSlips = rs.slips;
  std::sort(caseSlips.begin(), caseSlips.end());
  scm::io::RigSeriesWriter series(out, caseSlips, rs.seriesEvery);
  scm::io::RoverSeriesWriter roverSeries(out, caseSlips, rs.seriesEvery);
  std::vector<scm::StageTimes> seriesTime(caseSlips.size());
  // Per case over the steady window: the chassis's attitude, speed and turn, and each wheel's
  // load band (the load transfer a mean hides).
  struct Track {
    std::size_t n = 0;
    double pitch = 0, roll = 0, speed = 0, yawRate = 0, pitchMin = 1e300, pitchMax = -1e300;
    double x0 = 0, y0 = 0, yaw0 = 0, x1 = 0, y1 = 0, yaw1 = 0;
    std::vector<double> fzMin = std::vector<double>(6, 1e300), fzMax = std::vector<double>(6, -1e300);
  };
  std::vector<Track> tracks(caseSlips.size());
  auto sample = [&](std::size_t c, const scm::RigSample& s) {
    const scm::StageClock clock(seriesTime[c].output);
    series.add(c, s);
  };
  auto state = [&](std::size_t c, const scm::RoverState& s, const std::vector<scm::RigWheelSample>& wheels) {
    const scm::StageClock clock(seriesTime[c].output);
    roverSeries.add(c, s, wheels);
    if (s.time < rs.steadyFrom) return;
    Track& t = tracks[c];
    if (t.n++ == 0) t.x0 = s.position.x(), t.y0 = s.position.y(), t.yaw0 = s.yaw;
    t.x1 = s.position.x(), t.y1 = s.position.y(), t.yaw1 = s.yaw;
    t.pitch += s.pitch, t.roll += s.roll, t.speed += s.speed, t.yawRate += s.yawRate;
    t.pitchMin = std::min(t.pitchMin, s.pitch), t.pitchMax = std::max(t.pitchMax, s.pitch);
    for (std::size_t k = 0; k < wheels.size() && k < 6; ++k)
      t.fzMin[k] = std::min(t.fzMin[k], wheels[k].verticalForce), t.fzMax[k] = std::max(t.fzMax[k], wheels[k].verticalForce);
  };
  const auto sweep = scm::runMujocoSweep(scene.model, wheel, ms.rover, rs.slips, rs.dt, rs.steps, rs.steadyFrom,
                                         std::ref(bar), terrain, sample, state);
  for (const auto& t : seriesTime) timing.stages += t;
  bar.finish();
  const double W = rs.rig.mass * rs.rig.gravity;  // [N]
  const double perWheel = W / 6.0;
  {
    const scm::StageClock clock(timing.stages.output);
    summary = scm::io::writeRigOutputs(out, scene, sweep, bekkerPerCase(scene, sweep, perWheel));
    series.finish();
    roverSeries.finish();
    if (ms.mjcf) scm::io::writeFileAtomic(out, "rover.xml", scm::roverMjcf(ms.rover, rs.dt));
  }
  worlds.summarise(summary);
  summary["scenario"] = "mujoco_rover";
  summary["files"]["rover_series"] = "rover_series.csv";
  if (ms.mjcf) summary["files"]["mjcf"] = "rover.xml";
  nlohmann::json cases = nlohmann::json::array();
  for (std::size_t c = 0; c < sweep.size(); ++c) {
    const Track& t = tracks[c];
    const double n = double(std::max<std::size_t>(t.n, 1));
    nlohmann::json loads = nlohmann::json::array();
    for (std::size_t k = 0; k < 6; ++k)
      loads.push_back({{"mean", sweep[c].wheels[k].verticalForce}, {"min", t.n ? t.fzMin[k] : 0.0}, {"max", t.n ? t.fzMax[k] : 0.0}});
    const double yawRate = t.yawRate / n, speed = t.speed / n;
    cases.push_back({{"slip", sweep[c].slip},
                     {"measured_slip", sweep[c].measuredSlip},
                     {"speed", speed},
                     {"yaw_rate", yawRate},
                     {"turn_radius", std::abs(yawRate) > 1e-9 ? speed / yawRate : 0.0},
                     {"pitch", t.pitch / n},
                     {"pitch_min", t.n ? t.pitchMin : 0.0},
                     {"pitch_max", t.n ? t.pitchMax : 0.0},
                     {"roll", t.roll / n},
                     {"start", {t.x0, t.y0, t.yaw0}},
                     {"end", {t.x1, t.y1, t.yaw1}},
                     {"wheel_loads", loads}});
  }
  const scm::MujocoRoverSpec& rv = ms.rover;
  summary["mujoco"] = {{"version", mj_versionString()},
                       {"drive", rv.drive == scm::RoverDrive::Tethered ? "tethered" : "free"},
                       {"turn_radius", rv.turnRadius},
                       {"dt", rs.dt},
                       {"integrator", "implicit"},
                       {"masses", {{"wheel", rv.wheelMass}, {"bogie", rv.bogieMass}, {"rocker", rv.rockerMass},
                                   {"chassis", rv.chassisMass()}}},
                       {"chassis_height", rv.chassisHeight},
                       {"cases", cases}};
  say(report, "%-8s %10s %12s %12s %12s %12s %12s %12s\n", "slip", "found", "pull [N]", "torque [Nm]", "sinkage [mm]",
      "Fz min [N]", "Fz max [N]", "pitch [deg]");
  for (std::size_t c = 0; c < sweep.size(); ++c) {
    const auto& p = sweep[c];
    double lo = 1e300, hi = -1e300;
    for (const auto& wk : p.wheels) lo = std::min(lo, wk.verticalForce), hi = std::max(hi, wk.verticalForce);
    say(report, "%-8.3f %10.4f %12.3f %12.4f %12.3f %12.2f %12.2f %12.3f\n", p.slip, p.measuredSlip, p.drawbarPull,
        p.torque, 1e3 * p.sinkage, lo, hi, cases[c]["pitch"].get<double>() * 180.0 / std::numbers::pi);
  }
  warnUntrustedCases(scenePath, scene, sweep, W);
  if (opt.plot) {
    summary["files"]["plot"] = "rover.png";
    summary["plot"] = drawPlot("plot_mujoco_rover.py", out);
  }
#endif
}

// press: the bodies follow their prescribed motions; series streamed, terrain snapshots.
void runPrescribedScene(SceneRun& run) {
  auto& [scenePath, out, scene, opt, timing, summary, runPeak] = run;
  std::FILE* const report = opt.report;
  const scm::io::PrescribedScene& ps = scene.prescribed();
  scm::World world;
  std::vector<scm::Trajectory> paths;
  for (const auto& b : ps.bodies) {
    scm::BodyModel body(b.name, b.mesh, b.mu, b.vEps);
    body.setMuOfSoil(b.muOfSoil);
    scm::addBody(scene.model, world, std::move(body));
    world.bodies.back().setPose(b.pose);
    world.bodies.back().setTwist(b.twist);
    paths.push_back(b.path);
  }
  Progress bar("press", opt.progress);
  nlohmann::json snapshots = nlohmann::json::array();
  auto snapshot = [&](const std::string& tag, double t) {
    const scm::StageClock clock(world.timing.output);
    nlohmann::json s = {{"time", t}};
    writeTerrainFiles(out, scene, world.terrain, tag, s);
    snapshots.push_back(s);
  };
  std::size_t nextSnapshot = 0;
  std::vector<std::string> names;
  for (const auto& b : scene.model.bodies) names.push_back(b.name());
  scm::io::PrescribedSeriesWriter series(out, scene, names);  // streamed: nothing kept per step
  const scm::PrescribedResult r = scm::runPrescribed(
      scene.model, world, paths, ps.dt, ps.steps,
      [&](std::size_t k, double t) {
        bar(k + 1, std::size_t(ps.steps));
        while (nextSnapshot < ps.snapshotTimes.size() && t >= ps.snapshotTimes[nextSnapshot] - 0.5 * ps.dt) {
          char tag[32];
          std::snprintf(tag, sizeof tag, "t%.4f", ps.snapshotTimes[nextSnapshot++]);
          snapshot(tag, t);
        }
      },
      [&](const std::vector<scm::PrescribedSample>& samples, int passes) {
        const scm::StageClock clock(world.timing.output);
        series.add(samples, passes);
      },
      false);
  bar.finish();
  runPeak = peakRssBytes();
  snapshot("final", world.time);
  {
    const scm::StageClock clock(world.timing.output);
    summary = scm::io::writePrescribedOutputs(out, scene, r, series, world);
  }
  timing.steps = world.steps;
  timing.simulatedSeconds = world.time;
  timing.stages = world.timing;
  summary["snapshots"] = snapshots;
  summary["erosion"] = scm::io::erosionSummary(world.erosion.totals);
  for (const auto& b : summary["bodies"])
    say(report, "%s: max sinkage %.4g m, final force (%.4g, %.4g, %.4g) N, displaced %.4g m^3\n",
        b["name"].get<std::string>().c_str(), b["max_sinkage"].get<double>(), b["final_force"][0].get<double>(),
        b["final_force"][1].get<double>(), b["final_force"][2].get<double>(), b["displaced_volume"].get<double>());
  say(report, "volume: displaced %.6g m^3, deposited %.6g m^3, relative error %.3g\n",
      summary["volume"]["displaced"].get<double>(), summary["volume"]["deposited"].get<double>(),
      summary["volume"]["relative_error"].get<double>());
  say(report, "terrain: %llu touched nodes, %.2f bytes per touched node\n",
      (unsigned long long)summary["terrain"]["touched_nodes"].get<std::uint64_t>(),
      summary["terrain"]["bytes_per_touched_node"].get<double>());
}

// One runner per scenario, indexed by scm::io::Scenario (Bevameter, Prescribed, WheelRig, MujocoRover).
static_assert(int(scm::io::Scenario::Bevameter) == 0 && int(scm::io::Scenario::Prescribed) == 1 &&
              int(scm::io::Scenario::WheelRig) == 2 && int(scm::io::Scenario::MujocoRover) == 3);
constexpr void (*kRunners[])(SceneRun&) = {runBevameterScene, runPrescribedScene, runRigScene, runMujocoRoverScene};

}  // namespace

nlohmann::json runScene(const std::string& scenePath, const std::string& outArg, const RunOptions& opt) {
  const int threads = opt.threads;
  const bool force = opt.force;
  std::FILE* const report = opt.report;
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  const auto t0 = std::chrono::steady_clock::now();
  scm::io::SceneSpec scene = scm::io::readScene(scenePath, force);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "scm: warning: %s\n", w.c_str());
  // Bounds up front: what cannot fit is refused, what only runs long needs --force.
  const std::string slow = checkWork(scene, estimateWork(scene), force);
  if (!slow.empty()) std::fprintf(stderr, "scm: warning: %s\n", slow.c_str());
  // Written whole or not at all: into a fresh folder that replaces --out when the run ends.
  scm::io::OutputFolder folder(outArg);
  const std::string& out = folder.path();

  // Wall time from here (the scene read) to the summary; stage times from the worlds.
  scm::RunTiming timing;
  const auto tRun = std::chrono::steady_clock::now();
  nlohmann::json summary;
  std::uint64_t runPeak = 0;  // peak RSS before the final terrain export [bytes]
  SceneRun run{scenePath, out, scene, opt, timing, summary, runPeak};
  kRunners[static_cast<int>(scene.scenario())](run);
  summary["scene"] = scenePath;
  summary["name"] = scene.name;
  summary["soil"] = {{"name", scene.model.soil.name}, {"file", scene.soilFile}};
  summary["threads"] = threads;
  summary["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timing.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tRun).count();
  summary["timing"] = scm::io::timingSummary(timing);
  summary["memory"] = {{"peak_rss_bytes", peakRssBytes()}, {"run_peak_rss_bytes", runPeak ? runPeak : peakRssBytes()}};
  printTiming(report, timing);
  scm::io::writeSummary(out, summary);
  folder.commit();
  say(report, "outputs in %s (summary: %s)\n", outArg.c_str(), (fs::path(outArg) / "summary.json").string().c_str());
  return summary;
}

}  // namespace scm::app
