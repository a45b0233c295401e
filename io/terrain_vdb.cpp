#include "io/terrain_vdb.hpp"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/region_heights.hpp"
#include "io/temporary_path.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;


void initialiseOnce() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::Coord node(std::int64_t i, std::int64_t j, std::int64_t k = 0) {
  return openvdb::Coord(openvdb::Int32(i), openvdb::Int32(j), openvdb::Int32(k));
}

void addCommonMeta(openvdb::MetaMap& meta, const Model& m) {
  meta.insertMeta("scm_spacing_m", openvdb::DoubleMetadata(m.grid.spacing));
  meta.insertMeta("scm_origin_x_m", openvdb::DoubleMetadata(m.grid.x0));
  meta.insertMeta("scm_origin_y_m", openvdb::DoubleMetadata(m.grid.y0));
  meta.insertMeta("scm_soil", openvdb::StringMetadata(m.soil.name));
  meta.insertMeta("scm_units", openvdb::StringMetadata("m"));
}

openvdb::FloatGrid::Ptr makeGrid(const std::string& name, float background, const openvdb::math::Transform::Ptr& xf,
                                 const Model& m) {
  auto g = openvdb::FloatGrid::create(background);
  g->setName(name);
  g->setTransform(xf);
  g->setGridClass(openvdb::GRID_UNKNOWN);
  g->setSaveFloatAsHalf(false);  // float32 is the export format
  addCommonMeta(*g, m);
  return g;
}

void writeHeight(openvdb::FloatGrid& g, const RegionHeights& s, const TerrainRegion& r) {
  auto acc = g.getAccessor();
  for (std::int64_t j = r.j0; j <= r.j1; ++j)
    for (std::int64_t i = r.i0; i <= r.i1; ++i) acc.setValue(node(i, j), float(s.h(i, j)));
}

void writeDelta(openvdb::FloatGrid& g, const GridSpec& grid, const HeightField& f) {
  auto acc = g.getAccessor();
  f.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny) return;
    acc.setValueOn(node(i, j), float(HeightField::toMetres(u)));  // setValueOn: a zero offset stays active
  });
}

// Band half-width [m] as float, rounded up: OpenVDB's level-set check wants background >= hw d.
float bandHalfWidth(double halfWidth, double d) {
  float w = float(halfWidth * d);
  if (double(w) < halfWidth * d) w = std::nextafter(w, std::numeric_limits<float>::infinity());
  return w;
}

std::int64_t floor8(std::int64_t k) { return (k >> 3) * 8; }  // arithmetic shift: floors negatives too

