#include "io/mesh_import.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <limits>
#include <set>
#include <system_error>
#include <vector>

#include "engine/errors.hpp"
#include "io/ply_check.hpp"

namespace scm::io {

namespace {

std::string lowerCase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// The rotations documented at UpAxis (header); rows are the scm x, y, z of a file vector.
Eigen::Matrix3d upRotation(UpAxis up, const std::string& where) {
  Eigen::Matrix3d r;
  switch (up) {
    case UpAxis::Z: r << 1, 0, 0, 0, 1, 0, 0, 0, 1; break;
    case UpAxis::NegZ: r << 1, 0, 0, 0, -1, 0, 0, 0, -1; break;
    case UpAxis::Y: r << 1, 0, 0, 0, 0, -1, 0, 1, 0; break;
    case UpAxis::NegY: r << 1, 0, 0, 0, 0, 1, 0, -1, 0; break;
    case UpAxis::X: r << 0, 0, -1, 0, 1, 0, 1, 0, 0; break;
    case UpAxis::NegX: r << 0, 0, 1, 0, 1, 0, -1, 0, 0; break;
    default: throwInput(where, "up_axis", std::to_string(int(up)), "unknown up axis");
  }
  return r;
}

// Leaves the importer with only the loaders that claim this extension. When a file's content
// does not fit its extension (a PLY named .glb), assimp otherwise falls back to guessing the
// format from the content among all of its ~60 loaders, and some of them loop without end on
// malformed input (the fuzzer found a PLY named .glb that hung in a seek loop). With the
// others removed, such a file is refused as "no suitable reader".
void keepOnlyImportersFor(Assimp::Importer& importer, const std::string& extension) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* loader = importer.GetImporter(i);
    std::set<std::string> claimed;
    loader->GetExtensionList(claimed);
    if (!claimed.count(extension)) others.push_back(loader);
  }
  for (Assimp::BaseImporter* loader : others) {
    // A removed loader is ours to delete: the Importer deletes only those still registered.
    if (importer.UnregisterLoader(loader) == aiReturn_SUCCESS) delete loader;
  }
}

}  // namespace

UpAxis parseUpAxis(const std::string& text, const std::string& where) {
  std::string t = lowerCase(text);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t == "x") return UpAxis::X;
  if (t == "y") return UpAxis::Y;
  if (t == "z") return UpAxis::Z;
  if (t == "-x") return UpAxis::NegX;
  if (t == "-y") return UpAxis::NegY;
  if (t == "-z") return UpAxis::NegZ;
  throwInput(where, "up_axis", "'" + text + "'", "expected one of x, y, z, -x, -y, -z");
}

scm::TriangleMesh importMesh(const std::string& path, const MeshImportOptions& opt) {
  if (!std::isfinite(opt.scale) || opt.scale <= 0)
    throwInput(path, "scale", formatValue(opt.scale), "scale must be a finite number > 0 (metres per file unit)");
  const Eigen::Matrix3d rot = upRotation(opt.up, path);

  // Checked here so the message says what is wrong rather than assimp's generic failure.
  std::error_code ec;
  const std::filesystem::path fsPath(path);
  if (!std::filesystem::exists(fsPath, ec)) throwInput(path, "mesh", path, "file not found");
  if (!std::filesystem::is_regular_file(fsPath, ec)) throwInput(path, "mesh", path, "not a regular file");
  // Only formats that are tested; assimp would otherwise guess at anything it can half-read.
  const std::string ext = lowerCase(fsPath.extension().string());
  if (ext != ".obj" && ext != ".stl" && ext != ".ply" && ext != ".gltf" && ext != ".glb")
    throwInput(path, "mesh", path,
               "unsupported mesh format '" + ext + "' (expected .obj, .stl, .ply, .gltf or .glb)");

  if (ext == ".ply") checkPly(path);

  Assimp::Importer importer;
  keepOnlyImportersFor(importer, ext.substr(1));
  // Only positions matter for contact; dropping normals (STL has one per face), texture
  // coordinates and colours lets JoinIdenticalVertices merge vertices that share a position.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_TEXCOORDS | aiComponent_COLORS);
  // ValidateDataStructure runs before the other steps: a face index past the vertices (an
  // ASCII PLY's -1 or 65536) would otherwise be followed by JoinIdenticalVertices out of bounds.
  const unsigned flags = aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_RemoveComponent;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const std::exception& e) {  // assimp normally catches its own; be sure
    throwInput(path, "mesh", path, std::string("cannot read mesh: ") + e.what());
  }
  if (!scene) {
    const std::string why = importer.GetErrorString();
    if (why.rfind("No suitable reader found", 0) == 0)  // keepOnlyImportersFor left none that fits
      throwInput(path, "mesh", path, "cannot read mesh: the content is not a " + ext.substr(1) + " file (no " + ext +
                                         " reader accepts it; is the extension right?)");
    throwInput(path, "mesh", path, "cannot read mesh: " + why);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throwInput(path, "mesh", path, "cannot read mesh: scene is incomplete");

  scm::TriangleMesh mesh;
  const std::size_t maxIndex = std::numeric_limits<std::uint32_t>::max();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (!am || !am->HasPositions()) continue;
    const std::size_t base = mesh.vertices.size();
    if (base + am->mNumVertices > maxIndex)
      throwInput(path, "mesh", std::to_string(base + am->mNumVertices) + " vertices", "too many vertices");
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.push_back(rot * (opt.scale * Eigen::Vector3d(p.x, p.y, p.z)));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no contact surface
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        // Checked per mesh: an index past this mesh must not land in the next one's vertices.
        if (face.mIndices[k] >= am->mNumVertices)
          throwInput(path, "meshes[" + std::to_string(m) + "].faces[" + std::to_string(f) + "]",
                     std::to_string(face.mIndices[k]), "vertex index out of range");
        tri[k] = std::uint32_t(base + face.mIndices[k]);
      }
      mesh.triangles.push_back(tri);
    }
  }
  scm::validateMesh(mesh, path);
  return mesh;
}

}  // namespace scm::io
