#include "io/dem_gdal.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/errors.hpp"
#include "io/dem.hpp"

namespace scm::io {

namespace {


// The elevation formats scm lets GDAL open (GDAL has ~150 raster drivers): GeoTIFF, ESRI ASCII
// and BIL, PDS 3/4 and ISIS 2/3 (planetary DTMs: HiRISE, CTX, LOLA), ERDAS IMG, ENVI, USGS DEM,
// SRTM HGT, Surfer grids, netCDF, PNG. Not VRT, whose XML can point at any file.
const char* const kDrivers[] = {"GTiff", "AAIGrid", "EHdr", "PDS", "PDS4", "ISIS2", "ISIS3", "HFA", "ENVI",
                                "USGSDEM", "SRTMHGT", "GSAG", "GSBG", "GS7BG", "netCDF", "PNG", nullptr};

std::string driverList() {
  std::string s;
  for (const char* const* d = kDrivers; *d; ++d) s += (s.empty() ? "" : ", ") + std::string(*d);
  return s;
}

// GDAL reports through CPLError; while scm reads, its messages are kept (not printed) and the
// last one goes into scm's own error.
struct QuietGdal {
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  static std::string last() {
    const char* m = CPLGetLastErrorMsg();
    return m && *m ? std::string(": ") + m : std::string();
  }
};

void registerDrivers() {
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
}

// A PNG ends with its IEND chunk (length 0, type, CRC): GDAL reads a file cut just before it
// without a word, scm refuses it as truncated (the last 12 bytes must be exactly that chunk).
bool endsWithIend(const std::string& path) {
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f || f.tellg() < std::streamoff(sizeof kIend)) return false;
  f.seekg(-std::streamoff(sizeof kIend), std::ios::end);
  unsigned char tail[12] = {};
  f.read(reinterpret_cast<char*>(tail), sizeof tail);
  return f && std::equal(tail, tail + 12, kIend);
}

}  // namespace

// 16-bit greyscale PNG through GDAL's PNG driver (which reads with libpng, CRCs checked).
scm::ElevationGrid readPng16(const std::string& path, const PngDemOptions& opt) {
  if (!std::isfinite(opt.cell) || opt.cell <= 0)
    throwInput(path, "cell", formatValue(opt.cell), "pixel size must be a finite number > 0 m");
  if (!std::isfinite(opt.x0)) throwInput(path, "x0", formatValue(opt.x0), "must be finite");
  if (!std::isfinite(opt.y0)) throwInput(path, "y0", formatValue(opt.y0), "must be finite");
  if (!(std::abs(opt.zmin) <= kMaxDemHeight)) throwInput(path, "zmin", formatValue(opt.zmin), "must be finite and within +-1e5 m");
  if (!(std::abs(opt.zmax) <= kMaxDemHeight)) throwInput(path, "zmax", formatValue(opt.zmax), "must be finite and within +-1e5 m");
  if (opt.zmax < opt.zmin)
    throwInput(path, "zmax", formatValue(opt.zmax), "must be >= zmin = " + formatValue(opt.zmin));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throwInput(path, "dem", path, "file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path, "dem", path, "not a regular file");
  registerDrivers();
  const QuietGdal quiet;
  static const char* const kPng[] = {"PNG", nullptr};
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kPng, nullptr, nullptr)));
  if (!ds) throwInput(path, "dem", path, "not a PNG file" + QuietGdal::last());
  GDALRasterBand* band = ds->GetRasterCount() >= 1 ? ds->GetRasterBand(1) : nullptr;
  const GDALDataType type = band ? band->GetRasterDataType() : GDT_Unknown;
  if (ds->GetRasterCount() != 1 || type != GDT_UInt16 || band->GetColorTable())
    throwInput(path, "png format",
               std::to_string(ds->GetRasterCount()) + " band(s) of " + GDALGetDataTypeName(type),
               "16-bit greyscale PNG required");
  const int W = ds->GetRasterXSize(), H = ds->GetRasterYSize();
  if (W < 2) throwInput(path, "width", std::to_string(W), "must be >= 2 pixels");
  if (H < 2) throwInput(path, "height", std::to_string(H), "must be >= 2 pixels");
  if (double(W) * double(H) > double(std::uint64_t(1) << 28))
    throwInput(path, "width x height", std::to_string(W) + " x " + std::to_string(H), "image too large for a DEM");
  std::vector<std::uint16_t> pixels(std::size_t(W) * std::size_t(H));
  if (band->RasterIO(GF_Read, 0, 0, W, H, pixels.data(), W, H, GDT_UInt16, 0, 0, nullptr) != CE_None)
    throwInput(path, "dem", path, "cannot read the pixels" + QuietGdal::last());
  if (!endsWithIend(path)) throwInput(path, "dem", path, "truncated: the file does not end with its IEND chunk");
  scm::ElevationGrid g;
  g.nx = W;
  g.ny = H;
  g.x0 = opt.x0;
  g.y0 = opt.y0;
  g.cell = opt.cell;
  g.z.resize(pixels.size());
  const double step = (opt.zmax - opt.zmin) / 65535.0;  // [m per grey level]
  for (int r = 0; r < H; ++r) {
    const int j = H - 1 - r;  // row 0 is north
    for (int i = 0; i < W; ++i)
      g.z[std::size_t(j) * std::size_t(W) + std::size_t(i)] = opt.zmin + pixels[std::size_t(r) * std::size_t(W) + std::size_t(i)] * step;
  }
  return g;
}

