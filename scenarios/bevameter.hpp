#pragma once
// The paper's verification (docs/equations.md §8): flat cylindrical probes pressed quasi-statically into
// soil, force against sinkage beside the ideal Bekker curve, and the Bekker parameters
// identified back from the curves (the paper's Fig. 9 and Tab. 2).
#include <functional>
#include <string>
#include <vector>

#include "scenarios/identification.hpp"
#include "engine/model.hpp"
#include "engine/timing.hpp"

namespace scm {

enum class ProbeMesh { Fine, Paper };  // >= 256 rim segments | rim sides ~ grid spacing

struct BevameterSpec {
  std::vector<double> diameters{0.15, 0.30};           // [m]
  std::vector<double> resolutions{0.005, 0.0075, 0.01};  // grid spacing = paper probe resolution [m]
  std::vector<kernels::FootprintMethod> methods{kernels::FootprintMethod::Columns, kernels::FootprintMethod::Rays,
                                                kernels::FootprintMethod::Subcell};
  std::vector<ProbeMesh> probes{ProbeMesh::Fine, ProbeMesh::Paper};
  int fineRimSegments = 256;
  double probeHeight = 0.05;          // [m]
  double maxSinkage = 0.12;           // [m]
  double sinkageStep = 0.001;         // [m] per quasi-static step
  double fitMinSinkage = 0.005;       // smallest sinkage in the error and the fit [m]
  double offsetX = 0.0013, offsetY = 0.0007;  // probe centre relative to a grid node [m]
};

struct BevameterCase {
  double diameter = 0.0, resolution = 0.0;
  kernels::FootprintMethod method = kernels::FootprintMethod::Subcell;
  ProbeMesh probe = ProbeMesh::Fine;
  int rimSegments = 0;
  std::vector<double> sinkage, force, ideal, area, bstar;  // per step [m], [N], [N], [m^2], [m]
  double maxForceError = 0.0;  // largest |F/F_ideal - 1| at sinkage >= fitMinSinkage
  double displacedVolume = 0.0;  // [m^3]
  std::uint64_t steps = 0;       // steps run
  StageTimes timing;             // per stage [s]
};

struct BevameterIdentification {
  kernels::FootprintMethod method;
  ProbeMesh probe;
  double resolution;
  BekkerFit identified;
};

struct BevameterResult {
  std::vector<BevameterCase> cases;
  std::vector<BevameterIdentification> identification;
};

// Ideal curve F = pi r^2 (kc/r + kphi) z^n [N].
double idealProbeForce(const Soil& soil, double diameter, double z);

// One probe pressed from the surface to spec.maxSinkage in spec.sinkageStep increments.
BevameterCase runProbeCase(const Soil& soil, const ModelOptions& opt, const BevameterSpec& spec, double diameter,
                           double resolution, kernels::FootprintMethod method, ProbeMesh probe);

// Every case of the spec (in parallel over cases; each case is deterministic), then the
// identification per method, probe and resolution. progress(done, total) after each case.
BevameterResult runBevameter(const Soil& soil, const ModelOptions& opt, const BevameterSpec& spec,
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

const char* methodName(kernels::FootprintMethod m);
const char* probeName(ProbeMesh p);

}  // namespace scm
