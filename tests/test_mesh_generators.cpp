// Generated contact bodies (engine/mesh_generators.hpp, docs/equations.md §2): closed where their
// construction allows it, wound outwards (positive signed volume, consistent edges), with
// the enclosed volume of the shape they stand for; and validateMesh's rejections.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/errors.hpp"
#include "engine/mesh.hpp"
#include "engine/mesh_generators.hpp"

namespace scm {
namespace {

constexpr double kPi = std::numbers::pi;

// Divergence theorem: V = sum over triangles of a . (b x c) / 6 (positive when outward).
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

struct EdgeStats {
  std::size_t edges = 0;        // undirected
  std::size_t notTwo = 0;       // undirected edges not shared by exactly two triangles
  std::size_t badDirected = 0;  // directed edges used twice or without their reverse
};

EdgeStats edgeStats(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> und, dir;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      ++dir[{a, b}];
      ++und[{std::min(a, b), std::max(a, b)}];
    }
  EdgeStats s;
  s.edges = und.size();
  for (const auto& [e, c] : und) s.notTwo += c != 2;
  for (const auto& [e, c] : dir) s.badDirected += c != 1 || !dir.count({e.second, e.first});
  return s;
}

// For a convex body: every face normal points away from an interior point.
std::size_t inwardFaces(const TriangleMesh& m, const Eigen::Vector3d& inside) {
  std::size_t bad = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    const Eigen::Vector3d c = (a + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    bad += !(n.dot(c - inside) > 0.0);
  }
  return bad;
}

// Area of a regular N-gon inscribed in radius r.
double polygonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }

TEST(MeshGenerators, ProbeIsClosedOutwardWithPolygonVolume) {
  const double D = 0.15, r = 0.5 * D, h = 0.05;
  for (auto [rim, spacing] : {std::pair{256, 0.01}, std::pair{256, 0.005}, std::pair{48, 0.0075}, std::pair{16, 1.0}}) {
    TriangleMesh m = makeProbe(D, h, rim, spacing);
    const EdgeStats e = edgeStats(m);
    EXPECT_EQ(e.notTwo, 0u) << "rim " << rim << " spacing " << spacing;
    EXPECT_EQ(e.badDirected, 0u) << "rim " << rim << " spacing " << spacing;
    EXPECT_EQ(inwardFaces(m, {0, 0, 0.5 * h}), 0u) << "rim " << rim;
    // Euler characteristic of a closed genus-0 surface: V - E + F = 2.
    EXPECT_EQ(std::int64_t(m.vertices.size()) - std::int64_t(e.edges) + std::int64_t(m.triangles.size()), 2);
    // Enclosed volume: the rim polygon times the height; pi r^2 h less the polygon deficit.
    const double V = signedVolume(m), Vpoly = polygonArea(r, rim) * h, Vcyl = kPi * r * r * h;
    EXPECT_GT(V, 0.0);
    EXPECT_NEAR(V, Vpoly, 1e-9 * Vpoly) << "rim " << rim;
    const double deficit = 1.0 - std::sin(2 * kPi / rim) / (2 * kPi / rim);
    EXPECT_LE(V, Vcyl);
    EXPECT_NEAR(V / Vcyl, 1.0 - deficit, 1e-9);
    // Bottom at z = 0, top at z = h, within the radius.
    EXPECT_NEAR(m.lower().z(), 0.0, 1e-15);
    EXPECT_NEAR(m.upper().z(), h, 1e-15);
    EXPECT_NEAR(m.upper().x(), r, 1e-12);
    EXPECT_NEAR(m.lower().x(), -r, 1e-12);
    EXPECT_EQ(validateMesh(m, "probe"), 0u);
  }
}

