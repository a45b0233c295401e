#pragma once
// Result files: CSV for series, JSON for summaries. Every file is written to a temporary
// name and renamed into place, and summary.json goes last, so a failed run leaves nothing
// half-written.
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/bevameter.hpp"
#include "scenarios/prescribed.hpp"
#include "scenarios/slip_sweep.hpp"
#include "engine/timing.hpp"
#include "engine/world.hpp"
#include "io/prescribed_series_writer.hpp"
#include "io/scene.hpp"

namespace scm::io {

// Writes text to dir/name atomically; returns the path.
std::string writeFileAtomic(const std::string& dir, const std::string& name, const std::string& text);

// The paper's Tab. 2 as read in docs/equations.md §8, for printing beside scm's identification.
nlohmann::json paperTable2();

// bevameter_curves.csv, identification.csv; returns the summary (not yet written).
nlohmann::json writeBevameterOutputs(const std::string& dir, const SceneSpec& scene, const BevameterResult& r);

// Finishes series.csv (streamed by `series` as the run went); returns the summary (not yet
// written).
nlohmann::json writePrescribedOutputs(const std::string& dir, const SceneSpec& scene, const PrescribedResult& r,
                                 PrescribedSeriesWriter& series, const World& world);

// sweep.csv, sweep_wheels.csv (rig_series.csv is streamed: io/rig_series_writer.hpp);
// returns the summary (not yet written).
// bekkerBstar: per case, Bekker's sinkage with the run's own mean b* as the plate size [m].
nlohmann::json writeRigOutputs(const std::string& dir, const SceneSpec& scene, const std::vector<SweepPoint>& sweep,
                               const std::vector<double>& bekkerBstar);

// A steering sweep (rig.slip_angles): steer_sweep.csv, one row per slip angle in increasing
// order; returns the summary (not yet written) with "steer_sweep".
nlohmann::json writeSteerOutputs(const std::string& dir, const SceneSpec& scene, const std::vector<SweepPoint>& sweep);

// summary.json's "timing": steps, wall and simulated seconds, real-time factor and the
// seconds per stage (engine/timing.hpp).
nlohmann::json timingSummary(const RunTiming& t);
// What erosion did over a run: "steps" it ran, "passes_per_step", "tile_sweeps_per_step",
// "node_visits_per_step" (means), "capped_steps" (stopped at the pass cap).
nlohmann::json erosionSummary(const ErosionState::Totals& t);

std::string writeSummary(const std::string& dir, const nlohmann::json& summary);

}  // namespace scm::io
