// io/dem: ESRI ASCII grids and 16-bit PNG heightmaps for the base surface, and bilinear
// sampling of what they give. Every file is written here at test time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "engine/base_surface.hpp"
#include "engine/errors.hpp"
#include "test_support.hpp"
#include "io/dem.hpp"

namespace {

using scm::testing::contains;
using scm::testing::inputErrorOf;
using scm::testing::writeFile;

struct TempDir : scm::testing::TempDir {
  TempDir() : scm::testing::TempDir("scm_dem") {}
};

namespace fs = std::filesystem;





// Heights [m] of sample (i, j), j counted from the south; not bilinear, so a misplaced
// sample or a wrong flip shows.
double heightAt(int i, int j) { return 1.25 * i - 0.5 * j + 0.125 * i * j * j + 3.0; }

struct AscSpec {
  int nx = 4, ny = 3;
  double cell = 2.5;            // [m]
  double xll = 100, yll = -50;  // [m]
  bool centre = false;          // xllcenter/yllcenter instead of *corner
  const char* eol = "\n";
  std::string nodataLine;  // e.g. "NODATA_value -9999"
};

// Rows north to south, as the format stores them; `value(i, j)` gives each cell's text.
std::string ascFile(const AscSpec& a, const std::function<std::string(int, int)>& value) {
  std::ostringstream s;
  s.precision(17);
  const char* xk = a.centre ? "xllcenter" : "xllcorner";
  const char* yk = a.centre ? "yllcenter" : "yllcorner";
  s << "ncols " << a.nx << a.eol << "nrows " << a.ny << a.eol << xk << ' ' << a.xll << a.eol << yk << ' ' << a.yll
    << a.eol << "cellsize " << a.cell << a.eol;
  if (!a.nodataLine.empty()) s << a.nodataLine << a.eol;
  for (int r = 0; r < a.ny; ++r) {
    const int j = a.ny - 1 - r;
    for (int i = 0; i < a.nx; ++i) s << (i ? " " : "") << value(i, j);
    s << a.eol;
  }
  return s.str();
}

std::string numberText(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string defaultValue(int i, int j) { return numberText(heightAt(i, j)); }

}  // namespace

TEST(Dem, EsriAsciiCornerOriginIsCellCentreAndRowsFlip) {
  TempDir tmp;
  const AscSpec a;
  const std::string path = writeFile(tmp.file("grid.asc"), ascFile(a, defaultValue));
  const scm::ElevationGrid g = scm::io::readEsriAscii(path);
  ASSERT_EQ(g.nx, a.nx);
  ASSERT_EQ(g.ny, a.ny);
  EXPECT_DOUBLE_EQ(g.cell, a.cell);
  EXPECT_DOUBLE_EQ(g.x0, a.xll + 0.5 * a.cell);
  EXPECT_DOUBLE_EQ(g.y0, a.yll + 0.5 * a.cell);
  ASSERT_EQ(g.z.size(), std::size_t(a.nx * a.ny));
  for (int j = 0; j < a.ny; ++j)
    for (int i = 0; i < a.nx; ++i) EXPECT_DOUBLE_EQ(g.z[std::size_t(j * a.nx + i)], heightAt(i, j)) << i << ',' << j;
  // The first value in the file is the north-west sample (0, ny - 1).
  EXPECT_DOUBLE_EQ(g.z[std::size_t((a.ny - 1) * a.nx)], heightAt(0, a.ny - 1));
}

TEST(Dem, EsriAsciiCentreOriginCrlfAndUpperCaseKeywords) {
  TempDir tmp;
  AscSpec a;
  a.centre = true;
  a.eol = "\r\n";
  a.nodataLine = "NODATA_value -9999";
  std::string text = ascFile(a, defaultValue);
  for (const char* key : {"ncols", "nrows", "cellsize"}) {
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos);
    for (std::size_t k = at; k < at + std::strlen(key); ++k) text[k] = char(std::toupper(text[k]));
  }
  const std::string path = writeFile(tmp.file("centre.asc"), text);
  const scm::ElevationGrid g = scm::io::readEsriAscii(path);
  EXPECT_DOUBLE_EQ(g.x0, a.xll);
  EXPECT_DOUBLE_EQ(g.y0, a.yll);
  for (int j = 0; j < a.ny; ++j)
    for (int i = 0; i < a.nx; ++i) EXPECT_DOUBLE_EQ(g.z[std::size_t(j * a.nx + i)], heightAt(i, j)) << i << ',' << j;
}

