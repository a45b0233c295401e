#pragma once
// The vertical force the soil will put on a body one step later, as a function of the body's
// vertical move dz over that step, predicted from this step's footprint. A driver (the rig's
// vertical slides) integrates the body's height implicitly against it, so that the stiff,
// one-sided plastic contact is neither overshot nor left bouncing, at any grid and dt.
//
// After this step's displacement the soil under the body lies on the body. Over the next
// step the body moves with its twist and by dz vertically; its surface point over node i
// moves with v_i = velocity + omega x (x_i - reference), so the lower surface over the node
// moves to zb_i + dt (v_iz - v_ih . grad(zb)_i) + dz (the gradient from the hit normal; a
// wheel's rolling leaves a surface of revolution where it is). The node's penetration is
// then s_i - dz with s_i = h_i - zb_i - dt (v_iz - v_ih . grad(zb)_i): the soil a wheel
// meets ahead of its lowest point, or loses behind it. The node's dual cell is covered by a
// fraction that ramps from 0 to 1 as that penetration grows by w_i (its change across one
// cell, from the neighbours: the linear zero line of the footprint's marching squares), and
// presses with Bekker's pressure at the node's next sinkage zeta_i - dz, eq (4), vertically
// (the vertical part of eq (5) is p a). The sum falls with dz (a body that rises presses
// less) and is exactly flat where every node is clear.
#include <Eigen/Core>
#include <vector>

#include "kernels/footprint.hpp"

namespace scm::kernels {

struct VerticalResponseInput {
  double dt = 0.0;                                     // the next step [s]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // the body's reference point, less the move dz asks about [m/s]
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();     // its angular velocity [rad/s]
  Eigen::Vector3d reference = Eigen::Vector3d::Zero(); // its reference point [m]
  double exponent = 1.0;                            // n of eq (1) [-]
  double modulus = 0.0;  // kc/b* + kphi for nodes outside this step's patches, eq (4) [N/m^(n+2)]
  double cosThetaMax = 0.17364817766693041;  // cap of the surface slope on near-vertical faces (docs/equations.md §5)
  // Soil that varies by node (a soil map): per window node its own exponent and modulus,
  // replacing the two above (null: those everywhere).
  const double* nodeExponent = nullptr;
  const double* nodeModulus = nullptr;
};

class VerticalResponse {
 public:
  // f: this step's footprint, with h after this step's displacement; pressure[k]: this step's
  // pressure at the footprint's nodes (label >= 0) [Pa]; reach: the largest downward move to
  // be asked about [m] (nodes the body cannot meet within it are left out). Nothing allocated
  // once the window has been as large before.
  void build(const FootprintField& f, const std::vector<double>& pressure, const VerticalResponseInput& in,
             double reach);
  // The predicted change of the vertical force [N] between dz = 0 and dz [m] (<= 0 for
  // dz > 0), and, if slope is given, d(change)/d(dz) at dz [N/m] (<= 0).
  double change(double dz, double* slope = nullptr) const;
  // -dF/dz at dz = 0 [N/m]: the contact's tangent stiffness.
  double stiffness() const { return stiffness0_; }
  // The smooth part of it: the pressure law's, over the nodes covered at dz = 0 [N/m].
  double pressureStiffness() const { return pressureStiffness0_; }
  // No node the body can press within reach: the force stays 0 whatever dz.
  bool empty() const { return nodes_.empty() && covered_.empty(); }

 private:
  struct Node {
    double s;      // penetration at dz = 0 [m]
    double w;      // its change across the cell: the ramp of the covered fraction [m]
    double zeta;   // sinkage below the undisturbed level at dz = 0 [m]
    double p0;     // pressure at dz = 0 [Pa] (0: from the modulus at the dz asked about)
    double n;      // its soil's exponent [-]
    double modulus;  // its soil's kc/b* + kphi [N/m^(n+2)]
  };
  double pressure(const Node& q, double dz) const;  // at next sinkage zeta - dz [Pa]
  // nodes_: those whose cell may be partly covered; covered_: those wholly covered at dz = 0
  // (s - w/2 >= 0) with a positive sinkage, also summed as moments of p0 / zeta^k (k = 1..3)
  // for the series of their pressure change, good while dz <= coveredDown_ (they stay covered)
  // and |dz| <= kSeries zetaMin_.
  std::vector<Node> nodes_, covered_;
  double moment_[3] = {0.0, 0.0, 0.0};
  double coveredDown_ = 0.0, zetaMin_ = 0.0;
  std::vector<double> s_;  // per window node: s, or -inf where the ray missed
  double cell_ = 0.0, n_ = 1.0, modulus_ = 0.0;
  bool perNode_ = false;  // soil by node (VerticalResponseInput::nodeExponent)
  bool mixedN_ = false;   // exponents differ across the window: no moment series
  double stiffness0_ = 0.0, pressureStiffness0_ = 0.0;
};

}  // namespace scm::kernels
