#include "io/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "engine/errors.hpp"
#include "io/temporary_path.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// Soil volume bookkeeping (docs/equations.md §6, one quadrature): the total soil volume is the sum of all
// offsets times d^2; removal, deposition and erosion move integer units, so it is exact.
nlohmann::json volumeSummary(const SceneSpec& scene, const World& world) {
  const double cell = scene.model.grid.spacing * scene.model.grid.spacing;
  const double change = double(world.terrain.sumUnits()) * HeightField::kUnit * cell;
  // With deposition off the displaced soil is compacted away, not moved: the total then
  // falls by exactly the displaced volume (relative error 1 by design), so "conserving"
  // says which of the two a run is.
  return {{"conserving", scene.model.options.deformation.deposition},
          {"displaced", world.displacedTotal},
          {"deposited", world.depositedTotal},
          {"eroded_net", double(world.erodedNetUnits) * HeightField::kUnit * cell},
          {"eroded_moved", world.erodedMovedTotal},
          {"total_change", change},
          {"relative_error", world.displacedTotal > 0 ? std::abs(change) / world.displacedTotal : 0.0}};
}

// FNV-1a over every touched node's (i, j, offset) in the tree's order: equal checksums
// mean the same terrain to the last 10 nm unit (a .vdb file itself carries a random UUID).
std::string terrainChecksum(const HeightField& field) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&](std::int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= std::uint64_t(v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  field.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    mix(i);
    mix(j);
    mix(u);
  });
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", (unsigned long long)h);
  return text;
}

nlohmann::json bekker(double n, double kc, double kphi) { return {{"n", n}, {"kc", kc}, {"kphi", kphi}}; }

}  // namespace

std::string writeFileAtomic(const std::string& dir, const std::string& name, const std::string& text) {
  const fs::path final = fs::path(dir) / name;
  const fs::path tmp = temporarySibling(final);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throwInput(tmp.string(), "output", name, "cannot write file");
  }
  std::error_code ec;
  fs::rename(tmp, final, ec);
  if (ec) throwInput(final.string(), "output", name, "cannot move file into place: " + ec.message());
  return final.string();
}

nlohmann::json paperTable2() {
  // docs/equations.md §8: applied n = 0.63, kc = 2370, kphi = 63000; values marked "≈" are readings.
  return nlohmann::json::array({
      {{"resolution", 0.005}, {"n", 0.6343}, {"kc", 2270.0}, {"kphi", 62620.0}},
      {{"resolution", 0.0075}, {"n", 0.633}, {"kc", 2357.78}, {"kphi", 63020.0}},
      {{"resolution", 0.01}, {"n", 0.6323}, {"kc", 2351.0}, {"kphi", 68740.0}},
  });
}

