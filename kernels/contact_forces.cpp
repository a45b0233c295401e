#include "kernels/contact_forces.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "kernels/bekker.hpp"
namespace scm::kernels {
namespace {

constexpr std::size_t kGrain = 512;

struct Parts {
  Wrench sink, bull, fric;
};

void addTo(Wrench& w, const Eigen::Vector3d& arm, const Eigen::Vector3d& F) {
  w.force += F;
  w.moment += arm.cross(F);
}

Wrench sum(const Wrench& a, const Wrench& b) { return {a.force + b.force, a.moment + b.moment}; }

}  // namespace

double layeredPressure(const SoilColumns& col, std::uint8_t top, double b, double gamma, double z,
                       std::uint8_t& layer) {
  std::uint8_t s = top;
  double depth = 0.0, zeq = 0.0;  // the interface above soil s [m]; the sinkage at which s alone carries its pressure [m]
  for (;;) {
    const ContactSoil& soil = col.soils[s];
    const double modulus = bekkerModulus(soil.kc, soil.kphi, std::max(b, soil.bMin));  // eq (4)
    const double t = col.thickness[s];
    if (t <= 0.0 || z <= depth + t) {
      layer = s;
      return std::max(0.0, bekkerPressure(gamma * modulus, z - depth + zeq, soil.n));
    }
    // Down through the interface at depth + t: the pressure there, and the sinkage of the
    // soil below that carries it alone.
    const double p = std::max(0.0, bekkerPressure(modulus, t + zeq, soil.n));
    const std::uint8_t next = col.below[s];
    const ContactSoil& lower = col.soils[next];
    const double m2 = bekkerModulus(lower.kc, lower.kphi, std::max(b, lower.bMin));
    zeq = m2 > 0.0 && p > 0.0 ? std::pow(p / m2, 1.0 / lower.n) : 0.0;
    depth += t;
    s = next;
  }
}

double consolidatedPressure(double modulus, double n, double k0, double au, double zc, double h, double h0, double hc,
                            double pc, double& reloadStiffness) {
  reloadStiffness = 0.0;
  if (!(zc < h) || !(modulus > 0.0)) return 0.0;
  const double level = std::min(hc, h);  // soil eroded below its consolidated level: what is left is consolidated
  if (zc >= level) return modulus * std::pow(h - zc, n);  // only loose soil pressed: its own virgin law
  const double loose = h > level ? modulus * std::pow(h - level, n) : 0.0;
  const double d = level - zc;  // into the consolidated soil [m]
  (void)h0;
  // The sinkage it was pressed to, as the virgin curve carries pc (the equivalent sinkage:
  // the same z_u the displacement used when it kept the elastic part, whatever b* is now).
  const double zu = pc > 0.0 ? std::pow(pc / modulus, 1.0 / n) : 0.0;
  const double ku = k0 + au * zu;  // Wong's reloading stiffness [Pa/m]
  reloadStiffness = ku;
  double p;
  if (ku > 0.0 && ku * d < pc) {
    p = ku * d;  // reloading, below its old pressure
  } else {
    // Past its old pressure: yielding on along Bekker's law, from the sinkage that carries pc.
    p = modulus * std::pow(zu + d - (ku > 0.0 ? pc / ku : 0.0), n);
  }
  return std::max(loose, p);
}

ContactResult contactForces(const FootprintField& f, const PatchSet& ps, const std::vector<double>& gamma,
                            const ContactSoil& soil, const ContactSwitches& sw, const BodyMotion& motion,
                            std::vector<double>& pressure, std::vector<Eigen::Vector3d>& force,
                            const ShearDisplacement& shear, const SoilColumns* columns, const Consolidation* memory) {
  const bool janosi = sw.frictionModel == FrictionModel::JanosiHanamoto && shear.previous && shear.current;
  ContactResult out;
  const Window& w = f.win;
  for (const Patch& patch : ps.patches) {
    const double b = std::max(patch.bstar, soil.bMin);
    if (patch.bstar < soil.bMin) ++out.clampedPatches;
    const double modulus = bekkerModulus(soil.kc, soil.kphi, b);  // eq (4): kc/b* + kphi
    const Parts parts = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(patch.begin, patch.end, kGrain), Parts{},
        [&](const tbb::blocked_range<std::size_t>& r, Parts acc) {
          for (std::size_t k = r.begin(); k != r.end(); ++k) {
            const std::size_t n = ps.order[k];
            const double a = f.area[n];
            const Eigen::Vector3d x(w.x(w.li(n)), w.y(w.lj(n)), f.zcell[n]);
            const Eigen::Vector3d& nu = f.ncell[n];
            const double z = f.h0[n] - f.zcell[n];  // sinkage below the undisturbed level, §4
            // The soil pressed: the scene's, or the node's own layer at this sinkage.
            std::uint8_t layer = columns ? columns->top[n] : 0;
            double p;
            if (memory) {
              const ContactSoil& top = columns ? columns->soils[layer] : soil;
              const double mod = gamma[n] * bekkerModulus(top.kc, top.kphi, std::max(patch.bstar, top.bMin));
              if (memory->modulus) memory->modulus[n] = mod;
              double ku;
              p = consolidatedPressure(mod, top.n, top.reloadK0, top.reloadAu, f.zcell[n], f.h[n], f.h0[n],
                                       memory->level[n], memory->pressure[n], ku);
            } else {
              p = columns ? layeredPressure(*columns, columns->top[n], patch.bstar, gamma[n], z, layer)
                          : std::max(0.0, bekkerPressure(gamma[n] * modulus, z, soil.n));  // eq (4)
            }
            const ContactSoil& here = columns ? columns->soils[layer] : soil;
            pressure[n] = p;
            const double as = a / std::max(std::abs(nu.z()), here.cosThetaMax);  // body surface area, §5
            const Eigen::Vector3d arm = x - motion.reference;
            const Eigen::Vector3d v = motion.velocity + motion.omega.cross(arm);
            const double strength = here.c + p * here.tanPhi;  // Mohr-Coulomb strength [Pa]

            // eq (5): sinkage resistance along the normal, or vertical (Bekker on a_i).
            const Eigen::Vector3d Fs = sw.direction == PressureDirection::Normal
                                           ? Eigen::Vector3d(-p * as * nu)
                                           : Eigen::Vector3d(0.0, 0.0, p * a);
            Eigen::Vector3d Fb = Eigen::Vector3d::Zero();
            if (sw.bulldozing) {
              // eq (6): only where the surface point moves horizontally into the soil.
              const Eigen::Vector3d nuh(nu.x(), nu.y(), 0.0);
              if (nuh.norm() > 1e-9 && v.x() * nuh.x() + v.y() * nuh.y() > 0.0) Fb = -strength * as * nuh;
            }
            Eigen::Vector3d Ff = Eigen::Vector3d::Zero();
            if (sw.friction) {
              const Eigen::Vector3d vt = v - v.dot(nu) * nu;
              const double speed = vt.norm();
              if (janosi) {
                // docs/equations.md §5: tau = (c + p tan phi)(1 - e^(-j/K)), j grown by |v_t| dt in contact.
                const double j = (*shear.previous)[n] + speed * shear.dt;
                (*shear.current)[n] = j;
                const double tau = strength * (1.0 - std::exp(-j / here.shearK));
                if (speed > 0.0) Ff = -tau * as * (vt / speed);
              } else if (speed > 0.0) {
                // eq (7): Coulomb capped by Mohr-Coulomb, regularised below v_eps.
                const double traction = std::min(here.mu * p, strength) * std::min(1.0, speed / here.vEps);
                Ff = -traction * as * (vt / speed);
              }
            }
            force[n] = Fs + Fb + Ff;
            addTo(acc.sink, arm, Fs);
            addTo(acc.bull, arm, Fb);
            addTo(acc.fric, arm, Ff);
          }
          return acc;
        },
        [](Parts a, const Parts& b) { return Parts{sum(a.sink, b.sink), sum(a.bull, b.bull), sum(a.fric, b.fric)}; });
    out.sinkage = sum(out.sinkage, parts.sink);
    out.bulldozing = sum(out.bulldozing, parts.bull);
    out.friction = sum(out.friction, parts.fric);
  }
  out.total = sum(sum(out.sinkage, out.bulldozing), out.friction);
  return out;
}

}  // namespace scm::kernels
