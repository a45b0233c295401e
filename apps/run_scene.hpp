#pragma once
// One scene run from its file to its output folder: read and check the scene, estimate its
// work, run its scenario (press, wheel rig or bevameter), write every result file, and return
// the summary that went into summary.json. Shared by the command line (apps/scm.cpp) and the
// Python module (python/), so both give the same files and numbers.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace scm::app {

struct RunOptions {
  int threads = 0;             // worker threads; 0: all cores
  bool plot = true;            // draw the scenario's plot with matplotlib (when it has one)
  bool force = false;          // run past the 4-hour estimate and read meshes above 200 MB
  std::FILE* report = stdout;  // the tables and timing lines; nullptr: silent
  bool progress = true;        // a progress bar (on a terminal only)
};

// Throws scm::InputError (bad scene, mesh, soil or DEM; the message names file, field and
// value), scm::RunError (a failure mid-run; names the body and the time) or another
// std::exception. Nothing is left in `out` unless the run completes (io/output_folder.hpp).
nlohmann::json runScene(const std::string& scenePath, const std::string& out, const RunOptions& options = {});

}  // namespace scm::app
