#include "engine/mesh_generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace scm {
namespace {

constexpr double kTau = 2.0 * std::numbers::pi;

// Adds a triangle wound so that its normal points along `outward`.
void addTriangle(TriangleMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, const Eigen::Vector3d& outward) {
  const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
  if (n.dot(outward) < 0) std::swap(b, c);
  m.triangles.push_back({a, b, c});
}

std::uint32_t addVertex(TriangleMesh& m, double x, double y, double z) {
  m.vertices.emplace_back(x, y, z);
  return std::uint32_t(m.vertices.size() - 1);
}

// Triangulates the band between two closed rings whose points run by increasing angle.
void zipRings(TriangleMesh& m, const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b,
              const Eigen::Vector3d& outward) {
  const std::size_t na = a.size(), nb = b.size();
  std::size_t i = 0, j = 0;
  while (i < na || j < nb) {
    const double nextA = double(i + 1) / double(na), nextB = double(j + 1) / double(nb);
    if (j < nb && (i >= na || nextB <= nextA)) {
      addTriangle(m, a[i % na], b[j % nb], b[(j + 1) % nb], outward);
      ++j;
    } else {
      addTriangle(m, a[i % na], b[j % nb], a[(i + 1) % na], outward);
      ++i;
    }
  }
}

std::vector<std::uint32_t> ring(TriangleMesh& m, double radius, int segments, double z) {
  std::vector<std::uint32_t> r(static_cast<std::size_t>(segments));
  for (int k = 0; k < segments; ++k) {
    const double a = kTau * k / segments;
    r[std::size_t(k)] = addVertex(m, radius * std::cos(a), radius * std::sin(a), z);
  }
  return r;
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

// Triangles of the side caps, as indices into the profile; index == profile.size() is
// the centre (the axis).
using CapTriangles = std::vector<std::array<std::size_t, 3>>;

CapTriangles fanCap(std::size_t np) {
  CapTriangles cap;
  for (std::size_t k = 0; k < np; ++k) cap.push_back({np, k, (k + 1) % np});
  return cap;
}

// Extrudes a closed counter-clockwise profile in the x-z plane along y, closed by caps.
TriangleMesh extrudeProfile(const std::vector<std::pair<double, double>>& profile, double width, int widthSegments,
                            const CapTriangles& cap) {
  TriangleMesh m;
  const std::size_t np = profile.size();
  std::vector<std::vector<std::uint32_t>> layers(std::size_t(widthSegments) + 1);
  for (int s = 0; s <= widthSegments; ++s) {
    const double y = -0.5 * width + width * s / widthSegments;
    for (const auto& [x, z] : profile) layers[std::size_t(s)].push_back(addVertex(m, x, y, z));
  }
  for (int s = 0; s < widthSegments; ++s)
    for (std::size_t k = 0; k < np; ++k) {
      const std::uint32_t a = layers[std::size_t(s)][k], b = layers[std::size_t(s)][(k + 1) % np];
      const std::uint32_t c = layers[std::size_t(s) + 1][(k + 1) % np], d = layers[std::size_t(s) + 1][k];
      // Outward normal of the profile edge (counter-clockwise in x-z): the edge turned by
      // -90 degrees. Radial guesses fail on a grouser's flanks, whose normal is tangential.
      const auto& [x0, z0] = profile[k];
      const auto& [x1, z1] = profile[(k + 1) % np];
      const Eigen::Vector3d out(z1 - z0, 0.0, -(x1 - x0));
      addTriangle(m, a, b, c, out);
      addTriangle(m, a, c, d, out);
    }
  for (int side = 0; side < 2; ++side) {
    const auto& layer = layers[side == 0 ? 0 : std::size_t(widthSegments)];
    const double y = side == 0 ? -0.5 * width : 0.5 * width;
    const std::uint32_t centre = addVertex(m, 0.0, y, 0.0);
    auto id = [&](std::size_t k) { return k == np ? centre : layer[k]; };
    for (const auto& t : cap) addTriangle(m, id(t[0]), id(t[1]), id(t[2]), Eigen::Vector3d(0, side == 0 ? -1 : 1, 0));
  }
  return m;
}

}  // namespace

TriangleMesh makeProbe(double diameter, double height, int rimSegments, double interiorSpacing) {
  require(diameter > 0 && height > 0 && interiorSpacing > 0, "probe: diameter, height and spacing must be > 0");
  require(rimSegments >= 3, "probe: rim segments must be >= 3");
  TriangleMesh m;
  const double R = 0.5 * diameter;
  const Eigen::Vector3d down(0, 0, -1), up(0, 0, 1);
  // Bottom: centre, then rings every <= interiorSpacing; the outer ring is the rim.
  const int rings = std::max(1, int(std::ceil(R / interiorSpacing)));
  std::vector<std::uint32_t> inner{addVertex(m, 0, 0, 0)};
  std::vector<std::uint32_t> rim;
  for (int k = 1; k <= rings; ++k) {
    const double r = R * k / rings;
    const int segs = k == rings ? rimSegments : std::max(6, int(std::ceil(kTau * r / interiorSpacing)));
    std::vector<std::uint32_t> outer = ring(m, r, segs, 0.0);
    if (inner.size() == 1)
      for (int s = 0; s < segs; ++s) addTriangle(m, inner[0], outer[std::size_t(s)], outer[std::size_t((s + 1) % segs)], down);
    else
      zipRings(m, inner, outer, down);
    inner = std::move(outer);
  }
  rim = inner;
  const std::vector<std::uint32_t> top = ring(m, R, rimSegments, height);
  const std::uint32_t topCentre = addVertex(m, 0, 0, height);
  for (int s = 0; s < rimSegments; ++s) {
    const std::size_t a = std::size_t(s), b = std::size_t((s + 1) % rimSegments);
    addTriangle(m, topCentre, top[a], top[b], up);
    const Eigen::Vector3d mid = 0.5 * (m.vertices[rim[a]] + m.vertices[rim[b]]);
    const Eigen::Vector3d out(mid.x(), mid.y(), 0.0);
    addTriangle(m, rim[a], rim[b], top[b], out);
    addTriangle(m, rim[a], top[b], top[a], out);
  }
  return m;
}

TriangleMesh makeHemisphere(double radius, int segments, int rings) {
  require(radius > 0, "hemisphere: radius must be > 0");
  require(segments >= 3 && rings >= 1, "hemisphere: segments must be >= 3 and rings >= 1");
  TriangleMesh m;
  const std::uint32_t bottom = addVertex(m, 0, 0, 0);
  const Eigen::Vector3d centre(0, 0, radius);
  std::vector<std::uint32_t> inner;
  for (int k = 1; k <= rings; ++k) {
    const double polar = 0.5 * std::numbers::pi * k / rings;  // from the lowest point
    std::vector<std::uint32_t> outer = ring(m, radius * std::sin(polar), segments, radius * (1.0 - std::cos(polar)));
    for (int s = 0; s < segments; ++s) {
      const std::size_t a = std::size_t(s), b = std::size_t((s + 1) % segments);
      const Eigen::Vector3d mid = (m.vertices[outer[a]] + m.vertices[outer[b]]) / 2.0;
      if (inner.empty()) {
        addTriangle(m, bottom, outer[a], outer[b], mid - centre);
      } else {
        const Eigen::Vector3d quad = (mid + (m.vertices[inner[a]] + m.vertices[inner[b]]) / 2.0) / 2.0;
        addTriangle(m, inner[a], outer[a], outer[b], quad - centre);
        addTriangle(m, inner[a], outer[b], inner[b], quad - centre);
      }
    }
    inner = std::move(outer);
  }
  const std::uint32_t top = addVertex(m, 0, 0, radius);  // the equator's disc
  for (int s = 0; s < segments; ++s)
    addTriangle(m, top, inner[std::size_t(s)], inner[std::size_t((s + 1) % segments)], Eigen::Vector3d(0, 0, 1));
  return m;
}

TriangleMesh makePlate(double lx, double ly, double height, double spacing) {
  require(lx > 0 && ly > 0 && height > 0 && spacing > 0, "plate: sizes and spacing must be > 0");
  TriangleMesh m;
  const int nx = std::max(1, int(std::ceil(lx / spacing))), ny = std::max(1, int(std::ceil(ly / spacing)));
  auto id = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) addVertex(m, -0.5 * lx + lx * i / nx, -0.5 * ly + ly * j / ny, 0.0);
  const Eigen::Vector3d down(0, 0, -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      addTriangle(m, id(i, j), id(i + 1, j), id(i + 1, j + 1), down);
      addTriangle(m, id(i, j), id(i + 1, j + 1), id(i, j + 1), down);
    }
  // Top and four sides, attached to the bottom's corners.
  const std::uint32_t b0 = id(0, 0), b1 = id(nx, 0), b2 = id(nx, ny), b3 = id(0, ny);
  const std::uint32_t t0 = addVertex(m, -0.5 * lx, -0.5 * ly, height), t1 = addVertex(m, 0.5 * lx, -0.5 * ly, height);
  const std::uint32_t t2 = addVertex(m, 0.5 * lx, 0.5 * ly, height), t3 = addVertex(m, -0.5 * lx, 0.5 * ly, height);
  const Eigen::Vector3d up(0, 0, 1);
  addTriangle(m, t0, t1, t2, up);
  addTriangle(m, t0, t2, t3, up);
  const std::uint32_t bottom[4] = {b0, b1, b2, b3}, top[4] = {t0, t1, t2, t3};
  const Eigen::Vector3d out[4] = {{0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  for (int s = 0; s < 4; ++s) {
    const int e = (s + 1) % 4;
    addTriangle(m, bottom[s], bottom[e], top[e], out[s]);
    addTriangle(m, bottom[s], top[e], top[s], out[s]);
  }
  return m;
}

TriangleMesh makeWheel(double radius, double width, int segments, int widthSegments) {
  require(radius > 0 && width > 0, "wheel: radius and width must be > 0");
  require(segments >= 3 && widthSegments >= 1, "wheel: segments >= 3 and width segments >= 1");
  std::vector<std::pair<double, double>> profile;
  for (int k = 0; k < segments; ++k) {
    const double a = kTau * k / segments;
    profile.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return extrudeProfile(profile, width, widthSegments, fanCap(profile.size()));
}

TriangleMesh makeGrouserWheel(double radius, double width, int segments, int widthSegments, int count,
                              double grouserHeight, double grouserThickness) {
  require(count >= 1 && grouserHeight > 0 && grouserThickness > 0, "grouser wheel: count, height, thickness > 0");
  require(count * grouserThickness < kTau * radius, "grouser wheel: grousers overlap");
  require(segments >= 3 && widthSegments >= 1, "grouser wheel: segments >= 3 and width segments >= 1");
  // Profile by increasing angle: rim arcs between grousers, each grouser a radial block.
  const double half = 0.5 * grouserThickness / radius;  // angular half-width of a grouser
  const double pitch = kTau / count;
  const int arcSegs = std::max(1, segments / count);
  std::vector<std::pair<double, double>> profile;
  auto at = [&](double r, double a) { profile.emplace_back(r * std::cos(a), r * std::sin(a)); };
  // Caps: a fan from the axis over the rim points, and two triangles per grouser block
  // (a fan over the grouser tops would have zero-area triangles along the radial flanks).
  std::vector<std::size_t> rim;
  CapTriangles cap;
  for (int g = 0; g < count; ++g) {
    const double c = g * pitch;
    const std::size_t b = profile.size();
    at(radius, c - half);
    at(radius + grouserHeight, c - half);
    at(radius + grouserHeight, c + half);
    at(radius, c + half);
    cap.push_back({b, b + 1, b + 2});
    cap.push_back({b, b + 2, b + 3});
    rim.push_back(b);
    rim.push_back(b + 3);
    for (int k = 1; k < arcSegs; ++k) {
      rim.push_back(profile.size());
      at(radius, c + half + (pitch - 2 * half) * k / arcSegs);
    }
  }
  for (std::size_t k = 0; k < rim.size(); ++k) cap.push_back({profile.size(), rim[k], rim[(k + 1) % rim.size()]});
  return extrudeProfile(profile, width, widthSegments, cap);
}

}  // namespace scm
