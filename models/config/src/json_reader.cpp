#include "gleanmer/config/json_reader.h"

#include <fstream>
#include <sstream>
#include <unordered_set>
#include <vector>

namespace gleanmer::config {

namespace {

using json = nlohmann::json;

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: ..." without the
// exception id and on one line.
std::string reasonOf(const std::exception& e) {
  std::string what = e.what();
  const auto close = what.find("] ");
  if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) {
    what = what.substr(close + 2);
  }
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  return what;
}

// Builds the DOM like nlohmann's own SAX DOM parser, plus the depth and duplicate-key checks.
// Errors are thrown from inside the parse, so the partial value is never deeper than the limit.
class StrictDomBuilder : public nlohmann::json_sax<json> {
 public:
  StrictDomBuilder(json& root, const std::string& source) : root_(root), source_(source) {}

  bool null() override { return value(nullptr); }
  bool boolean(bool v) override { return value(v); }
  bool number_integer(number_integer_t v) override { return value(v); }
  bool number_unsigned(number_unsigned_t v) override { return value(v); }
  bool number_float(number_float_t v, const string_t&) override { return value(v); }
  bool string(string_t& v) override { return value(std::move(v)); }
  bool binary(binary_t& v) override { return value(json::binary(std::move(v))); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) {
      fail("duplicate key '" + k + "'" + (f.path.empty() ? "" : " in " + f.path));
    }
    f.last_key = k;
    slot_ = &(*f.value)[k];
    return true;
  }

  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    // Syntax errors carry their line and column in the message; the others (a number out of
    // double range) only the byte offset.
    if (ex.id >= 100 && ex.id < 200) fail(reasonOf(ex));
    fail("byte " + std::to_string(position) + ": " + reasonOf(ex));
  }

 private:
  struct Frame {
    json* value;
    std::string path;
    std::unordered_set<std::string> keys;
    std::string last_key;
  };

  [[noreturn]] void fail(const std::string& reason) const {
    throw JsonInputError(source_ + ": invalid JSON: " + reason);
  }

  std::string childPath() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    if (f.value->is_array()) return f.path + "[" + std::to_string(f.value->size()) + "]";
    return f.path.empty() ? f.last_key : f.path + "." + f.last_key;
  }

  json* place(json&& v) {
    if (frames_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& parent = *frames_.back().value;
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }

  bool value(json&& v) {
    place(std::move(v));
    return true;
  }

  bool open(json&& container) {
    if (frames_.size() >= kMaxJsonDepth) {
      fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    std::string path = childPath();
    json* p = place(std::move(container));
    frames_.push_back(Frame{p, std::move(path), {}, {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  json& root_;
  const std::string& source_;
  std::vector<Frame> frames_;
  json* slot_ = nullptr;
};

}  // namespace

json parseJsonText(const std::string& text, const std::string& source,
                   const JsonReadOptions& options) {
  json root;
  StrictDomBuilder builder(root, source);
  json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true,
                  options.allow_comments);
  return root;
}

std::string readJsonFileText(const std::filesystem::path& path, const std::string& what) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw JsonInputError(name + ": cannot open " + what);
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw JsonInputError(name + ": cannot read " + what + ": not a regular file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw JsonInputError(name + ": cannot open " + what);
  if (size > kMaxJsonFileBytes) {
    throw JsonInputError(name + ": " + what + " too large (" + std::to_string(size) +
                         " bytes, at most " + std::to_string(kMaxJsonFileBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JsonInputError(name + ": cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json readJsonFile(const std::filesystem::path& path, const std::string& what,
                  const JsonReadOptions& options) {
  return parseJsonText(readJsonFileText(path, what), path.string(), options);
}

}  // namespace gleanmer::config
