#include "engine/rig.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/motion.hpp"
#include "engine/step.hpp"

namespace scm {
namespace {

// Mean soil height [m] over the nodes of the row nearest x with |y - yc| <= halfWidth; the
// undisturbed height there if the row is off the terrain.
double laneHeight(const Model& m, const World& w, double x, double yc, double halfWidth) {
  const GridSpec& g = m.grid;
  const std::int64_t i = std::llround((x - g.x0) / g.spacing);
  const std::int64_t j0 = std::max<std::int64_t>(0, std::int64_t(std::ceil((yc - halfWidth - g.y0) / g.spacing)));
  const std::int64_t j1 = std::min<std::int64_t>(g.ny - 1, std::int64_t(std::floor((yc + halfWidth - g.y0) / g.spacing)));
  if (i < 0 || i >= g.nx || j1 < j0) return m.base.height(x, yc);
  double sum = 0.0;
  for (std::int64_t j = j0; j <= j1; ++j)
    sum += m.base.height(g.x(i), g.y(j)) + HeightField::toMetres(w.soil.offset(i, j));
  return sum / double(j1 - j0 + 1);
}

}  // namespace

std::vector<RigSample> runRig(const Model& m, World& w, const RigSpec& rig, double dt, int steps,
                              const std::function<void(std::size_t, std::size_t)>& progress,
                              std::vector<std::vector<RigWheelSample>>* perWheel) {
  const std::size_t nw = rig.wheelOffsets.size();
  if (nw == 0 || w.bodies.size() != nw) throw std::invalid_argument("rig: one body per wheel offset");
  if (!(rig.mass > 0 && rig.gravity > 0 && rig.radius > 0 && rig.zeta >= 0))
    throw std::invalid_argument("rig: mass, gravity and radius must be > 0, zeta >= 0");
  double omega = drivenWheelOmega(rig.radius, rig.speed, rig.slip);
  const double share = rig.mass * rig.gravity / double(nw);  // load per wheel [N]
  const double massShare = rig.mass / double(nw);
  std::vector<RigSample> out;
  out.reserve(std::size_t(steps));
  if (perWheel) perWheel->assign(nw, {});
  std::vector<double> z(nw, rig.startZ), vz(nw, 0.0);
  // Sinkage behind each slide's stiffness estimate: a running mean over the steps in contact,
  // so that k (and the damping) do not jump when a wheel loses contact for a step.
  std::vector<double> zRef(nw, 1e-3);
  const double zRefRate = std::min(1.0, dt / 0.1);
  std::vector<Eigen::Quaterniond> spin(nw);
  for (std::size_t k = 0; k < nw; ++k) spin[k] = w.bodies[k].pose().orientation;
  for (int step_ = 0; step_ < steps; ++step_) {
    const double t = w.time + dt;
    for (std::size_t k = 0; k < nw; ++k) {
      // Pose at the end of the step, then the contact there.
      Pose pose;
      pose.position = Eigen::Vector3d(rig.startX + rig.speed * t + rig.wheelOffsets[k].x(), rig.wheelOffsets[k].y(), z[k]);
      spin[k] = Eigen::Quaterniond(Eigen::AngleAxisd(omega * dt, Eigen::Vector3d::UnitY())) * spin[k];
      pose.orientation = spin[k];
      w.bodies[k].setPose(pose);
      w.bodies[k].setTwist({Eigen::Vector3d(rig.speed, 0, vz[k]), Eigen::Vector3d(0, omega, 0)});
    }
    step(m, w, dt);
    const double W = share * std::min(1.0, t / std::max(rig.rampTime, 1e-12));
    RigSample s;
    s.time = w.time;
    s.x = rig.startX + rig.speed * t;
    double soilTorque = 0.0;
    for (std::size_t k = 0; k < nw; ++k) {
      const BodyContact& c = w.contacts[k];
      const double Fz = c.contact.total.force.z();
      // Vertical slide: m z'' = Fz(z) - W(t) - c z', backward Euler on the contact force
      // linearised with the stiffness estimate k (Fz grows by k per metre of sinkage) and on
      // the damping: (m + dt c + dt^2 k) v' = m v + dt (Fz - W). Stable at any dt, also on
      // stiff soils whose one-sided contact would otherwise chatter step to step.
      if (c.maxSinkage > 0) zRef[k] += zRefRate * (std::max(c.maxSinkage, 1e-3) - zRef[k]);
      const double stiffness = (m.soil.n + 0.5) * std::max(W, 1e-9) / zRef[k];
      const double damping = 2.0 * rig.zeta * std::sqrt(stiffness * massShare);
      vz[k] = (massShare * vz[k] + dt * (Fz - W)) / (massShare + dt * damping + dt * dt * stiffness);
      if (k == 0) s.z = z[0];
      z[k] += dt * vz[k];
      s.drawbarPull += c.contact.total.force.x();
      s.torque -= c.contact.total.moment.y();
      s.verticalForce += Fz;
      s.sinkage = std::max(s.sinkage, c.maxSinkage);
      soilTorque += c.contact.total.moment.y();
      if (perWheel) {
        const Eigen::Vector3d axle = w.bodies[k].pose().position;
        const double met = laneHeight(m, w, axle.x() + rig.radius, axle.y(), 0.5 * rig.width);
        (*perWheel)[k].push_back({c.contact.total.force.x(), -c.contact.total.moment.y(), Fz, c.maxSinkage,
                                  -(c.contact.sinkage.force.x() + c.contact.bulldozing.force.x()), met,
                                  met - (axle.z() - rig.radius)});
      }
    }
    if (rig.spin != RigSpin::Prescribed) {
      // All wheels share one spin (one drive), balanced against the summed soil torque.
      const double drive = rig.spin == RigSpin::Torque ? rig.driveTorque : 0.0;
      const double D = double(nw) * rig.radius * rig.radius * w.bodies[0].mu() * std::max(W, 1e-9) / w.bodies[0].vEps();
      omega += (drive + soilTorque) / (double(nw) * rig.inertia / dt + D);
    }
    s.slip = omega > 0 ? 1.0 - rig.speed / (omega * rig.radius) : -1.0;
    out.push_back(s);
    if (progress) progress(std::size_t(step_ + 1), std::size_t(steps));
  }
  return out;
}

}  // namespace scm
