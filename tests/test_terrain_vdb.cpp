// io/terrain_vdb and io/terrain_image: terrain snapshots as .vdb (read back with OpenVDB and
// with the external vdb_print) and as a colour-mapped, hillshaded PNG (read back with libpng).
#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Diagnostics.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "test_support.hpp"
#include "engine/height_field.hpp"
#include "engine/model.hpp"
#include "io/terrain_image.hpp"
#include "io/terrain_vdb.hpp"

namespace {

using scm::testing::inputErrorOf;

struct TempDir : scm::testing::TempDir {
  TempDir() : scm::testing::TempDir("scm_terrain_vdb") {}
};

namespace fs = std::filesystem;


constexpr double kBaseZ = 1000.0;  // flat base [m]: absolute heights far from 0
constexpr double kD = 0.01;        // spacing [m]
constexpr double kX0 = -5.0, kY0 = -5.0;
constexpr std::int64_t kN = 1001;

struct Rect {
  std::int64_t i0, j0, i1, j1;  // inclusive
};
// Rut west and south of the heap, so a flip of x or y in the image moves colours.
constexpr Rect kRut{480, 500, 499, 509};
constexpr Rect kHeap{505, 520, 512, 529};

double rutOffset(std::int64_t i, std::int64_t) { return -0.02012345678 - 1.1e-4 * double(i - kRut.i0); }  // [m]
double heapOffset(std::int64_t, std::int64_t j) { return 0.008 + 1e-4 * double(j - kHeap.j0); }  // [m]

scm::Model makeModel() {
  scm::Model m;
  m.soil.name = "test sand";
  m.soil.n = 1.1;
  m.soil.kphi = 1e6;
  m.grid.spacing = kD;
  m.grid.x0 = kX0;
  m.grid.y0 = kY0;
  m.grid.nx = kN;
  m.grid.ny = kN;
  m.base = scm::BaseSurface::flat(kBaseZ);
  return m;
}

// Rut and heap; returns the offsets actually stored [m] (after fixed-point rounding).
std::map<std::pair<std::int64_t, std::int64_t>, double> fillRutAndHeap(scm::HeightField& f) {
  std::map<std::pair<std::int64_t, std::int64_t>, double> set;
  auto put = [&](const Rect& r, double (*offset)(std::int64_t, std::int64_t)) {
    for (std::int64_t j = r.j0; j <= r.j1; ++j)
      for (std::int64_t i = r.i0; i <= r.i1; ++i) {
        const std::int32_t u = scm::HeightField::toUnits(offset(i, j));
        f.setOffset(i, j, u);
        set[{i, j}] = scm::HeightField::toMetres(u);
      }
  };
  put(kRut, rutOffset);
  put(kHeap, heapOffset);
  return set;
}

Rect bboxOf(const Rect& a, const Rect& b) {
  return {std::min(a.i0, b.i0), std::min(a.j0, b.j0), std::max(a.i1, b.i1), std::max(a.j1, b.j1)};
}


struct VdbFile {
  openvdb::MetaMap::Ptr meta;
  std::map<std::string, openvdb::FloatGrid::Ptr> grids;
};

VdbFile readVdb(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  VdbFile out;
  out.meta = file.getMetadata();
  const openvdb::GridPtrVecPtr grids = file.getGrids();  // keep the vector alive while iterating
  for (auto& base : *grids) out.grids[base->getName()] = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  file.close();
  return out;
}

openvdb::Coord c3(std::int64_t i, std::int64_t j, std::int64_t k = 0) {
  return openvdb::Coord(openvdb::Int32(i), openvdb::Int32(j), openvdb::Int32(k));
}

// --- libpng reader (setjmp in small functions whose locals are all trivial) -----------------
struct PngIn {
  std::FILE* fp = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, colorType = 0;
  std::size_t rowBytes = 0;
};

bool readHeader(PngIn* p) {
  if (setjmp(png_jmpbuf(p->png))) return false;
  png_init_io(p->png, p->fp);
  png_read_info(p->png, p->info);
  int interlace = 0, compression = 0, filter = 0;
  png_get_IHDR(p->png, p->info, &p->width, &p->height, &p->bitDepth, &p->colorType, &interlace, &compression,
               &filter);
  p->rowBytes = png_get_rowbytes(p->png, p->info);
  return true;
}
bool readRows(PngIn* p, png_bytepp rows) {
  if (setjmp(png_jmpbuf(p->png))) return false;
  png_read_image(p->png, rows);
  png_read_end(p->png, p->info);  // text after the image lands in info too
  return true;
}

struct Png {
  bool ok = false;
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, colorType = 0;
  std::vector<png_byte> pixels;  // rows top (north) first
  std::map<std::string, std::string> text;
  std::array<int, 3> rgb(std::int64_t col, std::int64_t row) const {
    const std::size_t k = (std::size_t(row) * width + std::size_t(col)) * 3;
    return {pixels[k], pixels[k + 1], pixels[k + 2]};
  }
};

Png readPng(const std::string& path) {
  Png out;
  PngIn p;
  p.fp = std::fopen(path.c_str(), "rb");
  if (!p.fp) return out;
  p.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  p.info = p.png ? png_create_info_struct(p.png) : nullptr;
  bool ok = p.info && readHeader(&p);
  if (ok) {
    out.width = p.width;
    out.height = p.height;
    out.bitDepth = p.bitDepth;
    out.colorType = p.colorType;
    out.pixels.resize(std::size_t(p.height) * p.rowBytes);
    std::vector<png_bytep> rows(p.height);
    for (png_uint_32 r = 0; r < p.height; ++r) rows[r] = out.pixels.data() + std::size_t(r) * p.rowBytes;
    ok = readRows(&p, rows.data());
  }
  if (ok) {
    png_textp text = nullptr;
    const int n = png_get_text(p.png, p.info, &text, nullptr);
    for (int k = 0; k < n; ++k) out.text[text[k].key] = text[k].text;
  }
  png_destroy_read_struct(&p.png, p.info ? &p.info : nullptr, nullptr);
  std::fclose(p.fp);
  out.ok = ok;
  return out;
}

// --- VDB ------------------------------------------------------------------------------------

TEST(TerrainVdb, HeightDeltaAndSurfaceGridsReadBack) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  const auto set = fillRutAndHeap(field);
  const int margin = 8;
  const std::string path = tmp.file("terrain.vdb");
  scm::io::TerrainVdbOptions opt;
  opt.margin = margin;
  opt.levelSet = true;
  scm::io::writeTerrainVdb(path, model, field, opt);

