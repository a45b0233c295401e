#include "engine/step.hpp"
#include "engine/terrain.hpp"

namespace scm {

void detectFootprint(const Model& m, World& w, std::size_t b) {
  const Body& body = w.bodies[b];
  BodyScratch& s = w.scratch[b];
  // Only the nodes under the body's projected bounds (plus one ring for the boundary) are read.
  const Eigen::Vector3d lo = body.worldLower(), hi = body.worldUpper();
  const kernels::Window win = windowFor(m.grid, lo.x(), lo.y(), hi.x(), hi.y(), 1);
  s.field.resize(win);
  if (win.size() == 0) return;
  gatherHeights(m.grid, m.base, w.soil, win, s.units, s.field.h, s.field.h0);

  const kernels::RayFrame frame = body.rayFrame();
  switch (m.options.footprint) {
    case kernels::FootprintMethod::Columns:
      body.worldVertices(s.vertices, s.vertexNormals);
      kernels::lowestVertexColumns(s.vertices, s.vertexNormals, s.field);
      kernels::wholeCellAreas(s.field);
      break;
    case kernels::FootprintMethod::Rays:
      kernels::castNodeRays(body.caster(), frame, s.field);
      kernels::wholeCellAreas(s.field);
      break;
    case kernels::FootprintMethod::Subcell:
      kernels::castNodeRays(body.caster(), frame, s.field);
      kernels::subcellAreas(body.caster(), frame, m.options.subcell, s.field);
      break;
  }
}

}  // namespace scm
