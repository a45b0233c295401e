#pragma once
// Any raster GDAL reads (GeoTIFF, ESRI ASCII, PDS, IMG, netCDF, ...) as the base surface, with
// its georeferencing. The raster's pixel centres are its samples; the scene's world frame is
// the raster's projected frame shifted by `offset` (UTM eastings of 10^5-10^6 m would
// otherwise put the terrain far from the origin), heights shifted by `zOffset`.
#include <array>
#include <optional>
#include <string>

#include "engine/base_surface.hpp"

namespace scm::io {

struct GdalDemOptions {
  int band = 1;                                // raster band, from 1
  std::optional<std::array<double, 4>> window;  // xmin, ymin, xmax, ymax in the raster's frame [m]: only
                                               // the pixels whose centres lie inside are read
  std::array<double, 2> offset{0.0, 0.0};      // world = raster frame + offset [m]
  double zOffset = 0.0;                        // world height = raster value * zScale + zOffset [m]
  double zScale = 1.0;                         // raster units to metres (e.g. 0.001 for mm)
  double finestCell = 0.0;                     // > 0: a raster finer than this [m] is averaged
                                               // (GDAL's average resampling) to about this cell
};

// Refused with an InputError naming the file, the field and the value: a file GDAL cannot open
// as a raster, a band that is not there, a rotated or sheared geotransform, pixels that are
// not square (to 1e-6), a geographic CRS (degrees: reproject to metres, e.g. gdalwarp -t_srs),
// a window with no pixel centre inside, a NODATA or non-finite sample in what is read (a hole
// in the base surface is an input error, not a guess), heights beyond +-1e5 m, fewer than
// 2 x 2 samples. A raster without a CRS is taken to be in metres. An ESRI ASCII grid is also
// checked value by value as readEsriAscii does (GDAL's driver reads a garbled value as 0).
scm::ElevationGrid readGdalDem(const std::string& path, const GdalDemOptions& opt);

}  // namespace scm::io
