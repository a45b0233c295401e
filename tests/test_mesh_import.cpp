// io/mesh_import: OBJ, STL, PLY and glTF bodies through assimp; scale, up axis and bad files.
// Every file is written here at test time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "test_support.hpp"
#include "engine/mesh.hpp"
#include "io/mesh_import.hpp"

namespace {

using scm::testing::contains;
using scm::testing::inputErrorOf;
using scm::testing::writeFile;

struct TempDir : scm::testing::TempDir {
  TempDir() : scm::testing::TempDir("scm_mesh_import") {}
};

namespace fs = std::filesystem;
using scm::io::importMesh;
using scm::io::MeshImportOptions;
using scm::io::UpAxis;





// Signed volume by the divergence theorem [m^3]: positive for outward winding, and its sign
// flips under a reflection, so it tells a proper rotation from an improper one.
double signedVolume(const scm::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

void expectNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const char* what) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << what << " component " << k;
}

// An axis-aligned box [lo, lo + size] (file units) with outward-wound faces.
struct Box {
  Eigen::Vector3d lo{5, -7, 2};
  Eigen::Vector3d size{10, 20, 30};
  Eigen::Vector3d corner(int n) const {  // n = i + 2 j + 4 k, (i, j, k) in {0, 1}^3
    return lo + Eigen::Vector3d((n & 1) * size.x(), ((n >> 1) & 1) * size.y(), ((n >> 2) & 1) * size.z());
  }
  // Quads, counter-clockwise seen from outside.
  static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

  std::string obj() const {
    std::ostringstream s;
    s.precision(17);
    s << "# box\n";
    for (int n = 0; n < 8; ++n) s << "v " << corner(n).x() << ' ' << corner(n).y() << ' ' << corner(n).z() << '\n';
    for (const auto& q : kQuads) s << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
    return s.str();
  }
  std::string asciiStl() const {
    std::ostringstream s;
    s.precision(17);
    s << "solid box\n";
    for (const auto& q : kQuads) {
      const int tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
      for (const auto& t : tris) {
        const Eigen::Vector3d n =
            (corner(t[1]) - corner(t[0])).cross(corner(t[2]) - corner(t[0])).normalized();
        s << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
        for (int v : t) s << "   vertex " << corner(v).x() << ' ' << corner(v).y() << ' ' << corner(v).z() << '\n';
        s << "  endloop\n endfacet\n";
      }
    }
    s << "endsolid box\n";
    return s.str();
  }
  double volume() const { return size.x() * size.y() * size.z(); }
};

}  // namespace

TEST(MeshImport, ObjBoxTriangulatesAndScalesMillimetresToMetres) {
  TempDir tmp;
  const Box box;
  const std::string path = writeFile(tmp.file("box.obj"), box.obj());
  const double s = 0.001;  // mm -> m
  const scm::TriangleMesh m = importMesh(path, {s, UpAxis::Z});
  EXPECT_EQ(m.triangles.size(), 12u);  // 6 quads, 2 triangles each
  EXPECT_EQ(m.vertices.size(), 8u);
  expectNear(m.lower(), s * box.lo, 1e-12, "lower");
  expectNear(m.upper(), s * (box.lo + box.size), 1e-12, "upper");
  EXPECT_NEAR(signedVolume(m), s * s * s * box.volume(), 1e-15);
}

TEST(MeshImport, AsciiStlBoxMergesVerticesToEight) {
  TempDir tmp;
  const Box box;
  const std::string path = writeFile(tmp.file("box.stl"), box.asciiStl());
  const double s = 0.001;
  const scm::TriangleMesh m = importMesh(path, {s, UpAxis::Z});
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);  // STL repeats each corner per facet; normals removed so they merge
  expectNear(m.lower(), s * box.lo, 1e-9, "lower");
  expectNear(m.upper(), s * (box.lo + box.size), 1e-9, "upper");
  EXPECT_NEAR(signedVolume(m), s * s * s * box.volume(), 1e-12);
}

TEST(MeshImport, UpAxisYMapsFileYToZ) {
  TempDir tmp;
  const Box box;
  const double s = 0.001;
  for (const char* name : {"box.obj", "box.stl"}) {
    SCOPED_TRACE(name);
    const std::string path =
        writeFile(tmp.file(name), std::string(name) == "box.obj" ? box.obj() : box.asciiStl());
    const scm::TriangleMesh m = importMesh(path, {s, UpAxis::Y});
    // (x, y, z) -> (x, -z, y): file y becomes height, file z becomes -y.
    const Eigen::Vector3d hi = box.lo + box.size;
    expectNear(m.lower(), s * Eigen::Vector3d(box.lo.x(), -hi.z(), box.lo.y()), 1e-9, "lower");
    expectNear(m.upper(), s * Eigen::Vector3d(hi.x(), -box.lo.z(), hi.y()), 1e-9, "upper");
    EXPECT_NEAR(signedVolume(m), s * s * s * box.volume(), 1e-12);  // rotation, not reflection
  }
}

