#include "io/dem.hpp"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "engine/errors.hpp"

namespace scm::io {

namespace {

// Base heights beyond +-100 km are no terrain (and their differences could overflow) [m].


// --- ESRI ASCII ------------------------------------------------------------------------------

std::string lowerCase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

// Whitespace-separated tokens of the whole file (CRLF files included).
class Tokens {
 public:
  explicit Tokens(const std::string& s) : s_(s) {}
  bool next(std::string_view& tok) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ >= s_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    tok = std::string_view(s_).substr(start, pos_ - start);
    return true;
  }
  std::size_t pos() const { return pos_; }
  void rewind(std::size_t p) { pos_ = p; }

 private:
  const std::string& s_;
  std::size_t pos_ = 0;
};

// Whole-token parse, locale-independent; "nan"/"inf" parse and are rejected by the caller.
bool parseDouble(std::string_view t, double& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}

bool parseInt(std::string_view t, long long& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}

std::string readWholeFile(const std::string& path, const char* field) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throwInput(path, field, path, "file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path, field, path, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throwInput(path, field, path, "cannot open file");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throwInput(path, field, path, "read error");
  return s;
}

// --- PNG writer (libpng; the reader is GDAL's PNG driver, io/dem_gdal.cpp) ------------------
// libpng reports errors by longjmp. The functions that call setjmp below hold only trivially
// destructible locals and all state lives in a plain struct owned by the caller, so the jump
// skips no C++ destructor; the caller turns the saved message into an InputError afterwards.

struct PngCtx {
  std::FILE* fp = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, colorType = 0;
  std::size_t rowBytes = 0;
  char msg[256] = {};
};

void pngError(png_structp png, png_const_charp msg) {
  auto* ctx = static_cast<PngCtx*>(png_get_error_ptr(png));
  std::snprintf(ctx->msg, sizeof ctx->msg, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}  // warnings are not failures; keep stderr quiet

bool pngWriteImage(PngCtx* c, png_bytepp rows) {
  if (setjmp(png_jmpbuf(c->png))) return false;
  png_init_io(c->png, c->fp);
  png_set_IHDR(c->png, c->info, c->width, c->height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(c->png, c->info);
  png_write_image(c->png, rows);
  png_write_end(c->png, nullptr);
  return true;
}

// Releases libpng state and the file on every path out, including after a longjmp.
struct PngWriteGuard {
  PngCtx& c;
  ~PngWriteGuard() {
    if (c.png) png_destroy_write_struct(&c.png, c.info ? &c.info : nullptr);
    if (c.fp) std::fclose(c.fp);
  }
};

// A grid this large is a garbled header, not a DEM: refuse before allocating for it.
constexpr std::uint64_t kMaxSamples = std::uint64_t(1) << 28;

}  // namespace

scm::ElevationGrid readEsriAscii(const std::string& path) {
  const std::string text = readWholeFile(path, "dem");
  Tokens tok(text);

  // Header: keyword/value pairs until the first token that is not a known keyword.
  static const char* const kKeys[] = {"ncols",     "nrows",     "xllcorner", "xllcenter",
                                      "yllcorner", "yllcenter", "cellsize",  "nodata_value"};
  std::map<std::string, std::string> header;
  for (;;) {
    const std::size_t at = tok.pos();
    std::string_view t;
    if (!tok.next(t)) break;
    const std::string key = lowerCase(t);
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      // A word is a bad keyword; anything else is the first data value (checked there).
      double dummy;
      if (std::isalpha(static_cast<unsigned char>(t[0])) && !parseDouble(t, dummy))
        throwInput(path, "header", std::string(t), "unknown header keyword");
      tok.rewind(at);
      break;
    }
    if (header.count(key)) throwInput(path, key, std::string(t), "header keyword given twice");
    std::string_view v;
    if (!tok.next(v)) throwInput(path, key, "", "header keyword without a value (file ends)");
    header[key] = std::string(v);
  }

  auto require = [&](const char* key) -> const std::string& {
    const auto it = header.find(key);
    if (it == header.end()) throwInput(path, key, "", "missing header line");
    return it->second;
  };
  auto gridInt = [&](const char* key) {
    long long n = 0;
    const std::string& v = require(key);
    if (!parseInt(v, n) || n < 2 || n > (1 << 30)) throwInput(path, key, v, "must be an integer >= 2");
    return int(n);
  };
  auto finiteHeader = [&](const std::string& key) {
    double d = 0;
    const std::string& v = header.at(key);
    if (!parseDouble(v, d) || !std::isfinite(d)) throwInput(path, key, v, "must be a finite number");
    return d;
  };
  // Cell-centre origin from either the lower-left corner or the lower-left centre.
  auto origin = [&](const std::string& axis, double cell) {
    const bool corner = header.count(axis + "llcorner") > 0, centre = header.count(axis + "llcenter") > 0;
    if (corner && centre)
      throwInput(path, axis + "llcorner", header.at(axis + "llcorner"), "give " + axis + "llcorner or " + axis +
                                                                             "llcenter, not both");
    if (!corner && !centre) throwInput(path, axis + "llcorner", "", "missing header line (or " + axis + "llcenter)");
    return corner ? finiteHeader(axis + "llcorner") + 0.5 * cell : finiteHeader(axis + "llcenter");
  };

  scm::ElevationGrid g;
  g.nx = gridInt("ncols");
  g.ny = gridInt("nrows");
  require("cellsize");
  g.cell = finiteHeader("cellsize");
  if (!(g.cell > 0)) throwInput(path, "cellsize", header.at("cellsize"), "must be > 0 m");
  g.x0 = origin("x", g.cell);
  g.y0 = origin("y", g.cell);
  const bool hasNodata = header.count("nodata_value") > 0;
  double nodata = 0;
  if (hasNodata && !parseDouble(header.at("nodata_value"), nodata))
    throwInput(path, "NODATA_value", header.at("nodata_value"), "not a number");

  const std::uint64_t count = std::uint64_t(g.nx) * std::uint64_t(g.ny);
  // Each value needs at least one character and a separator: a shorter file cannot hold them.
  if (count > kMaxSamples || count > text.size() - std::min(text.size(), tok.pos()))
    throwInput(path, "ncols x nrows", std::to_string(g.nx) + " x " + std::to_string(g.ny),
               "the file cannot hold that many values");
  g.z.assign(count, 0.0);
  for (int r = 0; r < g.ny; ++r) {
    const int j = g.ny - 1 - r;  // file runs north to south; grid row 0 is south
    for (int c = 0; c < g.nx; ++c) {
      std::string_view t;
      auto field = [&] { return "row " + std::to_string(r + 1) + " col " + std::to_string(c + 1); };
      if (!tok.next(t))
        throwInput(path, field(), "end of file",
                   "file ends after " + std::to_string(std::uint64_t(r) * g.nx + c) + " of " + std::to_string(count) +
                       " values");
      double v = 0;
      if (!parseDouble(t, v)) throwInput(path, field(), std::string(t), "not a number");
      if (hasNodata && v == nodata)
        throwInput(path, field(), std::string(t), "NODATA cell: the base surface must be complete");
      if (!(std::abs(v) <= kMaxDemHeight))
        throwInput(path, field(), std::string(t), "height must be finite and within +-1e5 m");
      g.z[std::size_t(j) * std::size_t(g.nx) + std::size_t(c)] = v;
    }
  }
  std::string_view extra;
  if (tok.next(extra))
    throwInput(path, "data", std::string(extra), "more values than ncols x nrows (" + std::to_string(count) + ")");
  return g;
}

void writePng16(const std::string& path, const scm::ElevationGrid& g, double zmin, double zmax) {
  if (!std::isfinite(zmin)) throwInput(path, "zmin", formatValue(zmin), "must be finite");
  if (!std::isfinite(zmax)) throwInput(path, "zmax", formatValue(zmax), "must be finite");
  if (zmax < zmin) throwInput(path, "zmax", formatValue(zmax), "must be >= zmin = " + formatValue(zmin));
  if (g.nx < 2 || g.ny < 2)
    throwInput(path, "grid", std::to_string(g.nx) + " x " + std::to_string(g.ny), "needs at least 2 x 2 samples");
  const std::uint64_t count = std::uint64_t(g.nx) * std::uint64_t(g.ny);
  if (count > kMaxSamples) throwInput(path, "grid", std::to_string(count) + " samples", "grid too large for a PNG DEM");
  if (g.z.size() != count)
    throwInput(path, "grid.z", std::to_string(g.z.size()) + " values", "expected nx * ny = " + std::to_string(count));

  // Quantise first, so a bad height throws before the file is touched.
  const double range = zmax - zmin;  // [m]
  const double tol = 1e-9 * std::max({range, std::abs(zmin), std::abs(zmax), 1.0});  // rounding slack [m]
  const std::size_t rowBytes = std::size_t(g.nx) * 2;
  std::vector<png_byte> pixels(std::size_t(g.ny) * rowBytes);
  std::vector<png_bytep> rows(std::size_t(g.ny));
  for (int r = 0; r < g.ny; ++r) {
    rows[std::size_t(r)] = pixels.data() + std::size_t(r) * rowBytes;
    const int j = g.ny - 1 - r;  // row 0 is north
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(g.nx) + std::size_t(i);
      const double z = g.z[k];
      if (!std::isfinite(z) || z < zmin - tol || z > zmax + tol)
        throwInput(path, "z[" + std::to_string(k) + "]", formatValue(z),
                   "height outside [zmin, zmax] = [" + formatValue(zmin) + ", " + formatValue(zmax) + "] m");
      const double t = range > 0 ? std::clamp((z - zmin) / range, 0.0, 1.0) : 0.0;
      const unsigned v = unsigned(std::lround(t * 65535.0));
      rows[std::size_t(r)][2 * i] = png_byte(v >> 8);
      rows[std::size_t(r)][2 * i + 1] = png_byte(v & 0xff);
    }
  }

