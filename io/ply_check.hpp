#pragma once
// A check of a PLY file before assimp reads it: the header strictly (assimp 5.2 loops forever
// on some malformed headers, found by tests/fuzz), and an ASCII body against the header
// (assimp's ASCII reader fills what a line lacks: a face that declares 255 indices and gives 3
// becomes 253 triangles of made-up indices). A binary body is left to assimp.
#include <string>

namespace scm::io {

// Throws InputError naming the file, the line and what it holds where the header is malformed
// (not 'ply' first, an unknown line, a property without a known type, no format), where a line
// of an ASCII element has more or fewer values than the header declares (a list: its count plus
// that many), or where the file ends before the declared elements do.
void checkPly(const std::string& path);

}  // namespace scm::io
