#pragma once
// Typed access to JSON fields that turns every missing or mistyped value into an
// InputError naming the file, the field path and the value found.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

namespace scm::io {

// The keys a reader asked about, per JSON object: after reading, every other key is a typo or
// a field this scenario does not use, and is refused (strict scenes).
class KeyLog {
 public:
  void known(const nlohmann::json& object, const std::string& key) { keys_[&object].push_back(key); }
  // A key whose value is free-form documentation: known, and nothing below it checked.
  void note(const nlohmann::json& object, const std::string& key) { notes_[&object].push_back(key); }
  // Throws InputError for the first key (in file order) of any object below `root` that the
  // reader never asked about, naming its path and the nearest known key.
  void refuseUnknown(const nlohmann::json& root, const std::string& file) const;

 private:
  void walk(const nlohmann::json& j, const std::string& file, const std::string& path) const;
  std::unordered_map<const nlohmann::json*, std::vector<std::string>> keys_, notes_;
};

// A JSON object with the file it came from and its path inside that file ("bodies[0].mesh").
struct JsonNode {
  const nlohmann::json& j;
  std::string file;
  std::string path;
  KeyLog* log = nullptr;  // where the keys asked about are noted (none: not strict)

  std::string field(const std::string& key) const { return path.empty() ? key : path + "." + key; }
  // Every accessor asks here first, so a key asked about is a known key.
  bool has(const std::string& key) const {
    if (log && j.is_object()) log->known(j, key);
    return j.is_object() && j.contains(key);
  }
  // Keys that only document (a description, units): known, never read.
  void notes(std::initializer_list<const char*> keys) const {
    if (log && j.is_object())
      for (const char* k : keys) log->known(j, k), log->note(j, k);
  }
  // A sub-value by hand (a list of lists): the same file and log, the path given.
  JsonNode at(const nlohmann::json& v, const std::string& subPath) const { return {v, file, subPath, log}; }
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

// Parses a JSON file; a missing file, a directory, a syntax error, a number beyond double's
// range and a key given twice in one object each name the file (and the byte or the key).
nlohmann::json readJsonFile(const std::string& path);

// The known key nearest to `key` (edit distance, at most 3 and less than half its length),
// or "" when none is near.
std::string nearestKey(const std::string& key, const std::vector<std::string>& known);

}  // namespace scm::io
