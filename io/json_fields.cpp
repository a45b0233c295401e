#include "io/json_fields.hpp"

#include <cmath>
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
  return {c, file, field(key)};
}

JsonNode JsonNode::element(std::size_t i) const {
  return {j.at(i), file, path + "[" + std::to_string(i) + "]"};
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
  std::ifstream in(path);
  if (!in) throwInput(path, "file", path, "cannot open file");
  try {
    return nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throwInput(path, "json", "byte " + std::to_string(e.byte), std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace scm::io
