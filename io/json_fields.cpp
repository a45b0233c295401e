#include "io/json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engine/errors.hpp"

namespace scm::io {
namespace {

std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

}  // namespace

JsonNode JsonNode::child(const std::string& key) const {
  if (!has(key)) throwInput(file, field(key), "", "required object is missing");
  const nlohmann::json& c = j.at(key);
  if (!c.is_object()) throwInput(file, field(key), shown(c), "must be a JSON object");
  return {c, file, field(key), log};
}

JsonNode JsonNode::element(std::size_t i) const {
  return {j.at(i), file, path + "[" + std::to_string(i) + "]", log};
}

std::string nearestKey(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t bestD = std::string::npos;
  for (const std::string& k : known) {
    // Edit distance with adjacent transpositions (optimal string alignment): "kpih" is one
    // step from "kphi", as a typist would count it.
    const std::size_t m = key.size(), n = k.size();
    std::vector<std::vector<std::size_t>> t(m + 1, std::vector<std::size_t>(n + 1));
    for (std::size_t a = 0; a <= m; ++a) t[a][0] = a;
    for (std::size_t b = 0; b <= n; ++b) t[0][b] = b;
    for (std::size_t a = 1; a <= m; ++a)
      for (std::size_t b = 1; b <= n; ++b) {
        t[a][b] = std::min({t[a - 1][b] + 1, t[a][b - 1] + 1, t[a - 1][b - 1] + (key[a - 1] == k[b - 1] ? 0 : 1)});
        if (a > 1 && b > 1 && key[a - 1] == k[b - 2] && key[a - 2] == k[b - 1]) t[a][b] = std::min(t[a][b], t[a - 2][b - 2] + 1);
      }
    const std::vector<std::size_t> row = t[m];
    if (row[k.size()] < bestD) bestD = row[k.size()], best = k;
  }
  return bestD <= 3 && 2 * bestD < key.size() ? best : "";
}

void KeyLog::refuseUnknown(const nlohmann::json& root, const std::string& file) const { walk(root, file, ""); }

void KeyLog::walk(const nlohmann::json& j, const std::string& file, const std::string& path) const {
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], file, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!j.is_object()) return;
  const auto it = keys_.find(&j);
  static const std::vector<std::string> none;
  const std::vector<std::string>& known = it == keys_.end() ? none : it->second;
  for (auto e = j.begin(); e != j.end(); ++e) {
    const std::string sub = path.empty() ? e.key() : path + "." + e.key();
    if (std::find(known.begin(), known.end(), e.key()) == known.end()) {
      std::vector<std::string> names(known);
      std::sort(names.begin(), names.end());
      names.erase(std::unique(names.begin(), names.end()), names.end());
      const std::string near = nearestKey(e.key(), names);
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throwInput(file, sub, shown(e.value()),
                 "unknown field" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                     (list.empty() ? std::string("; this object takes no fields here") : "; known here: " + list));
    }
    const auto n = notes_.find(&j);
    if (n != notes_.end() && std::find(n->second.begin(), n->second.end(), e.key()) != n->second.end()) continue;
    walk(e.value(), file, sub);
  }
}

