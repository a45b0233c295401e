#include "engine/soil_map.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"

namespace scm {
namespace {

// Where edge (a, b) crosses the horizontal line at y, if it does: the half-open rule (a.y > y)
// != (b.y > y) counts a vertex on the line once. at() and fill() use the same arithmetic,
// so a node is inside for both or for neither.
bool crossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double y, double& x) {
  if ((a.y() > y) == (b.y() > y)) return false;
  x = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
  return true;
}

bool inside(const SoilPolygon& p, double x, double y) {
  if (x < p.lo.x() || x > p.hi.x() || y < p.lo.y() || y > p.hi.y()) return false;
  bool in = false;
  const std::size_t n = p.vertices.size();
  for (std::size_t k = 0, l = n - 1; k < n; l = k++) {
    double xi;
    if (crossing(p.vertices[l], p.vertices[k], y, xi) && xi > x) in = !in;
  }
  return in;
}

}  // namespace

SoilMap::SoilMap() {
  soils_.emplace_back();
  soils_[0].label = "default";
}

std::uint8_t SoilMap::addSoil(const MappedSoil& s) {
  if (soils_.size() > kMaxSoils)
    throwParameter("soils", std::to_string(soils_.size()), "a soil map holds at most 254 soils");
  if (!(std::isfinite(s.thickness) && s.thickness >= 0.0))
    throwParameter("thickness", formatValue(s.thickness), "layer thickness must be a finite number >= 0 m");
  if (s.thickness > 0.0 && s.below >= soils_.size())
    throwParameter("over", std::to_string(s.below), "the soil below a layer must be one added before it");
  validateSoil(s.soil);
  soils_.push_back(s);
  return std::uint8_t(soils_.size() - 1);
}

void SoilMap::addPolygon(SoilPolygon p) {
  if (p.vertices.size() < 3)
    throwParameter("polygon", std::to_string(p.vertices.size()) + " vertices", "a polygon needs at least 3 vertices");
  if (p.soil >= soils_.size()) throwParameter("soil", std::to_string(p.soil), "no such soil in the map");
  p.lo = p.hi = p.vertices.front();
  for (const Eigen::Vector2d& v : p.vertices) {
    if (!v.allFinite()) throwParameter("polygon", formatValue(v.x()) + ", " + formatValue(v.y()), "vertices must be finite");
    p.lo = p.lo.cwiseMin(v);
    p.hi = p.hi.cwiseMax(v);
  }
  polygons_.push_back(std::move(p));
}

void SoilMap::setRaster(SoilRaster r) {
  if (r.nx < 1 || r.ny < 1 || r.soil.size() != std::size_t(r.nx) * std::size_t(r.ny))
    throwParameter("raster", std::to_string(r.nx) + " x " + std::to_string(r.ny), "labels do not fill the raster");
  if (!(r.cell > 0.0 && std::isfinite(r.cell))) throwParameter("cell", formatValue(r.cell), "raster cell must be > 0 m");
  for (std::uint8_t s : r.soil)
    if (s != SoilRaster::kNone && s >= soils_.size()) throwParameter("raster", std::to_string(s), "no such soil in the map");
  raster_ = std::move(r);
}

std::uint8_t SoilMap::at(double x, double y) const {
  for (std::size_t k = polygons_.size(); k-- > 0;)
    if (inside(polygons_[k], x, y)) return polygons_[k].soil;
  if (!raster_.soil.empty()) {
    const double fi = std::floor((x - raster_.x0) / raster_.cell + 0.5), fj = std::floor((y - raster_.y0) / raster_.cell + 0.5);
    if (fi >= 0 && fj >= 0 && fi < raster_.nx && fj < raster_.ny) {
      const std::uint8_t s = raster_.soil[std::size_t(fj) * std::size_t(raster_.nx) + std::size_t(fi)];
      if (s != SoilRaster::kNone) return s;
    }
  }
  return 0;
}

void SoilMap::fill(const kernels::Window& w, std::vector<std::uint8_t>& out, std::vector<double>& xs) const {
  out.assign(w.size(), 0);
  if (uniform() || w.size() == 0) return;
  if (!raster_.soil.empty())
    for (int lj = 0; lj < w.ny; ++lj) {
      const double fj = std::floor((w.y(lj) - raster_.y0) / raster_.cell + 0.5);
      if (!(fj >= 0 && fj < raster_.ny)) continue;
      const std::uint8_t* row = &raster_.soil[std::size_t(fj) * std::size_t(raster_.nx)];
      std::uint8_t* o = &out[w.index(0, lj)];
      for (int li = 0; li < w.nx; ++li) {
        const double fi = std::floor((w.x(li) - raster_.x0) / raster_.cell + 0.5);
        if (fi >= 0 && fi < raster_.nx && row[std::size_t(fi)] != SoilRaster::kNone) o[li] = row[std::size_t(fi)];
      }
    }
  // Polygons in order, each over what is laid so far: per row, the crossings of its edges
  // with the row, sorted; nodes between the 2k-th and the (2k+1)-th are inside.
  for (const SoilPolygon& p : polygons_) {
    if (p.hi.x() < w.x(0) || p.lo.x() > w.x(w.nx - 1)) continue;
    for (int lj = 0; lj < w.ny; ++lj) {
      const double y = w.y(lj);
      if (y < p.lo.y() || y > p.hi.y()) continue;
      xs.clear();
      const std::size_t n = p.vertices.size();
      for (std::size_t k = 0, l = n - 1; k < n; l = k++) {
        double xi;
        if (crossing(p.vertices[l], p.vertices[k], y, xi)) xs.push_back(xi);
      }
      std::sort(xs.begin(), xs.end());
      std::uint8_t* o = &out[w.index(0, lj)];
      for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
        // Nodes with xs[k] <= x < xs[k + 1] (x > xi for an odd number of crossings).
        const int a = std::max(0, int(std::ceil((xs[k] - w.x0) / w.d)) - 1);
        const int b = std::min(w.nx - 1, int(std::floor((xs[k + 1] - w.x0) / w.d)) + 1);
        for (int li = a; li <= b; ++li) {
          const double x = w.x(li);
          if (x >= xs[k] && x < xs[k + 1]) o[li] = p.soil;
        }
      }
    }
  }
}

std::uint8_t SoilMap::atDepth(std::uint8_t top, double z) const {
  double depth = 0.0;
  std::uint8_t s = top;
  while (soils_[s].thickness > 0.0 && z > depth + soils_[s].thickness) {
    depth += soils_[s].thickness;
    s = soils_[s].below;
  }
  return s;
}

}  // namespace scm
