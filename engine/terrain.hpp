#pragma once
#include <array>
// The soil grid's geometry (docs/equations.md §1): square spacing d, global node indices (i, j) at world
// (x0 + i d, y0 + j d), and the undisturbed base surface. Heights live in HeightField.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/base_surface.hpp"
#include "engine/height_field.hpp"
#include "kernels/window.hpp"

namespace scm {

struct GridSpec {
  double spacing = 0.01;       // d [m]
  double x0 = 0.0, y0 = 0.0;   // world position of node (0, 0) [m]
  std::int64_t nx = 0, ny = 0; // terrain extent in nodes

  double x(std::int64_t i) const { return x0 + double(i) * spacing; }
  double y(std::int64_t j) const { return y0 + double(j) * spacing; }
};

// ParameterError (spacing, origin[k], size) for a grid the terrain cannot hold.
void validateGrid(const GridSpec& g);

// The grid with node (0, 0) at `origin` [m] covering `size` [m] at `spacing` [m]: as many whole
// spacings as fit along each side, plus one node. Validated; ParameterErrors name spacing,
// size[k] (> 0 m and at most 2^30 spacings) or origin[k].
GridSpec gridOver(double spacing, const std::array<double, 2>& size, const std::array<double, 2>& origin);

// The window of nodes covering [xlo, xhi] x [ylo, yhi] widened by `margin` nodes, clipped to
// the terrain; nx = 0 when it misses the terrain.
kernels::Window windowFor(const GridSpec& g, double xlo, double ylo, double xhi, double yhi, int margin);

// Offsets [units], h0 and h = h0 + offset [m] over a window.
void gatherHeights(const GridSpec& g, const BaseSurface& base, const HeightField& field, const kernels::Window& w,
                   std::vector<std::int64_t>& units, std::vector<double>& h, std::vector<double>& h0);

}  // namespace scm
