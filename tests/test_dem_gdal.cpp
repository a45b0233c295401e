// io/dem_gdal: rasters read through GDAL, with their georeferencing. The shipped GeoTIFF is
// checked against the formula that made it (scripts/make_geotiff.py); the other files are
// ESRI ASCII grids written here (GDAL reads them too), so GDAL's reading is also checked
// against scm's own ESRI reader.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/errors.hpp"
#include "io/dem.hpp"
#include "io/dem_gdal.hpp"
#include "test_support.hpp"

namespace {

using scm::testing::contains;
using scm::testing::inputErrorOf;
using scm::testing::writeFile;

struct TempDir : scm::testing::TempDir {
  TempDir() : scm::testing::TempDir("scm_dem_gdal") {}
};

// scripts/make_geotiff.py's heights at (X, Y), metres from the patch's centre.
double ridge(double X, double Y) {
  return 1350.0 + 0.06 * std::exp(-std::pow((X - 0.3) / 0.25, 2)) +
         0.005 * std::sin(2 * std::numbers::pi * (X + 0.4 * Y) / 0.35);
}

// A 6 x 5 grid, first row north, heights distinct and not bilinear: a flip or shift shows.
std::string asc(const std::string& nodataValue = "-9999", int holeRow = -1, int holeCol = -1) {
  std::ostringstream s;
  s << "ncols 6\nnrows 5\nxllcorner 500000\nyllcorner 4000000\ncellsize 0.5\nNODATA_value " << nodataValue << "\n";
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 6; ++c)
      s << (r == holeRow && c == holeCol ? nodataValue : std::to_string(100.0 + 1.25 * c - 0.5 * r + 0.125 * c * r * r))
        << (c < 5 ? " " : "\n");
  }
  return s.str();
}

TEST(DemGdal, ReadsTheShippedGeoTiffWithItsGeoreferencing) {
  scm::io::GdalDemOptions o;
  o.offset = {-431001.0, -4582001.0};
  o.zOffset = -1350.0;
  const scm::ElevationGrid g = scm::io::readGdalDem(SCM_SOURCE_DIR "/datasets/dem/ridge-utm33n.tif", o);
  ASSERT_EQ(g.nx, 100);
  ASSERT_EQ(g.ny, 100);
  EXPECT_NEAR(g.cell, 0.02, 1e-12);
  EXPECT_NEAR(g.x0, -0.99, 1e-6);  // the south-west pixel's centre, relative to the patch centre
  EXPECT_NEAR(g.y0, -0.99, 1e-6);
  double worst = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double X = g.x0 + i * g.cell, Y = g.y0 + j * g.cell;
      worst = std::max(worst, std::abs(g.z[std::size_t(j) * 100 + std::size_t(i)] - (ridge(X, Y) - 1350.0)));
    }
  EXPECT_LT(worst, 2e-4);  // Float32 pixels near 1350 m hold 1.2e-4 m steps; 5-decimal text before
}

TEST(DemGdal, AgreesWithScmsOwnEsriReader) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("g.asc"), asc());
  const scm::ElevationGrid a = scm::io::readEsriAscii(path);
  const scm::ElevationGrid b = scm::io::readGdalDem(path, {});
  ASSERT_EQ(a.nx, b.nx);
  ASSERT_EQ(a.ny, b.ny);
  EXPECT_DOUBLE_EQ(a.cell, b.cell);
  EXPECT_DOUBLE_EQ(a.x0, b.x0);
  EXPECT_DOUBLE_EQ(a.y0, b.y0);
  for (std::size_t k = 0; k < a.z.size(); ++k) EXPECT_NEAR(a.z[k], b.z[k], 1e-9) << k;
}

TEST(DemGdal, AWindowReadsOnlyThePixelsInsideIt) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("g.asc"), asc());
  const scm::ElevationGrid all = scm::io::readGdalDem(path, {});
  scm::io::GdalDemOptions o;
  o.window = std::array<double, 4>{500000.6, 4000000.6, 500002.0, 4000002.0};  // pixel centres 0.75, 1.25, 1.75 m in
  const scm::ElevationGrid w = scm::io::readGdalDem(path, o);
  ASSERT_EQ(w.nx, 3);
  ASSERT_EQ(w.ny, 3);
  EXPECT_DOUBLE_EQ(w.x0, all.x0 + 0.5);  // one pixel in
  EXPECT_DOUBLE_EQ(w.y0, all.y0 + 0.5);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      EXPECT_DOUBLE_EQ(w.z[std::size_t(j * 3 + i)], all.z[std::size_t((j + 1) * 6 + i + 1)]);
}