TEST(MeshImport, EveryUpAxisIsAProperRotationTakingUpToPlusZ) {
  TempDir tmp;
  // Octahedron with a different half-extent on each of the six semi-axes (file units).
  const double a[6] = {1.0, 4.0, 2.0, 5.0, 3.0, 6.0};  // +x, -x, +y, -y, +z, -z
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p[k / 2] = (k % 2 ? -1.0 : 1.0) * a[k];
    v.push_back(p);
  }
  std::ostringstream obj;
  obj << "o octahedron\n";
  for (const auto& p : v) obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  double fileVolume = 0;
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        std::array<int, 3> t{0 + sx, 2 + sy, 4 + sz};
        if (v[t[0]].dot(v[t[1]].cross(v[t[2]])) < 0) std::swap(t[1], t[2]);  // wind outward
        obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
        fileVolume += a[sx] * a[2 + sy] * a[4 + sz] / 6;  // this octant's corner tetrahedron
      }
  const std::string path = writeFile(tmp.file("octahedron.obj"), obj.str());

  // The table in io/mesh_import.hpp, transcribed independently of the implementation.
  struct Case {
    const char* text;
    UpAxis up;
    int upVertex;  // index into v of the file's up semi-axis
    std::function<Eigen::Vector3d(const Eigen::Vector3d&)> map;
  };
  const Case cases[] = {
      {"z", UpAxis::Z, 4, [](const Eigen::Vector3d& p) { return p; }},
      {"-z", UpAxis::NegZ, 5, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), -p.y(), -p.z()); }},
      {"y", UpAxis::Y, 2, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), -p.z(), p.y()); }},
      {"-y", UpAxis::NegY, 3, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.z(), -p.y()); }},
      {"x", UpAxis::X, 0, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.z(), p.y(), p.x()); }},
      {"-x", UpAxis::NegX, 1, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.z(), p.y(), -p.x()); }},
  };
  const double s = 0.5;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(scm::io::parseUpAxis(c.text, "test"), c.up);
    const scm::TriangleMesh m = importMesh(path, {s, c.up});
    ASSERT_EQ(m.vertices.size(), 6u);
    EXPECT_EQ(m.triangles.size(), 8u);
    EXPECT_NEAR(signedVolume(m), s * s * s * fileVolume, 1e-12);  // det +1 keeps outward winding
    EXPECT_NEAR(m.upper().z(), s * a[c.upVertex], 1e-12);           // the up semi-axis is highest
    for (const auto& p : v) {  // every file vertex lands where the table says
      const Eigen::Vector3d want = s * c.map(p);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& q : m.vertices) best = std::min(best, (q - want).norm());
      EXPECT_LT(best, 1e-12) << "file vertex " << p.transpose();
    }
  }
}

TEST(MeshImport, ParseUpAxisAcceptsVariantsAndRejectsOthers) {
  EXPECT_EQ(scm::io::parseUpAxis("Y", "f.json"), UpAxis::Y);
  EXPECT_EQ(scm::io::parseUpAxis("+z", "f.json"), UpAxis::Z);
  EXPECT_EQ(scm::io::parseUpAxis("-X", "f.json"), UpAxis::NegX);
  for (const char* bad : {"", "w", "up", "--y", "y ", "xy"}) {
    const std::string msg = inputErrorOf([&] { scm::io::parseUpAxis(bad, "scene.json"); });
    EXPECT_TRUE(contains(msg, "scene.json")) << msg;
    EXPECT_TRUE(contains(msg, "up_axis")) << msg;
  }
}

TEST(MeshImport, AsciiPlyTetrahedron) {
  TempDir tmp;
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment tetrahedron\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string path = writeFile(tmp.file("tet.ply"), ply);
  const double s = 2.0;
  const scm::TriangleMesh m = importMesh(path, {s, UpAxis::Z});
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.vertices.size(), 4u);
  expectNear(m.lower(), Eigen::Vector3d::Zero(), 1e-12, "lower");
  expectNear(m.upper(), Eigen::Vector3d::Constant(s), 1e-12, "upper");
  EXPECT_NEAR(signedVolume(m), s * s * s / 6.0, 1e-12);
}

namespace {

std::string base64(const std::string& in) {
  static const char* const tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = std::uint8_t(in[i]);
    const std::uint32_t b1 = i + 1 < in.size() ? std::uint8_t(in[i + 1]) : 0;
    const std::uint32_t b2 = i + 2 < in.size() ? std::uint8_t(in[i + 2]) : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += tbl[(n >> 18) & 63];
    out += tbl[(n >> 12) & 63];
    out += i + 1 < in.size() ? tbl[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? tbl[n & 63] : '=';
  }
  return out;
}

void putU32(std::string& s, std::uint32_t v) {  // little-endian, as glTF requires
  for (int k = 0; k < 4; ++k) s += char((v >> (8 * k)) & 0xff);
}
void putF32(std::string& s, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  putU32(s, bits);
}

// One triangle (0,0,0), (1,0,0), (0,1,0) under a node translated by (1, 2, 3): 36 bytes of
// positions then 3 uint16 indices.
std::string triangleBuffer() {
  std::string b;
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) putF32(b, c);
  for (int i : {0, 1, 2}) {
    b += char(i);
    b += char(0);
  }
  return b;
}