TEST(MeshGenerators, HemisphereIsClosedOutwardWithSphereVolume) {
  const double r = 0.04;
  for (auto [segs, rings] : {std::pair{128, 32}, std::pair{16, 4}, std::pair{3, 1}}) {
    TriangleMesh m = makeHemisphere(r, segs, rings);
    const EdgeStats e = edgeStats(m);
    EXPECT_EQ(e.notTwo, 0u) << segs << " x " << rings;
    EXPECT_EQ(e.badDirected, 0u) << segs << " x " << rings;
    EXPECT_EQ(inwardFaces(m, {0, 0, 0.6 * r}), 0u) << segs << " x " << rings;
    EXPECT_EQ(std::int64_t(m.vertices.size()) - std::int64_t(e.edges) + std::int64_t(m.triangles.size()), 2);
    // Inscribed in the hemisphere, so below its volume 2/3 pi r^3; fine meshes close to it.
    const double V = signedVolume(m), Vsphere = 2.0 / 3.0 * kPi * r * r * r;
    EXPECT_GT(V, 0.0);
    EXPECT_LT(V, Vsphere);
    if (segs >= 128) {
      EXPECT_NEAR(V / Vsphere, 1.0, 2e-3);
    }
    EXPECT_NEAR(m.lower().z(), 0.0, 1e-15);  // the lowest point at the origin
    EXPECT_NEAR(m.upper().z(), r, 1e-15);
    EXPECT_EQ(validateMesh(m, "hemisphere"), 0u);
  }
}

TEST(MeshGenerators, ProbeBottomMeshedAtInteriorSpacing) {
  // Rings every <= spacing: the bottom has enough vertices for the columns method.
  const double D = 0.15, spacing = 0.005;
  const TriangleMesh m = makeProbe(D, 0.05, 256, spacing);
  std::size_t bottom = 0;
  for (const auto& v : m.vertices) bottom += std::abs(v.z()) < 1e-15;
  // A disc of radius r meshed at spacing s holds about pi r^2 / s^2 vertices or more.
  const double r = 0.5 * D;
  EXPECT_GE(double(bottom), 0.8 * kPi * r * r / (spacing * spacing));
}

TEST(MeshGenerators, PlateVolumeAndOutwardWinding) {
  const double lx = 0.1, ly = 0.06, h = 0.02;
  for (double spacing : {1.0, 0.01, 0.007}) {
    TriangleMesh m = makePlate(lx, ly, h, spacing);
    // The fine bottom meets the sides only at its corners (T-junctions on the bottom rim):
    // closedness is tested only where the bottom is one cell; the volume holds regardless.
    if (spacing >= lx) {
      const EdgeStats e = edgeStats(m);
      EXPECT_EQ(e.notTwo, 0u);
      EXPECT_EQ(e.badDirected, 0u);
    }
    const double V = signedVolume(m);
    EXPECT_NEAR(V, lx * ly * h, 1e-12 * lx * ly * h) << "spacing " << spacing;
    EXPECT_EQ(inwardFaces(m, {0, 0, 0.5 * h}), 0u) << "spacing " << spacing;
    EXPECT_NEAR(m.lower().x(), -0.5 * lx, 1e-15);
    EXPECT_NEAR(m.upper().y(), 0.5 * ly, 1e-15);
    EXPECT_NEAR(m.lower().z(), 0.0, 1e-15);
    EXPECT_NEAR(m.upper().z(), h, 1e-15);
    EXPECT_EQ(validateMesh(m, "plate"), 0u);
  }
}