scm::ElevationGrid readGdalDem(const std::string& path, const GdalDemOptions& opt) {
  registerDrivers();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throwInput(path, "file", path, "file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path, "file", path, "not a regular file");
  const QuietGdal quiet;
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDrivers, nullptr, nullptr)));
  if (!ds)
    throwInput(path, "file", path,
               "GDAL cannot open it as a raster of the formats scm reads (" + driverList() + ")" + QuietGdal::last());
  // GDAL's ESRI ASCII driver (GDAL 3.6) is lenient where scm is not: it reads a garbled value
  // ("abc") as 0, lets a short row shift every value after it and pads the end with 0, and
  // ignores values beyond ncols x nrows. scm's own reader refuses each of these, naming the
  // row and column, so an ASCII grid passes it before GDAL reads it (small files: twice is cheap).
  if (ds->GetDriver() && std::string(ds->GetDriver()->GetDescription()) == "AAIGrid") (void)readEsriAscii(path);
  if (opt.band < 1 || opt.band > ds->GetRasterCount())
    throwInput(path, "band", std::to_string(opt.band),
               "the raster has " + std::to_string(ds->GetRasterCount()) + " band(s)");
  const int W = ds->GetRasterXSize(), H = ds->GetRasterYSize();
  double gt[6] = {0, 1, 0, 0, 0, -1};
  const bool georeferenced = ds->GetGeoTransform(gt) == CE_None;
  if (!georeferenced)  // GDAL's default: pixel (col, row) at (col, -row); row 0 north
    gt[0] = 0, gt[1] = 1, gt[2] = 0, gt[3] = double(H), gt[4] = 0, gt[5] = -1;
  if (gt[2] != 0.0 || gt[4] != 0.0)
    throwInput(path, "geotransform", formatValue(gt[2]) + ", " + formatValue(gt[4]),
               "rotated or sheared rasters are not supported (gdalwarp to a north-up grid)");
  const double cell = std::abs(gt[1]);
  if (!(cell > 0) || !std::isfinite(cell) || std::abs(std::abs(gt[5]) - cell) > 1e-6 * cell)
    throwInput(path, "pixel size", formatValue(gt[1]) + " x " + formatValue(gt[5]),
               "pixels must be square (gdalwarp -tr to resample)");
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    if (srs->IsGeographic())
      throwInput(path, "crs", srs->GetName() ? srs->GetName() : "geographic",
                 "a geographic CRS (degrees): reproject to a projected CRS in metres (gdalwarp -t_srs)");
    const double unit = srs->GetLinearUnits();
    if (srs->IsProjected() && std::abs(unit - 1.0) > 1e-9)
      throwInput(path, "crs", formatValue(unit) + " m per unit", "linear units must be metres");
  }
  // Pixel centres: x(col) = gt0 + (col + 1/2) gt1, y(row) = gt3 + (row + 1/2) gt5.
  int c0 = 0, c1 = W - 1, r0 = 0, r1 = H - 1;
  if (opt.window) {
    const auto& w = *opt.window;
    if (!(w[0] < w[2]) || !(w[1] < w[3]))
      throwInput(path, "window", formatValue(w[0]) + ", " + formatValue(w[1]) + ", " + formatValue(w[2]) + ", " +
                     formatValue(w[3]), "expected xmin < xmax and ymin < ymax");
    auto cols = [&](double x) { return (x - gt[0]) / gt[1] - 0.5; };
    auto rows = [&](double y) { return (y - gt[3]) / gt[5] - 0.5; };
    const double ca = cols(w[0]), cb = cols(w[2]), ra = rows(w[1]), rb = rows(w[3]);
    c0 = std::max(0, int(std::ceil(std::min(ca, cb)))), c1 = std::min(W - 1, int(std::floor(std::max(ca, cb))));
    r0 = std::max(0, int(std::ceil(std::min(ra, rb)))), r1 = std::min(H - 1, int(std::floor(std::max(ra, rb))));
    if (c1 - c0 < 1 || r1 - r0 < 1)
      throwInput(path, "window", formatValue(w[0]) + ", " + formatValue(w[1]) + ", " + formatValue(w[2]) + ", " +
                     formatValue(w[3]), "holds fewer than 2 x 2 of the raster's pixel centres");
  }
  const int wc = c1 - c0 + 1, wr = r1 - r0 + 1;
  if (wc < 2 || wr < 2) throwInput(path, "size", std::to_string(W) + " x " + std::to_string(H), "needs >= 2 x 2 pixels");
  // A raster much finer than the soil grid is averaged down: bilinear sampling of every node
  // would otherwise alias it, and it would cost memory for detail the grid cannot hold.
  int factor = 1;
  if (opt.finestCell > 0 && cell < opt.finestCell) factor = std::max(1, int(std::floor(opt.finestCell / cell)));
  const int bc = std::max(2, wc / factor), br = std::max(2, wr / factor);
  if (double(bc) * double(br) > 4e8)
    throwInput(path, "size", std::to_string(bc) + " x " + std::to_string(br) + " samples",
               "more than 4e8 samples: read a window of it");
  std::vector<double> buf(std::size_t(bc) * std::size_t(br));
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.eResampleAlg = factor > 1 ? GRIORA_Average : GRIORA_NearestNeighbour;
  GDALRasterBand* band = ds->GetRasterBand(opt.band);
  if (band->RasterIO(GF_Read, c0, r0, wc, wr, buf.data(), bc, br, GDT_Float64, 0, 0, &extra) != CE_None)
    throwInput(path, "band " + std::to_string(opt.band), path, "GDAL cannot read the pixels" + QuietGdal::last());
  int hasNoData = 0;
  const double noData = band->GetNoDataValue(&hasNoData);
  // The buffer's sample spacing along each axis (equal for square pixels unless bc, br round).
  const double sx = gt[1] * double(wc) / double(bc), sy = gt[5] * double(wr) / double(br);
  scm::ElevationGrid g;
  g.nx = bc, g.ny = br;
  g.cell = std::abs(sx);
  if (std::abs(std::abs(sy) - g.cell) > 1e-6 * g.cell)
    throwInput(path, "window", std::to_string(wc) + " x " + std::to_string(wr) + " pixels",
               "averaging by " + std::to_string(factor) + " leaves unequal x and y spacing; choose a window "
               "whose sides are multiples of it");
  // The buffer's sample (i, row) centre; ElevationGrid's j runs south to north.
  const double xLeft = gt[0] + double(c0) * gt[1] + 0.5 * sx;
  const double yTop = gt[3] + double(r0) * gt[5] + 0.5 * sy;
  const bool northUp = gt[5] < 0, eastRight = gt[1] > 0;
  g.x0 = (eastRight ? xLeft : xLeft + double(bc - 1) * sx) + opt.offset[0];
  g.y0 = (northUp ? yTop + double(br - 1) * sy : yTop) + opt.offset[1];
  g.z.resize(buf.size());
  for (int row = 0; row < br; ++row)
    for (int col = 0; col < bc; ++col) {
      const double v = buf[std::size_t(row) * std::size_t(bc) + std::size_t(col)];
      const std::string where = "row " + std::to_string(r0 + row * factor + 1) + " col " +
                                std::to_string(c0 + col * factor + 1);
      if (hasNoData && (v == noData || (std::isnan(noData) && std::isnan(v))))
        throwInput(path, where, formatValue(v), "NODATA in the base surface (fill it, or read a window without it)");
      const double z = v * opt.zScale + opt.zOffset;
      if (!(std::abs(z) <= kMaxDemHeight))
        throwInput(path, where, formatValue(v), "height must be finite and within +-1e5 m after z_scale and z_offset");
      const int i = eastRight ? col : bc - 1 - col, j = northUp ? br - 1 - row : row;
      g.z[std::size_t(j) * std::size_t(bc) + std::size_t(i)] = z;
    }
  return g;
}

}  // namespace scm::io
