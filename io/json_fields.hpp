#pragma once
// Typed access to JSON fields that turns every missing or mistyped value into an
// InputError naming the file, the field path and the value found.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace scm::io {

// A JSON object with the file it came from and its path inside that file ("bodies[0].mesh").
struct JsonNode {
  const nlohmann::json& j;
  std::string file;
  std::string path;

  std::string field(const std::string& key) const { return path.empty() ? key : path + "." + key; }
  bool has(const std::string& key) const { return j.is_object() && j.contains(key); }
  JsonNode child(const std::string& key) const;  // required object
  JsonNode element(std::size_t i) const;

  double number(const std::string& key) const;                       // required, finite
  double number(const std::string& key, double fallback) const;      // optional, finite
  double positive(const std::string& key) const;                     // required, > 0
  double positive(const std::string& key, double fallback) const;
  int integer(const std::string& key, int lo, int hi) const;         // required, in [lo, hi]
  int integer(const std::string& key, int fallback, int lo, int hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, std::size_t minCount, std::size_t maxCount) const;
  std::vector<std::string> strings(const std::string& key) const;
  // One of `choices`; otherwise an error listing them.
  std::string choice(const std::string& key, const std::vector<std::string>& choices, const std::string& fallback) const;
};

// Parses a JSON file; a missing file or a syntax error names the file (and the byte).
nlohmann::json readJsonFile(const std::string& path);

}  // namespace scm::io
