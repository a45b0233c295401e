#pragma once
// A single-wheel test rig: the wheel's axle rides on a carriage that moves forward at a
// prescribed speed and is free vertically, loaded by its weight W (mass x gravity, ramped
// in) and damped near critically; the wheel spins at a prescribed angular speed (slip
// s = 1 - v/(omega r)). The one-sided plastic contact ratchets an undamped wheel deeper at
// every bounce, so the vertical motion is damped with zeta ~ 1 for the contact stiffness
// k ~ (n + 1/2) W / z, and both the damping and the linearised contact force are implicit.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "engine/model.hpp"
#include "engine/world.hpp"
#include "kernels/vertical_response.hpp"

namespace scm {

// How the wheel spins: at the prescribed slip, free (towed), or under a driving torque.
enum class RigSpin { Prescribed, Towed, Torque };

struct RigSpec {
  RigSpin spin = RigSpin::Prescribed;
  double driveTorque = 0.0;   // about +y, for RigSpin::Torque [N m]
  double inertia = 0.02;      // wheel spin inertia [kg m^2]
  double mass = 10.0;         // carried mass [kg]
  double gravity = 9.81;      // [m/s^2] (Earth 9.81, Mars 3.71, Moon 1.62)
  double radius = 0.15;       // wheel radius [m]
  double width = 0.1;         // wheel width [m] (the lane whose surface a wheel meets)
  double speed = 0.1;         // forward carriage speed [m/s]
  double slip = 0.0;          // s = 1 - v cos(slip angle) / (omega r), in [-1, 1)
  // Slip angle [rad]: from the carriage's direction of travel (+x) to the wheel's heading,
  // counter-clockwise seen from above (about +z); the wheel spins about its own axle, turned
  // by it. 0: the wheel rolls straight ahead. In (-pi/2, pi/2).
  double slipAngle = 0.0;
  double rampTime = 0.5;      // load ramp [s]
  double zeta = 1.0;          // damping ratio of the vertical motion
  double startX = 0.0;        // axle x at t = 0 [m]
  double startZ = 0.15;       // axle height at t = 0 above the undisturbed surface under it [m] (radius: touching)
  // Wheels on the carriage (a tethered rover: several), axle positions (x, y) relative to
  // the carriage reference [m]. Each rides on its own vertical slide carrying an equal share
  // of the load: an ideal load-equalising suspension (every wheel carries W / count).
  std::vector<Eigen::Vector2d> wheelOffsets{Eigen::Vector2d::Zero()};
  // Each wheel's initial turn about its axle [rad]; empty: wheel k turned by k times the golden
  // angle (137.5 deg), so that grousers of wheels spinning at one omega do not strike in step.
  std::vector<double> wheelPhases;
};

struct RigSample {
  double time = 0.0;          // [s]
  double x = 0.0, z = 0.0;    // axle position [m]
  double drawbarPull = 0.0;   // soil force on the wheel along +x: what the carriage must resist [N]
  double torque = 0.0;        // driving torque about the axle (+y) to hold omega [N m]
  double verticalForce = 0.0; // soil force on the wheel along +z [N]
  double sinkage = 0.0;       // largest sinkage below the undisturbed surface [m]
  double slip = 0.0;
  // At a slip angle (RigSpec::slipAngle): the soil force along the wheel's axle, horizontal,
  // toward its left (+y of the wheel) [N], and the soil moment about the vertical through
  // the axle's centre (+z) [N m]: the lateral force and the self-aligning moment.
  double lateralForce = 0.0;
  double aligningMoment = 0.0;
  double sidewallForce = 0.0;  // the part of lateralForce that the side walls' bulldozing carries [N]
  // With a soil map (Model::soilMap), the first wheel's: the soil under most of its footprint
  // (index), and the share of its vertical force that the nodes of other soils carry (0 on
  // one soil; > 0 while the footprint spans two).
  int soil = 0;
  double otherSoilShare = 0.0;
};

// Per wheel, per step (multi-wheel rigs).
struct RigWheelSample {
  double drawbarPull = 0.0, torque = 0.0, verticalForce = 0.0, sinkage = 0.0;  // [N], [N m], [N], [m]
  double rolling = 0.0;  // compaction + bulldozing resistance along -x, eqs (5)-(6) [N]
  // The surface the wheel meets: the mean soil height over its lane (|y - y_axle| <= width/2)
  // one radius ahead of the axle, beyond its contact front, and the depth of the wheel's
  // lowest point below it [m]. In a rut this is the rut the wheels ahead left.
  double surfaceAhead = 0.0, sinkageBelowMet = 0.0;
  double bstar = 0.0;  // b* = 2A/U of its largest patch, eq (2) (0: no contact) [m]
  double lateralForce = 0.0, aligningMoment = 0.0;  // as RigSample's, this wheel's [N], [N m]
  double sidewallForce = 0.0;                       // as RigSample's, this wheel's [N]