  VdbFile f = readVdb(path);
  for (const char* name : {"height", "delta", "surface"}) {
    ASSERT_TRUE(f.grids.count(name)) << "grid " << name << " missing";
    const openvdb::Vec3d vs = f.grids[name]->voxelSize();
    EXPECT_NEAR(vs.x(), kD, 1e-12) << name;
    EXPECT_NEAR(vs.y(), kD, 1e-12) << name;
    EXPECT_NEAR(vs.z(), kD, 1e-12) << name;
    EXPECT_EQ(f.grids[name]->getMetadata<openvdb::StringMetadata>("scm_soil")->value(), model.soil.name) << name;
    EXPECT_EQ(f.grids[name]->metaValue<double>("scm_spacing_m"), kD) << name;
  }
  const auto& height = *f.grids["height"];
  const auto& delta = *f.grids["delta"];
  const auto& surface = *f.grids["surface"];
  EXPECT_EQ(height.getGridClass(), openvdb::GRID_UNKNOWN);
  EXPECT_EQ(delta.getGridClass(), openvdb::GRID_UNKNOWN);
  EXPECT_EQ(surface.getGridClass(), openvdb::GRID_LEVEL_SET);

  // File metadata.
  EXPECT_EQ(f.meta->metaValue<double>("scm_spacing_m"), kD);
  EXPECT_EQ(f.meta->metaValue<double>("scm_origin_x_m"), kX0);
  EXPECT_EQ(f.meta->metaValue<double>("scm_origin_y_m"), kY0);
  EXPECT_EQ(f.meta->metaValue<std::string>("scm_soil"), model.soil.name);
  EXPECT_EQ(f.meta->metaValue<std::string>("scm_units"), "m");
  EXPECT_FALSE(f.meta->metaValue<bool>("scm_region_empty"));

