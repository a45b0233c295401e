#pragma once
// Footprint (docs/equations.md §3): which window nodes the body presses, with what area, sinkage and
// normal. Three methods trade speed for accuracy:
//   columns  the paper's lowest mesh vertex per grid column (baseline);
//   rays     one vertical Embree ray per node, a node owns its whole d x d dual cell;
//   subcell  rays plus refinement rays inside boundary cells, so a node's area is the
//            covered fraction of its dual cell and the contour is located inside cells.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "kernels/ray_caster.hpp"
#include "kernels/surface_mesh.hpp"
#include "kernels/window.hpp"

namespace scm::kernels {

enum class FootprintMethod { Columns, Rays, Subcell };

// Per-node contact state over a window (structure of arrays). `resize` stays within
// capacity after the first steps, so a step allocates nothing.
struct FootprintField {
  Window win;
  std::vector<double> h;                 // current soil height [m] (input)
  std::vector<double> h0;                // undisturbed base height [m] (input)
  std::vector<double> zb;                // body's lowest surface over the node centre [m], +inf if none
  std::vector<Eigen::Vector3d> normal;   // body normal at that hit, into the soil (n_z <= 0)
  std::vector<std::int32_t> prim;        // the triangle the node's ray hit, -1 if none (rays)
  std::vector<std::uint8_t> inside;      // node centre under the body and below the soil
  std::vector<double> area;              // covered horizontal area of the dual cell [m^2]
  std::vector<double> zcell;             // body height over the covered part of the cell [m]
  std::vector<Eigen::Vector3d> ncell;    // mean body normal over the covered part
  std::vector<double> contour;           // footprint boundary length inside this cell [m]
  std::vector<std::int32_t> label;       // patch id, -1 outside the footprint
  std::vector<std::uint32_t> scratch;    // per-step index lists (candidates, patch order)

  void resize(const Window& w);
};

// Where the body is: rays start below its lowest point and stop above its highest.
struct RayFrame {
  Eigen::Vector3d position;  // body reference point, world [m]
  RayRotation rotation;      // body orientation
  double zlo = 0.0, zhi = 0.0;  // world z extent of the body [m]
  // World x, y bounds of the body [m]: a node outside them misses without a ray.
  double xlo = -std::numeric_limits<double>::infinity(), xhi = std::numeric_limits<double>::infinity();
  double ylo = -std::numeric_limits<double>::infinity(), yhi = std::numeric_limits<double>::infinity();
  double margin = 0.01;         // [m]
  float originZ() const { return float(zlo - margin - position.z()); }
  float tfar() const { return float(zhi - zlo + 2.0 * margin); }
};

struct SubcellOptions {
  bool traced = true;   // follow the contour through the mesh (exact); false: the sampled lattice only
  // traced, on soil twisted within a cell (its bilinear not a plane): where the body's plane
  // meets it is a curve, followed by points added until it departs from its chords by less
  // than sagitta d. 1e-4: a cell's area to about 1e-4 of it.
  double sagitta = 1e-4;
  int samples = 4;      // lattice: sub-cells per dual-cell side, (samples+1)^2 corner rays
  int bisections = 10;  // lattice: rays per boundary crossing on a sub-cell edge
};

// The triangle each node's ray hit in the last step, by the window it was laid out in (-1:
// none). Steps move a body by a small part of a cell, so most nodes hit the same triangle
// again or one next to it.
struct NodeRayHints {
  Window win;
  std::vector<std::int32_t> prim;
  std::int32_t at(std::int64_t i, std::int64_t j) const;  // -2 outside the window
};

// rays: one vertical ray per window node -> zb, normal, inside. With `mesh` in convex
// position and `hints`, a node's ray is first met with last step's triangle (walking across
// edges towards the node, down-facing triangles only): on a convex body a ray that crosses a
// down-facing triangle meets the body there first, so only what that cannot settle (a miss,
// a silhouette, a node near an edge, a new node) goes to Embree.
struct NodeRayReport {
  std::size_t outside = 0;  // nodes beyond the body's bounds: a miss without a ray
  std::size_t walked = 0;   // nodes the fast path settled
  std::size_t cast = 0;     // rays left to Embree
};
NodeRayReport castNodeRays(const RayCaster& rc, const RayFrame& frame, FootprintField& f,
                           const SurfaceMesh* mesh = nullptr, const NodeRayHints* hints = nullptr);

// columns: lowest world-space mesh vertex per grid column -> zb, normal, inside.
// vertexNormals are unit outward normals, oriented here into the soil.
void lowestVertexColumns(const std::vector<Eigen::Vector3d>& worldVertices,
                         const std::vector<Eigen::Vector3d>& worldVertexNormals, FootprintField& f);

// Whole-cell areas (rays, columns): a node in the footprint owns its full dual cell; the
// contour is the marching-squares line of the penetration h - zb on the node grid.
void wholeCellAreas(FootprintField& f);

// subcell, sampled: covered fraction of each boundary cell and the contour inside it from a
// lattice of (samples + 1)^2 rays per boundary cell and bisection rays per crossing. The
// reference the traced method is tested against, and its fall-back.
void subcellAreas(const RayCaster& rc, const RayFrame& frame, const SubcellOptions& opt,
                  FootprintField& f);

// subcell, traced (footprint_traced.cpp): the contour followed through the mesh, exact for a
// piecewise planar body on soil that is planar within each grid cell; area, contour, zcell
// and ncell of every node from it. Needs castNodeRays first. Returns ok = false, leaving
// area, contour, zcell and ncell to be filled by the caller, when the contour cannot be
// followed consistently with the node rays (a part of the body hidden under another, a
// contour through a node, a mesh whose adjacency is broken).
struct TraceReport {
  bool ok = false;
  int failure = 0;    // why not (internal code; 0 when ok)
  int loops = 0;      // closed contours followed
  int rays = 0;       // verification and centroid rays cast
  int points = 0;     // contour vertices
};
struct TraceScratch {
  TraceScratch();
  ~TraceScratch();
  TraceScratch(TraceScratch&&) noexcept;
  TraceScratch& operator=(TraceScratch&&) noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl;
};
// sagitta: SubcellOptions::sagitta [fraction of d].
TraceReport tracedAreas(const RayCaster& rc, const RayFrame& frame, const SurfaceMesh& mesh, FootprintField& f,
                        TraceScratch& scratch, double sagitta = SubcellOptions{}.sagitta);

}  // namespace scm::kernels