std::string triangleGltfJson(const std::string& bufferUri) {
  const std::string buffer = triangleBuffer();
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
                     R"("nodes":[{"mesh":0,"translation":[1,2,3]}],)"
                     R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],)"
                     R"("buffers":[{"byteLength":)" +
                     std::to_string(buffer.size());
  if (!bufferUri.empty()) json += R"(,"uri":")" + bufferUri + "\"";
  json += R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36,"target":34962},)"
          R"({"buffer":0,"byteOffset":36,"byteLength":6,"target":34963}],)"
          R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
          R"("min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  return json;
}

std::string triangleGlb() {
  std::string json = triangleGltfJson("");
  while (json.size() % 4) json += ' ';
  std::string bin = triangleBuffer();
  while (bin.size() % 4) bin += '\0';
  std::string glb = "glTF";
  putU32(glb, 2);
  putU32(glb, std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  putU32(glb, std::uint32_t(json.size()));
  glb += "JSON";
  glb += json;
  putU32(glb, std::uint32_t(bin.size()));
  glb += std::string("BIN\0", 4);
  glb += bin;
  return glb;
}

}  // namespace

TEST(MeshImport, GltfAndGlbTriangleWithNodeTransformAndYUp) {
  TempDir tmp;
  const std::string gltf = writeFile(
      tmp.file("tri.gltf"), triangleGltfJson("data:application/octet-stream;base64," + base64(triangleBuffer())));
  const std::string glb = writeFile(tmp.file("tri.glb"), triangleGlb());
  for (const std::string& path : {gltf, glb}) {
    SCOPED_TRACE(path);
    const scm::TriangleMesh m = importMesh(path, {1.0, UpAxis::Y});
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.vertices.size(), 3u);
    // File positions after the node translation: (1,2,3), (2,2,3), (1,3,3); Y up maps
    // (x, y, z) -> (x, -z, y).
    expectNear(m.lower(), Eigen::Vector3d(1, -3, 2), 1e-6, "lower");
    expectNear(m.upper(), Eigen::Vector3d(2, -3, 3), 1e-6, "upper");
    // The file's face normal +z (counter-clockwise in the xy plane) becomes -y.
    const auto& t = m.triangles[0];
    const Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    expectNear(n.normalized(), Eigen::Vector3d(0, -1, 0), 1e-6, "normal");
  }
}

TEST(MeshImport, MissingFileNamesThePath) {
  TempDir tmp;
  const std::string path = tmp.file("no_such_wheel.obj");
  const std::string msg = inputErrorOf([&] { importMesh(path, {}); });
  EXPECT_TRUE(contains(msg, path)) << msg;
}

TEST(MeshImport, EmptyObjIsRejected) {
  TempDir tmp;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"zero.obj", ""},
                                   {"comment.obj", "# nothing here\n"},
                                   {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"}}) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(tmp.file(name), text);
    const std::string msg = inputErrorOf([&] { importMesh(path, {}); });
    EXPECT_TRUE(contains(msg, path)) << msg;
  }
}

TEST(MeshImport, AllDegenerateObjIsRejected) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("line.obj"), "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n");
  const std::string msg = inputErrorOf([&] { importMesh(path, {}); });
  EXPECT_TRUE(contains(msg, "degenerate")) << msg;
  EXPECT_TRUE(contains(msg, path)) << msg;
}

TEST(MeshImport, NanCoordinateIsRejected) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("nan.obj"), "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 2 3 4\n");
  const std::string msg = inputErrorOf([&] { importMesh(path, {}); });
  EXPECT_TRUE(contains(msg, path)) << msg;
}

TEST(MeshImport, UnsupportedOrGarbledFilesAreInputErrors) {
  TempDir tmp;
  const Box box;
  std::string shortBinaryStl(80, 'x');  // header, then a facet count with no facets behind it
  shortBinaryStl += std::string("\xe8\x03\0\0", 4);
  const std::pair<std::string, std::string> files[] = {
      {"box.xyz", box.obj()},
      {"short.stl", shortBinaryStl},
      {"garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n"},
      {"garbage.glb", std::string("glTF\x02\0\0\0 garbage", 16)},
      {"garbage.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {"},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(tmp.file(name), bytes);
    const std::string msg = inputErrorOf([&] { importMesh(path, {}); });
    EXPECT_TRUE(contains(msg, path)) << msg;
  }
}

TEST(MeshImport, BadScaleIsRejected) {
  TempDir tmp;
  const std::string path = writeFile(tmp.file("box.obj"), Box().obj());
  for (double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(s);
    const std::string msg = inputErrorOf([&] { importMesh(path, {s, UpAxis::Z}); });
    EXPECT_TRUE(contains(msg, "scale")) << msg;
    EXPECT_TRUE(contains(msg, path)) << msg;
  }
}