  // Values at a rut and a heap node. float32 at 1000 m resolves ~6e-5 m: 1e-4 allows its rounding.
  for (const auto& [i, j] : {std::pair<std::int64_t, std::int64_t>{490, 505}, {508, 525}}) {
    const double off = set.at({i, j});
    EXPECT_NEAR(height.tree().getValue(c3(i, j)), kBaseZ + off, 1e-4) << i << "," << j;
    EXPECT_NEAR(delta.tree().getValue(c3(i, j)), off, 1e-7) << i << "," << j;
    EXPECT_TRUE(delta.tree().isValueOn(c3(i, j)));
  }
  // Index -> world: voxel (i, j, 0) at node (i, j).
  for (const auto& [i, j] : {std::pair<std::int64_t, std::int64_t>{0, 0}, {490, 505}, {1000, 3}}) {
    const openvdb::Vec3d w = height.transform().indexToWorld(c3(i, j));
    EXPECT_NEAR(w.x(), kX0 + double(i) * kD, 1e-9);
    EXPECT_NEAR(w.y(), kY0 + double(j) * kD, 1e-9);
    EXPECT_NEAR(w.z(), 0.0, 1e-12);
    EXPECT_EQ(surface.transform().indexToWorld(c3(i, j, 7)), height.transform().indexToWorld(c3(i, j, 7)));
  }

  // Height covers the touched bbox + margin (away from the terrain edge), untouched nodes at h0.
  const Rect bb = bboxOf(kRut, kHeap);
  const std::int64_t w = bb.i1 - bb.i0 + 1, h = bb.j1 - bb.j0 + 1;
  EXPECT_EQ(height.activeVoxelCount(), openvdb::Index64((w + 2 * margin) * (h + 2 * margin)));
  const openvdb::CoordBBox box = height.evalActiveVoxelBoundingBox();
  EXPECT_EQ(box, openvdb::CoordBBox(c3(bb.i0 - margin, bb.j0 - margin), c3(bb.i1 + margin, bb.j1 + margin)));
  EXPECT_FLOAT_EQ(height.tree().getValue(c3(bb.i0 - margin, bb.j1 + margin)), float(kBaseZ));
  EXPECT_FALSE(height.tree().isValueOn(c3(bb.i0 - margin - 1, bb.j0)));

  // Delta: exactly the touched nodes; an untouched node inside the region is inactive and 0.
  EXPECT_EQ(delta.activeVoxelCount(), openvdb::Index64(set.size()));
  EXPECT_FALSE(delta.tree().isValueOn(c3(kRut.i0 - 1, kRut.j0)));
  EXPECT_EQ(delta.tree().getValue(c3(kRut.i0 - 1, kRut.j0)), 0.0f);
  EXPECT_FALSE(delta.tree().isValueOn(c3(502, 515)));

  auto fileRegion = [&](const char* key) { return f.meta->metaValue<openvdb::Int64>(key); };
  EXPECT_EQ(fileRegion("scm_region_i0"), bb.i0 - margin);
  EXPECT_EQ(fileRegion("scm_region_j1"), bb.j1 + margin);
}

