// The Python module scm._scm (imported by scm/__init__.py): scm.run_scene runs a scene file as
// `scm run` does (apps/run_scene.hpp) and returns its summary as a dict. Errors arrive as
// scm.InputError (a ValueError: the message names the file, the field and the value) and
// scm.RunError (a failure mid-run, an InputError too: it names the body and the time).
#include <pybind11/pybind11.h>

#include <cstdio>
#include <string>

#include "apps/run_scene.hpp"
#include "engine/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_scm, m) {
  m.doc() = "scm: the DLR Soil Contact Model (terramechanics) engine";
  // Translators are tried last-registered first: RunError before the InputError it derives from.
  auto& inputError = py::register_exception<scm::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<scm::RunError>(m, "RunError", inputError.ptr());
  m.def(
      "run_scene",
      [](const std::string& scene, const std::string& out, int threads, bool force, bool plot, bool verbose) {
        if (threads < 0) throw py::value_error("run_scene: threads must be >= 0 (0: all cores), got " +
                                               std::to_string(threads));
        scm::app::RunOptions opt;
        opt.threads = threads, opt.force = force, opt.plot = plot;
        opt.report = verbose ? stdout : nullptr;
        opt.progress = verbose;
        std::string summary;
        {
          py::gil_scoped_release free;  // a run takes seconds to hours: let other Python threads go on
          summary = scm::app::runScene(scene, out, opt).dump();
          if (verbose) std::fflush(stdout);
        }
        return py::module_::import("json").attr("loads")(summary);
      },
      py::arg("scene"), py::arg("out"), py::kw_only(), py::arg("threads") = 0, py::arg("force") = false,
      py::arg("plot") = false, py::arg("verbose") = false,
      R"(Runs the scene file `scene` as `scm run SCENE --out OUT` does and returns summary.json as a dict.

threads: worker threads (0: all cores). force: run past the 4-hour estimate, read meshes above
200 MB. plot: draw the scenario's plot (matplotlib). verbose: print the tables and timing lines
and a progress bar, as the command line does. Every result file is written into `out`, which
appears only when the run completes.)");
}