TEST(Dem, EsriAsciiNodataNamesRowAndColumn) {
  TempDir tmp;
  AscSpec a;
  a.nodataLine = "NODATA_value -9999";
  const int badI = 2, badJ = 1;  // file row ny - badJ, file column badI + 1 (both from 1)
  const std::string path = writeFile(tmp.file("hole.asc"), ascFile(a, [&](int i, int j) {
                                       return i == badI && j == badJ ? std::string("-9999") : defaultValue(i, j);
                                     }));
  const std::string msg = inputErrorOf([&] { scm::io::readEsriAscii(path); });
  const std::string where = "row " + std::to_string(a.ny - badJ) + " col " + std::to_string(badI + 1);
  EXPECT_TRUE(contains(msg, where)) << msg;
  EXPECT_TRUE(contains(msg, "-9999")) << msg;
  EXPECT_TRUE(contains(msg, path)) << msg;
}

TEST(Dem, EsriAsciiTruncatedFileNamesTheFirstMissingCell) {
  TempDir tmp;
  const AscSpec a;
  std::string text = ascFile(a, defaultValue);
  // Drop the last two values.
  for (int k = 0; k < 2; ++k) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    text.erase(text.find_last_of(" \n") + 1);
  }
  const std::string path = writeFile(tmp.file("short.asc"), text);
  const std::string msg = inputErrorOf([&] { scm::io::readEsriAscii(path); });
  const int missing = a.nx * a.ny - 2;  // file order index of the first absent value
  const std::string where = "row " + std::to_string(missing / a.nx + 1) + " col " + std::to_string(missing % a.nx + 1);
  EXPECT_TRUE(contains(msg, where)) << msg;
  EXPECT_TRUE(contains(msg, path)) << msg;
}

TEST(Dem, EsriAsciiBadHeadersAndValues) {
  TempDir tmp;
  const AscSpec a;
  const std::string good = ascFile(a, defaultValue);
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> mustName;  // field and value the message has to carry
  };
  // The first value in the file (row 1 col 1) is sample (0, ny - 1).
  auto firstValueAs = [&](const std::string& text) {
    return ascFile(a, [&](int i, int j) { return i == 0 && j == a.ny - 1 ? text : defaultValue(i, j); });
  };
  const Case cases[] = {
      {"no_ncols.asc", replaced("ncols 4\n", ""), {"ncols"}},
      {"word_ncols.asc", replaced("ncols 4", "ncols four"), {"ncols", "four"}},
      {"one_row.asc", replaced("nrows 3", "nrows 1"), {"nrows", "1"}},
      {"bad_cell.asc", replaced("cellsize 2.5", "cellsize -2.5"), {"cellsize", "-2.5"}},
      {"no_y.asc", replaced("yllcorner -50\n", ""), {"yllcorner"}},
      {"unknown_key.asc", replaced("cellsize", "cellsiz"), {"cellsiz"}},
      {"garbled_value.asc", firstValueAs("1.2.3"), {"row 1 col 1", "1.2.3"}},
      {"nan_value.asc", firstValueAs("nan"), {"row 1 col 1", "nan"}},
      {"extra_value.asc", good + "42\n", {"42"}},
      {"empty.asc", "", {"ncols"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = writeFile(tmp.file(c.name), c.text);
    const std::string msg = inputErrorOf([&] { scm::io::readEsriAscii(path); });
    EXPECT_TRUE(contains(msg, path)) << msg;
    for (const auto& part : c.mustName) EXPECT_TRUE(contains(msg, part)) << part << " in: " << msg;
  }
  const std::string missing = tmp.file("absent.asc");
  EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::readEsriAscii(missing); }), missing));
}