double JsonNode::number(const std::string& key) const {
  if (!has(key)) throwInput(file, field(key), "", "required number is missing");
  const nlohmann::json& v = j.at(key);
  if (!v.is_number()) throwInput(file, field(key), shown(v), "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throwInput(file, field(key), shown(v), "must be finite");
  return d;
}

double JsonNode::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

double JsonNode::positive(const std::string& key) const {
  const double d = number(key);
  if (!(d > 0.0)) throwInput(file, field(key), formatValue(d), "must be > 0");
  return d;
}

double JsonNode::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

int JsonNode::integer(const std::string& key, int lo, int hi) const {
  if (!has(key)) throwInput(file, field(key), "", "required integer is missing");
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer()) throwInput(file, field(key), shown(v), "must be an integer");
  const long long x = v.get<long long>();
  if (x < lo || x > hi)
    throwInput(file, field(key), shown(v), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(x);
}

int JsonNode::integer(const std::string& key, int fallback, int lo, int hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool JsonNode::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& v = j.at(key);
  if (!v.is_boolean()) throwInput(file, field(key), shown(v), "must be true or false");
  return v.get<bool>();
}

std::string JsonNode::string(const std::string& key) const {
  if (!has(key)) throwInput(file, field(key), "", "required string is missing");
  const nlohmann::json& v = j.at(key);
  if (!v.is_string()) throwInput(file, field(key), shown(v), "must be a string");
  return v.get<std::string>();
}

std::string JsonNode::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::vector<double> JsonNode::numbers(const std::string& key, std::size_t minCount, std::size_t maxCount) const {
  if (!has(key)) throwInput(file, field(key), "", "required list of numbers is missing");
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() < minCount || v.size() > maxCount)
    throwInput(file, field(key), shown(v),
               "must be a list of " + std::to_string(minCount) +
                   (maxCount == minCount ? "" : " to " + std::to_string(maxCount)) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throwInput(file, field(key) + "[" + std::to_string(i) + "]", shown(v[i]), "must be a finite number");
    out.push_back(v[i].get<double>());
  }
  return out;
}

std::vector<std::string> JsonNode::strings(const std::string& key) const {
  if (!has(key)) throwInput(file, field(key), "", "required list of strings is missing");
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.empty()) throwInput(file, field(key), shown(v), "must be a non-empty list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throwInput(file, field(key) + "[" + std::to_string(i) + "]", shown(v[i]), "must be a string");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

std::string JsonNode::choice(const std::string& key, const std::vector<std::string>& choices,
                             const std::string& fallback) const {
  const std::string s = string(key, fallback);
  for (const auto& c : choices)
    if (c == s) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
  throwInput(file, field(key), "\"" + s + "\"", "must be one of " + list);
}

nlohmann::json readJsonFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throwInput(path, "file", path, "is a directory, not a JSON file");
  std::ifstream in(path);
  if (!in) throwInput(path, "file", path, "cannot open file");
  // Keys given twice in one object: nlohmann keeps the last silently, so each object's keys
  // are collected as the parser meets them (a stack of objects and arrays, with the path).
  struct Level {
    bool array;
    std::string path;
    std::vector<std::string> keys;
    std::string key;     // the object's current key
    long index = -1;     // the array's current element
  };
  std::vector<Level> stack;
  auto childPath = [&]() -> std::string {
    if (stack.empty()) return "";
    const Level& l = stack.back();
    if (l.array) return l.path + "[" + std::to_string(l.index) + "]";
    return l.path.empty() ? l.key : l.path + "." + l.key;
  };
  auto element = [&] {  // a value begins: in an array it is the next element
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  const nlohmann::json::parser_callback_t onEvent = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start: {
        element();
        const std::string p = childPath();
        stack.push_back({event == E::array_start, p, {}, {}, -1});
        break;
      }
      case E::object_end:
      case E::array_end: stack.pop_back(); break;
      case E::key: {
        Level& l = stack.back();
        const std::string k = parsed.get<std::string>();
        if (std::find(l.keys.begin(), l.keys.end(), k) != l.keys.end())
          throwInput(path, l.path.empty() ? k : l.path + "." + k, "", "key given twice in one object");
        l.keys.push_back(k);
        l.key = k;
        break;
      }
      case E::value: element(); break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(in, onEvent, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throwInput(path, "json", "byte " + std::to_string(e.byte), std::string("malformed JSON: ") + e.what());
  } catch (const nlohmann::json::out_of_range& e) {  // a number beyond double's range (1e999)
    std::string what = e.what();
    const std::size_t colon = what.find("] ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throwInput(path, childPath(), "", "malformed JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    throwInput(path, "json", "", std::string("malformed JSON: ") + e.what());
  } catch (const std::ios_base::failure& e) {  // a read error underneath (a device, a vanished file)
    throwInput(path, "file", path, std::string("cannot read file: ") + e.what());
  }
}

}  // namespace scm::io
