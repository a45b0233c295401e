#pragma once
// Readers (and a PNG writer) for the undisturbed base surface h0(x, y) as a regular grid.
// A DEM must be complete: a hole in the base surface is an input error, not a guess.
#include <cstdint>
#include <string>

#include "engine/base_surface.hpp"

namespace scm::io {

inline constexpr double kMaxDemHeight = 1e5;  // every DEM reader's bound on heights [m]

// ESRI ASCII grid (.asc). Header (keywords case-insensitive, any order): ncols, nrows,
// xllcorner | xllcenter, yllcorner | yllcenter, cellsize [m], optional NODATA_value; then
// nrows x ncols values [m], first row = northernmost (largest y). Samples sit at cell centres
// (for *llcorner, x0 = xllcorner + cellsize/2). Requires ncols, nrows >= 2. A NODATA cell, a
// missing, short or garbled header or value -> InputError naming the file, the field
// ("ncols", "row R col C" with R, C counted from 1 in file order) and the value.
scm::ElevationGrid readEsriAscii(const std::string& path);

struct PngDemOptions {
  double cell = 1.0;              // pixel size [m], finite and > 0
  double x0 = 0.0, y0 = 0.0;      // world position of the south-west pixel centre [m]
  double zmin = 0.0, zmax = 1.0;  // heights of grey values 0 and 65535 [m], zmax >= zmin
};

// 16-bit greyscale PNG, read with GDAL's PNG driver (io/dem_gdal.cpp): z = zmin + v / 65535 (zmax - zmin). Pixel (col, row) with row 0 =
// north (largest y) is sample (i, j) = (col, height - 1 - row). Requires width, height >= 2.
// 8-bit, colour or alpha PNG -> InputError ("16-bit greyscale PNG required").
scm::ElevationGrid readPng16(const std::string& path, const PngDemOptions& opt);

// The inverse of readPng16 (row 0 written = north): v = round((z - zmin) / (zmax - zmin) 65535).
// A height outside [zmin, zmax] [m] or a non-finite one -> InputError; no silent clamping.
void writePng16(const std::string& path, const scm::ElevationGrid& g, double zmin, double zmax);

// A rolling base surface generated from a seed, for long traverses without a shipped DEM:
// the sum of `components` plane waves of wavelengths between 0.7 and 1.4 x `wavelength`,
// in random directions and phases, scaled so that the heights' RMS is `amplitude`
// (steepest slopes about 2 pi amplitude / wavelength x sqrt 2). Sampled every `cell` over
// [x0, x0 + (nx - 1) cell] x [y0, y0 + (ny - 1) cell]. The random numbers come from
// std::mt19937_64 (its sequence is fixed by the standard) turned into doubles here, so
// a seed gives the same surface on every platform.
struct RollingDemOptions {
  double cell = 1.0;            // sample spacing [m]
  double x0 = 0.0, y0 = 0.0;    // world position of sample (0, 0) [m]
  int nx = 2, ny = 2;           // samples along x and y
  double amplitude = 0.2;       // RMS height [m]
  double wavelength = 40.0;     // typical wavelength [m]
  int components = 4;           // plane waves
  std::uint64_t seed = 1;
};
scm::ElevationGrid makeRollingDem(const RollingDemOptions& opt);

}  // namespace scm::io
