#include "apps/work_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/errors.hpp"

namespace scm::app {
namespace {

// Per window node the step's scratch (heights, hits, normals, areas, forces, labels, shear,
// deposition: about 40 arrays of 1-8 doubles) [B]; per triangle the mesh, its normals and
// Embree's BVH [B]; per bevameter step its series [B].
constexpr double kBytesPerWindowNode = 600.0, kBytesPerTriangle = 200.0, kBytesPerProbeStep = 64.0;

double windowOf(double radius, double spacing, double terrainNodes) {
  const double side = 2.0 * radius / spacing + 3.0;
  return std::min(side * side, terrainNodes);
}

double physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 8e9;
}

std::string human(double seconds) {
  char b[64];
  if (seconds < 120) std::snprintf(b, sizeof b, "%.0f s", seconds);
  else if (seconds < 7200) std::snprintf(b, sizeof b, "%.0f min", seconds / 60);
  else if (seconds < 3 * 86400) std::snprintf(b, sizeof b, "%.1f h", seconds / 3600);
  else std::snprintf(b, sizeof b, "%.3g days", seconds / 86400);
  return b;
}

std::string bytesText(double b) {
  char s[64];
  std::snprintf(s, sizeof s, "%.3g GB", b / 1e9);
  return s;
}

std::string count(double x) {
  char s[64];
  std::snprintf(s, sizeof s, x < 1e6 ? "%.0f" : "%.3g", x);
  return s;
}

}  // namespace

WorkEstimate estimateWork(const io::SceneSpec& scene) {
  WorkEstimate e;
  if (scene.scenario() == io::Scenario::Bevameter) {
    const BevameterSpec& b = scene.bevameter().spec;
    const double steps = std::ceil(b.maxSinkage / b.sinkageStep);
    const double perCaseSet = double(b.methods.size() * b.probes.size());
    for (double D : b.diameters)
      for (double d : b.resolutions) {
        const double window = windowOf(0.5 * D, d, 1e300);
        // The probe's bottom is meshed every d/2; the paper probe's rim every d.
        const double tris = 8.0 * (D / d + 2.0) * (D / d + 2.0) + 4.0 * std::max(double(b.fineRimSegments), std::numbers::pi * D / d);
        e.steps += steps * perCaseSet;
        e.nodeSteps += steps * perCaseSet * window;
        e.windowNodes = std::max(e.windowNodes, window);
        e.triangles = std::max(e.triangles, tris);
      }
    // The cases run in parallel: two at once on two cores.
    e.bytes = 2.0 * (e.windowNodes * kBytesPerWindowNode + e.triangles * kBytesPerTriangle + steps * kBytesPerProbeStep);
  } else {
    const double terrainNodes = double(scene.model.grid.nx) * double(scene.model.grid.ny);
    const double d = scene.model.grid.spacing;
    double window = 0.0, tris = 0.0;
    const bool rig = scene.scenario() == io::Scenario::WheelRig || scene.scenario() == io::Scenario::MujocoRover;
    const std::size_t wheels = rig ? std::max<std::size_t>(1, scene.wheelRig().rig.wheelOffsets.size()) : 1;
    const std::vector<io::BodySpec> rigWheel = rig ? std::vector<io::BodySpec>{scene.wheelRig().wheel} : std::vector<io::BodySpec>{};
    for (const io::BodySpec& b : rig ? rigWheel : scene.prescribed().bodies) {
      double r = 0.0;
      for (const Eigen::Vector3d& v : b.mesh.vertices) r = std::max(r, v.norm());
      window += double(wheels) * windowOf(r, d, terrainNodes);
      tris += double(wheels) * double(b.mesh.triangles.size());
    }
    const double cases = rig ? double(std::max<std::size_t>(1, scene.wheelRig().slips.size())) : 1.0;
    e.steps = double(rig ? scene.wheelRig().steps : scene.prescribed().steps) * cases;
    e.nodeSteps = e.steps * window;
    e.windowNodes = window;
    e.triangles = tris;
    const double parallel = std::min(cases, 2.0);  // a sweep's cases run side by side
    e.bytes = parallel * (window * kBytesPerWindowNode + tris * kBytesPerTriangle);
  }
  e.seconds = e.nodeSteps / kNodeRate;
  return e;
}

std::string checkWork(const io::SceneSpec& scene, const WorkEstimate& e, bool force, double maxSeconds,
                      double memoryBytes) {
  const double memory = memoryBytes > 0.0 ? memoryBytes : physicalMemory();
  const bool bev = scene.scenario() == io::Scenario::Bevameter;
  const std::string what = count(e.steps) + " steps x ~" + count(e.windowNodes) + " window nodes";
  if (e.bytes > 0.75 * memory) {
    const bool meshes = e.triangles * kBytesPerTriangle > e.windowNodes * kBytesPerWindowNode;
    const bool series = bev && e.steps * kBytesPerProbeStep > e.windowNodes * kBytesPerWindowNode;
    const std::string field = bev ? (series ? "bevameter.max_sinkage" : "bevameter.resolutions")
                                  : meshes ? "bodies" : "terrain.spacing";
    throwInput(scene.file, field, bytesText(e.bytes),
               "the run needs about " + bytesText(e.bytes) + " (~" + count(e.windowNodes) + " window nodes, ~" +
                   count(e.triangles) + " mesh triangles, " + count(e.steps) + " steps), more than 3/4 of this machine's " + bytesText(memory) +
                   ": use a coarser grid or mesh");
  }
  if (e.seconds > maxSeconds && !force) {
    const std::string field = bev ? "bevameter.max_sinkage" : "steps";
    throwInput(scene.file, field, what,
               "estimated " + human(e.seconds) + " at ~" + count(kNodeRate) +
                   " window nodes per second; shorten the run or coarsen the grid, or pass --force to run it anyway");
  }
  if (e.seconds > 600.0)
    return scene.file + ": estimated " + human(e.seconds) + " (" + what + "; the estimate errs long)";
  return "";
}

}  // namespace scm::app
