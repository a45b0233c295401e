// scm: run a scene and write its results.
//   scm run SCENE.json --out DIR [--threads N] [--no-plot]
// Exit status 0 on success; on any error (bad input, the command line, a failure mid-run) one
// line "scm: error: ..." on standard error and status 2.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>

#include "apps/run_scene.hpp"
#include "engine/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"scm: the DLR Soil Contact Model (terramechanics) engine"};
  app.require_subcommand(1);
  CLI::App* runCmd = app.add_subcommand("run", "run a scene and write its results");
  std::string scene, out;
  int threads = 0;
  bool noPlot = false;
  runCmd->add_option("scene", scene, "scene file (JSON)")->required();
  runCmd->add_option("--out", out, "output folder")->required();
  runCmd->add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  runCmd->add_flag("--no-plot", noPlot, "do not draw plots");
  bool force = false;
  runCmd->add_flag("--force", force,
                   "run a scene whose estimated time exceeds 4 hours, or read a mesh file above 200 MB");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help (CallForHelp is one)
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and status 2, as for every other refused input.
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::fprintf(stderr, "scm: error: command line: %s (see scm run --help)\n", what.c_str());
    return 2;
  }
  try {
    scm::app::RunOptions opt;
    opt.threads = threads, opt.plot = !noPlot, opt.force = force;
    scm::app::runScene(scene, out, opt);
    return 0;
  } catch (const scm::RunError& e) {  // mid-run: the message names the body and the time
    std::fprintf(stderr, "scm: error: %s: %s\n", scene.c_str(), e.what());
    return 2;
  } catch (const scm::InputError& e) {
    std::fprintf(stderr, "scm: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "scm: error: out of memory (the scene needs more than this machine has)\n");
    return 2;
  } catch (const std::exception& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::fprintf(stderr, "scm: error: %s\n", what.c_str());
    return 2;
  }
}