nlohmann::json writeBevameterOutputs(const std::string& dir, const SceneSpec& scene, const BevameterResult& r) {
  const Soil& soil = scene.model.soil;
  std::ostringstream curves;
  curves << "method,probe,diameter_m,resolution_m,rim_segments,sinkage_m,force_N,ideal_force_N,relative_error,"
            "area_m2,bstar_m\n";
  nlohmann::json cases = nlohmann::json::array();
  nlohmann::json maxErr = nlohmann::json::object();
  for (const auto& c : r.cases) {
    for (std::size_t k = 0; k < c.sinkage.size(); ++k)
      curves << methodName(c.method) << ',' << probeName(c.probe) << ',' << num(c.diameter) << ','
             << num(c.resolution) << ',' << c.rimSegments << ',' << num(c.sinkage[k]) << ',' << num(c.force[k]) << ','
             << num(c.ideal[k]) << ',' << num(c.force[k] / c.ideal[k] - 1.0) << ',' << num(c.area[k]) << ','
             << num(c.bstar[k]) << '\n';
    cases.push_back({{"method", methodName(c.method)},
                     {"probe", probeName(c.probe)},
                     {"diameter", c.diameter},
                     {"resolution", c.resolution},
                     {"rim_segments", c.rimSegments},
                     {"max_force_error", c.maxForceError},
                     {"displaced_volume", c.displacedVolume}});
    if (c.probe == ProbeMesh::Fine) {
      const std::string m = methodName(c.method);
      maxErr[m] = std::max(maxErr.value(m, 0.0), c.maxForceError);
    }
  }
  writeFileAtomic(dir, "bevameter_curves.csv", curves.str());

  std::ostringstream table;
  table << "method,probe,resolution_m,n_applied,n_identified,n_error,kc_applied,kc_identified,kc_error,"
           "kphi_applied,kphi_identified,kphi_error,paper_n,paper_kc,paper_kphi\n";
  const nlohmann::json paper = paperTable2();
  nlohmann::json ident = nlohmann::json::array();
  for (const auto& id : r.identification) {
    const BekkerFit& f = id.identified;
    const double en = f.n / soil.n - 1, ekc = f.kc / soil.kc - 1, ekphi = f.kphi / soil.kphi - 1;
    table << methodName(id.method) << ',' << probeName(id.probe) << ',' << num(id.resolution) << ',' << num(soil.n)
          << ',' << num(f.n) << ',' << num(en) << ',' << num(soil.kc) << ',' << num(f.kc) << ',' << num(ekc) << ','
          << num(soil.kphi) << ',' << num(f.kphi) << ',' << num(ekphi);
    // The paper's Tab. 2 row at the same resolution, where it has one.
    bool paperRow = false;
    for (const auto& row : paper)
      if (!paperRow && std::abs(row["resolution"].get<double>() - id.resolution) < 1e-9) {
        table << ',' << num(row["n"].get<double>()) << ',' << num(row["kc"].get<double>()) << ','
              << num(row["kphi"].get<double>());
        paperRow = true;
      }
    table << (paperRow ? "" : ",,,") << '\n';
    ident.push_back({{"method", methodName(id.method)},
                     {"probe", probeName(id.probe)},
                     {"resolution", id.resolution},
                     {"applied", bekker(soil.n, soil.kc, soil.kphi)},
                     {"identified", bekker(f.n, f.kc, f.kphi)},
                     {"relative_error", bekker(en, ekc, ekphi)}});
  }
  writeFileAtomic(dir, "identification.csv", table.str());
  return {{"scenario", "bevameter"},
          {"identification", ident},
          {"max_force_error", maxErr},
          {"cases", cases},
          {"paper_table2", paperTable2()},
          {"fit_min_sinkage", scene.bevameter().spec.fitMinSinkage},
          {"files", {{"curves", "bevameter_curves.csv"}, {"identification", "identification.csv"}}}};
}

