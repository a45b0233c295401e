// libFuzzer harness: the mesh importer (io/mesh_import.cpp: assimp, then scm's checks). The
// first byte picks the format (.obj, .stl, .ply, .gltf, .glb); the rest is the file. A refused
// input must be an scm::InputError. Seeds: tests/fuzz/seeds/mesh (one per format).
#include <cstdint>

#include "engine/errors.hpp"
#include "io/mesh_import.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExt[] = {".obj", ".stl", ".ply", ".gltf", ".glb"};
  const std::string path = scm::fuzz::writeInput(data + 1, size - 1, kExt[data[0] % 5]);
  try {
    (void)scm::io::importMesh(path, scm::io::MeshImportOptions{});
  } catch (const scm::InputError&) {
  }
  return 0;
}
