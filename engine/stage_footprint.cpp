#include "engine/step.hpp"
#include "engine/terrain.hpp"

namespace scm {

kernels::Window footprintWindow(const Model& m, const World& w, std::size_t b, std::int32_t offsetBound) {
  const BodyState& body = w.bodies[b];
  // Only nodes where the body reaches below the highest the soil can be under it (the base's
  // highest under each cluster of its triangles plus offsetBound, at least the largest
  // offset stored), plus one ring for the boundary: a wheel's window is its lower part.
  const double offset = HeightField::toMetres(offsetBound);
  auto zcut = [&](double xlo, double ylo, double xhi, double yhi) { return m.base.maxOver(xlo, ylo, xhi, yhi) + offset + 1e-9; };  // 1 nm: rounding
  Eigen::Vector2d blo, bhi;
  kernels::Window win;
  win.d = m.grid.spacing;
  if (body.boundsBelow(zcut, blo, bhi)) win = windowFor(m.grid, blo.x(), blo.y(), bhi.x(), bhi.y(), 1);
  return win;
}

void detectFootprint(const Model& m, World& w, std::size_t b) {
  kinematics(m.bodies[b], w.bodies[b]);
  detectFootprintIn(m, w, b, footprintWindow(m, w, b, w.terrain.maxOffsetBound()));
}

void detectFootprintIn(const Model& m, World& w, std::size_t b, const kernels::Window& win) {
  const BodyModel& body = m.bodies[b];
  const BodyState& state = w.bodies[b];
  BodyScratch& s = w.scratch[b];
  // Last step's hit triangles become this step's hints (the two buffers alternate).
  if (s.field.win.size() > 0) {
    s.rayHints.win = s.field.win;
    s.rayHints.prim.swap(s.field.prim);
  }
  s.field.resize(win);
  if (win.size() == 0) return;
  gatherHeights(m.grid, m.base, w.terrain, win, s.units, s.field.h, s.field.h0);

  const kernels::RayFrame frame = state.rayFrame();
  auto nodeRays = [&] {
    const kernels::NodeRayReport r = kernels::castNodeRays(body.caster(), frame, s.field, &body.surface(), &s.rayHints);
    s.nodeRaysWalked += r.walked;
    s.nodeRaysCast += r.cast;
    s.nodeRaysOutside += r.outside;
  };
  switch (m.options.footprint) {
    case kernels::FootprintMethod::Columns:
      worldVertices(body, state, s.vertices, s.vertexNormals);
      kernels::lowestVertexColumns(s.vertices, s.vertexNormals, s.field);
      kernels::wholeCellAreas(s.field);
      break;
    case kernels::FootprintMethod::Rays:
      nodeRays();
      kernels::wholeCellAreas(s.field);
      break;
    case kernels::FootprintMethod::Subcell: {
      nodeRays();
      // The contour traced through the mesh; the sampled lattice where it cannot be.
      const kernels::TraceReport trace = m.options.subcell.traced
                                             ? kernels::tracedAreas(body.caster(), frame, body.surface(), s.field, s.trace, m.options.subcell.sagitta)
                                             : kernels::TraceReport{};
      ++s.footprintSteps;
      if (!trace.ok) {
        ++s.footprintFallbacks;
        kernels::subcellAreas(body.caster(), frame, m.options.subcell, s.field);
      }
      break;
    }
  }
}

}  // namespace scm