nlohmann::json writePrescribedOutputs(const std::string& dir, const SceneSpec& scene, const PrescribedResult& r,
                                 PrescribedSeriesWriter& series, const World& world) {
  series.finish();
  nlohmann::json bodies = nlohmann::json::array();
  std::size_t nonFinite = 0;
  const auto& stats = series.stats();
  for (std::size_t b = 0; b < stats.size(); ++b) {
    const PrescribedSample& last = stats[b].last;
    nonFinite += stats[b].nonFinite;
    bodies.push_back({{"name", scene.prescribed().bodies[b].name},
                      {"final_force", {last.wrench.force.x(), last.wrench.force.y(), last.wrench.force.z()}},
                      {"final_moment", {last.wrench.moment.x(), last.wrench.moment.y(), last.wrench.moment.z()}},
                      {"max_sinkage", stats[b].maxSinkage},
                      {"displaced_volume", stats[b].displaced}});
  }

  // Multi-pass: per body in track (scene) order, means over the steady window. The refill
  // ahead of body k is the soil added (deposited or eroded) onto the rut of body k - 1.
  nlohmann::json wheels = nlohmann::json::array();
  if (scene.model.options.deformation.trackRuts) {
    const double cell = scene.model.grid.spacing * scene.model.grid.spacing * HeightField::kUnit;
    for (std::size_t b = 0; b < stats.size(); ++b) {
      const auto& st = stats[b];
      const double c = st.steadySteps > 0 ? double(st.steadySteps) : 1.0;
      wheels.push_back({{"name", scene.prescribed().bodies[b].name},
                        {"displaced_volume", st.steadyDisplaced / c},
                        {"refill_volume", st.steadyRefill / c},
                        {"rolling_resistance", st.steadyRolling / c},
                        {"sinkage", st.steadySinkage / c},
                        {"displaced_refill", st.steadyFromRuts / c},
                        {"total_displaced_from_ruts", double(world.ruts.removedFromRuts[b]) * cell},
                        {"total_refill_onto_rut", double(world.ruts.refillOnto[b]) * cell},
                        {"steady_from", series.steadyFrom()},
                        {"steady_x", scene.prescribed().steadyX},
                        {"steady_steps", st.steadySteps}});
    }
  }
  const double touched = double(world.terrain.touchedNodes());
  return {{"scenario", "press"},
          {"steps", scene.prescribed().steps},
          {"dt", scene.prescribed().dt},
          {"bodies", bodies},
          {"volume", volumeSummary(scene, world)},
          {"erosion",
           {{"enabled", scene.model.options.deformation.enabled && scene.model.options.deformation.erosion},
            {"max_passes", r.maxErosionPasses},
            {"unconverged_steps", r.erosionUnconvergedSteps},
            {"moved_volume", world.erodedMovedTotal}}},
          {"terrain",
           {{"checksum", terrainChecksum(world.terrain)},
            {"spacing", scene.model.grid.spacing},
            {"nodes", {scene.model.grid.nx, scene.model.grid.ny}},
            {"touched_nodes", world.terrain.touchedNodes()},
            {"memory_bytes", world.terrain.memoryBytes()},
            {"bytes", world.terrain.memoryBytes()},
            {"bytes_per_touched_node", touched > 0 ? double(world.terrain.memoryBytes()) / touched : 0.0}}},
          {"non_finite_node_forces", nonFinite},
          {"wheels", wheels},
          {"files", {{"series", "series.csv"}}}};
}