TEST(MeshGenerators, WheelIsClosedOutwardWithCylinderVolume) {
  const double r = 0.15, b = 0.1;
  for (auto [segments, widthSegments] : {std::pair{512, 4}, std::pair{64, 1}, std::pair{7, 3}}) {
    TriangleMesh m = makeWheel(r, b, segments, widthSegments);
    const EdgeStats e = edgeStats(m);
    EXPECT_EQ(e.notTwo, 0u) << segments;
    EXPECT_EQ(e.badDirected, 0u) << segments;
    EXPECT_EQ(std::int64_t(m.vertices.size()) - std::int64_t(e.edges) + std::int64_t(m.triangles.size()), 2);
    EXPECT_EQ(inwardFaces(m, {0, 0, 0}), 0u) << segments;
    const double V = signedVolume(m), Vpoly = polygonArea(r, segments) * b;
    EXPECT_NEAR(V, Vpoly, 1e-9 * Vpoly) << segments;
    if (segments >= 512) {
      EXPECT_NEAR(V, kPi * r * r * b, 1e-4 * kPi * r * r * b);
    }
    // Axis along y through the origin.
    EXPECT_NEAR(m.lower().y(), -0.5 * b, 1e-15);
    EXPECT_NEAR(m.upper().y(), 0.5 * b, 1e-15);
    EXPECT_NEAR(m.upper().x(), r, 1e-12);
    // The lowest vertex of an inscribed N-gon is within pi/N of straight down.
    EXPECT_GE(m.lower().z(), -r - 1e-15) << segments;
    EXPECT_LE(m.lower().z(), -r * std::cos(kPi / segments) + 1e-15) << segments;
    EXPECT_EQ(validateMesh(m, "wheel"), 0u);
  }
}

constexpr double kGr = 0.15, kGb = 0.1, kGh = 0.03, kGt = 0.02;  // radius, width, grouser height, thickness
constexpr int kGcount = 8, kGsegments = 256;

TEST(MeshGenerators, GrouserWheelIsClosedWithVolume) {
  const double r = kGr, b = kGb, hg = kGh, tg = kGt;
  const TriangleMesh m = makeGrouserWheel(r, b, kGsegments, 3, kGcount, hg, tg);
  const EdgeStats e = edgeStats(m);
  EXPECT_EQ(e.notTwo, 0u);
  EXPECT_EQ(std::int64_t(m.vertices.size()) - std::int64_t(e.edges) + std::int64_t(m.triangles.size()), 2);
  // Volume: a disc plus `count` annular blocks of angular width tg / r, within the
  // polygon deficits (~1e-4 at 256 segments, ~3e-3 of the grousers' share on their tops).
  const double half = 0.5 * tg / r;
  const double area = kPi * r * r + kGcount * half * ((r + hg) * (r + hg) - r * r);
  const double V = signedVolume(m);
  EXPECT_GT(V, 0.0);
  EXPECT_NEAR(V, area * b, 1e-3 * area * b);
  EXPECT_GT(V, kPi * r * r * b * 1.05);  // the grousers are there (7 % of the volume)
  // A grouser centred at angle 0 reaches r + hg (its corners at +-half: (r + hg) cos(half)).
  EXPECT_LE(m.upper().x(), r + hg + 1e-15);
  EXPECT_GE(m.upper().x(), (r + hg) * std::cos(half) - 1e-15);
}

// Outward winding everywhere, including the grousers' flanks (whose normals are
// tangential, so a radial "outward" hint cannot orient them), and no zero-area triangles
// (the side caps' fan from the axis is collinear with a grouser's radial flank).
TEST(MeshGenerators, GrouserWheelWoundOutwardWithoutDegenerateFaces) {
  TriangleMesh m = makeGrouserWheel(kGr, kGb, kGsegments, 3, kGcount, kGh, kGt);
  const EdgeStats e = edgeStats(m);
  // Consistent winding: every directed edge once, its reverse in the neighbour.
  EXPECT_EQ(e.badDirected, 0u) << "of " << 2 * e.edges << " directed edges";
  // Flank faces: normal along the tangent, pointing away from the grouser's centre line.
  const double pitch = 2 * kPi / kGcount;
  std::size_t flanks = 0, inward = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    const Eigen::Vector3d c = (a + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    const Eigen::Vector3d radial(c.x(), 0, c.z());
    if (n.norm() < 1e-12 || std::abs(n.normalized().y()) > 0.5) continue;  // caps (and zero-area ones)
    if (std::abs(n.normalized().dot(radial.normalized())) > 1e-6) continue;        // rim and tops
    ++flanks;
    const double ang = std::atan2(c.z(), c.x());
    const Eigen::Vector3d tangent(-std::sin(ang), 0, std::cos(ang));  // increasing angle
    const double side = std::remainder(ang, pitch) > 0 ? 1.0 : -1.0;  // which flank of its grouser
    inward += n.dot(tangent) * side < 0;
  }
  EXPECT_EQ(flanks, std::size_t(kGcount) * 2 * 3 * 2);  // 2 flanks x 3 width segments x 2 triangles
  EXPECT_EQ(inward, 0u) << "of " << flanks << " grouser flank triangles";
  // A generated mesh has no zero-area triangles for validateMesh to drop.
  EXPECT_EQ(validateMesh(m, "grouser wheel"), 0u);
}

