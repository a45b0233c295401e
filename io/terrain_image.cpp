#include "io/terrain_image.hpp"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/region_heights.hpp"
#include "io/temporary_path.hpp"
#include "io/terrain_vdb.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;


constexpr double kBlue[3] = {59, 76, 192}, kRed[3] = {180, 4, 38};  // map ends (Moreland's cool-warm)
constexpr double kLevelShade = 0.85;                                // brightness of level ground [-]

// Sun in the north-west (azimuth 315 deg from north, clockwise), 45 deg above the horizon;
// x east, y north, z up.
constexpr double kPi = std::numbers::pi;
const double kSinEl = std::sin(kPi / 4), kCosEl = std::cos(kPi / 4);
const double kSun[3] = {kCosEl * std::sin(7 * kPi / 4), kCosEl * std::cos(7 * kPi / 4), kSinEl};

// RGB [0, 255] of one node: the delta colour times the hillshade.
void nodeColour(const RegionHeights& s, std::int64_t i, std::int64_t j, double d, double range, double rgb[3]) {
  const double hc = s.h(i, j);
  double g[2] = {0.0, 0.0};  // dh/dx, dh/dy [-]
  const std::int64_t di[2][2] = {{1, 0}, {0, 1}};
  for (int a = 0; a < 2; ++a) {
    const std::int64_t ip = i + di[a][0], jp = j + di[a][1], im = i - di[a][0], jm = j - di[a][1];
    const bool hp = s.has(ip, jp), hm = s.has(im, jm);
    const int steps = int(hp) + int(hm);  // one-sided at the terrain edge
    if (steps > 0) g[a] = ((hp ? s.h(ip, jp) : hc) - (hm ? s.h(im, jm) : hc)) / (steps * d);
  }
  const double normal = std::sqrt(1 + g[0] * g[0] + g[1] * g[1]);  // |(-dh/dx, -dh/dy, 1)|
  const double lambert = std::max(0.0, (-g[0] * kSun[0] - g[1] * kSun[1] + kSun[2]) / normal);
  const double shade = std::min(1.0, kLevelShade * lambert / kSinEl);
  const double t = range > 0 ? std::clamp(s.delta(i, j) / range, -1.0, 1.0) : 0.0;
  const double* end = t < 0 ? kBlue : kRed;
  for (int c = 0; c < 3; ++c) rgb[c] = shade * (255.0 + std::abs(t) * (end[c] - 255.0));
}

// --- libpng: errors arrive by longjmp. The setjmp function holds only trivially destructible
// locals and all state lives in a plain struct, so the jump skips no C++ destructor.
struct PngOut {
  std::FILE* fp = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  png_text text[3] = {};
  char msg[256] = {};
};

