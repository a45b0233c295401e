#pragma once
// The undisturbed base surface h0(x, y) (docs/equations.md §1): a flat plane or a DEM sampled
// bilinearly. The DEM may be much coarser than the soil grid.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

struct ElevationGrid {
  int nx = 0, ny = 0;     // samples along x (columns) and y (rows)
  double x0 = 0.0;        // world x of sample (0, *) [m]
  double y0 = 0.0;        // world y of sample (*, 0) [m]
  double cell = 1.0;      // sample spacing [m]
  std::vector<double> z;  // heights [m], row-major: z[j * nx + i] at (x0 + i cell, y0 + j cell)
};

class BaseSurface {
 public:
  static BaseSurface flat(double z);  // [m]
  static BaseSurface dem(ElevationGrid grid);

  // Bilinear inside the DEM; clamped to the edge samples outside it.
  double height(double x, double y) const;
  // out[k] = height(x0 + (i0 + k) dx, y) for k in [0, n), to rounding (the row's part and
  // each DEM cell's ends done once).
  void heightRow(double x0, double dx, std::int64_t i0, int n, double y, double* out) const;
  // The highest height over [xlo, xhi] x [ylo, yhi] [m] (exact for the bilinear surface).
  double maxOver(double xlo, double ylo, double xhi, double yhi) const;
  bool isFlat() const { return grid_.z.empty(); }
  const ElevationGrid& grid() const { return grid_; }

 private:
  double flatZ_ = 0.0;
  ElevationGrid grid_;
};

}  // namespace scm
