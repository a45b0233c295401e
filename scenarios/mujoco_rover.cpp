#include "scenarios/mujoco_rover.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/step.hpp"
#include "scenarios/motion.hpp"

namespace scm {
namespace {

// The suspension's layout in the rover frame: x forward, y left, z up, origin at the rocker
// pivots' midpoint on the contact line (axle height - radius).
struct Layout {
  struct Side {
    int front = -1, middle = -1, rear = -1;  // wheel indices, by x
    double y = 0.0;                          // the side's mean axle y [m]
    double pivot = 0.0, bogie = 0.0;         // rocker and bogie pivot x [m]
  };
  Side side[2];                  // 0: right (y < 0), 1: left (y > 0)
  double originX = 0.0;          // the frame origin's x in the offsets' frame [m]
  double middleX = 0.0;          // the middle axles' mean x, rover frame [m]
  std::vector<Eigen::Vector2d> axle;  // per wheel, rover frame (x, y) [m]
};

Layout layoutOf(const MujocoRoverSpec& s) {
  const auto& o = s.rig.wheelOffsets;
  if (o.size() != 6) throw std::invalid_argument("mujoco rover: six wheels, three a side");
  Layout L;
  for (int sd = 0; sd < 2; ++sd) {
    std::vector<int> idx;
    for (int k = 0; k < 6; ++k)
      if ((o[std::size_t(k)].y() > 0) == (sd == 1)) idx.push_back(k);
    if (idx.size() != 3) throw std::invalid_argument("mujoco rover: three wheels a side (y < 0 and y > 0)");
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return o[std::size_t(a)].x() > o[std::size_t(b)].x(); });
    Layout::Side& S = L.side[sd];
    S.front = idx[0], S.middle = idx[1], S.rear = idx[2];
    // The loads' lines of action: loadOffset ahead of each axle (a rolling wheel's pressure
    // centre); the linkage is laid out about them.
    const double e = s.loadOffset;
    const double xf = o[std::size_t(S.front)].x() + e, xm = o[std::size_t(S.middle)].x() + e,
                 xr = o[std::size_t(S.rear)].x() + e;
    if (!(xf > xm && xm > xr)) throw std::invalid_argument("mujoco rover: a side's three axles at distinct x");
    S.y = (o[std::size_t(idx[0])].y() + o[std::size_t(idx[1])].y() + o[std::size_t(idx[2])].y()) / 3.0;
    S.pivot = (xf + xm + xr) / 3.0;  // the centroid: front load = each bogie wheel's load
    S.bogie = 0.5 * (xm + xr);
  }
  L.originX = 0.5 * (L.side[0].pivot + L.side[1].pivot);
  for (int sd = 0; sd < 2; ++sd) L.side[sd].pivot -= L.originX, L.side[sd].bogie -= L.originX;
  for (const auto& v : o) L.axle.emplace_back(v.x() - L.originX, v.y());
  L.middleX = 0.5 * (L.axle[std::size_t(L.side[0].middle)].x() + L.axle[std::size_t(L.side[1].middle)].x());
  return L;
}

bool steered(const MujocoRoverSpec& s) { return s.drive == RoverDrive::Free && s.turnRadius != 0.0; }

// Steering angle [rad] and spin [rad/s] of each wheel for the commanded motion: straight, or
// Ackermann about a centre on the middle axles' line at y = turnRadius.
void wheelCommands(const MujocoRoverSpec& s, const Layout& L, std::vector<double>& steer, std::vector<double>& omega) {
  const double spin = drivenWheelOmega(s.rig.radius, s.rig.speed, s.rig.slip);  // straight: every wheel
  steer.assign(6, 0.0);
  omega.assign(6, spin);
  if (!steered(s)) return;
  const double R = s.turnRadius;
  const double ref = std::hypot(L.middleX, R);  // the reference point's distance from the centre
  for (std::size_t k = 0; k < 6; ++k) {
    const double dx = L.axle[k].x() - L.middleX, dy = R - L.axle[k].y();
    steer[k] = std::atan(dx / dy);
    omega[k] = spin * std::hypot(dx, dy) / ref;
  }
}

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string vec(double a, double b, double c) { return fmt(a) + " " + fmt(b) + " " + fmt(c); }