TEST(TerrainVdb, SurfaceIsANarrowBandLevelSetOfTheDeformedSurface) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  const auto set = fillRutAndHeap(field);
  const std::string path = tmp.file("surface.vdb");
  scm::io::TerrainVdbOptions opt;
  opt.levelSet = true;
  opt.levelSetHalfWidth = 3.0;
  scm::io::writeTerrainVdb(path, model, field, opt);
  auto surface = readVdb(path).grids.at("surface");

  // OpenVDB's own checks 1-8: class, uniform voxels, background >= 3 voxels, no active tiles,
  // finite, active values within +-background, inactive values = +-background.
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*surface);
  EXPECT_EQ(check.check(8), "");
  EXPECT_GE(surface->background(), 3.0 * kD);

  // Zero crossing between the two voxels around each column's height: the linear zero is h.
  const double w = surface->background();
  for (const auto& [i, j] : {std::pair<std::int64_t, std::int64_t>{490, 505}, {508, 525}, {474, 494}}) {
    const double hTrue = kBaseZ + (set.count({i, j}) ? set.at({i, j}) : 0.0);
    const auto k = std::int64_t(std::floor(hTrue / kD));
    const double v0 = surface->tree().getValue(c3(i, j, k)), v1 = surface->tree().getValue(c3(i, j, k + 1));
    EXPECT_TRUE(surface->tree().isValueOn(c3(i, j, k)) && surface->tree().isValueOn(c3(i, j, k + 1)));
    ASSERT_LE(v0, 0.0) << i << "," << j;
    ASSERT_GT(v1, 0.0) << i << "," << j;
    EXPECT_NEAR(double(k) * kD + kD * (-v0) / (v1 - v0), hTrue, 1e-6) << i << "," << j;
    // Below the band: the soil block (-w, >= 8 voxels thick); above it and below the block: air (+w).
    EXPECT_FALSE(surface->tree().isValueOn(c3(i, j, k - 9)));
    EXPECT_FLOAT_EQ(surface->tree().getValue(c3(i, j, k - 9)), float(-w));
    EXPECT_FLOAT_EQ(surface->tree().getValue(c3(i, j, k + 20)), float(w));
    EXPECT_FLOAT_EQ(surface->tree().getValue(c3(i, j, k - 400)), float(w));
  }
  EXPECT_FLOAT_EQ(surface->tree().getValue(c3(100, 100, 99990)), float(w));
  // Each column's band spans at least halfWidth voxels either side of the surface.
  const double hRut = kBaseZ + set.at({490, 505});  // [m]
  EXPECT_TRUE(surface->tree().isValueOn(c3(490, 505, std::int64_t(std::floor(hRut / kD)) - 2)));
  EXPECT_TRUE(surface->tree().isValueOn(c3(490, 505, std::int64_t(std::ceil(hRut / kD)) + 2)));
}

TEST(TerrainVdb, SmoothDimpleSatisfiesTheEikonalCheckInsideTheRegion) {
  // Where the surface is smooth (slope <= 0.11) the tangent-plane distance is close to a true
  // distance: OpenVDB's check 9 (|grad| in [0.5, 1.5] at zero crossings) fails only on the
  // region's outermost columns, where the soil block's side jumps to +w (documented).
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  Rect touched{kN, kN, -1, -1};
  for (std::int64_t j = 460; j <= 540; ++j)
    for (std::int64_t i = 460; i <= 540; ++i) {
      const double r = std::hypot(double(i - 500), double(j - 500)) * kD;  // [m]
      if (r >= 0.3) continue;
      field.setOffset(i, j, scm::HeightField::toUnits(-0.01 * (1 + std::cos(std::numbers::pi * r / 0.3))));
      touched = {std::min(touched.i0, i), std::min(touched.j0, j), std::max(touched.i1, i), std::max(touched.j1, j)};
    }
  const std::string path = tmp.file("dimple.vdb");
  scm::io::TerrainVdbOptions opt;
  opt.levelSet = true;
  opt.margin = 4;
  scm::io::writeTerrainVdb(path, model, field, opt);
  auto surface = readVdb(path).grids.at("surface");
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*surface);
  EXPECT_EQ(check.check(8), "");
  check.checkEikonal(/*updateMask=*/true);
  const Rect region{touched.i0 - opt.margin, touched.j0 - opt.margin, touched.i1 + opt.margin, touched.j1 + opt.margin};
  std::size_t inside = 0;
  for (auto it = check.mask()->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    if (!(c.x() == region.i0 || c.x() == region.i1 || c.y() == region.j0 || c.y() == region.j1)) ++inside;
  }
  EXPECT_EQ(inside, 0u) << "non-eikonal zero crossings inside the region";
  EXPECT_GT(check.failureCount(), 0u) << "the block's sides are expected to fail the check";
}

