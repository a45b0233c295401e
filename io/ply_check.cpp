#include "io/ply_check.hpp"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

#include "engine/errors.hpp"

namespace scm::io {
namespace {

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int scalars = 0;      // scalar properties before the list (or all of them)
  bool list = false;    // one list property (faces), after the scalars
  int after = 0;        // scalar properties after the list
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

}  // namespace

void checkPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwInput(path, "mesh", path, "cannot open file");
  std::string line;
  std::uint64_t lineNo = 0;
  auto bad = [&](const std::string& what) {
    std::string shown = line.substr(0, 60);
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';  // one printable line
    throwInput(path, "line " + std::to_string(lineNo), "\"" + shown + "\"", what);
  };
  // The header, strictly (assimp 5.2 loops forever on some malformed headers): "ply", one
  // format line, elements with counts, typed properties, end_header.
  static const char* const kTypes[] = {"char",  "uchar",  "short",  "ushort", "int",     "uint",    "float",
                                       "double", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                                       "float32", "float64"};
  auto isType = [](const std::string& t) {
    for (const char* k : kTypes)
      if (t == k) return true;
    return false;
  };
  ++lineNo;
  if (!std::getline(in, line) || words(line) != std::vector<std::string>{"ply"})
    bad("not a PLY file: its first line must be 'ply'");
  std::vector<Element> elements;
  bool ascii = false, format = false;
  for (;;) {
    if (!std::getline(in, line)) bad("the header has no end_header");
    ++lineNo;
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (format || w.size() != 3 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        bad("one format line: ascii, binary_little_endian or binary_big_endian, and a version");
      format = true;
      ascii = w[1] == "ascii";
    } else if (w[0] == "element") {
      std::uint64_t n = 0;
      if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), n).ec != std::errc())
        bad("an element needs a name and a count");
      elements.push_back({w[1], n});
    } else if (w[0] == "property") {
      if (elements.empty()) bad("a property before any element");
      Element& e = elements.back();
      if (w.size() == 5 && w[1] == "list" && isType(w[2]) && isType(w[3])) {
        if (e.list) bad("more than one list property in element '" + e.name + "' (not supported)");
        e.list = true;
      } else if (w.size() == 3 && isType(w[1])) {
        (e.list ? e.after : e.scalars) += 1;
      } else {
        bad("a property is 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      }
    } else {
      bad("unknown header line");
    }
  }
  if (!format) bad("the header has no format line");
  if (!ascii) return;  // binary: assimp reads exact byte counts
  // The body: one line per element instance, in header order.
  for (const Element& e : elements)
    for (std::uint64_t k = 0; k < e.count; ++k) {
      do {
        if (!std::getline(in, line))
          throwInput(path, e.name + "[" + std::to_string(k) + "]", "end of file",
                     "the file ends after " + std::to_string(k) + " of the " + std::to_string(e.count) + " " +
                         e.name + " lines the header declares");
        ++lineNo;
      } while (words(line).empty());
      const std::vector<std::string> w = words(line);
      std::size_t want = std::size_t(e.scalars + e.after);
      if (e.list) {
        if (w.size() <= std::size_t(e.scalars)) bad(e.name + " " + std::to_string(k) + " lacks its list");
        std::uint64_t n = 0;
        const std::string& c = w[std::size_t(e.scalars)];
        if (std::from_chars(c.data(), c.data() + c.size(), n).ec != std::errc() || n > 1000000)
          bad(e.name + " " + std::to_string(k) + ": list count '" + c + "' is not a count");
        want += 1 + std::size_t(n);
        if (w.size() != want)
          bad(e.name + " " + std::to_string(k) + " declares " + std::to_string(n) + " values in its list and gives " +
              std::to_string(w.size() - std::size_t(e.scalars) - 1 - std::size_t(e.after)));
      } else if (w.size() != want) {
        bad(e.name + " " + std::to_string(k) + " has " + std::to_string(w.size()) + " values, the header declares " +
            std::to_string(want));
      }
    }
}

}  // namespace scm::io