TEST(Dem, BilinearSamplingOfAnEsriGrid) {
  TempDir tmp;
  const AscSpec a;
  const std::string path = writeFile(tmp.file("grid.asc"), ascFile(a, defaultValue));
  const scm::ElevationGrid g = scm::io::readEsriAscii(path);
  const scm::BaseSurface surface = scm::BaseSurface::dem(g);
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const double x = g.x0 + (i + 0.5) * g.cell, y = g.y0 + (j + 0.5) * g.cell;  // cell midpoint [m]
      const double mean = (heightAt(i, j) + heightAt(i + 1, j) + heightAt(i, j + 1) + heightAt(i + 1, j + 1)) / 4;
      EXPECT_NEAR(surface.height(x, y), mean, 1e-12) << i << ',' << j;
      // At a node the surface is that node's sample, at its world position.
      EXPECT_NEAR(surface.height(g.x0 + i * g.cell, g.y0 + j * g.cell), heightAt(i, j), 1e-12) << i << ',' << j;
    }
}

// ---- PNG ------------------------------------------------------------------------------------
namespace {

// A minimal PNG encoder independent of libpng (stored deflate blocks), so the reader is
// checked against bytes whose meaning the test fixes, and 8-bit or colour files can be made.
std::uint32_t crc32(const std::string& data) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void putBe32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += char((v >> (8 * k)) & 0xff);
}

void putChunk(std::string& png, const char* type, const std::string& data) {
  putBe32(png, std::uint32_t(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  putBe32(png, crc32(body));
}

// rows: unfiltered scanlines, top (north) first.
std::string encodePng(std::uint32_t w, std::uint32_t h, int bitDepth, int colourType, const std::vector<std::string>& rows) {
  std::string raw;
  for (const auto& r : rows) raw += '\0' + r;  // filter type 0 (None)
  std::string z = "\x78\x01";                  // zlib header, no dictionary
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    z += char(at + n == raw.size() ? 1 : 0);  // BFINAL, BTYPE = stored
    z += char(n & 0xff);
    z += char(n >> 8);
    z += char(~n & 0xff);
    z += char((~n >> 8) & 0xff);
    z += raw.substr(at, n);
    at += n;
  } while (at < raw.size());
  std::uint32_t s1 = 1, s2 = 0;  // Adler-32 of the uncompressed data
  for (unsigned char b : raw) {
    s1 = (s1 + b) % 65521;
    s2 = (s2 + s1) % 65521;
  }
  putBe32(z, (s2 << 16) | s1);

  std::string ihdr;
  putBe32(ihdr, w);
  putBe32(ihdr, h);
  ihdr += char(bitDepth);
  ihdr += char(colourType);
  ihdr += std::string(3, '\0');  // deflate, adaptive filtering, no interlace
  std::string png = "\x89PNG\r\n\x1a\n";
  putChunk(png, "IHDR", ihdr);
  putChunk(png, "IDAT", z);
  putChunk(png, "IEND", "");
  return png;
}

// Grey value of pixel (col, row), row 0 = north; spans 0 .. 65535.
unsigned greyAt(int col, int row, int w, int h) {
  if (col == 0 && row == 0) return 65535;
  if (col == w - 1 && row == h - 1) return 0;
  return unsigned(1000 * col + 7 * row + 3);
}

std::string grey16Png(int w, int h) {
  std::vector<std::string> rows;
  for (int r = 0; r < h; ++r) {
    std::string line;
    for (int c = 0; c < w; ++c) {
      const unsigned v = greyAt(c, r, w, h);
      line += char(v >> 8);  // PNG samples are big-endian
      line += char(v & 0xff);
    }
    rows.push_back(line);
  }
  return encodePng(std::uint32_t(w), std::uint32_t(h), 16, 0, rows);
}

}  // namespace