TEST(DemGdal, AFinerRasterIsAveragedToTheSoilGrid) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("g.asc"), asc());
  const scm::ElevationGrid all = scm::io::readGdalDem(path, {});
  scm::io::GdalDemOptions o;
  o.window = std::array<double, 4>{500000.0, 4000000.5, 500002.0, 4000002.5};  // 4 x 4 pixels
  o.finestCell = 1.0;                                                         // twice the pixel
  const scm::ElevationGrid g = scm::io::readGdalDem(path, o);
  ASSERT_EQ(g.nx, 2);
  ASSERT_EQ(g.ny, 2);
  EXPECT_DOUBLE_EQ(g.cell, 1.0);
  EXPECT_DOUBLE_EQ(g.x0, all.x0 + 0.25);  // the centre of the first 2 x 2 block
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      double mean = 0.0;
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) mean += 0.25 * all.z[std::size_t((1 + 2 * j + b) * 6 + 2 * i + a)];
      EXPECT_NEAR(g.z[std::size_t(j * 2 + i)], mean, 1e-9);
    }
}

TEST(DemGdal, RefusesHolesDegreesBadWindowsAndNonRasters) {
  TempDir tmp;
  const std::string hole = writeFile(tmp.file("hole.asc"), asc("-9999", 2, 3));
  std::string e = inputErrorOf([&] { scm::io::readGdalDem(hole, {}); });
  EXPECT_TRUE(contains(e, "hole.asc") && contains(e, "row 3 col 4") && contains(e, "NODATA")) << e;

  const std::string geo = writeFile(tmp.file("geo.asc"), asc());
  writeFile(tmp.file("geo.prj"),
            "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],PRIMEM[\"Greenwich\",0],"
            "UNIT[\"degree\",0.0174532925199433]]");
  e = inputErrorOf([&] { scm::io::readGdalDem(geo, {}); });
  EXPECT_TRUE(contains(e, "field 'crs'") && contains(e, "geographic")) << e;

  scm::io::GdalDemOptions o;
  o.window = std::array<double, 4>{0.0, 0.0, 10.0, 10.0};
  const std::string ok = writeFile(tmp.file("ok.asc"), asc());
  e = inputErrorOf([&] { scm::io::readGdalDem(ok, o); });
  EXPECT_TRUE(contains(e, "field 'window'") && contains(e, "fewer than 2 x 2")) << e;
  o = {};
  o.band = 2;
  e = inputErrorOf([&] { scm::io::readGdalDem(ok, o); });
  EXPECT_TRUE(contains(e, "field 'band' = 2") && contains(e, "1 band")) << e;

  const std::string junk = writeFile(tmp.file("junk.tif"), "not a raster at all");
  e = inputErrorOf([&] { scm::io::readGdalDem(junk, {}); });
  EXPECT_TRUE(contains(e, "junk.tif") && contains(e, "GDAL cannot open it")) << e;
  // A VRT could point anywhere: its driver is not among those offered.
  const std::string vrt = writeFile(tmp.file("g.vrt"), "<VRTDataset rasterXSize=\"6\" rasterYSize=\"5\"><VRTRasterBand "
                                    "dataType=\"Float64\" band=\"1\"><SimpleSource><SourceFilename>" + ok +
                                    "</SourceFilename></SimpleSource></VRTRasterBand></VRTDataset>");
  EXPECT_NO_THROW(scm::io::readGdalDem(ok, {}));
  e = inputErrorOf([&] { scm::io::readGdalDem(vrt, {}); });
  EXPECT_TRUE(contains(e, "g.vrt") && contains(e, "formats scm reads")) << e;
  e = inputErrorOf([&] { scm::io::readGdalDem(tmp.file("none.tif"), {}); });
  EXPECT_TRUE(contains(e, "none.tif")) << e;
}

}  // namespace

// GDAL's ESRI ASCII driver reads "abc" as 0, shifts the values after a short row and ignores
// extra ones; through scm each of these is an error naming the file, the row and the column.
TEST(DemGdal, AGarbledAsciiGridIsRefusedNotReadAsZeros) {
  const TempDir dir;
  const std::string head = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
  const struct {
    const char* name;
    std::string body, expect;
  } cases[] = {{"garbled.asc", "1 2 abc\n4 5 6\n", "row 1 col 3"},
               {"short.asc", "1 2\n4 5 6\n", "row 2 col 3"},
               {"long.asc", "1 2 3\n4 5 6 7\n", "7"}};
  for (const auto& c : cases) {
    const std::string path = dir.file(c.name);
    writeFile(path, head + c.body);
    const std::string msg = inputErrorOf([&] { scm::io::readGdalDem(path, {}); });
    EXPECT_TRUE(contains(msg, path)) << msg;
    EXPECT_TRUE(contains(msg, c.expect)) << c.name << ": " << msg;
  }
}
