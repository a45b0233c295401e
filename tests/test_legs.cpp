// A legged foot stepping (issue 12): datasets/scenes/foot-steps.json, a hemispherical foot that
// comes down, slides back while pressed, lifts off and swings forward, three times. Each step
// meets fresh soil alike, the slide is resisted (the stance's traction), the foot is free in
// swing, and the terrain keeps three separate footprints, each lengthened by the slide.
#include <gtest/gtest.h>

#include <cmath>

#include <tbb/global_control.h>

#include "io/scene.hpp"
#include "scenarios/prescribed.hpp"

namespace {

constexpr double kCycle = 1.2;  // s: load 0.3, slide 0.4, lift 0.2, swing 0.3 (scripts/make_gait_scenes.py)

// Runs a press scene's bodies on its terrain; the world is kept for its terrain.
scm::PrescribedResult runScene(scm::io::SceneSpec& scene, scm::World& w) {
  const scm::io::PrescribedScene& ps = scene.prescribed();
  std::vector<scm::Trajectory> paths;
  for (const auto& b : ps.bodies) {
    scm::addBody(scene.model, w, scm::BodyModel(b.name, b.mesh, b.mu, b.vEps));
    w.bodies.back().setPose(b.pose);
    w.bodies.back().setTwist(b.twist);
    paths.push_back(b.path);
  }
  return scm::runPrescribed(scene.model, w, paths, ps.dt, ps.steps);
}

}  // namespace

TEST(Legs, AFootStepsSlidesAndLeavesOneFootprintPerStep) {
  scm::io::SceneSpec scene = scm::io::readScene(SCM_SOURCE_DIR "/datasets/scenes/foot-steps.json");
  ASSERT_EQ(scene.prescribed().bodies.size(), 1u);
  scm::World w;
  const scm::PrescribedResult r = runScene(scene, w);
  const auto& series = r.series.at(0);
  double loaded[3] = {0, 0, 0}, slideFx[3] = {0, 0, 0}, slideFz[3] = {0, 0, 0};
  int slideSteps[3] = {0, 0, 0};
  for (const scm::PrescribedSample& s : series) {
    const int k = std::min(2, int(s.time / kCycle));
    const double phase = s.time - k * kCycle;
    if (phase > 0.2475 && phase < 0.2525) loaded[k] = s.wrench.force.z();  // 0.25 s into the descent
    if (phase > 0.35 && phase < 0.65) {  // sliding back while pressed
      slideFx[k] += s.wrench.force.x();
      slideFz[k] += s.wrench.force.z();
      ++slideSteps[k];
    }
    if (phase > 0.95) {  // swinging, clear of the soil
      EXPECT_EQ(s.wrench.force.z(), 0.0) << "t " << s.time;
      EXPECT_EQ(s.area, 0.0) << "t " << s.time;
    }
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(s.wrench.force[c]));
  }
  for (int k = 0; k < 3; ++k) {
    ASSERT_GT(slideSteps[k], 0);
    std::printf("step %d: Fz %.3f N 0.25 s into the descent; sliding back: Fx %.3f N, Fz %.3f N (means)\n", k,
                loaded[k], slideFx[k] / slideSteps[k], slideFz[k] / slideSteps[k]);
    ASSERT_GT(loaded[k], 0.5) << "step " << k;
    // Each step comes down on fresh soil: the same force at the same point of its descent.
    EXPECT_NEAR(loaded[k], loaded[0], 1e-3 * loaded[0]) << "step " << k;
    // The soil behind the foot resists its slide back (it pushes the leg forward: traction),
    // and the foot still carries load while it slides.
    EXPECT_GT(slideFx[k] / slideSteps[k], 0.1 * loaded[k]) << "step " << k;
    EXPECT_GT(slideFz[k] / slideSteps[k], 0.0) << "step " << k;
  }
  // The footprints along the line of travel (y = 0): three depressions, separated by undisturbed
  // or heaped soil, each at least the dome's chord at the stance depth plus most of the slide.
  const scm::GridSpec& g = scene.model.grid;
  const std::int64_t j = std::llround((0.0 - g.y0) / g.spacing);
  const double depth = 0.010, radius = 0.025, slide = 0.010;  // m, as the scene
  const double chord = 2.0 * std::sqrt(2.0 * radius * depth - depth * depth);
  std::vector<std::pair<double, double>> pits;  // [x start, x end] where the soil is 2 mm down
  bool in = false;
  for (std::int64_t i = 0; i < g.nx; ++i) {
    const bool low = scm::HeightField::toMetres(w.terrain.offset(i, j)) < -0.002;
    if (low && !in) pits.push_back({g.x(i), g.x(i)});
    if (low) pits.back().second = g.x(i);
    in = low;
  }
  ASSERT_EQ(pits.size(), 3u);
  for (std::size_t k = 0; k < pits.size(); ++k) {
    const double length = pits[k].second - pits[k].first;
    std::printf("footprint %zu: x %.4f .. %.4f m (%.1f mm; chord %.1f mm + slide %.0f mm)\n", k, pits[k].first,
                pits[k].second, 1e3 * length, 1e3 * chord, 1e3 * slide);
    // Erosion rounds the pit's walls off (2 mm down is not the rim), so somewhat less than the
    // chord plus the slide; never as long as two footprints.
    EXPECT_GT(length, chord) << "pit " << k;
    EXPECT_LT(length, chord + slide + 4 * g.spacing) << "pit " << k;
    // Centred on the stance: touch-down at 0.1 k m, lifted 10 mm further back.
    EXPECT_NEAR(0.5 * (pits[k].first + pits[k].second), 0.1 * double(k) - 0.5 * slide, 2 * g.spacing) << "pit " << k;
  }
}

// The tripod gait of datasets/scenes/crawler-tripod-gait.json: while one tripod slides back on
// the ground the other is in the air, and the six feet's forces are the same on 1 and 2 threads.
TEST(Legs, TripodGaitAlternatesAndIsTheSameOnOneAndTwoThreads) {
  std::vector<std::vector<scm::PrescribedSample>> runs[2];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    scm::io::SceneSpec scene = scm::io::readScene(SCM_SOURCE_DIR "/datasets/scenes/crawler-tripod-gait.json");
    scm::World w;
    runs[threads - 1] = runScene(scene, w).series;
  }
  const auto& series = runs[0];
  ASSERT_EQ(series.size(), 6u);
  // Tripod A: front left, middle right, rear left (bodies 0, 3, 4 in the scene's order).
  const bool tripodA[6] = {true, false, false, true, true, false};
  int checked = 0;
  for (std::size_t k = 0; k < series[0].size(); ++k) {
    const double t = series[0][k].time;
    for (int tripod = 0; tripod < 2; ++tripod) {
      const double phase = std::fmod(t - 0.5 * kCycle * tripod + 10 * kCycle, kCycle);
      const double start = 0.5 * kCycle * tripod;  // each tripod takes three steps from here
      if (phase < 0.35 || phase > 0.65 || t < start || t > start + 3 * kCycle) continue;  // its slides only
      for (std::size_t b = 0; b < 6; ++b) {
        const bool mine = tripodA[b] == (tripod == 0);
        if (mine)
          EXPECT_GT(series[b][k].wrench.force.z(), 0.5) << "t " << t << " foot " << b;
        else
          EXPECT_EQ(series[b][k].wrench.force.z(), 0.0) << "t " << t << " foot " << b;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
  for (std::size_t b = 0; b < 6; ++b)
    for (std::size_t k = 0; k < series[b].size(); ++k)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(series[b][k].wrench.force[c], runs[1][b][k].wrench.force[c]) << "foot " << b << " step " << k;
}