nlohmann::json writeRigOutputs(const std::string& dir, const SceneSpec& scene, const std::vector<SweepPoint>& sweep,
                               const std::vector<double>& bekkerBstar) {
  auto bekkerBstarOf = [&](const SweepPoint& p) { return bekkerBstar.at(std::size_t(&p - sweep.data())); };
  std::ostringstream table;
  table << "slip,drawbar_pull_N,drawbar_pull_min_N,drawbar_pull_max_N,torque_Nm,torque_min_Nm,torque_max_Nm,"
           "sinkage_m,sinkage_min_m,sinkage_max_m,vertical_force_N,vertical_force_min_N,vertical_force_max_N,"
           "contact_lost_share,sinkage_trend_m_per_s,bstar_m,bekker_exact_bstar_m\n";
  nlohmann::json list = nlohmann::json::array();
  for (const SweepPoint& p : sweep) {
    table << num(p.slip) << ',' << num(p.drawbarPull) << ',' << num(p.drawbarPullMin) << ',' << num(p.drawbarPullMax)
          << ',' << num(p.torque) << ',' << num(p.torqueMin) << ',' << num(p.torqueMax) << ',' << num(p.sinkage) << ','
          << num(p.sinkageMin) << ',' << num(p.sinkageMax) << ',' << num(p.verticalForce) << ','
          << num(p.verticalForceMin) << ',' << num(p.verticalForceMax) << ',' << num(p.contactLostShare) << ','
          << num(p.sinkageTrend) << ',' << num(p.bstar()) << ',' << num(bekkerBstarOf(p)) << '\n';
    nlohmann::json wheels = nlohmann::json::array();
    for (std::size_t k = 0; k < p.wheels.size(); ++k) {
      const RigWheelSample& w = p.wheels[k];
      wheels.push_back({{"x_offset", scene.wheelRig().rig.wheelOffsets[k].x()},
                        {"y_offset", scene.wheelRig().rig.wheelOffsets[k].y()},
                        {"drawbar_pull", w.drawbarPull}, {"torque", w.torque}, {"vertical_force", w.verticalForce},
                        {"sinkage", w.sinkage}, {"rolling_resistance", w.rolling},
                        {"surface_ahead", w.surfaceAhead}, {"sinkage_below_met_surface", w.sinkageBelowMet}});
    }
    list.push_back({{"wheels", wheels},
                    {"slip", p.slip},
                    {"drawbar_pull", p.drawbarPull},
                    {"drawbar_pull_min", p.drawbarPullMin},
                    {"drawbar_pull_max", p.drawbarPullMax},
                    {"torque", p.torque},
                    {"torque_min", p.torqueMin},
                    {"torque_max", p.torqueMax},
                    {"sinkage", p.sinkage},
                    {"sinkage_min", p.sinkageMin},
                    {"sinkage_max", p.sinkageMax},
                    {"vertical_force", p.verticalForce},
                    {"vertical_force_min", p.verticalForceMin},
                    {"vertical_force_max", p.verticalForceMax},
                    {"contact_lost_share", p.contactLostShare},
                    {"sinkage_trend", p.sinkageTrend},
                    {"bstar", p.bstar()},
                    {"bekker_exact_bstar", bekkerBstarOf(p)},
                    {"drawbar_pull_drift", p.drawbarPullDrift},
                    {"steady_steps", p.steadySteps}});
  }
  // Per wheel (a rover: which wheel meets which rut): steady means per slip.
  std::ostringstream perWheel;
  perWheel << "slip,wheel,x_offset_m,y_offset_m,drawbar_pull_N,torque_Nm,vertical_force_N,rolling_resistance_N,"
              "sinkage_m,surface_ahead_m,sinkage_below_met_surface_m\n";
  for (const SweepPoint& p : sweep)
    for (std::size_t k = 0; k < p.wheels.size(); ++k) {
      const RigWheelSample& w = p.wheels[k];
      const Eigen::Vector2d& o = scene.wheelRig().rig.wheelOffsets[k];
      perWheel << num(p.slip) << ',' << k << ',' << num(o.x()) << ',' << num(o.y()) << ',' << num(w.drawbarPull) << ','
               << num(w.torque) << ',' << num(w.verticalForce) << ',' << num(w.rolling) << ',' << num(w.sinkage) << ','
               << num(w.surfaceAhead) << ',' << num(w.sinkageBelowMet) << '\n';
    }
  writeFileAtomic(dir, "sweep.csv", table.str());
  writeFileAtomic(dir, "sweep_wheels.csv", perWheel.str());
  nlohmann::json out = {{"scenario", "wheel_rig"},
                        {"sweep", list},
                        {"load", scene.wheelRig().rig.mass * scene.wheelRig().rig.gravity},
                        {"steady_from", scene.wheelRig().steadyFrom},
                        {"files", {{"series", "rig_series.csv"}, {"sweep", "sweep.csv"}, {"wheels", "sweep_wheels.csv"}}}};
  if (sweep.size() == 1) {  // a single case: its steady values at the top level
    out["sinkage"] = sweep[0].sinkage;
    out["drawbar_pull"] = sweep[0].drawbarPull;
    out["torque"] = sweep[0].torque;
    out["vertical_force"] = sweep[0].verticalForce;
  }
  return out;
}