void pngError(png_structp png, png_const_charp msg) {
  auto* o = static_cast<PngOut*>(png_get_error_ptr(png));
  std::snprintf(o->msg, sizeof o->msg, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}  // warnings are not failures

bool pngWrite(PngOut* o, png_bytepp rows) {
  if (setjmp(png_jmpbuf(o->png))) return false;
  png_init_io(o->png, o->fp);
  png_set_IHDR(o->png, o->info, o->width, o->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_text(o->png, o->info, o->text, 3);
  png_write_info(o->png, o->info);
  png_write_image(o->png, rows);
  png_write_end(o->png, nullptr);
  return true;
}

// Releases libpng state and the file on every path out, including after a longjmp; returns
// false (message in o.msg) if the data did not reach the file.
bool pngFinish(PngOut& o) {
  if (o.png) png_destroy_write_struct(&o.png, o.info ? &o.info : nullptr);
  if (!o.fp) return false;
  const bool ok = std::fflush(o.fp) == 0 && !std::ferror(o.fp);
  const bool closed = std::fclose(o.fp) == 0;
  o.fp = nullptr;
  if (!(ok && closed)) std::snprintf(o.msg, sizeof o.msg, "write error");
  return ok && closed;
}

}  // namespace

void writeTerrainPng(const std::string& path, const Model& model, const HeightField& field, int margin,
                     int maxPixels) {
  withSource(path, "terrain.", [&] { validateGrid(model.grid); });
  if (margin < 0) throwInput(path, "margin", std::to_string(margin), "must be >= 0 nodes");
  if (maxPixels < 1) throwInput(path, "maxPixels", std::to_string(maxPixels), "must be >= 1");

  const TerrainRegion r = touchedRegion(field, model.grid, margin);
  const std::int64_t nx = r.empty ? 1 : r.i1 - r.i0 + 1, ny = r.empty ? 1 : r.j1 - r.j0 + 1;
  const std::int64_t f = std::max<std::int64_t>(1, (std::max(nx, ny) + maxPixels - 1) / maxPixels);
  const std::int64_t width = (nx + f - 1) / f, height = (ny + f - 1) / f;

  double range = 0.0;  // max |delta| over the touched nodes in the terrain [m]
  field.forEachTouched([&](std::int64_t i, std::int64_t j, std::int32_t u) {
    if (i >= 0 && j >= 0 && i < model.grid.nx && j < model.grid.ny)
      range = std::max(range, std::abs(HeightField::toMetres(u)));
  });

  std::vector<png_byte> pixels(static_cast<std::size_t>(width * height * 3));
  if (r.empty) {
    std::fill(pixels.begin(), pixels.end(), png_byte(std::lround(255 * kLevelShade)));
  } else {
    const RegionHeights s(model, field, r);
    std::vector<double> sum(static_cast<std::size_t>(width) * 3);
    std::vector<int> count(static_cast<std::size_t>(width));
    for (std::int64_t row = 0; row < height; ++row) {
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(count.begin(), count.end(), 0);
      const std::int64_t jTop = r.j1 - row * f, jBottom = std::max(r.j0, jTop - f + 1);  // row 0 = north
      for (std::int64_t j = jTop; j >= jBottom; --j)
        for (std::int64_t i = r.i0; i <= r.i1; ++i) {
          const std::size_t c = std::size_t((i - r.i0) / f);
          double rgb[3];
          nodeColour(s, i, j, model.grid.spacing, range, rgb);
          for (int k = 0; k < 3; ++k) sum[3 * c + k] += rgb[k];
          ++count[c];
        }
      png_byte* out = pixels.data() + std::size_t(row * width * 3);
      for (std::size_t k = 0; k < sum.size(); ++k)
        out[k] = png_byte(std::clamp(std::lround(sum[k] / count[k / 3]), 0L, 255L));
    }
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (std::int64_t row = 0; row < height; ++row)
    rows[std::size_t(row)] = pixels.data() + std::size_t(row * width * 3);

  char rangeText[64], factorText[32], regionText[128];
  std::snprintf(rangeText, sizeof rangeText, "%.17g", range);
  std::snprintf(factorText, sizeof factorText, "%lld", static_cast<long long>(f));
  if (r.empty)
    std::snprintf(regionText, sizeof regionText, "empty");
  else
    std::snprintf(regionText, sizeof regionText, "%lld %lld %lld %lld", static_cast<long long>(r.i0),
                  static_cast<long long>(r.j0), static_cast<long long>(r.i1), static_cast<long long>(r.j1));

  const fs::path final(path);
  const fs::path tmp = temporarySibling(final);
  PngOut o;
  o.width = png_uint_32(width);
  o.height = png_uint_32(height);
  char keyRange[] = "scm_delta_range_m", keyFactor[] = "scm_downsample", keyRegion[] = "scm_region";
  char* keys[3] = {keyRange, keyFactor, keyRegion};
  char* values[3] = {rangeText, factorText, regionText};
  for (int k = 0; k < 3; ++k) {
    o.text[k].compression = PNG_TEXT_COMPRESSION_NONE;
    o.text[k].key = keys[k];
    o.text[k].text = values[k];
  }
  bool ok = false;
  o.fp = std::fopen(tmp.c_str(), "wb");
  if (!o.fp) {
    std::snprintf(o.msg, sizeof o.msg, "cannot open %s for writing", tmp.c_str());
  } else {
    o.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &o, pngError, pngWarning);
    if (o.png) o.info = png_create_info_struct(o.png);
    if (!o.png || !o.info)
      std::snprintf(o.msg, sizeof o.msg, "libpng: cannot create write struct");
    else
      ok = pngWrite(&o, rows.data());
    ok = pngFinish(o) && ok;
  }
  std::error_code ec;
  if (ok) fs::rename(tmp, final, ec);
  if (!ok || ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);  // leave nothing half-written
    throwInput(path, "png", path,
               std::string("cannot write PNG: ") + (ok ? "cannot move file into place: " + ec.message() : o.msg));
  }
}

}  // namespace scm::io