  // Sums and scaling, for means over a window.
  RigWheelSample& operator+=(const RigWheelSample& o) {
    drawbarPull += o.drawbarPull, torque += o.torque, verticalForce += o.verticalForce, sinkage += o.sinkage;
    rolling += o.rolling, surfaceAhead += o.surfaceAhead, sinkageBelowMet += o.sinkageBelowMet, bstar += o.bstar;
    lateralForce += o.lateralForce, aligningMoment += o.aligningMoment, sidewallForce += o.sidewallForce;
    return *this;
  }
  RigWheelSample& operator*=(double f) {
    drawbarPull *= f, torque *= f, verticalForce *= f, sinkage *= f;
    rolling *= f, surfaceAhead *= f, sinkageBelowMet *= f, bstar *= f;
    lateralForce *= f, aligningMoment *= f, sidewallForce *= f;
    return *this;
  }
};

// The rig's own state between steps: each slide's height, speed and stiffness sinkage, each
// wheel's orientation and the common spin. The world (terrain, bodies) is stepped through it.
//
// A free or torque-driven wheel's spin is stiff under regularised friction (docs/equations.md §5:
// damping ~ r^2 mu W / v_eps against an inertia of ~0.02 kg m^2), so it is updated
// implicitly: omega += (T_drive + M_soil) / (I/dt + D) with D = r^2 mu W / v_eps, an
// upper bound of the soil's torque slope, which makes the update stable at any dt.
// world.bodies[k] is the wheel at rig.wheelOffsets[k] (axle at its reference point). A sample
// sums the wheels' pull and torque (a rover's drawbar pull is the tether force), adds their
// vertical forces and takes the largest sinkage; perWheel, if given, receives every wheel's
// own values (resized to the wheel count).
class RigRun {
 public:
  RigRun(const Model& m, World& w, const RigSpec& rig, double dt);
  RigSample step(std::vector<RigWheelSample>* perWheel = nullptr);
  double omega() const { return omega_; }  // [rad/s]
  // Wheel k's vertical force against its move over the next step, as the last step predicted it.
  const kernels::VerticalResponse& response(std::size_t k) const { return response_.at(k); }

 private:
  const Model& m_;
  World& w_;
  RigSpec rig_;
  double dt_;
  double omega_;
  void slide(std::size_t k, double Fz, double W, const BodyContact& c, double mass);
  std::vector<double> z_, vz_;  // [m], [m/s]
  std::vector<kernels::VerticalResponse> response_;  // per wheel: the next step's force against its move
  std::vector<std::vector<double>> nodeExponent_, nodeModulus_;  // per wheel, a soil map's per-node soil
  std::vector<Eigen::Quaterniond> spin_;  // each wheel's turn about its axle (body y)
  Eigen::Quaterniond heading_;             // the slip angle's turn about +z
  Eigen::Vector3d axle_;                   // the wheels' axle direction, world
};

// Mean soil height [m] over the nodes of the grid row nearest x with |y - yc| <= halfWidth (a
// wheel's lane); the undisturbed height there if the row is off the terrain.
double laneHeight(const Model& m, const World& w, double x, double yc, double halfWidth);

// Runs the rig for `steps` steps (a RigRun from the world's current state); perWheel, if
// given, receives every wheel's values per step.
std::vector<RigSample> runRig(const Model& m, World& w, const RigSpec& rig, double dt, int steps,
                              const std::function<void(std::size_t, std::size_t)>& progress = {},
                              std::vector<std::vector<RigWheelSample>>* perWheel = nullptr);

}  // namespace scm
