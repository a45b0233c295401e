#include "engine/press.hpp"

#include "engine/step.hpp"

namespace scm {

PressResult runPress(const Model& m, World& w, double dt, int steps,
                     const std::function<void(std::size_t, std::size_t)>& progress) {
  PressResult r;
  r.series.resize(w.bodies.size());
  for (auto& s : r.series) s.reserve(std::size_t(steps));
  for (int k = 0; k < steps; ++k) {
    for (Body& b : w.bodies) {
      Pose p = b.pose();
      p.position += b.twist().linear * dt;
      const Eigen::Vector3d turn = b.twist().angular * dt;
      if (turn.norm() > 0) p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) * p.orientation;
      b.setPose(p);
    }
    step(m, w, dt);
    for (std::size_t b = 0; b < w.bodies.size(); ++b) {
      const BodyContact& c = w.contacts[b];
      PressSample s;
      s.time = w.time;
      s.wrench = c.contact.total;
      s.sinkage = c.maxSinkage;
      s.area = c.area;
      s.bstar = c.bstar;
      s.displaced = c.displacedVolume;
      s.nodes = c.footprintNodes;
      s.patches = c.patches;
      s.clamped = c.contact.clampedPatches;
      s.nonFinite = c.nonFinite;
      r.series[b].push_back(s);
    }
    if (progress) progress(std::size_t(k + 1), std::size_t(steps));
  }
  return r;
}

}  // namespace scm
