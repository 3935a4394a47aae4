#include "json_reader.h"

#include <cmath>
#include <sstream>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/scenarios/input_error.h"

namespace gleanmer::scenarios::detail {

nlohmann::json parseJsonText(const std::string& text, const std::string& file) {
  try {
    return config::parseJsonText(text, file, {.allow_comments = true});
  } catch (const config::JsonInputError& e) {
    throw InputError(e.what());
  }
}

std::string readJsonFileText(const std::string& path, const std::string& what) {
  try {
    return config::readJsonFileText(path, what);
  } catch (const config::JsonInputError& e) {
    throw InputError(e.what());
  }
}

std::string describeJsonType(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  std::string s = v.type_name();
  if (v.is_primitive()) {
    std::string text = v.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    s += " " + text;
  }
  return s;
}

JsonObject::JsonObject(const nlohmann::json& value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {
  if (!value_.is_object()) {
    throw InputError(file_ + ": " + (path_.empty() ? std::string("top level") : path_) +
                     ": expected an object, got " + describeJsonType(value_));
  }
}

std::string JsonObject::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonObject::has(const std::string& key) const {
  known_.insert(key);
  return value_.contains(key);
}

void JsonObject::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_ + ": " + keyPath(key) + ": " + message);
}

void JsonObject::failHere(const std::string& message) const {
  throw InputError(file_ + ": " + (path_.empty() ? std::string("top level") : path_) + ": " +
                   message);
}

const nlohmann::json& JsonObject::get(const std::string& key) const {
  const auto it = value_.find(key);
  known_.insert(key);
  if (it == value_.end()) fail(key, "missing (required)");
  used_.insert(key);
  return *it;
}

const nlohmann::json& JsonObject::raw(const std::string& key) const {
  return get(key);
}

namespace {
std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
}  // namespace

double JsonObject::number(const std::string& key, double lo, double hi) const {
  const auto& v = get(key);
  if (!v.is_number()) fail(key, "expected a number, got " + describeJsonType(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) {
    fail(key, "out of range [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " +
                  formatNumber(x));
  }
  return x;
}

double JsonObject::number(const std::string& key, double lo, double hi, double fallback) const {
  if (!has(key)) return fallback;
  return number(key, lo, hi);
}

int JsonObject::integer(const std::string& key, long long lo, long long hi) const {
  const auto& v = get(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + describeJsonType(v));
  const long long x = v.is_number_unsigned() && v.get<unsigned long long>() > 1ull << 62
                          ? (1ll << 62)
                          : v.get<long long>();
  if (x < lo || x > hi) {
    fail(key,
         "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  }
  return static_cast<int>(x);
}

int JsonObject::integer(const std::string& key, long long lo, long long hi, int fallback) const {
  if (!has(key)) return fallback;
  return integer(key, lo, hi);
}

std::uint64_t JsonObject::unsignedInteger(const std::string& key, std::uint64_t fallback) const {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_number_unsigned()) {
    fail(key, "expected a non-negative integer, got " + describeJsonType(v));
  }
  return v.get<std::uint64_t>();
}

bool JsonObject::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + describeJsonType(v));
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) const {
  const auto& v = get(key);
  if (!v.is_string()) fail(key, "expected a string, got " + describeJsonType(v));
  return v.get<std::string>();
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  return string(key);
}

std::string JsonObject::choice(const std::string& key, std::initializer_list<const char*> choices,
                               const std::string& fallback) const {
  const std::string s = string(key, fallback);
  std::string list;
  for (const char* c : choices) {
    if (s == c) return s;
    list += list.empty() ? "" : ", ";
    list += c;
  }
  fail(key, "unknown value '" + s + "' (expected one of: " + list + ")");
}

std::vector<double> JsonObject::numbers(const std::string& key, std::size_t min_size,
                                        std::size_t max_size) const {
  const auto& v = get(key);
  if (!v.is_array()) fail(key, "expected an array of numbers, got " + describeJsonType(v));
  if (v.size() < min_size || v.size() > max_size) {
    fail(key,
         min_size == max_size
             ? "expected " + std::to_string(min_size) + " numbers, got " + std::to_string(v.size())
             : "expected " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                   " numbers, got " + std::to_string(v.size()));
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      fail(key,
           "element " + std::to_string(i) + " is not a finite number: " + describeJsonType(v[i]));
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

Eigen::Vector3f JsonObject::vec3(const std::string& key) const {
  const auto n = numbers(key, 3, 3);
  return Eigen::Vector3d(n[0], n[1], n[2]).cast<float>();
}

Eigen::Vector2f JsonObject::vec2(const std::string& key) const {
  const auto n = numbers(key, 2, 2);
  return Eigen::Vector2d(n[0], n[1]).cast<float>();
}

JsonObject JsonObject::object(const std::string& key) const {
  return JsonObject(get(key), file_, keyPath(key));
}

std::optional<JsonObject> JsonObject::optionalObject(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return object(key);
}

const nlohmann::json& JsonObject::array(const std::string& key) const {
  const auto& v = get(key);
  if (!v.is_array()) fail(key, "expected an array, got " + describeJsonType(v));
  return v;
}

void JsonObject::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    if (used_.count(it.key()) == 0) {
      std::string known;
      for (const auto& k : known_)
        known += (known.empty() ? "" : ", ") + k;
      fail(it.key(),
           "unknown key" + (known.empty() ? std::string() : " (known keys here: " + known + ")"));
    }
  }
}

}  // namespace gleanmer::scenarios::detail