TEST(Dem, Png16HandMadeFileOrientationAndScaling) {
  TempDir tmp;
  const int w = 5, h = 3;
  const std::string path = writeFile(tmp.file("hand16.png"), grey16Png(w, h));
  scm::io::PngDemOptions opt;
  opt.cell = 0.25;
  opt.x0 = -3;
  opt.y0 = 7;
  opt.zmin = 10;
  opt.zmax = 20;
  const scm::ElevationGrid g = scm::io::readPng16(path, opt);
  ASSERT_EQ(g.nx, w);
  ASSERT_EQ(g.ny, h);
  EXPECT_DOUBLE_EQ(g.cell, opt.cell);
  EXPECT_DOUBLE_EQ(g.x0, opt.x0);
  EXPECT_DOUBLE_EQ(g.y0, opt.y0);
  ASSERT_EQ(g.z.size(), std::size_t(w * h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double want = opt.zmin + greyAt(i, h - 1 - j, w, h) / 65535.0 * (opt.zmax - opt.zmin);
      EXPECT_NEAR(g.z[std::size_t(j * w + i)], want, 1e-12) << i << ',' << j;
    }
  EXPECT_NEAR(g.z[std::size_t((h - 1) * w)], opt.zmax, 1e-12);  // north-west pixel is white
  EXPECT_NEAR(g.z[std::size_t(w - 1)], opt.zmin, 1e-12);        // south-east pixel is black
}

TEST(Dem, Png16RoundTripWithinQuantisation) {
  TempDir tmp;
  scm::ElevationGrid g;
  g.nx = 7;
  g.ny = 4;
  g.x0 = 12.5;
  g.y0 = -3.25;
  g.cell = 0.05;
  const double zmin = -2.0, zmax = 3.5;  // [m]
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.z.push_back(zmin + (zmax - zmin) * (0.5 + 0.45 * std::sin(1.3 * i + 0.7 * j * j)));
  g.z[0] = zmin;  // the ends of the range must survive exactly
  g.z.back() = zmax;
  const std::string path = tmp.file("roundtrip.png");
  scm::io::writePng16(path, g, zmin, zmax);
  scm::io::PngDemOptions opt;
  opt.cell = g.cell;
  opt.x0 = g.x0;
  opt.y0 = g.y0;
  opt.zmin = zmin;
  opt.zmax = zmax;
  const scm::ElevationGrid back = scm::io::readPng16(path, opt);
  ASSERT_EQ(back.nx, g.nx);
  ASSERT_EQ(back.ny, g.ny);
  EXPECT_DOUBLE_EQ(back.x0, g.x0);
  EXPECT_DOUBLE_EQ(back.y0, g.y0);
  EXPECT_DOUBLE_EQ(back.cell, g.cell);
  ASSERT_EQ(back.z.size(), g.z.size());
  const double step = (zmax - zmin) / 65535;  // one grey level [m]
  for (std::size_t k = 0; k < g.z.size(); ++k) EXPECT_LE(std::abs(back.z[k] - g.z[k]), 0.5 * step + 1e-12) << k;
  EXPECT_NEAR(back.z[0], zmin, 1e-12);
  EXPECT_NEAR(back.z.back(), zmax, 1e-12);

  // Bilinear sampling of the PNG surface at a cell midpoint is the mean of its corners.
  const scm::BaseSurface surface = scm::BaseSurface::dem(back);
  const int i = 3, j = 1;
  const double mean = (back.z[j * g.nx + i] + back.z[j * g.nx + i + 1] + back.z[(j + 1) * g.nx + i] +
                       back.z[(j + 1) * g.nx + i + 1]) /
                      4;
  EXPECT_NEAR(surface.height(g.x0 + (i + 0.5) * g.cell, g.y0 + (j + 0.5) * g.cell), mean, 1e-12);
}

TEST(Dem, PngEightBitColourAndAlphaAreRejected) {
  TempDir tmp;
  const int w = 3, h = 2;
  struct Case {
    const char* name;
    int bitDepth, colourType, bytesPerPixel;
  };
  const Case cases[] = {{"grey8.png", 8, 0, 1}, {"rgb16.png", 16, 2, 6}, {"greyalpha16.png", 16, 4, 4},
                        {"rgb8.png", 8, 2, 3}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::vector<std::string> rows(h, std::string(std::size_t(w * c.bytesPerPixel), '\x40'));
    const std::string path = writeFile(tmp.file(c.name), encodePng(w, h, c.bitDepth, c.colourType, rows));
    const std::string msg = inputErrorOf([&] { scm::io::readPng16(path, {}); });
    EXPECT_TRUE(contains(msg, "16-bit greyscale PNG required")) << msg;
    EXPECT_TRUE(contains(msg, path)) << msg;
  }
}

TEST(Dem, PngBadFilesAndOptionsAreInputErrors) {
  TempDir tmp;
  const std::string good = grey16Png(4, 3);
  const std::string okPath = writeFile(tmp.file("good.png"), good);
  ASSERT_NO_THROW(scm::io::readPng16(okPath, {}));

  const std::pair<const char*, std::string> files[] = {
      {"truncated.png", good.substr(0, good.size() / 2)},
      {"no_iend.png", good.substr(0, good.size() - 12)},
      {"not_png.png", "this is not a PNG file at all"},
      {"one_row.png", encodePng(4, 1, 16, 0, {std::string(8, '\x10')})},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(tmp.file(name), bytes);
    EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::readPng16(path, {}); }), path));
  }
  std::string badCrc = good;
  badCrc[48] = char(badCrc[48] ^ 0x5a);  // IDAT pixel data (33 + 8 + 7): the chunk CRC no longer matches
  const std::string crcPath = writeFile(tmp.file("bad_crc.png"), badCrc);
  EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::readPng16(crcPath, {}); }), crcPath));

  const std::string missing = tmp.file("absent.png");
  EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::readPng16(missing, {}); }), missing));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct OptCase {
    const char* field;
    scm::io::PngDemOptions opt;
  };
  const OptCase opts[] = {
      {"cell", {0.0, 0, 0, 0, 1}},    {"cell", {-1.0, 0, 0, 0, 1}}, {"cell", {nan, 0, 0, 0, 1}},
      {"zmax", {1.0, 0, 0, 2.0, 1.0}}, {"x0", {1.0, nan, 0, 0, 1}},  {"zmin", {1.0, 0, 0, nan, 1}},
  };
  for (const auto& c : opts) {
    SCOPED_TRACE(c.field);
    const std::string msg = inputErrorOf([&] { scm::io::readPng16(okPath, c.opt); });
    EXPECT_TRUE(contains(msg, c.field)) << msg;
  }
}

