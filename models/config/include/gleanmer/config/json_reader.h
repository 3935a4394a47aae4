#pragma once
// The one strict reader of user JSON (configuration, scenario, sweep, power table and report
// files). Beyond the JSON grammar it refuses what nlohmann accepts silently or crashes on:
// duplicate keys in an object, nesting deeper than kMaxJsonDepth (refused while parsing, before a
// deep value exists: nlohmann's copy and destructor recurse), numbers outside double range, and
// files that are not regular or larger than kMaxJsonFileBytes. Errors are one line naming the file.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace gleanmer::config {

// Containers nested in one another: `{"a": [1]}` has depth 2.
inline constexpr std::size_t kMaxJsonDepth = 64;
inline constexpr std::uintmax_t kMaxJsonFileBytes = 64ull << 20;  // 64 MiB

// A JSON input refused; what() is "<source>: <reason>" on one line.
class JsonInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JsonReadOptions {
  bool allow_comments = false;  // scenario files may carry // and /* */ comments
};

// Parses `text`; `source` names it in errors (a file name, "--set key", ...).
nlohmann::json parseJsonText(const std::string& text, const std::string& source,
                             const JsonReadOptions& options = {});

// Reads and parses `path`; `what` says what the file is for the cannot-open message
// ("configuration file", "scenario file", ...).
nlohmann::json readJsonFile(const std::filesystem::path& path, const std::string& what,
                            const JsonReadOptions& options = {});

// The file's text after the same checks as readJsonFile (exists, regular, not oversize).
std::string readJsonFileText(const std::filesystem::path& path, const std::string& what);

}  // namespace gleanmer::config
