#pragma once
// Lateral bulldozing on near-vertical faces (docs/model.md, "Sidewall bulldozing"; issue 12):
// the faces vertical rays cannot see, a wheel's side walls or a grouser's flanks, push the
// soil beside them. Hegedus' passive earth pressure, the sidewall term of the steering model
// of Ishigami et al. (the seed paper's reference [4]), as a pressure on each submerged face,
// mobilised by how far the face has pushed the soil beside it.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "kernels/contact_forces.hpp"
#include "kernels/window.hpp"

namespace scm::kernels {

// Hegedus' bulldozing per unit width of a blade of depth h: R = D1 (c h + D2 gamma h^2 / 2)
// [N/m], with D1 = cot Xc + tan(Xc + phi), D2 = cot Xc + cot^2 Xc / cot phi and
// Xc = 45 deg - phi / 2, the failure plane's angle. Its depth derivative is the pressure on the
// face at depth z below the soil beside it, p(z) = D1 (c + D2 gamma z) [Pa], which is what is
// integrated over each face here.
struct SidewallSoil {
  double c = 0.0;           // cohesion [Pa]
  double unitWeight = 0.0;  // gamma = rho g [N/m^3]
  double d1 = 0.0, d2 = 0.0;  // Hegedus' coefficients [-]
  double shearK = 0.01;     // the displacement [m] over which the pressure builds (1 - exp(-j/K))
};
SidewallSoil sidewallSoil(double c, double phi, double unitWeight, double shearK);

// A face steeper than the rays' cap (|n_z| < cos 80 deg), posed into the world.
struct SidewallFace {
  Eigen::Vector3d p[3];  // vertices, world [m]
  Eigen::Vector3d n;     // unit outward normal (out of the body, into the soil), world
};

// Ground-fixed state: the soil beside the faces remembers how far they have pushed it, j [m],
// per grid node over a window of its own; a node no face stands against this step forgets
// (j < 0: untouched).
struct SidewallState {
  Window win;             // the window j is laid out over
  std::vector<double> j;  // [m] per node of win
};

struct SidewallScratch {
  std::vector<double> rate;          // per window node: the fastest face pushing it [m/s], then its mobilisation [-]
  std::vector<std::uint32_t> touched;  // window nodes some face stands against, in face order
  std::vector<Eigen::Vector2d> normals;  // per touched node: its first face's horizontal normal
  std::vector<Eigen::Vector2d> along;    // ... and the direction it slides along itself (or 0)
  struct Face {                       // a submerged face's integrals, kept between the two passes
    std::uint32_t node;
    double force;                     // the fully mobilised pressure's resultant [N]
    Eigen::Vector3d moment;           // its first moment, sum p x dA [N m]
    Eigen::Vector3d n;                // the face's outward normal
  };
  std::vector<Face> faces;
  SidewallState next;
};

struct SidewallResult {
  Wrench total;                 // on the body, about motion.reference
  double area = 0.0;            // submerged face area [m^2]
  std::size_t faces = 0;        // faces with a submerged part
};

// The faces' resultant. h: soil heights [m] over win (the body's footprint window, which holds
// one ring of nodes beyond the body's parts below the soil); the soil a face meets is read one
// cell out along its horizontal normal (bilinear, clamped to the window), so a side wall is
// measured against the soil beside it rather than the rut under it. A face's depth is linear
// between its vertices' depths; its submerged part is clipped exactly. Each face's soil node (the
// node nearest to its submerged centroid one cell out) accumulates j += v_n dt (v_n the fastest
// face's speed into the soil there, negative when it draws back; j >= 0), a node new to the
// faces taking the j of its neighbour one cell back toward the face (the row pushed before: the
// pushed soil moves with the face; never a neighbour downstream along the face, whose soil the
// face has passed), and the face carries p (1 - exp(-j / K)) along -n. Serial, in face order:
// the same numbers on any thread count.
SidewallResult sidewallForces(const std::vector<SidewallFace>& faces, const Window& win, const std::vector<double>& h,
                              const SidewallSoil& soil, const BodyMotion& motion, double dt, SidewallState& state,
                              SidewallScratch& scratch);

}  // namespace scm::kernels
