#pragma once
// Readers (and a PNG writer) for the undisturbed base surface h0(x, y) as a regular grid.
// A DEM must be complete: a hole in the base surface is an input error, not a guess.
#include <string>

#include "engine/base_surface.hpp"

namespace scm::io {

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

// 16-bit greyscale PNG: z = zmin + v / 65535 (zmax - zmin). Pixel (col, row) with row 0 =
// north (largest y) is sample (i, j) = (col, height - 1 - row). Requires width, height >= 2.
// 8-bit, colour or alpha PNG -> InputError ("16-bit greyscale PNG required").
scm::ElevationGrid readPng16(const std::string& path, const PngDemOptions& opt);

// The inverse of readPng16 (row 0 written = north): v = round((z - zmin) / (zmax - zmin) 65535).
// A height outside [zmin, zmax] [m] or a non-finite one -> InputError; no silent clamping.
void writePng16(const std::string& path, const scm::ElevationGrid& g, double zmin, double zmax);

}  // namespace scm::io