TEST(TerrainVdb, VdbPrintListsTheGridsAndVoxelSize) {
  const char* tool = "/usr/bin/vdb_print";
  ASSERT_TRUE(fs::exists(tool)) << tool << " is missing: install it with `apt-get install -y libopenvdb-tools`";
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  fillRutAndHeap(field);
  const std::string path = tmp.file("print.vdb");
  scm::io::TerrainVdbOptions opt;
  opt.levelSet = true;
  scm::io::writeTerrainVdb(path, model, field, opt);

  const std::string cmd = std::string(tool) + " '" + path + "' -l -m 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  ASSERT_EQ(status, 0) << out;
  for (const char* name : {"Name: height", "Name: delta", "Name: surface"})
    EXPECT_NE(out.find(name), std::string::npos) << "no '" << name << "' in:\n" << out;
  // vdb_print -l prints "voxel size: 0.01" under each grid's "Transform:" (one number for
  // uniform voxels).
  std::size_t count = 0;
  for (std::size_t at = out.find("voxel size: 0.01\n"); at != std::string::npos;
       at = out.find("voxel size: 0.01\n", at + 1))
    ++count;
  EXPECT_EQ(count, 3u) << out;
  EXPECT_NE(out.find("scm_soil: " + model.soil.name), std::string::npos) << out;
  EXPECT_NE(out.find("class: level set"), std::string::npos) << out;
}

TEST(TerrainVdb, UnwritablePathThrowsAndLeavesNothing) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  fillRutAndHeap(field);
  const std::string path = tmp.file("no/such/dir/terrain.vdb");
  const std::string msg = inputErrorOf([&] { scm::io::writeTerrainVdb(path, model, field); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(tmp.path()));

  scm::io::TerrainVdbOptions bad;
  bad.margin = -1;
  EXPECT_NE(inputErrorOf([&] { scm::io::writeTerrainVdb(tmp.file("a.vdb"), model, field, bad); }).find("margin"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(TerrainVdb, ReplacesAnExistingFileAtomically) {
  TempDir tmp;
  const scm::Model model = makeModel();
  const std::string path = tmp.file("t.vdb");
  scm::HeightField a;
  a.setOffset(10, 10, scm::HeightField::toUnits(-0.01));
  scm::io::writeTerrainVdb(path, model, a);
  scm::HeightField b;
  fillRutAndHeap(b);
  scm::io::writeTerrainVdb(path, model, b);
  const VdbFile f = readVdb(path);
  EXPECT_EQ(f.grids.at("delta")->tree().getValue(c3(10, 10)), 0.0f);
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);  // no temp left
}

TEST(TerrainVdb, EmptyFieldWritesGridsWithoutActiveVoxels) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  const std::string path = tmp.file("empty.vdb");
  scm::io::TerrainVdbOptions opt;
  opt.levelSet = true;
  scm::io::writeTerrainVdb(path, model, field, opt);
  const VdbFile f = readVdb(path);
  for (const char* name : {"height", "delta", "surface"}) {
    ASSERT_TRUE(f.grids.count(name)) << name;
    EXPECT_EQ(f.grids.at(name)->activeVoxelCount(), 0u) << name;
  }
  EXPECT_TRUE(f.meta->metaValue<bool>("scm_region_empty"));
  EXPECT_TRUE(scm::io::touchedRegion(field, model.grid, 8).empty);
}

TEST(TerrainVdb, RegionIsClippedToTheTerrain) {
  const scm::Model model = makeModel();
  scm::HeightField field;
  field.setOffset(2, kN - 3, scm::HeightField::toUnits(-0.01));
  field.setOffset(40, kN - 30, scm::HeightField::toUnits(0.01));
  field.setOffset(-5, 20, scm::HeightField::toUnits(0.01));  // outside the terrain: ignored
  const scm::io::TerrainRegion r = scm::io::touchedRegion(field, model.grid, 8);
  EXPECT_FALSE(r.empty);
  EXPECT_EQ(r.i0, 0);
  EXPECT_EQ(r.i1, 48);
  EXPECT_EQ(r.j0, kN - 38);
  EXPECT_EQ(r.j1, kN - 1);
}

// --- PNG ------------------------------------------------------------------------------------

TEST(TerrainImage, ColourMappedHillshadeOfTheTouchedRegion) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  const auto set = fillRutAndHeap(field);
  const int margin = 8;
  const std::string path = tmp.file("terrain.png");
  scm::io::writeTerrainPng(path, model, field, margin);
  ASSERT_TRUE(fs::exists(path));
  const Png png = readPng(path);
  ASSERT_TRUE(png.ok) << "libpng could not read " << path;

  const Rect bb = bboxOf(kRut, kHeap);
  const std::int64_t i0 = bb.i0 - margin, j1 = bb.j1 + margin;
  EXPECT_EQ(png.width, png_uint_32(bb.i1 - bb.i0 + 1 + 2 * margin));
  EXPECT_EQ(png.height, png_uint_32(bb.j1 - bb.j0 + 1 + 2 * margin));
  EXPECT_EQ(png.bitDepth, 8);
  EXPECT_EQ(png.colorType, PNG_COLOR_TYPE_RGB);

  // Pixel (col, row) = node (i0 + col, j1 - row): north at the top.
  auto px = [&](std::int64_t i, std::int64_t j) { return png.rgb(i - i0, j1 - j); };
  const auto rut = px(490, 505), heap = px(508, 525), level = px(474, 494);
  EXPECT_GT(rut[2] - rut[0], heap[2] - heap[0]) << "rut should be bluer than heap";
  EXPECT_GT(rut[2], rut[0]);
  EXPECT_GT(heap[0], heap[2]);
  EXPECT_EQ(level[0], level[2]) << "level ground is neutral";
  // Hillshade, sun in the north-west: the rut's south edge faces north (lit), its north edge
  // faces south (in shade).
  const auto south = px(490, kRut.j0), north = px(490, kRut.j1);
  EXPECT_GT(south[0] + south[1] + south[2], north[0] + north[1] + north[2] + 30);

  double maxAbs = 0.0;
  for (const auto& [ij, off] : set) maxAbs = std::max(maxAbs, std::abs(off));
  ASSERT_TRUE(png.text.count("scm_delta_range_m"));
  EXPECT_EQ(std::strtod(png.text.at("scm_delta_range_m").c_str(), nullptr), maxAbs);
  EXPECT_EQ(png.text.at("scm_downsample"), "1");
}