nlohmann::json writeSteerOutputs(const std::string& dir, const SceneSpec& scene, const std::vector<SweepPoint>& sweep) {
  std::ostringstream table;
  table << "slip_angle_rad,lateral_force_N,aligning_moment_Nm,sinkage_m,drawbar_pull_N,torque_Nm,vertical_force_N,"
           "vertical_force_min_N,vertical_force_max_N,contact_lost_share,sinkage_trend_m_per_s,slip,sidewall_force_N\n";
  nlohmann::json list = nlohmann::json::array();
  for (const SweepPoint& p : sweep) {
    table << num(p.slipAngle) << ',' << num(p.lateralForce) << ',' << num(p.aligningMoment) << ',' << num(p.sinkage)
          << ',' << num(p.drawbarPull) << ',' << num(p.torque) << ',' << num(p.verticalForce) << ','
          << num(p.verticalForceMin) << ',' << num(p.verticalForceMax) << ',' << num(p.contactLostShare) << ','
          << num(p.sinkageTrend) << ',' << num(p.slip) << ',' << num(p.sidewallForce) << '\n';
    nlohmann::json wheels = nlohmann::json::array();
    for (std::size_t k = 0; k < p.wheels.size(); ++k) {
      const RigWheelSample& w = p.wheels[k];
      wheels.push_back({{"x_offset", scene.wheelRig().rig.wheelOffsets[k].x()},
                        {"y_offset", scene.wheelRig().rig.wheelOffsets[k].y()},
                        {"lateral_force", w.lateralForce}, {"aligning_moment", w.aligningMoment},
                        {"sidewall_force", w.sidewallForce},
                        {"drawbar_pull", w.drawbarPull}, {"vertical_force", w.verticalForce}, {"sinkage", w.sinkage},
                        {"sinkage_below_met_surface", w.sinkageBelowMet}});
    }
    list.push_back({{"wheels", wheels},
                    {"slip_angle", p.slipAngle},
                    {"lateral_force", p.lateralForce},
                    {"aligning_moment", p.aligningMoment},
                    {"sidewall_force", p.sidewallForce},
                    {"sinkage", p.sinkage},
                    {"drawbar_pull", p.drawbarPull},
                    {"torque", p.torque},
                    {"vertical_force", p.verticalForce},
                    {"vertical_force_min", p.verticalForceMin},
                    {"vertical_force_max", p.verticalForceMax},
                    {"contact_lost_share", p.contactLostShare},
                    {"sinkage_trend", p.sinkageTrend},
                    {"slip", p.slip}});
  }
  writeFileAtomic(dir, "steer_sweep.csv", table.str());
  const WheelRigScene& rs = scene.wheelRig();
  return {{"scenario", "wheel_rig"},
          {"steer_sweep", list},
          {"slip", rs.slips.at(0)},
          {"load", rs.rig.mass * rs.rig.gravity},
          {"steady_from", rs.steadyFrom},
          {"files", {{"steer_sweep", "steer_sweep.csv"}}}};
}

nlohmann::json erosionSummary(const ErosionState::Totals& t) {
  const double n = t.steps > 0 ? double(t.steps) : 1.0;
  return {{"steps", t.steps},
          {"passes_per_step", double(t.passes) / n},
          {"tile_sweeps_per_step", double(t.tileSweeps) / n},
          {"node_visits_per_step", double(t.nodeVisits) / n},
          {"capped_steps", t.capped}};
}

nlohmann::json timingSummary(const RunTiming& t) {
  const StageTimes& s = t.stages;
  return {{"steps", t.steps},
          {"wall_seconds", t.wallSeconds},
          {"simulated_seconds", t.simulatedSeconds},
          {"real_time_factor", t.realTimeFactor()},
          {"stages",
           {{"pose", s.pose},
            {"footprint", s.footprint},
            {"contact", s.contact},
            {"displacement", s.displacement},
            {"deposition", s.deposition},
            {"erosion", s.erosion},
            {"output", s.output}}}};
}

std::string writeSummary(const std::string& dir, const nlohmann::json& summary) {
  return writeFileAtomic(dir, "summary.json", summary.dump(2) + "\n");
}

}  // namespace scm::io
