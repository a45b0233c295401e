// A rigid wheel driven across dry sand through scm's C++ API (<scm/scm.hpp>): the wheel's
// motion is prescribed here (another program would take it from its multibody model); the
// soil answers with a wrench each step. Usage: drive_wheel SOIL.json [VDB]
#include <algorithm>
#include <cstdio>
#include <scm/scm.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return std::fprintf(stderr, "usage: drive_wheel SOIL.json [terrain.vdb]\n"), 2;
  scm::Simulation sim(scm::Simulation::readSoil(argv[1]),
                      {.spacing = 0.005, .size = {1.0, 0.4}, .origin = {-0.3, -0.2}});
  const int wheel = sim.addBody("wheel", scm::makeWheel(0.15, 0.1, 360, 20));  // r 0.15 m, b 0.1 m
  const double dt = 0.01, speed = 0.1, slip = 0.2, r = 0.15, depth = 0.02;   // s, m/s, -, m, m
  const double omega = speed / (r * (1 - slip));                              // rad/s, about +y
  double angle = 0.0;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * dt, x = -0.1 + speed * t, z = r - depth * std::min(1.0, t / 0.5);
    angle += omega * dt;
    sim.setPose(wheel, {x, 0.0, z}, Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY())));
    sim.setTwist(wheel, {speed, 0.0, t < 0.5 ? -depth / 0.5 : 0.0}, {0.0, omega, 0.0});
    sim.step(dt);
    const scm::BodyWrench w = sim.wrench(wheel);
    if (k % 100 == 0)
      std::printf("t %.2f s  x %.3f m  Fx %7.2f N  Fz %7.2f N  My %6.2f N m  area %.4f m^2\n", t, x, w.force.x(),
                  w.force.z(), w.moment.y(), w.area);
  }
  std::printf("rut depth behind the wheel: %.4f m\n", -sim.height(0.05, 0.0));
  if (argc > 2) sim.exportVdb(argv[2]);
  return 0;
}