  PngCtx c;
  c.width = png_uint_32(g.nx);
  c.height = png_uint_32(g.ny);
  bool ok = false;
  {
    PngWriteGuard guard{c};
    c.fp = std::fopen(path.c_str(), "wb");
    if (!c.fp) throwInput(path, "png", path, "cannot open file for writing");
    c.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c, pngError, pngWarning);
    if (!c.png) throwInput(path, "png", path, "libpng: cannot create write struct");
    c.info = png_create_info_struct(c.png);
    if (!c.info) throwInput(path, "png", path, "libpng: cannot create info struct");
    ok = pngWriteImage(&c, rows.data());
    if (ok) {
      ok = std::fflush(c.fp) == 0 && !std::ferror(c.fp);
      if (!ok) std::snprintf(c.msg, sizeof c.msg, "write error");
    }
  }
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(path, ec);  // leave no half-written DEM behind
    throwInput(path, "png", path, std::string("cannot write PNG: ") + c.msg);
  }
}

scm::ElevationGrid makeRollingDem(const RollingDemOptions& opt) {
  std::mt19937_64 random(opt.seed);
  auto uniform = [&] { return double(random() >> 11) * 0x1.0p-53; };  // [0, 1)
  struct Wave {
    double kx, ky, phase;
  };
  std::vector<Wave> waves;
  for (int c = 0; c < opt.components; ++c) {
    const double lambda = opt.wavelength * (0.7 + 0.7 * uniform());
    const double theta = 2.0 * std::numbers::pi * uniform();
    const double k = 2.0 * std::numbers::pi / lambda;
    waves.push_back({k * std::cos(theta), k * std::sin(theta), 2.0 * std::numbers::pi * uniform()});
  }
  // Each unit sine has RMS 1/sqrt 2; K independent ones sum to RMS sqrt(K / 2).
  const double scale = opt.components > 0 ? opt.amplitude / std::sqrt(0.5 * opt.components) : 0.0;
  scm::ElevationGrid g;
  g.nx = opt.nx;
  g.ny = opt.ny;
  g.x0 = opt.x0;
  g.y0 = opt.y0;
  g.cell = opt.cell;
  g.z.resize(std::size_t(g.nx) * std::size_t(g.ny));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = opt.x0 + i * opt.cell, y = opt.y0 + j * opt.cell;
      double z = 0.0;
      for (const Wave& w : waves) z += std::sin(w.kx * x + w.ky * y + w.phase);
      g.z[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] = scale * z;
    }
  return g;
}

}  // namespace scm::io
