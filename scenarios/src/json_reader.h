#pragma once
// Strict reading of JSON objects for configuration files: every key must be known, every value
// in range; errors are InputError "<file>: <path>: <message>" (path like sensor.noise.sigma_m or
// scene.objects[3].radius).

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gleanmer::scenarios::detail {

// Parses `text` (comments allowed) with the strict reader of gleanmer::config (depth limit,
// duplicate keys, number range); errors are InputError naming `file`.
nlohmann::json parseJsonText(const std::string& text, const std::string& file);
// A JSON file's text after the reader's file checks (regular file, size limit).
std::string readJsonFileText(const std::string& path, const std::string& what);

class JsonObject {
 public:
  // `value` must be an object (else an error naming `path`).
  JsonObject(const nlohmann::json& value, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string keyPath(const std::string& key) const;
  bool has(const std::string& key) const;

  // Required and optional values. Ranges are inclusive; a value out of range is an error naming
  // the key, the range and the value.
  double number(const std::string& key, double lo, double hi) const;
  double number(const std::string& key, double lo, double hi, double fallback) const;
  int integer(const std::string& key, long long lo, long long hi) const;
  int integer(const std::string& key, long long lo, long long hi, int fallback) const;
  std::uint64_t unsignedInteger(const std::string& key, std::uint64_t fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // One of `choices`.
  std::string choice(const std::string& key, std::initializer_list<const char*> choices,
                     const std::string& fallback) const;
  // Fixed-size numeric arrays (every element finite).
  Eigen::Vector3f vec3(const std::string& key) const;
  Eigen::Vector2f vec2(const std::string& key) const;
  std::vector<double> numbers(const std::string& key, std::size_t min_size,
                              std::size_t max_size) const;
  JsonObject object(const std::string& key) const;
  std::optional<JsonObject> optionalObject(const std::string& key) const;
  // Array of anything; elements are addressed as path[i].
  const nlohmann::json& array(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key) const;  // marks the key as used

  // Throws if the object has keys that were never read.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void failHere(const std::string& message) const;

 private:
  const nlohmann::json& get(const std::string& key) const;

  const nlohmann::json& value_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> used_;   // keys read
  mutable std::set<std::string> known_;  // keys asked about (for the unknown-key message)
};

std::string describeJsonType(const nlohmann::json& v);

}  // namespace gleanmer::scenarios::detail
