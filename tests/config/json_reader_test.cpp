// The strict JSON reader: depth limit, duplicate keys, number range, file checks, one-line errors
// naming the source.
#include "gleanmer/config/json_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using gleanmer::config::JsonInputError;
using gleanmer::config::kMaxJsonDepth;
using gleanmer::config::kMaxJsonFileBytes;
using gleanmer::config::parseJsonText;
using gleanmer::config::readJsonFile;
namespace fs = std::filesystem;

std::string nested(std::size_t depth) {
  std::string s;
  for (std::size_t i = 0; i < depth; ++i)
    s += i % 2 == 0 ? "{\"a\":" : "[";
  s += "1";
  for (std::size_t i = depth; i-- > 0;)
    s += i % 2 == 0 ? "}" : "]";
  return s;
}

std::string errorOf(const std::string& text, const std::string& source = "in.json") {
  try {
    parseJsonText(text, source);
  } catch (const JsonInputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, AcceptsNestingUpToTheLimit) {
  const auto j = parseJsonText(nested(kMaxJsonDepth), "in.json");
  const nlohmann::json* v = &j;
  std::size_t depth = 0;
  while (v->is_structured()) {
    v = v->is_object() ? &v->at("a") : &v->at(0);
    ++depth;
  }
  EXPECT_EQ(depth, kMaxJsonDepth);
  EXPECT_EQ(*v, 1);
}

TEST(JsonReader, RefusesNestingPastTheLimit) {
  const std::string e = errorOf(nested(kMaxJsonDepth + 1));
  EXPECT_EQ(e.rfind("in.json: ", 0), 0u) << e;
  EXPECT_NE(e.find("nested deeper than " + std::to_string(kMaxJsonDepth)), std::string::npos) << e;
}

TEST(JsonReader, RefusesVeryDeepNestingWithoutOverflowingTheStack) {
  std::string deep;
  for (int i = 0; i < 100000; ++i)
    deep += "{\"a\":";
  deep += "1" + std::string(100000, '}');
  EXPECT_NE(errorOf(deep).find("nested deeper than"), std::string::npos);
}

TEST(JsonReader, RefusesDuplicateKeysNamingKeyAndPlace) {
  const std::string e = errorOf(R"({"sensor": {"fx": 50, "fy": 1, "fx": 500}})");
  EXPECT_EQ(e.rfind("in.json: ", 0), 0u) << e;
  EXPECT_NE(e.find("duplicate key 'fx' in sensor"), std::string::npos) << e;
  // The same key in two objects is fine.
  EXPECT_EQ(errorOf(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})"), "");
  EXPECT_NE(errorOf(R"({"c": [{"x": 1}, {"x": 2, "x": 3}]})").find("in c[1]"), std::string::npos);
}

TEST(JsonReader, RefusesNumbersOutOfDoubleRangeWithFileAndByte) {
  const std::string e = errorOf(R"({"a": 1e400})", "big.json");
  EXPECT_EQ(e.rfind("big.json: invalid JSON: byte ", 0), 0u) << e;
  EXPECT_NE(e.find("1e400"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(JsonReader, SyntaxErrorsAreOneLineWithLine) {
  const std::string e = errorOf("{\n\"a\": 1,\n}", "broken.json");
  EXPECT_EQ(e.rfind("broken.json: invalid JSON: parse error at line 3", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(JsonReader, CommentsOnlyWhenAllowed) {
  EXPECT_NE(errorOf("{\"a\": 1 // c\n}"), "");
  EXPECT_EQ(parseJsonText("{\"a\": 1 // c\n}", "in.json", {.allow_comments = true})["a"], 1);
}

TEST(JsonReader, FileChecks) {
  const fs::path dir =
      fs::temp_directory_path() / ("gleanmer_json_reader_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto fileError = [](const fs::path& p) -> std::string {
    try {
      readJsonFile(p, "configuration file");
    } catch (const JsonInputError& e) {
      return e.what();
    }
    return "";
  };
  std::ofstream(dir / "ok.json") << R"({"a": [1, 2]})";
  EXPECT_EQ(readJsonFile(dir / "ok.json", "configuration file")["a"][1], 2);
  EXPECT_NE(fileError(dir / "missing.json").find("cannot open configuration file"),
            std::string::npos);
  EXPECT_NE(fileError(dir).find("not a regular file"), std::string::npos);
  EXPECT_NE(fileError("/dev/zero").find("/dev/zero: cannot read configuration file: not a regular"),
            std::string::npos);
  // Sparse: the size check comes before any read.
  {
    std::ofstream big(dir / "big.json");
    big << "{}";
  }
  fs::resize_file(dir / "big.json", kMaxJsonFileBytes + 1);
  EXPECT_NE(fileError(dir / "big.json").find("too large"), std::string::npos);
  fs::resize_file(dir / "big.json", 2);
  EXPECT_EQ(fileError(dir / "big.json"), "");
  fs::remove_all(dir);
}

}  // namespace