TEST(Dem, WritePng16RejectsHeightsOutsideTheRange) {
  TempDir tmp;
  scm::ElevationGrid g;
  g.nx = 2;
  g.ny = 2;
  g.z = {0.0, 0.5, 1.0, 1.5};
  const std::string path = tmp.file("out.png");
  const std::string msg = inputErrorOf([&] { scm::io::writePng16(path, g, 0.0, 1.0); });
  EXPECT_TRUE(contains(msg, "z[3]")) << msg;
  EXPECT_FALSE(fs::exists(path));
  g.z[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::writePng16(path, g, 0.0, 2.0); }), "z[3]"));
  g.z.pop_back();
  EXPECT_TRUE(contains(inputErrorOf([&] { scm::io::writePng16(path, g, 0.0, 2.0); }), path));
}

// The generated rolling base of the traverse scenes: a seed fixes it, its heights' RMS is the
// amplitude asked for (over many wavelengths), and its slopes stay within the bound the
// sum of the K waves' steepest slopes allows (2 pi A / lambda_min x sqrt(2 K)).
TEST(Dem, RollingBaseIsFixedBySeedWithTheAskedRms) {
  scm::io::RollingDemOptions o;
  o.cell = 2.0;
  o.nx = o.ny = 501;  // 1 km square: 25 wavelengths
  o.amplitude = 0.25;
  o.wavelength = 40.0;
  o.components = 4;
  o.seed = 7;
  const scm::ElevationGrid a = scm::io::makeRollingDem(o), b = scm::io::makeRollingDem(o);
  EXPECT_EQ(a.z, b.z);
  o.seed = 8;
  const scm::ElevationGrid c = scm::io::makeRollingDem(o);
  EXPECT_NE(a.z, c.z);
  double sum2 = 0.0, mean = 0.0, steepest = 0.0;
  for (std::size_t k = 0; k < a.z.size(); ++k) {
    sum2 += a.z[k] * a.z[k];
    mean += a.z[k];
  }
  for (int j = 0; j + 1 < a.ny; ++j)
    for (int i = 0; i + 1 < a.nx; ++i) {
      const double z = a.z[std::size_t(j * a.nx + i)];
      steepest = std::max({steepest, std::abs(a.z[std::size_t(j * a.nx + i + 1)] - z) / o.cell,
                           std::abs(a.z[std::size_t((j + 1) * a.nx + i)] - z) / o.cell});
    }
  const double n = double(a.z.size());
  EXPECT_NEAR(std::sqrt(sum2 / n), o.amplitude, 0.1 * o.amplitude);
  EXPECT_LT(std::abs(mean / n), 0.1 * o.amplitude);
  const double bound = 2 * M_PI * o.amplitude / (0.7 * o.wavelength) * std::sqrt(2.0 * o.components);
  std::printf("steepest slope %.4f (%.2f deg), bound %.4f\n", steepest, std::atan(steepest) * 180 / M_PI, bound);
  EXPECT_GT(steepest, 0.1 * bound);
  EXPECT_LT(steepest, bound);
}

