#pragma once
// A check of an ASCII PLY file's body against its header, before assimp reads it: assimp's
// ASCII reader fills what a line lacks (a face that declares 255 indices and gives 3 becomes
// 253 triangles of made-up indices) instead of refusing it. Binary PLY is left to assimp.
#include <string>

namespace scm::io {

// Throws InputError naming the file, the line and what it holds where a line of an element
// has more or fewer values than the header declares (a list: its count plus that many), where
// the file ends before the declared elements do, or where the header is malformed.
void checkAsciiPly(const std::string& path);

}  // namespace scm::io