// MuJoCo's loader keeps global state (for mj_saveLastXML): one model load at a time.
std::mutex& loaderLock() {
  static std::mutex m;
  return m;
}

// MuJoCo's own handlers write MUJOCO_LOG.TXT into the working folder and exit the process on an
// error: its warnings go to standard error instead (the step then stops the run, naming the
// time), its errors become exceptions.
void mujocoWarning(const char* msg) { std::fprintf(stderr, "scm: MuJoCo: %s\n", msg); }
void mujocoError(const char* msg) { throw std::runtime_error(std::string("MuJoCo: ") + msg); }
void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = mujocoWarning;
    mju_user_error = mujocoError;
  });
}

}  // namespace

std::string roverMjcf(const MujocoRoverSpec& s, double dt) {
  const Layout L = layoutOf(s);
  const double r = s.rig.radius, wd = s.rig.width, mc = s.chassisMass();
  if (!(mc > 0)) throw std::invalid_argument("mujoco rover: the wheels, bogies and rockers weigh more than the rover");
  const double mw = s.wheelMass, mb = s.bogieMass, mr = s.rockerMass;
  const double steerMass = steered(s) ? std::min(0.2, 0.5 * mw) : 0.0;  // the steering link's part of a corner wheel
  auto wheelInertial = [&](double m) {
    const double ia = 0.5 * m * r * r, it = m * (3 * r * r + wd * wd) / 12.0;
    return "<inertial pos=\"0 0 0\" mass=\"" + fmt(m) + "\" diaginertia=\"" + vec(it, ia, it) + "\"/>";
  };
  std::ostringstream x;
  x << "<mujoco model=\"scm-rocker-bogie\">\n"
    << "  <!-- generated by scm (scenarios/mujoco_rover.cpp): rover frame x forward, y left, z up;\n"
    << "       origin at the rocker pivots' midpoint on the wheels' contact line -->\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << fmt(dt) << "\" integrator=\"implicit\" gravity=\"0 0 " << fmt(-s.rig.gravity) << "\">\n"
    << "    <flag contact=\"disable\"/>\n"
    << "  </option>\n"
    << "  <default><geom contype=\"0\" conaffinity=\"0\"/></default>\n"
    << "  <worldbody>\n"
    << "    <body name=\"chassis\" pos=\"0 0 0\">\n";
  if (s.drive == RoverDrive::Tethered) {
    x << "      <joint name=\"tether\" type=\"slide\" axis=\"1 0 0\"/>\n"
      << "      <joint name=\"heave\" type=\"slide\" axis=\"0 0 1\"/>\n"
      << "      <joint name=\"pitch\" type=\"hinge\" axis=\"0 1 0\" pos=\"0 0 0\"/>\n"
      << "      <joint name=\"roll\" type=\"hinge\" axis=\"1 0 0\" pos=\"0 0 0\"/>\n";
  } else {
    x << "      <freejoint name=\"free\"/>\n";
  }
  const double bx = 0.9, by = 2.0 * std::min(std::abs(L.side[0].y), std::abs(L.side[1].y)) - wd, bz = 0.2;
  x << "      <inertial pos=\"" << vec(0, 0, r + s.chassisHeight) << "\" mass=\"" << fmt(mc) << "\" diaginertia=\""
    << vec(mc * (by * by + bz * bz) / 12, mc * (bx * bx + bz * bz) / 12, mc * (bx * bx + by * by) / 12) << "\"/>\n"
    << "      <geom type=\"box\" pos=\"" << vec(0, 0, r + s.chassisHeight) << "\" size=\"" << vec(bx / 2, by / 2, bz / 2)
    << "\"/>\n";
  const char* sideName[2] = {"right", "left"};
  auto wheel = [&](int k, double px, double py, const std::string& indent, bool steer) {
    std::string out;
    const std::string name = std::to_string(k);
    // The soil's damping acts here (on the wheel's carrier, along its z: the surface normal
    // for a carrier that follows the ground).
    if (steer) {
      out += indent + "<body name=\"steer_" + name + "\" pos=\"" + vec(px, py, r) + "\">\n";
      out += indent + "  <site name=\"axle_" + name + "\" pos=\"0 0 0\"/>\n";
      const double iz = (mw - steerMass) * (3 * r * r + wd * wd) / 12.0 + steerMass * 0.01 * 0.01;
      out += indent + "  <joint name=\"steer_" + name + "\" type=\"hinge\" axis=\"0 0 1\" damping=\"" +
             fmt(2.0 * std::sqrt(s.steerGain * iz)) + "\"/>\n";
      out += indent + "  <inertial pos=\"0 0 0\" mass=\"" + fmt(steerMass) + "\" diaginertia=\"1e-4 1e-4 1e-4\"/>\n";
      out += indent + "  <body name=\"wheel_" + name + "\" pos=\"0 0 0\">\n";
    } else {
      out += indent + "  <site name=\"axle_" + name + "\" pos=\"" + vec(px, py, r) + "\"/>\n";
      out += indent + "  <body name=\"wheel_" + name + "\" pos=\"" + vec(px, py, r) + "\">\n";
    }
    out += indent + "    <joint name=\"spin_" + name + "\" type=\"hinge\" axis=\"0 1 0\"/>\n";
    out += indent + "    " + wheelInertial(mw - steerMass) + "\n";
    out += indent + "    <geom type=\"cylinder\" size=\"" + fmt(r) + " " + fmt(wd / 2) + "\" quat=\"0.70710678 0.70710678 0 0\"/>\n";
    out += indent + "  </body>\n";
    if (steer) out += indent + "</body>\n";
    return out;
  };
  for (int sd = 0; sd < 2; ++sd) {
    const Layout::Side& S = L.side[sd];
    const double c = S.pivot - S.bogie;  // bogie pivot behind the rocker pivot [m]
    const double e = mb * c / mr;        // the rocker's centre of mass ahead of its pivot [m]
    x << "      <body name=\"rocker_" << sideName[sd] << "\" pos=\"" << vec(S.pivot, S.y, 0) << "\">\n"
      << "        <joint name=\"rocker_" << sideName[sd] << "\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "        <inertial pos=\"" << vec(e, 0, r) << "\" mass=\"" << fmt(mr) << "\" diaginertia=\""
      << vec(0.01, mr * 0.5 * 0.5 / 12, mr * 0.5 * 0.5 / 12) << "\"/>\n"
      << "        <geom type=\"capsule\" fromto=\"" << vec(L.axle[std::size_t(S.front)].x() - S.pivot, 0, r) << " "
      << vec(S.bogie - S.pivot, 0, r) << "\" size=\"0.02\"/>\n";
    const Eigen::Vector2d& f = L.axle[std::size_t(S.front)];
    x << wheel(S.front, f.x() - S.pivot, f.y() - S.y, "        ", steered(s));
    x << "        <body name=\"bogie_" << sideName[sd] << "\" pos=\"" << vec(S.bogie - S.pivot, 0, 0) << "\">\n"
      << "          <joint name=\"bogie_" << sideName[sd] << "\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "          <inertial pos=\"" << vec(0, 0, r) << "\" mass=\"" << fmt(mb) << "\" diaginertia=\""
      << vec(0.005, mb * 0.35 * 0.35 / 12, mb * 0.35 * 0.35 / 12) << "\"/>\n";
    const Eigen::Vector2d& m = L.axle[std::size_t(S.middle)];
    const Eigen::Vector2d& b = L.axle[std::size_t(S.rear)];
    x << wheel(S.middle, m.x() - S.bogie, m.y() - S.y, "          ", false);
    x << wheel(S.rear, b.x() - S.bogie, b.y() - S.y, "          ", steered(s));
    x << "        </body>\n      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n"
    << "  <equality>\n"
    << "    <!-- the differential: the rockers turn opposite ways about their common axis -->\n"
    << "    <joint joint1=\"rocker_left\" joint2=\"rocker_right\" polycoef=\"0 -1 0 0 0\"/>\n"
    << "  </equality>\n"
    << "  <actuator>\n";
  if (s.drive == RoverDrive::Tethered) x << "    <velocity name=\"tether\" joint=\"tether\" kv=\"" << fmt(s.tetherGain) << "\"/>\n";
  for (int k = 0; k < 6; ++k)
    x << "    <velocity name=\"drive_" << k << "\" joint=\"spin_" << k << "\" kv=\"" << fmt(s.spinGain) << "\"/>\n";
  // The soil's damping of each wheel's sinking (its gain set every step from the contact):
  // an actuator, so that MuJoCo's implicit integrator takes it implicitly.
  for (int k = 0; k < 6; ++k)
    x << "    <velocity name=\"damp_" << k << "\" site=\"axle_" << k
      << "\" gear=\"0 0 1 0 0 0\" kv=\"0\" forcelimited=\"true\" forcerange=\"-1e9 1e9\"/>\n";
  if (steered(s))
    for (int sd = 0; sd < 2; ++sd)
      for (int k : {L.side[sd].front, L.side[sd].rear})
        x << "    <position name=\"steer_" << k << "\" joint=\"steer_" << k << "\" kp=\"" << fmt(s.steerGain) << "\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

struct MujocoRoverRun::Impl {
  const Model& m;
  World& w;
  MujocoRoverSpec spec;
  double dt;
  Layout layout;
  std::string xml;
  mjModel* mm = nullptr;
  mjData* d = nullptr;
  int chassis = -1, tetherAct = -1, tetherDof = -1;
  std::vector<int> wheelBody, spinAct, spinDof, steerAct, steerQpos, dampAct;
  std::vector<double> steerCmd, omegaCmd;
  RoverState state;

  Impl(const Model& model, World& world, const MujocoRoverSpec& s, double step)
      : m(model), w(world), spec(s), dt(step), layout(layoutOf(s)), xml(roverMjcf(s, step)) {
    if (w.bodies.size() != 6) throw std::invalid_argument("mujoco rover: one body per wheel");
    installMujocoHandlers();
    char error[1000] = "";
    {
      std::lock_guard<std::mutex> lock(loaderLock());
      mjVFS* vfs = new mjVFS;
      mj_defaultVFS(vfs);
      mj_makeEmptyFileVFS(vfs, "rover.xml", int(xml.size()));
      const int f = mj_findFileVFS(vfs, "rover.xml");
      std::memcpy(vfs->filedata[f], xml.data(), xml.size());
      mm = mj_loadXML("rover.xml", vfs, error, sizeof error);
      mj_deleteVFS(vfs);
      delete vfs;
    }
    if (!mm) throw std::runtime_error(std::string("mujoco rover: MuJoCo refused the generated MJCF: ") + error);
    d = mj_makeData(mm);
    chassis = mj_name2id(mm, mjOBJ_BODY, "chassis");
    auto actuator = [&](const std::string& n) { return mj_name2id(mm, mjOBJ_ACTUATOR, n.c_str()); };
    auto joint = [&](const std::string& n) { return mj_name2id(mm, mjOBJ_JOINT, n.c_str()); };
    wheelCommands(spec, layout, steerCmd, omegaCmd);
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < 6; ++k) {
      const std::string n = std::to_string(k);
      wheelBody.push_back(mj_name2id(mm, mjOBJ_BODY, ("wheel_" + n).c_str()));
      spinAct.push_back(actuator("drive_" + n));
      dampAct.push_back(actuator("damp_" + n));
      const int j = joint("spin_" + n);
      spinDof.push_back(mm->jnt_dofadr[j]);
      // Each wheel turned as the tethered rig turns it (grousers not striking in step).
      d->qpos[mm->jnt_qposadr[j]] = spec.rig.wheelPhases.empty() ? golden * k : spec.rig.wheelPhases[std::size_t(k)];
      const int sj = joint("steer_" + n);
      steerAct.push_back(sj >= 0 ? actuator("steer_" + n) : -1);
      steerQpos.push_back(sj >= 0 ? mm->jnt_qposadr[sj] : -1);
      if (sj >= 0) d->qpos[mm->jnt_qposadr[sj]] = steerCmd[std::size_t(k)];
    }
    // The start: the highest wheel's axle start_z above the undisturbed surface under it.
    const Eigen::Matrix2d yaw = Eigen::Rotation2Dd(spec.startYaw).toRotationMatrix();
    const Eigen::Vector2d origin(spec.rig.startX + layout.originX, spec.startY);
    double z0 = -1e300;
    for (std::size_t k = 0; k < 6; ++k) {
      const Eigen::Vector2d p = origin + yaw * layout.axle[k];
      z0 = std::max(z0, m.base.height(p.x(), p.y()) + spec.rig.startZ - spec.rig.radius);
    }
    if (spec.drive == RoverDrive::Tethered) {
      mm->body_pos[3 * chassis + 0] = origin.x(), mm->body_pos[3 * chassis + 1] = origin.y();
      mm->body_pos[3 * chassis + 2] = z0;
      tetherAct = actuator("tether");
      tetherDof = mm->jnt_dofadr[joint("tether")];
      d->qvel[tetherDof] = spec.rig.speed;
      d->ctrl[tetherAct] = spec.rig.speed;
    } else {
      const int j = joint("free");
      double* q = d->qpos + mm->jnt_qposadr[j];
      q[0] = origin.x(), q[1] = origin.y(), q[2] = z0;
      q[3] = std::cos(0.5 * spec.startYaw), q[4] = 0, q[5] = 0, q[6] = std::sin(0.5 * spec.startYaw);
      // Under way from the start, as the tethered rover is: wheels spinning on a rover at
      // rest would dig in at 100 % slip while the load ramps in.
      double* v = d->qvel + mm->jnt_dofadr[j];
      v[0] = spec.rig.speed * std::cos(spec.startYaw), v[1] = spec.rig.speed * std::sin(spec.startYaw);
      if (steered(spec)) v[5] = spec.rig.speed / std::hypot(layout.middleX, spec.turnRadius) * (spec.turnRadius > 0 ? 1 : -1);
    }
    for (int k = 0; k < 6; ++k) {
      d->ctrl[spinAct[std::size_t(k)]] = omegaCmd[std::size_t(k)];
      d->qvel[spinDof[std::size_t(k)]] = omegaCmd[std::size_t(k)];
      if (steerAct[std::size_t(k)] >= 0) d->ctrl[steerAct[std::size_t(k)]] = steerCmd[std::size_t(k)];
    }
    mm->opt.gravity[2] = 0.0;  // ramped in from the first step
    mj_forward(mm, d);
    state.steer.assign(6, 0.0);
    state.omega.assign(6, 0.0);
  }
  ~Impl() {
    if (d) mj_deleteData(d);
    if (mm) mj_deleteModel(mm);
  }

  // Wheel k's pose and twist (at its frame's origin, the axle centre), world frame.
  void pose(std::size_t k) {
    const int b = wheelBody[k];
    const double* p = d->xpos + 3 * b;
    const double* q = d->xquat + 4 * b;
    double v[6];
    mj_objectVelocity(mm, d, mjOBJ_XBODY, b, v, 0);  // (angular, linear), world orientation
    w.bodies[k].setPose(Pose{Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized()});
    w.bodies[k].setTwist(Twist{Eigen::Vector3d(v[3], v[4], v[5]), Eigen::Vector3d(v[0], v[1], v[2])});
  }

  // Soil damping of wheel k's sinking: a force -c v along its carrier's z (the ground's
  // normal, for a carrier that follows the ground), c = 2 zeta sqrt(k m) with k ~ (n + 1/2)
  // F_z / z the pressure law's stiffness and m a sixth of the rover (the rig's damping), and
  // none without contact; never pulling harder than the soil pushes. Without it the
  // one-sided plastic contact lets a light wheel bounce, and every bounce lands it deeper (the
  // rig damps its slides for the same reason). It is a MuJoCo velocity actuator, so that the
  // implicit integrator takes it implicitly: stable at any zeta, where an explicit damper of
  // the same size needs c dt / m < 2 for the lightest link.
  void damp(std::size_t k, double Fz, const BodyContact& c) {
    const int a = dampAct[k];
    double gain = 0.0;
    if (Fz > 0.0 && spec.rig.zeta > 0.0) {
      const Soil& soil = soilOf(m, c.soil);
      const double stiffness = (soil.n + 0.5) * Fz / std::max(c.maxSinkage, m.grid.spacing);
      gain = 2.0 * spec.rig.zeta * std::sqrt(stiffness * spec.rig.mass / 6.0);
    }
    mm->actuator_gainprm[mjNGAIN * a] = gain;
    mm->actuator_biasprm[mjNBIAS * a + 2] = -gain;
    mm->actuator_forcerange[2 * a] = -std::max(0.0, Fz);
  }

  RigSample step(std::vector<RigWheelSample>* perWheel) {
    const double t = w.time + dt;
    {
      const StageClock clock(w.timing.pose);
      for (std::size_t k = 0; k < 6; ++k) pose(k);
    }
    scm::step(m, w, dt);
    const StageClock clock(w.timing.pose);  // MuJoCo's step: the driver moving the bodies
    for (std::size_t k = 0; k < 6; ++k) {
      const BodyContact& c = w.contacts[k];
      double* f = d->xfrc_applied + 6 * wheelBody[k];
      const Eigen::Vector3d& F = c.contact.total.force;
      const Eigen::Vector3d& M = c.contact.total.moment;  // about the wheel's centre, its centre of mass
      f[0] = F.x(), f[1] = F.y(), f[2] = F.z();
      damp(k, F.z(), c);
      f[3] = M.x(), f[4] = M.y(), f[5] = M.z();
    }
    mm->opt.gravity[2] = -spec.rig.gravity * std::min(1.0, t / std::max(spec.rig.rampTime, 1e-12));
    mj_step(mm, d);
    for (int i = 0; i < mjNWARNING; ++i)
      if (d->warning[i].number > 0 && (i == mjWARN_BADQACC || i == mjWARN_BADQVEL || i == mjWARN_BADQPOS))
        throwRun("rover", t, "MuJoCo's state became non-finite (is dt too large for the soil's stiffness?)");
    // A wheel beyond the terrain has no soil under it: the rover would fall for ever.
    const GridSpec& g = m.grid;
    for (std::size_t k = 0; k < 6; ++k) {
      const double* p = d->xpos + 3 * wheelBody[k];
      const double r = spec.rig.radius;
      if (p[0] - r < g.x0 || p[0] + r > g.x(g.nx - 1) || p[1] - r < g.y0 || p[1] + r > g.y(g.ny - 1))
        throwRun("wheel_" + std::to_string(k), t,
                 "left the terrain at (" + fmt(p[0]) + ", " + fmt(p[1]) + ") m; the terrain spans x [" + fmt(g.x0) +
                     ", " + fmt(g.x(g.nx - 1)) + "], y [" + fmt(g.y0) + ", " + fmt(g.y(g.ny - 1)) +
                     "] m: enlarge it or shorten the run");
    }
    return sample(perWheel);
  }

  RigSample sample(std::vector<RigWheelSample>* perWheel) {
    const double* q = d->xquat + 4 * chassis;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    state.time = w.time;
    state.position = Eigen::Vector3d(d->xpos[3 * chassis], d->xpos[3 * chassis + 1], d->xpos[3 * chassis + 2]);
    state.yaw = std::atan2(R(1, 0), R(0, 0));
    state.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    state.roll = std::atan2(R(2, 1), R(2, 2));
    double v[6];
    mj_objectVelocity(mm, d, mjOBJ_XBODY, chassis, v, 0);
    const Eigen::Vector3d heading(std::cos(state.yaw), std::sin(state.yaw), 0.0);
    state.speed = Eigen::Vector3d(v[3], v[4], v[5]).dot(heading);
    state.yawRate = v[2];
    state.tetherForce = tetherAct >= 0 ? -d->actuator_force[tetherAct] : 0.0;
    RigSample s;
    s.time = w.time;
    s.x = w.bodies[0].pose().position.x();  // wheel 0's axle, as the rig's sample
    s.z = w.bodies[0].pose().position.z();
    if (perWheel) perWheel->resize(6);
    double slip = 0.0;
    for (std::size_t k = 0; k < 6; ++k) {
      const BodyContact& c = w.contacts[k];
      const Eigen::Vector3d& F = c.contact.total.force;
      const Pose& p = w.bodies[k].pose();
      const Eigen::Vector3d axle = p.orientation * Eigen::Vector3d::UnitY();
      const Eigen::Vector3d along = axle.cross(Eigen::Vector3d::UnitZ()).normalized();  // the wheel's heading
      const double torque = d->actuator_force[spinAct[k]];                                // drive, about +y [N m]
      const double omega = d->qvel[spinDof[k]];
      state.omega[k] = omega;
      state.steer[k] = steerQpos[k] >= 0 ? d->qpos[steerQpos[k]] : 0.0;
      const double vAlong = w.bodies[k].twist().linear.dot(along);
      slip += omega * spec.rig.radius > 0 ? 1.0 - vAlong / (omega * spec.rig.radius) : -1.0;
      s.drawbarPull += F.dot(heading);
      s.torque += torque;
      s.verticalForce += F.z();
      s.sinkage = std::max(s.sinkage, c.maxSinkage);
      s.lateralForce += F.dot(axle);
      s.aligningMoment += c.contact.total.moment.z();
      s.sidewallForce += c.contact.sidewall.force.dot(axle);
      if (perWheel) {
        const Eigen::Vector3d ahead = p.position + spec.rig.radius * along;
        const double met = laneHeight(m, w, ahead.x(), ahead.y(), 0.5 * spec.rig.width);
        (*perWheel)[k] = {F.dot(heading), torque, F.z(), c.maxSinkage,
                          -(c.contact.sinkage.force + c.contact.bulldozing.force).dot(heading), met,
                          met - (p.position.z() - spec.rig.radius), c.bstar, F.dot(axle), c.contact.total.moment.z()};
      }
    }
    s.slip = slip / 6.0;
    if (tetherAct >= 0) s.drawbarPull = state.tetherForce;  // the tether's force, as the tethered rig's
    if (!m.soilMap.uniform()) s.soil = w.contacts[0].soil;
    return s;
  }
};

MujocoRoverRun::MujocoRoverRun(const Model& m, World& w, const MujocoRoverSpec& spec, double dt)
    : impl_(std::make_unique<Impl>(m, w, spec, dt)) {}
MujocoRoverRun::~MujocoRoverRun() = default;
RigSample MujocoRoverRun::step(std::vector<RigWheelSample>* perWheel) { return impl_->step(perWheel); }
const RoverState& MujocoRoverRun::state() const { return impl_->state; }
const std::string& MujocoRoverRun::mjcf() const { return impl_->xml; }

std::vector<SweepPoint> runMujocoSweep(const Model& m, const WheelSpec& wheel, const MujocoRoverSpec& spec,
                                       const std::vector<double>& slips, double dt, int steps, double steadyFrom,
                                       const std::function<void(std::size_t, std::size_t)>& progress,
                                       const SweepCaseDone& caseDone, const SweepSample& onSample,
                                       const RoverStateSample& onState) {
  const std::size_t windowSteps = steadyWindowSteps(dt, steps, steadyFrom);
  return runSweepCases(m, wheel, spec.rig.wheelOffsets.size(), slips, steps, progress,
                       [&](std::size_t c, double slip, const Model& mw, World& w, const std::function<void(int)>& stepDone) {
                         MujocoRoverSpec s = spec;
                         s.rig.slip = slip;
                         MujocoRoverRun run(mw, w, s, dt);
                         SweepAccumulator acc(slip, 0.0, 6, windowSteps, steadyFrom);
                         std::vector<RigWheelSample> wheels;
                         for (int i = 0; i < steps; ++i) {
                           const RigSample r = run.step(&wheels);
                           if (onSample) onSample(c, r);
                           if (onState) onState(c, run.state(), wheels);
                           stepDone(i);
                           acc.add(r, wheels);
                         }
                         if (caseDone) caseDone(c, slip, w);
                         // Keyed by the commanded slip; measuredSlip is the one the rover found.
                         return acc.finish(false);
                       });
}

}  // namespace scm