TEST(Dem, MaxOverIsTheBilinearSurfacesHighestAndHeightRowIsHeight) {
  // The footprint window cuts a body where it reaches below the soil's highest over each of
  // its clusters, so maxOver must never be below the surface inside the rectangle, and it
  // should be the surface's own highest (not a DEM cell's) to keep the window tight.
  scm::io::RollingDemOptions o;
  o.cell = 1.0;
  o.nx = o.ny = 41;
  o.amplitude = 0.25;
  o.wavelength = 8.0;
  o.components = 4;
  o.seed = 3;
  scm::ElevationGrid g = scm::io::makeRollingDem(o);
  g.x0 = g.y0 = -20.0;
  const scm::BaseSurface base = scm::BaseSurface::dem(g);
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * double(state >> 11) / double(1ull << 53);
  };
  double worstGap = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const double x = uniform(-22.0, 21.0), y = uniform(-22.0, 21.0);
    const double w = uniform(0.0, trial % 2 ? 0.3 : 3.0), h = uniform(0.0, trial % 2 ? 0.3 : 3.0);
    const double top = base.maxOver(x, y, x + w, y + h);
    double sampled = -1e300;
    for (int b = 0; b <= 60; ++b)
      for (int a = 0; a <= 60; ++a) sampled = std::max(sampled, base.height(x + w * a / 60.0, y + h * b / 60.0));
    EXPECT_GE(top, sampled - 1e-12) << x << " " << y << " " << w << " " << h;
    worstGap = std::max(worstGap, top - sampled);
  }
  // The highest is at a corner, a grid-line crossing or a sample: a 61 x 61 lattice that
  // contains all the rectangle's corners finds it to within its spacing times the slope.
  EXPECT_LT(worstGap, 0.01);
  std::vector<double> row(257);
  for (int trial = 0; trial < 50; ++trial) {
    const double y = uniform(-21.0, 21.0), d = uniform(0.001, 0.2);
    const std::int64_t i0 = std::int64_t(uniform(-100.0, 100.0));
    base.heightRow(-20.5, d, i0, int(row.size()), y, row.data());
    for (std::size_t k = 0; k < row.size(); ++k)
      EXPECT_NEAR(row[k], base.height(-20.5 + double(i0 + std::int64_t(k)) * d, y), 1e-12);
  }
}
