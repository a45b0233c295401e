#include "scenarios/bevameter.hpp"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>

#include "engine/mesh_generators.hpp"
#include "engine/step.hpp"
#include "kernels/bekker.hpp"

namespace scm {

const char* methodName(kernels::FootprintMethod m) {
  switch (m) {
    case kernels::FootprintMethod::Columns: return "columns";
    case kernels::FootprintMethod::Rays: return "rays";
    case kernels::FootprintMethod::Subcell: return "subcell";
  }
  return "?";
}

const char* probeName(ProbeMesh p) { return p == ProbeMesh::Fine ? "fine" : "paper"; }

double idealProbeForce(const Soil& soil, double diameter, double z) {
  const double r = 0.5 * diameter;
  return kernels::bekkerPressure(std::numbers::pi * r * r * kernels::bekkerModulus(soil.kc, soil.kphi, r), z, soil.n);  // eq (1) on the plate
}

BevameterCase runProbeCase(const Soil& soil, const ModelOptions& opt, const BevameterSpec& spec, double diameter,
                           double resolution, kernels::FootprintMethod method, ProbeMesh probe) {
  BevameterCase c;
  c.diameter = diameter;
  c.resolution = resolution;
  c.method = method;
  c.probe = probe;
  // The paper's probe has rim sides about as long as the grid spacing (48/95 at 10 mm).
  c.rimSegments = probe == ProbeMesh::Fine
                      ? spec.fineRimSegments
                      : int(std::ceil(std::numbers::pi * diameter / resolution));

  Model model;
  model.soil = soil;
  model.options = opt;
  model.options.footprint = method;
  const std::int64_t half = std::int64_t(std::ceil(0.5 * diameter / resolution)) + 8;
  model.grid.spacing = resolution;
  model.grid.nx = model.grid.ny = 2 * half + 1;
  model.grid.x0 = model.grid.y0 = -double(half) * resolution;  // node (half, half) at the origin

  World world;
  // Bottom-face vertices every d/2, so that the columns method finds a vertex in every
  // grid column under the probe (its mesh must be at least as fine as the grid, §8).
  addBody(model, world, BodyModel("probe", makeProbe(diameter, spec.probeHeight, c.rimSegments, 0.5 * resolution),
                     std::tan(soil.phi), 0.005));
  const int steps = int(std::lround(spec.maxSinkage / spec.sinkageStep));
  for (int k = 1; k <= steps; ++k) {
    const double z = k * spec.sinkageStep;
    Pose pose;
    pose.position = Eigen::Vector3d(spec.offsetX, spec.offsetY, -z);
    {
      const StageClock clock(world.timing.pose);
      world.bodies[0].setPose(pose);
    }
    step(model, world, 1.0);
    const BodyContact& bc = world.contacts[0];
    c.sinkage.push_back(z);
    c.force.push_back(bc.contact.total.force.z());
    c.ideal.push_back(idealProbeForce(soil, diameter, z));
    c.area.push_back(bc.area);
    c.bstar.push_back(bc.bstar);
    if (z >= spec.fitMinSinkage - 1e-12)
      c.maxForceError = std::max(c.maxForceError, std::abs(c.force.back() / c.ideal.back() - 1.0));
  }
  c.displacedVolume = world.displacedTotal;
  c.steps = world.steps;
  c.timing = world.timing;
  return c;
}

BevameterResult runBevameter(const Soil& soil, const ModelOptions& opt, const BevameterSpec& spec,
                             const std::function<void(std::size_t, std::size_t)>& progress) {
  BevameterResult out;
  for (auto method : spec.methods)
    for (auto probe : spec.probes)
      for (double res : spec.resolutions)
        for (double dia : spec.diameters) {
          BevameterCase c;
          c.method = method;
          c.probe = probe;
          c.resolution = res;
          c.diameter = dia;
          out.cases.push_back(c);
        }
  std::atomic<std::size_t> done{0};
  std::mutex report;
  tbb::parallel_for(std::size_t(0), out.cases.size(), [&](std::size_t i) {
    const BevameterCase& key = out.cases[i];
    out.cases[i] = runProbeCase(soil, opt, spec, key.diameter, key.resolution, key.method, key.probe);
    const std::size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(report);
      progress(d, out.cases.size());
    }
  });

  // Identification per method, probe and resolution, jointly over the plates.
  for (std::size_t i = 0; i < out.cases.size();) {
    std::size_t j = i;
    std::vector<PlateCurve> plates;
    while (j < out.cases.size() && out.cases[j].method == out.cases[i].method &&
           out.cases[j].probe == out.cases[i].probe && out.cases[j].resolution == out.cases[i].resolution) {
      const BevameterCase& c = out.cases[j];
      PlateCurve pc;
      const double r = 0.5 * c.diameter;
      pc.b = r;
      for (std::size_t k = 0; k < c.sinkage.size(); ++k) {
        if (c.sinkage[k] < spec.fitMinSinkage - 1e-12) continue;
        pc.z.push_back(c.sinkage[k]);
        pc.p.push_back(c.force[k] / (std::numbers::pi * r * r));
      }
      plates.push_back(std::move(pc));
      ++j;
    }
    if (plates.size() >= 2)
      out.identification.push_back({out.cases[i].method, out.cases[i].probe, out.cases[i].resolution,
                                    identifyBekker(plates)});
    i = j;
  }
  return out;
}

}  // namespace scm
