#pragma once
// Pressure (docs/equations.md §4, eqs (1)-(4)) and contact forces (docs/equations.md §5, eqs (5)-(7)) per footprint
// node, and their resultant about the body's reference point, summed in a fixed order.
#include <Eigen/Geometry>
#include <vector>

#include "kernels/footprint.hpp"
#include "kernels/patches.hpp"

namespace scm::kernels {

struct ContactSoil {
  double n = 1.0;         // sinkage exponent [-]
  double kc = 0.0;        // cohesive modulus [N/m^(n+1)]
  double kphi = 0.0;      // frictional modulus [N/m^(n+2)]
  double c = 0.0;         // cohesion [Pa]
  double tanPhi = 0.0;    // tan(internal friction angle) [-]
  double mu = 0.0;        // body-soil friction coefficient [-]
  double vEps = 0.005;    // friction regularisation speed [m/s]
  double bMin = 0.02;     // smallest plate size in Bekker's law [m]
  double cosThetaMax = 0.17364817766693041;  // cos 80 deg: cap of as_i on near-vertical faces
  double shearK = 0.01;   // Janosi-Hanamoto shear deformation modulus K [m]
  double reloadK0 = 0.0;  // reloading stiffness k_u = k0 + A_u z_u: k0 [Pa/m] (compaction memory)
  double reloadAu = 0.0;  // A_u [Pa/m^2] (both 0: rigid reloading)
};

enum class PressureDirection { Normal, Vertical };

enum class FrictionModel {
  Coulomb,         // eq (7): min(mu p, c + p tan phi), regularised below v_eps
  JanosiHanamoto,  // docs/equations.md §5 extension: (c + p tan phi)(1 - exp(-j/K)), j the node's shear displacement
};

struct ContactSwitches {
  PressureDirection direction = PressureDirection::Normal;
  bool bulldozing = true;
  bool friction = true;
  FrictionModel frictionModel = FrictionModel::Coulomb;
  // Hegedus' lateral bulldozing on faces steeper than 80 deg (kernels/sidewall.hpp), which
  // vertical rays cannot see: a wheel's side walls, a grouser's flanks. Off by default.
  bool sidewall = false;
};

// Janosi-Hanamoto state: each node's accumulated shear displacement j [m] (window-indexed),
// carried over while the node stays in contact; the kernel adds |v_t| dt.
struct ShearDisplacement {
  const std::vector<double>* previous = nullptr;  // j before this step (0 for nodes new to contact)
  std::vector<double>* current = nullptr;         // j after this step
  double dt = 0.0;                                // [s]
};

// Soil that varies by node (docs/model.md, "Soil maps"): each window node's top soil, and
// each soil's layer, its thickness and the soil below it (a column of layers ends at a soil
// of thickness 0, which goes down forever). A node presses the layer its sinkage reaches:
// pressure by the equivalent-sinkage rule (continuous across each interface), strength and
// shear from that layer's soil.
struct SoilColumns {
  const ContactSoil* soils = nullptr;   // by soil index
  const double* thickness = nullptr;    // per soil: its layer's thickness [m] (0: no layer)
  const std::uint8_t* below = nullptr;  // per soil: the soil under its layer
  const std::uint8_t* top = nullptr;    // per window node: its top soil
};

// Pressure [Pa] at sinkage z [m] in the column of layers from soil `top`, with b the patch's
// size [m] and gamma its centrality: inside the first layer Bekker's law of its soil, eq (4);
// below an interface at depth D, the next soil's law from the sinkage z_eq at which that soil
// alone carries the pressure p(D) reached above it, p = gamma M'(z - D + z_eq)^n'. `layer`
// receives the soil pressed.
double layeredPressure(const SoilColumns& col, std::uint8_t top, double b, double gamma, double z,
                       std::uint8_t& layer);

// Compaction memory (docs/model.md, "Compaction memory"): per window node, the consolidated
// level h_c, the lowest a body has pressed it to [m, absolute height], and the pressure it
// carried there p_c [Pa]. Soil above h_c (deposited or eroded onto it since) is loose.
struct Consolidation {
  const double* level = nullptr;     // h_c per window node [m]
  const double* pressure = nullptr;  // p_c per window node [Pa]
  double* modulus = nullptr;         // out: per footprint node, the gamma (kc/b* + kphi) its pressure used
};

// Pressure [Pa] of a node with memory, the body's surface at zc over it [m], its surface h,
// undisturbed height h0, consolidated level hc [m] and pressure pc [Pa]; modulus gamma (kc/b* +
// kphi) [N/m^(n+2)]. Loose soil above hc presses with Bekker's law from its own top,
// modulus (h - zc)^n; below hc the consolidated soil reloads along k_u d (d = hc - zc,
// k_u = k0 + A_u z_u, z_u = (pc / modulus)^(1/n) the sinkage at which the virgin curve carries
// pc) until it carries pc, then yields along Bekker's law on from z_u; the larger of the two (the loose layer pressed
// through carries its full pressure on). A node never pressed (hc = h0, pc = 0) and no
// loose soil: Bekker's law with z = h0 - zc, eq (4). reloadStiffness receives k_u (0: rigid).
double consolidatedPressure(double modulus, double n, double k0, double au, double zc, double h, double h0, double hc,
                            double pc, double& reloadStiffness);

struct BodyMotion {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // moment reference point, world [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   // of the reference point [m/s]
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();      // angular velocity [rad/s]
};

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about BodyMotion::reference [N m]
};

struct ContactResult {
  Wrench total;
  Wrench sinkage, bulldozing, friction;  // parts of the total, eqs (5), (6), (7)
  Wrench sidewall;                        // part of the total: the steep faces' bulldozing (kernels/sidewall.hpp)
  std::size_t clampedPatches = 0;         // patches whose b* was raised to b_min
};

// gamma: centrality weight per node (window-indexed). Writes pressure [Pa] and force [N]
// per node (window-indexed) for the nodes of ps.order. columns: soil by node (null: `soil`
// everywhere; given, `soil` only counts the patches clamped at its b_min). memory: compaction
// memory (null: none); with it each node presses its top soil (layers are not followed).
ContactResult contactForces(const FootprintField& f, const PatchSet& ps, const std::vector<double>& gamma,
                            const ContactSoil& soil, const ContactSwitches& sw, const BodyMotion& motion,
                            std::vector<double>& pressure, std::vector<Eigen::Vector3d>& force,
                            const ShearDisplacement& shear = {}, const SoilColumns* columns = nullptr,
                            const Consolidation* memory = nullptr);

}  // namespace scm::kernels
