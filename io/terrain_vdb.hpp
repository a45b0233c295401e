#pragma once
// Terrain snapshots as OpenVDB files (.vdb) for Houdini, Blender and vdb_* tools. This header
// does not include OpenVDB: only terrain_vdb.cpp pays for it.
//
// File layout (all grids share one transform):
//   index (i, j, k) -> world (x0 + i d, y0 + j d, k d) [m]; i, j are the global soil-grid node
//   indices (engine/terrain.hpp), so voxel (i, j, 0) sits at node (i, j) on the plane z = 0.
//   OpenVDB places integer index coordinates at voxel centres: a voxel's value belongs to
//   its centre, i.e. to the node itself, not to a cell corner.
//   - "height"  FloatGrid, class unknown (GRID_UNKNOWN): absolute surface height
//     h = h0 + (h - h0) [m] at voxel (i, j, 0), active for every node of the touched region
//     (see touchedRegion); background 0 means "not written", not a height. This is the layout
//     of a Houdini heightfield (a 2-D float volume named "height" one voxel thick, value =
//     height); scm is z-up, Houdini heightfields are y-up: rotate on import.
//     float32: at 1000 m its steps are ~6e-5 m, so read "delta" for sinkage, not height - h0.
//   - "delta"   FloatGrid, class unknown: h - h0 [m] at voxel (i, j, 0), active at the touched
//     nodes inside the terrain only (a touched node whose offset is 0 is still active);
//     background 0 (= untouched).
//   - "surface" (optional) FloatGrid, class GRID_LEVEL_SET: signed distance [m] to the surface
//     z = h(x, y), negative below (soil), positive above (air), at voxels (i, j, k). Not an
//     exact distance: the vertical offset z - h times cos(slope) (the distance to the tangent
//     plane, slope from central differences of h), clamped to +-w, w = levelSetHalfWidth d
//     (also the background). Active band per column: from w below the lowest to w above the
//     highest of the node's and its 4 neighbours' heights, so a steep wall has no gap. Below
//     the band the soil inside the region is a closed block: inactive values read -w down to
//     the bottom of the block (one 8-voxel leaf below the lowest band, on leaf boundaries),
//     +w everywhere else (the block's sides run along the region edge, rounded out to 8-voxel
//     leaf boundaries below the band). Values are clamped there, not distances.
//   Metadata, on the file and on every grid: "scm_spacing_m" (double, d), "scm_origin_x_m",
//   "scm_origin_y_m" (double, x0, y0), "scm_soil" (string, soil name), "scm_units" = "m";
//   on the file also "scm_region_empty" (bool), and when it is false "scm_region_i0",
//   "scm_region_j0", "scm_region_i1", "scm_region_j1" (int64, inclusive node bounds of
//   "height") and "scm_margin" (int64).
#include <cstdint>
#include <string>

#include "engine/height_field.hpp"
#include "engine/model.hpp"

namespace scm::io {

struct TerrainVdbOptions {
  int margin = 8;                  // untouched nodes [count] written around the touched region, >= 0
  bool levelSet = false;           // also write the narrow-band level set "surface"
  double levelSetHalfWidth = 3.0;  // [voxels], finite and >= 1
};

// Writes `path` (a .vdb file) atomically: a temporary file beside it, renamed into place, so a
// failure leaves nothing half-written. Heights are computed in double and stored as float32.
// Nothing touched: "height" (and "surface") with no active voxels and an empty "delta".
// Bad options or grid, or a file that cannot be written -> scm::InputError naming the path.
void writeTerrainVdb(const std::string& path, const scm::Model& model, const scm::HeightField& field,
                     const TerrainVdbOptions& opt = {});

struct TerrainRegion {
  std::int64_t i0, j0, i1, j1;  // inclusive node-index bounds
  bool empty;                   // nothing touched inside the terrain (bounds then 0, 0, -1, -1)
};

// Bounding box of the touched nodes inside the terrain, grown by `margin` nodes on every side
// and clipped to [0, nx - 1] x [0, ny - 1]. Touched nodes outside the terrain are ignored.
TerrainRegion touchedRegion(const scm::HeightField& field, const scm::GridSpec& grid, int margin);

}  // namespace scm::io
