#pragma once
// What a scene will cost, estimated before it runs (docs/scenes.md, "Bounds up front"): the
// window nodes each step touches, the steps, the contact meshes' triangles and the memory
// they take. A scene that cannot fit in this machine's memory is refused; one that would
// only run long is refused unless --force; one that runs for minutes gets a warning.
#include <cstdint>
#include <string>

#include "io/scene.hpp"

namespace scm::app {

struct WorkEstimate {
  double nodeSteps = 0.0;   // window nodes summed over every step, body and case
  double steps = 0.0;       // steps summed over the cases
  double windowNodes = 0.0; // the largest window of one step (all bodies) [nodes]
  double triangles = 0.0;   // the largest set of contact meshes alive at once
  double bytes = 0.0;       // the peak memory this needs [B]
  double seconds = 0.0;     // at kNodeRate window nodes per second
};

// Window nodes per second of a full-physics step on one core (the 5 mm wheel: ~1 500 window
// nodes in ~450 us is 3.3e6/s; the matched wheel runs ~7x faster): deliberately slow, so the
// estimate errs long.
inline constexpr double kNodeRate = 3e6;

WorkEstimate estimateWork(const io::SceneSpec& scene);

// Refuses (InputError naming the scene, the field that drives the cost and the estimate) a
// scene whose memory exceeds `memoryBytes` (0: this machine's), or whose time exceeds
// `maxSeconds` unless `force`; returns a warning line ("" for none) for one over 10 minutes.
std::string checkWork(const io::SceneSpec& scene, const WorkEstimate& e, bool force, double maxSeconds = 4 * 3600.0,
                      double memoryBytes = 0.0);

}  // namespace scm::app