TEST(TerrainImage, LargeRegionIsDownsampledByAnIntegerFactor) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  fillRutAndHeap(field);
  const int margin = 8, maxPixels = 20;
  const std::string path = tmp.file("small.png");
  scm::io::writeTerrainPng(path, model, field, margin, maxPixels);
  const Png png = readPng(path);
  ASSERT_TRUE(png.ok);
  const Rect bb = bboxOf(kRut, kHeap);
  const std::int64_t w = bb.i1 - bb.i0 + 1 + 2 * margin, h = bb.j1 - bb.j0 + 1 + 2 * margin;
  const std::int64_t f = (std::max(w, h) + maxPixels - 1) / maxPixels;
  ASSERT_GT(f, 1);
  EXPECT_EQ(png.width, png_uint_32((w + f - 1) / f));
  EXPECT_EQ(png.height, png_uint_32((h + f - 1) / f));
  EXPECT_LE(std::max(png.width, png.height), png_uint_32(maxPixels));
  EXPECT_EQ(png.text.at("scm_downsample"), std::to_string(f));
}

TEST(TerrainImage, UnwritablePathThrowsAndLeavesNothing) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  fillRutAndHeap(field);
  const std::string path = tmp.file("missing/terrain.png");
  const std::string msg = inputErrorOf([&] { scm::io::writeTerrainPng(path, model, field); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(tmp.path()));
  EXPECT_NE(inputErrorOf([&] { scm::io::writeTerrainPng(tmp.file("b.png"), model, field, 8, 0); }).find("maxPixels"),
            std::string::npos);
}

TEST(TerrainImage, EmptyFieldWritesOnePixel) {
  TempDir tmp;
  const scm::Model model = makeModel();
  scm::HeightField field;
  const std::string path = tmp.file("empty.png");
  scm::io::writeTerrainPng(path, model, field);
  const Png png = readPng(path);
  ASSERT_TRUE(png.ok);
  EXPECT_EQ(png.width, 1u);
  EXPECT_EQ(png.height, 1u);
  EXPECT_EQ(std::strtod(png.text.at("scm_delta_range_m").c_str(), nullptr), 0.0);
  EXPECT_EQ(png.text.at("scm_region"), "empty");
}

}  // namespace
