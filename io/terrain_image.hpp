#pragma once
// A quick-look picture of the deformed terrain: colour-mapped sinkage over a hillshade.
#include <string>

#include "engine/height_field.hpp"
#include "engine/model.hpp"

namespace scm::io {

// Writes `path` as an 8-bit RGB PNG of the touched region (io/terrain_vdb.hpp: touchedRegion
// with `margin` nodes [count], >= 0), atomically (temporary file beside it, then rename).
//  - one pixel per node, north (largest y) at the top, east to the right; a region wider or
//    taller than maxPixels (>= 1) is reduced by the smallest integer factor f that fits (each
//    pixel the mean colour of an f x f block of nodes; edge blocks may be partial);
//  - colour: delta = h - h0 on a diverging map symmetric about 0, white at 0, blue (59, 76, 192)
//    at -R (ruts), red (180, 4, 38) at +R (heaps), R = max |delta| over the touched nodes;
//  - times a hillshade of h (sun in the north-west, 45 deg up; Lambert; no vertical
//    exaggeration), scaled so level ground is 0.85 and slopes facing the sun brighten up to 1;
//  - tEXt chunks: "scm_delta_range_m" = R [m] ("%.17g", round-trips to the double),
//    "scm_downsample" = f, "scm_region" = "i0 j0 i1 j1" (inclusive node bounds) or "empty".
// Nothing touched: a 1 x 1 image of level ground at delta 0, R = 0.
// Bad arguments or grid, or a file that cannot be written -> scm::InputError naming the path.
void writeTerrainPng(const std::string& path, const scm::Model& model, const scm::HeightField& field, int margin = 8,
                     int maxPixels = 2048);

}  // namespace scm::io
