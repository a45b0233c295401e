#pragma once
// Soil that varies over the terrain (docs/model.md, "Soil maps"): besides the model's own soil
// (index 0, everywhere nothing else is laid), named soils laid out by a label raster and by
// polygons, each of which may be a layer of some thickness over another soil (a crust over a
// softer sand). Every node's soil is the one over it: the last polygon that holds it, else the
// raster's label there, else the model's soil. Its column of layers gives the pressure,
// strength and shear at its sinkage, and its angle of repose the erosion's limit there.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/soil.hpp"
#include "kernels/window.hpp"

namespace scm {

// A soil of the map: its parameters and, for a layer, its thickness and what lies below it.
struct MappedSoil {
  std::string label;       // the name the scene gives it ("lete", "crust"); entry 0: "default"
  Soil soil;
  double thickness = 0.0;  // layer thickness below the undisturbed surface [m]; 0: no layer (it goes down forever)
  std::uint8_t below = 0;  // the soil under the layer (index; only for thickness > 0)
};

// Labels on a regular grid of samples: sample (i, j) at (x0 + i cell, y0 + j cell) stands for
// the square cell around it. A node outside every cell has no label.
struct SoilRaster {
  int nx = 0, ny = 0;
  double x0 = 0.0, y0 = 0.0;  // world position of sample (0, 0) [m]
  double cell = 1.0;          // [m]
  std::vector<std::uint8_t> soil;  // row-major soil index per sample; kNone: no soil laid there
  static constexpr std::uint8_t kNone = 255;
};

struct SoilPolygon {
  std::uint8_t soil = 0;                  // index
  std::vector<Eigen::Vector2d> vertices;  // world x, y [m], either orientation, not closed
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();  // bounds (set by SoilMap::addPolygon)
};

class SoilMap {
 public:
  static constexpr std::size_t kMaxSoils = 254;  // indices fit in a byte beside SoilRaster::kNone

  // True while nothing but the model's soil is laid: every node's soil is index 0.
  bool uniform() const { return polygons_.empty() && raster_.soil.empty(); }

  // Adds a named soil; returns its index (1, 2, ...; 0 is the model's soil). ParameterError
  // for a thickness that is negative or not finite, a `below` not yet added, or past kMaxSoils.
  std::uint8_t addSoil(const MappedSoil& s);
  void addPolygon(SoilPolygon p);   // later polygons lie over earlier ones; ParameterError below 3 vertices
  void setRaster(SoilRaster r);     // ParameterError for a size that does not match

  // The soils by index; entry 0 stands for the model's own soil (Model::soil: read it with
  // soilOf), with no layer.
  std::size_t size() const { return soils_.size(); }
  const MappedSoil& operator[](std::size_t k) const { return soils_[k]; }
  const std::vector<SoilPolygon>& polygons() const { return polygons_; }
  const SoilRaster& raster() const { return raster_; }

  // The soil index at world (x, y) [m].
  std::uint8_t at(double x, double y) const;
  // at() for every node of window w (node (li, lj) at (x0 + (i0 + li) d, y0 + (j0 + lj) d)),
  // row-major into out (resized). Polygons are tested only on the rows their bounds reach;
  // crossings is the caller's scratch (reused: nothing allocated once it has grown).
  void fill(const kernels::Window& w, std::vector<std::uint8_t>& out, std::vector<double>& crossings) const;
  // The soil that a node of top soil `top` presses at sinkage z [m] below its undisturbed
  // surface: the layer whose depths hold z.
  std::uint8_t atDepth(std::uint8_t top, double z) const;

  SoilMap();

 private:
  std::vector<MappedSoil> soils_;
  std::vector<SoilPolygon> polygons_;
  SoilRaster raster_;
};

}  // namespace scm