// The narrow band, then the signs of the inactive values (see the header): a closed soil block.
void writeSurface(openvdb::FloatGrid& g, const RegionHeights& s, double d, const TerrainRegion& r,
                  double halfWidth, const std::string& path) {
  const float w = bandHalfWidth(halfWidth, d);  // [m]
  const std::int64_t nxr = r.i1 - r.i0 + 1, nyr = r.j1 - r.j0 + 1;
  std::vector<std::int32_t> kBottom(std::size_t(nxr * nyr));  // lowest band voxel per column
  auto col = [&](std::int64_t i, std::int64_t j) { return std::size_t((j - r.j0) * nxr + (i - r.i0)); };
  const double kLimit = double(std::int64_t(1) << 30);  // VDB coordinates are 32-bit

  auto acc = g.getAccessor();
  for (std::int64_t j = r.j0; j <= r.j1; ++j)
    for (std::int64_t i = r.i0; i <= r.i1; ++i) {
      const double hc = s.h(i, j);
      double lo = hc, hi = hc;
      double slope[2] = {0.0, 0.0};  // dh/dx, dh/dy [-]
      const std::int64_t di[2][2] = {{1, 0}, {0, 1}};
      for (int a = 0; a < 2; ++a) {
        const std::int64_t ip = i + di[a][0], jp = j + di[a][1], im = i - di[a][0], jm = j - di[a][1];
        const bool hp = s.has(ip, jp), hm = s.has(im, jm);
        const double vp = hp ? s.h(ip, jp) : hc, vm = hm ? s.h(im, jm) : hc;
        lo = std::min({lo, vp, vm});
        hi = std::max({hi, vp, vm});
        const int steps = int(hp) + int(hm);
        if (steps > 0) slope[a] = (vp - vm) / (steps * d);
      }
      const double cosSlope = 1.0 / std::sqrt(1.0 + slope[0] * slope[0] + slope[1] * slope[1]);
      const double kbD = std::floor(lo / d - halfWidth), ktD = std::ceil(hi / d + halfWidth);
      if (!(std::abs(kbD) < kLimit && std::abs(ktD) < kLimit))
        throwInput(path, "surface", formatValue(hc) + " m",
                   "height / spacing is outside the 32-bit VDB index range of the level set");
      const auto kb = std::int64_t(kbD), kt = std::int64_t(ktD);
      kBottom[col(i, j)] = std::int32_t(kb);
      for (std::int64_t k = kb; k <= kt; ++k) {
        const double dist = (double(k) * d - hc) * cosSlope;
        acc.setValue(node(i, j, k), float(std::clamp(dist, -double(w), double(w))));
      }
    }

  // Inactive voxels inside the band's leaves: below a region column's band = soil (-w).
  for (auto leaf = g.tree().beginLeaf(); leaf; ++leaf) {
    for (auto it = leaf->beginValueOff(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const bool inRegion = c.x() >= r.i0 && c.x() <= r.i1 && c.y() >= r.j0 && c.y() <= r.j1;
      it.setValue(inRegion && c.z() < kBottom[col(c.x(), c.y())] ? -w : w);
    }
  }

  // Below the lowest leaf of each 8 x 8 column of leaves: soil tiles down to the block's bottom.
  const std::int64_t L0 = r.i0 >> 3, L1 = r.i1 >> 3, M0 = r.j0 >> 3, M1 = r.j1 >> 3;
  std::vector<std::int64_t> leafBottom(std::size_t((L1 - L0 + 1) * (M1 - M0 + 1)),
                                       std::numeric_limits<std::int64_t>::max());
  std::int64_t globalBottom = std::numeric_limits<std::int64_t>::max();
  for (std::int64_t j = r.j0; j <= r.j1; ++j)
    for (std::int64_t i = r.i0; i <= r.i1; ++i) {
      auto& lb = leafBottom[std::size_t(((j >> 3) - M0) * (L1 - L0 + 1) + ((i >> 3) - L0))];
      lb = std::min<std::int64_t>(lb, floor8(kBottom[col(i, j)]));
      globalBottom = std::min(globalBottom, lb);
    }
  const std::int64_t blockBottom = globalBottom - 8;
  for (std::int64_t M = M0; M <= M1; ++M)
    for (std::int64_t L = L0; L <= L1; ++L) {
      const std::int64_t top = leafBottom[std::size_t((M - M0) * (L1 - L0 + 1) + (L - L0))] - 1;
      g.tree().fill(openvdb::CoordBBox(node(L * 8, M * 8, blockBottom), node(L * 8 + 7, M * 8 + 7, top)), -w,
                    /*active=*/false);
    }
}

[[noreturn]] void failWrite(const std::string& path, const fs::path& tmp, const std::string& why) {
  std::error_code ec;
  fs::remove(tmp, ec);
  throwInput(path, "vdb", path, "cannot write VDB file: " + why);
}

}  // namespace

