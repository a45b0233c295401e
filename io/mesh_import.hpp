#pragma once
// Contact-body meshes from files (OBJ, STL, PLY, glTF .gltf/.glb) via assimp. The file says
// nothing reliable about units or up axis, so the caller states both.
#include <string>

#include "engine/mesh.hpp"

namespace scm::io {

// Which file axis is "up"; it becomes +z in scm. Each choice maps by a proper rotation
// (det +1, winding and outward normals kept): the quarter or half turn about a horizontal
// axis that carries the up axis onto +z:
//   Z:    (x, y, z) -> ( x,  y,  z)      NegZ: (x, y, z) -> ( x, -y, -z)  half turn about x
//   Y:    (x, y, z) -> ( x, -z,  y)      NegY: (x, y, z) -> ( x,  z, -y)  quarter turns about x
//   X:    (x, y, z) -> (-z,  y,  x)      NegX: (x, y, z) -> ( z,  y, -x)  quarter turns about y
// Y is the inverse of Blender's Z-up -> glTF Y-up export, so a glTF body keeps its +x.
enum class UpAxis { X, Y, Z, NegX, NegY, NegZ };

struct MeshImportOptions {
  double scale = 1.0;   // file units -> metres [m per file unit], finite and > 0
  UpAxis up = UpAxis::Z;
};

// "x", "y", "z", "-x", "-y", "-z" (case-insensitive, optional '+'); anything else -> InputError
// naming `where`, field "up_axis" and the text.
UpAxis parseUpAxis(const std::string& text, const std::string& where);

// Loads every mesh of the scene (node transforms applied), merges them into one body-frame
// mesh [m], scales, rotates `up` onto +z and validates (scm::validateMesh). Any failure (missing
// file, unsupported or unreadable format, bad options, empty or all-degenerate mesh) is an
// InputError naming the file.
scm::TriangleMesh importMesh(const std::string& path, const MeshImportOptions& opt);

}  // namespace scm::io