TEST(MeshGenerators, GeneratorsRejectBadArguments) {
  EXPECT_THROW(makeProbe(0.0, 0.05, 64, 0.01), std::invalid_argument);
  EXPECT_THROW(makeProbe(0.15, 0.05, 2, 0.01), std::invalid_argument);
  EXPECT_THROW(makeProbe(0.15, 0.05, 64, 0.0), std::invalid_argument);
  EXPECT_THROW(makePlate(0.1, -0.1, 0.02, 0.01), std::invalid_argument);
  EXPECT_THROW(makeWheel(0.15, 0.1, 2, 1), std::invalid_argument);
  EXPECT_THROW(makeWheel(0.15, 0.0, 64, 1), std::invalid_argument);
  EXPECT_THROW(makeGrouserWheel(0.15, 0.1, 64, 1, 100, 0.01, 0.01), std::invalid_argument);  // overlap
  EXPECT_THROW(makeGrouserWheel(0.15, 0.1, 64, 1, 0, 0.01, 0.01), std::invalid_argument);
}

// Runs validateMesh and returns the InputError's message ("" if it did not throw one).
std::string rejection(TriangleMesh m, const std::string& where) {
  try {
    validateMesh(m, where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(MeshGenerators, ValidateMeshRejectsEmpty) {
  const std::string msg = rejection(TriangleMesh{}, "wheel.stl");
  EXPECT_NE(msg.find("wheel.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'mesh'"), std::string::npos) << msg;
  TriangleMesh noTriangles;
  noTriangles.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_NE(rejection(noTriangles, "x").find("'mesh'"), std::string::npos);
}

TEST(MeshGenerators, ValidateMeshRejectsNonFiniteVertex) {
  TriangleMesh m = tetrahedron();
  m.vertices[2].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = rejection(m, "leg.obj");
  EXPECT_NE(msg.find("leg.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'vertices[2]'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  TriangleMesh inf = tetrahedron();
  inf.vertices[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(rejection(inf, "leg.obj").find("'vertices[3]'"), std::string::npos);
}

TEST(MeshGenerators, ValidateMeshRejectsAllDegenerate) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};  // collinear
  m.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 0, 3}};
  const std::string msg = rejection(m, "blade.stl");
  EXPECT_NE(msg.find("blade.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'triangles'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("degenerate"), std::string::npos) << msg;
}

TEST(MeshGenerators, ValidateMeshRejectsIndexOutOfRange) {
  TriangleMesh m = tetrahedron();
  m.triangles[1][2] = 9;
  const std::string msg = rejection(m, "shoe.ply");
  EXPECT_NE(msg.find("'triangles[1]'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("9"), std::string::npos) << msg;
}

TEST(MeshGenerators, ValidateMeshDropsSomeDegenerate) {
  TriangleMesh m = tetrahedron();
  m.triangles.push_back({1, 1, 2});  // repeated vertex
  m.triangles.push_back({0, 1, 1});
  EXPECT_EQ(validateMesh(m, "t"), 2u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(signedVolume(m), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(edgeStats(m).badDirected, 0u);
}

}  // namespace
}  // namespace scm