TerrainRegion touchedRegion(const HeightField& field, const GridSpec& grid, int margin) {
  if (margin < 0) throwInput("terrain region", "margin", std::to_string(margin), "must be >= 0 nodes");
  std::int64_t i0 = std::numeric_limits<std::int64_t>::max(), j0 = i0;
  std::int64_t i1 = std::numeric_limits<std::int64_t>::min(), j1 = i1;
  field.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t) {
    if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny) return;
    i0 = std::min(i0, i);
    j0 = std::min(j0, j);
    i1 = std::max(i1, i);
    j1 = std::max(j1, j);
  });
  if (i1 < i0) return TerrainRegion{0, 0, -1, -1, true};
  return TerrainRegion{std::max<std::int64_t>(0, i0 - margin), std::max<std::int64_t>(0, j0 - margin),
                       std::min(grid.nx - 1, i1 + margin), std::min(grid.ny - 1, j1 + margin), false};
}

void writeTerrainVdb(const std::string& path, const Model& model, const HeightField& field,
                     const TerrainVdbOptions& opt) {
  withSource(path, "terrain.", [&] { validateGrid(model.grid); });
  if (opt.margin < 0) throwInput(path, "margin", std::to_string(opt.margin), "must be >= 0 nodes");
  if (!(std::isfinite(opt.levelSetHalfWidth) && opt.levelSetHalfWidth >= 1.0))
    throwInput(path, "levelSetHalfWidth", formatValue(opt.levelSetHalfWidth), "must be a finite number >= 1 voxel");
  initialiseOnce();

  const TerrainRegion region = touchedRegion(field, model.grid, opt.margin);
  const double d = model.grid.spacing;
  // Index (i, j, k) -> world (x0 + i d, y0 + j d, k d): scale first, then translate.
  auto xf = openvdb::math::Transform::createLinearTransform(d);
  xf->postTranslate(openvdb::Vec3d(model.grid.x0, model.grid.y0, 0.0));

  openvdb::GridPtrVec grids;
  auto height = makeGrid("height", 0.0f, xf, model);
  std::optional<RegionHeights> heights;
  if (!region.empty) {
    heights.emplace(model, field, region);
    writeHeight(*height, *heights, region);
  }
  grids.push_back(height);
  auto delta = makeGrid("delta", 0.0f, xf, model);
  writeDelta(*delta, model.grid, field);
  grids.push_back(delta);
  if (opt.levelSet) {
    auto surface = makeGrid("surface", bandHalfWidth(opt.levelSetHalfWidth, d), xf, model);
    surface->setGridClass(openvdb::GRID_LEVEL_SET);
    if (heights) writeSurface(*surface, *heights, d, region, opt.levelSetHalfWidth, path);
    grids.push_back(surface);
  }

  openvdb::MetaMap meta;
  addCommonMeta(meta, model);
  meta.insertMeta("scm_region_empty", openvdb::BoolMetadata(region.empty));
  if (!region.empty) {
    meta.insertMeta("scm_region_i0", openvdb::Int64Metadata(region.i0));
    meta.insertMeta("scm_region_j0", openvdb::Int64Metadata(region.j0));
    meta.insertMeta("scm_region_i1", openvdb::Int64Metadata(region.i1));
    meta.insertMeta("scm_region_j1", openvdb::Int64Metadata(region.j1));
    meta.insertMeta("scm_margin", openvdb::Int64Metadata(opt.margin));
  }

  const fs::path final(path);
  const fs::path tmp = temporarySibling(final);
  try {
    openvdb::io::File(tmp.string()).write(grids, meta);
    // File::write does not report a failed flush: read the header and grid table back (cheap,
    // no trees) before renaming.
    openvdb::io::File check(tmp.string());
    check.open();
    const std::size_t n = check.readAllGridMetadata()->size();
    check.close();
    if (n != grids.size()) failWrite(path, tmp, "read back " + std::to_string(n) + " grids");
  } catch (const scm::InputError&) {
    throw;
  } catch (const std::exception& e) {
    failWrite(path, tmp, e.what());
  }
  std::error_code ec;
  fs::rename(tmp, final, ec);
  if (ec) failWrite(path, tmp, "cannot move file into place: " + ec.message());
}

}  // namespace scm::io
