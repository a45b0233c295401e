// The Python module scm._scm (imported by scm/__init__.py): scm.run_scene runs a scene file as
// `scm run` does (apps/run_scene.hpp) and returns its summary as a dict. Errors arrive as
// scm.InputError (a ValueError: the message names the file, the field and the value) and
// scm.RunError (a failure mid-run, an InputError too: it names the body and the time).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "apps/run_scene.hpp"
#include "engine/errors.hpp"
#include "scm/scm.hpp"

namespace py = pybind11;

namespace {

// (n, 3) float vertices [m] and (m, 3) integer vertex indices into a TriangleMesh.
scm::TriangleMesh meshFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& v,
                           const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& t) {
  if (v.ndim() != 2 || v.shape(1) != 3) throw py::value_error("vertices must be an (n, 3) array [m]");
  if (t.ndim() != 2 || t.shape(1) != 3) throw py::value_error("triangles must be an (m, 3) array of vertex indices");
  scm::TriangleMesh mesh;
  const auto vv = v.unchecked<2>();
  for (py::ssize_t i = 0; i < vv.shape(0); ++i) mesh.vertices.emplace_back(vv(i, 0), vv(i, 1), vv(i, 2));
  const auto tt = t.unchecked<2>();
  for (py::ssize_t i = 0; i < tt.shape(0); ++i) {
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const std::int64_t idx = tt(i, k);
      if (idx < 0 || idx >= py::ssize_t(mesh.vertices.size()))
        throw py::value_error("triangles[" + std::to_string(i) + "] has vertex index " + std::to_string(idx) +
                              ", outside 0.." + std::to_string(mesh.vertices.size() - 1));
      tri[std::size_t(k)] = std::uint32_t(idx);
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

scm::kernels::FootprintMethod footprintFrom(const std::string& name) {
  if (name == "subcell") return scm::kernels::FootprintMethod::Subcell;
  if (name == "rays") return scm::kernels::FootprintMethod::Rays;
  if (name == "columns") return scm::kernels::FootprintMethod::Columns;
  throw py::value_error("footprint must be 'subcell', 'rays' or 'columns', got '" + name + "'");
}

}  // namespace

PYBIND11_MODULE(_scm, m) {
  m.doc() = "scm: the DLR Soil Contact Model (terramechanics) engine";
  // Translators are tried last-registered first: RunError before the InputError it derives from.
  auto& inputError = py::register_exception<scm::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<scm::RunError>(m, "RunError", inputError.ptr());
  py::class_<scm::Simulation>(m, "Simulation", R"(Soft soil under bodies that your program moves (the C++ scm::Simulation).

Simulation(soil, spacing, size, origin=(0, 0), height=0, dem=None, dem_offset=(0, 0),
dem_z_offset=0, footprint="subcell", deposition=True, erosion=True, bulldozing=True,
friction=True, sidewall_bulldozing=False): soil is a soil file (datasets/soils/); spacing, size,
origin in m; sidewall_bulldozing needs the soil's unit_weight; dem a raster
GDAL reads as the base surface. Per step: set_pose, set_twist, step(dt), then wrench(body).)")
      .def(py::init([](const std::string& soil, double spacing, std::array<double, 2> size,
                       std::array<double, 2> origin, double height, std::optional<std::string> dem,
                       std::array<double, 2> demOffset, double demZOffset, const std::string& footprint,
                       bool deposition, bool erosion, bool bulldozing, bool friction, bool sidewall) {
             scm::TerrainOptions t;
             t.spacing = spacing, t.size = size, t.origin = origin, t.height = height;
             if (dem) t.dem = *dem;
             t.demOffset = demOffset, t.demZOffset = demZOffset;
             scm::ModelOptions o;
             o.footprint = footprintFrom(footprint);
             o.deformation.deposition = deposition, o.deformation.erosion = erosion;
             o.contact.bulldozing = bulldozing, o.contact.friction = friction, o.contact.sidewall = sidewall;
             return scm::Simulation(scm::Simulation::readSoil(soil), t, o);
           }),
           py::arg("soil"), py::arg("spacing"), py::arg("size"), py::arg("origin") = std::array<double, 2>{0, 0},
           py::arg("height") = 0.0, py::arg("dem") = py::none(), py::arg("dem_offset") = std::array<double, 2>{0, 0},
           py::arg("dem_z_offset") = 0.0, py::arg("footprint") = "subcell", py::arg("deposition") = true,
           py::arg("erosion") = true, py::arg("bulldozing") = true, py::arg("friction") = true,
           py::arg("sidewall_bulldozing") = false)
      .def(
          "add_body",
          [](scm::Simulation& s, const std::string& name,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& vertices,
             const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& triangles, double mu,
             double vEps) { return s.addBody(name, meshFrom(vertices, triangles), mu, vEps); },
          py::arg("name"), py::arg("vertices"), py::arg("triangles"), py::arg("mu") = 0.5, py::arg("v_eps") = 0.01,
          "Adds a body from (n, 3) vertices [m, body frame] and (m, 3) triangles; returns its index.")
      .def(
          "add_wheel",
          [](scm::Simulation& s, const std::string& name, double radius, double width, int segments,
             int widthSegments, double mu, double vEps) {
            return s.addBody(name, scm::makeWheel(radius, width, segments, widthSegments), mu, vEps);
          },
          py::arg("name"), py::arg("radius"), py::arg("width"), py::arg("segments") = 360,
          py::arg("width_segments") = 20, py::arg("mu") = 0.5, py::arg("v_eps") = 0.01,
          "Adds a cylindrical wheel (axis along y) of radius and width [m]; returns its index.")
      .def(
          "add_mesh_file",
          [](scm::Simulation& s, const std::string& name, const std::string& path, double scale, double mu,
             double vEps) { return s.addBody(name, scm::Simulation::readMesh(path, scale), mu, vEps); },
          py::arg("name"), py::arg("path"), py::arg("scale") = 1.0, py::arg("mu") = 0.5, py::arg("v_eps") = 0.01)
      .def(
          "set_pose",
          [](scm::Simulation& s, int body, const Eigen::Vector3d& position, const Eigen::Vector4d& wxyz) {
            s.setPose(body, position, Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]));
          },
          py::arg("body"), py::arg("position"), py::arg("quaternion") = std::array<double, 4>{1, 0, 0, 0},  // a list: no numpy at import
          "position [m]; quaternion (w, x, y, z), body to world.")
      .def(
          "add_soil",
          [](scm::Simulation& s, const std::string& label, const std::string& soil, double thickness, int over) {
            return s.addSoil(label, scm::Simulation::readSoil(soil), thickness, over);
          },
          py::arg("label"), py::arg("soil"), py::arg("thickness") = 0.0, py::arg("over") = 0,
          "A soil file laid by lay_soil (docs/model.md, 'Soil maps'), optionally a layer thickness [m] "
          "over soil `over` (0: the simulation's own); returns its index.")
      .def(
          "lay_soil",
          [](scm::Simulation& s, int soil, const std::vector<std::array<double, 2>>& polygon) {
            std::vector<Eigen::Vector2d> v;
            for (const auto& p : polygon) v.emplace_back(p[0], p[1]);
            s.laySoil(soil, v);
          },
          py::arg("soil"), py::arg("polygon"), "Lays soil `soil` over a polygon of (x, y) vertices [m].")
      .def("soil_at", &scm::Simulation::soilAt, py::arg("x"), py::arg("y"), "The soil index at (x, y) [m].")
      .def("set_twist", &scm::Simulation::setTwist, py::arg("body"), py::arg("linear"),
           py::arg("angular") = std::array<double, 3>{0, 0, 0}, "linear [m/s] of the reference point, angular [rad/s].")
      .def("step", &scm::Simulation::step, py::arg("dt"), py::call_guard<py::gil_scoped_release>(), "One step of dt [s].")
      .def(
          "wrench",
          [](const scm::Simulation& s, int body) {
            const scm::BodyWrench w = s.wrench(body);
            py::dict d;
            d["force"] = w.force, d["moment"] = w.moment, d["area"] = w.area, d["max_sinkage"] = w.maxSinkage;
            d["bstar"] = w.bstar, d["footprint_nodes"] = w.footprintNodes;
            return d;
          },
          py::arg("body"),
          "The soil's force [N] and moment about the body's reference point [N m] over the last step, "
          "with area [m^2], max_sinkage [m], bstar [m], footprint_nodes.")
      .def(
          "heights",
          [](const scm::Simulation& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& xx,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& yy) {
            if (xx.size() != yy.size()) throw py::value_error("heights: x and y must have the same size");
            py::array_t<double> out(xx.request().shape);
            const double *px = xx.data(), *py_ = yy.data();
            double* po = out.mutable_data();
            for (py::ssize_t k = 0; k < xx.size(); ++k) po[k] = s.height(px[k], py_[k]);
            return out;
          },
          py::arg("x"), py::arg("y"), "The soil surface [m] at the points (x, y) [m], same shape.")
      .def_property_readonly("time", &scm::Simulation::time, "simulated time [s]")
      .def("export_vdb", &scm::Simulation::exportVdb, py::arg("path"), "The terrain as an OpenVDB height grid.");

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
