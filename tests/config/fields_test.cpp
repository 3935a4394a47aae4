// Field descriptions: the registry entries (with the struct's initialisers as defaults) and the
// typed struct from a Config come from one list per struct, nested structs under a prefix.
#include "gleanmer/config/fields.h"

#include <gtest/gtest.h>

#include <sstream>

namespace gleanmer::config {
namespace {

enum class Policy { kFirst, kSecond };

struct Inner {
  std::uint32_t lines = 8;
  Policy policy = Policy::kSecond;
  static const Fields<Inner>& fields() {
    static const Fields<Inner> f = {
        number<Inner>("lines", &Inner::lines, "lines", 1, 64, "line count").pow2(),
        choice<Inner>("policy", &Inner::policy,
                      {{"first", Policy::kFirst}, {"second", Policy::kSecond}}, "policy"),
    };
    return f;
  }
};

struct Outer {
  double hz = 125e6;
  bool fast = true;
  std::uint32_t size_bytes = 2048;  // configured in KB
  Inner inner;
  static const Fields<Outer>& fields() {
    static const Fields<Outer> f = join<Outer>({
        {
            number<Outer>("clock.hz", &Outer::hz, "Hz", 1e6, 1e9, "clock"),
            flag<Outer>("fast", &Outer::fast, "fast path"),
            custom<Outer>(
                intParam("size_kb", 0, "KB", 0, 16, "size in KB"),
                [](const Outer& o) { return nlohmann::json(o.size_bytes / 1024); },
                [](Outer& o, const nlohmann::json& v) {
                  o.size_bytes = v.get<std::uint32_t>() * 1024;
                }),
        },
        nest<Outer>("inner.", &Outer::inner, Inner::fields()),
    });
    return f;
  }
};

ParamRegistry registry() {
  ParamRegistry r;
  r.add(specsOf(Outer::fields(), Outer{}, "top."));
  return r;
}

TEST(Fields, RegistryEntriesCarryTheStructDefaultsAndTheDescriptions) {
  const ParamRegistry r = registry();
  ASSERT_EQ(r.all().size(), 5u);
  EXPECT_EQ(r.find("top.clock.hz")->default_value, 125e6);
  EXPECT_EQ(r.find("top.clock.hz")->type, ParamType::kFloat);
  EXPECT_EQ(r.find("top.fast")->default_value, true);
  EXPECT_EQ(r.find("top.size_kb")->default_value, 2);
  const ParamSpec* lines = r.find("top.inner.lines");
  ASSERT_NE(lines, nullptr);
  EXPECT_EQ(lines->type, ParamType::kInt);
  EXPECT_TRUE(lines->power_of_two);
  EXPECT_EQ(lines->default_value, 8);
  EXPECT_EQ(lines->unit, "lines");
  EXPECT_EQ(lines->max, 64);
  const ParamSpec* policy = r.find("top.inner.policy");
  EXPECT_EQ(policy->default_value, "second");
  EXPECT_EQ(policy->choices, (std::vector<std::string>{"first", "second"}));
}

TEST(Fields, TheTypedStructIsReadFromTheEffectiveValues) {
  const ParamRegistry r = registry();
  Config c(r);
  c.set("top.clock.hz=250e6");
  c.set("top.fast=false");
  c.set("top.size_kb=4");
  c.set("top.inner.lines=32");
  c.set("top.inner.policy=first");
  Outer o;
  readFields(c, Outer::fields(), o, "top.");
  EXPECT_EQ(o.hz, 250e6);
  EXPECT_FALSE(o.fast);
  EXPECT_EQ(o.size_bytes, 4096u);
  EXPECT_EQ(o.inner.lines, 32u);
  EXPECT_EQ(o.inner.policy, Policy::kFirst);
  // Defaults round-trip: a default Config gives back the initialisers.
  Outer d;
  d.hz = 0;
  d.inner.lines = 1;
  readFields(Config(r), Outer::fields(), d, "top.");
  EXPECT_EQ(d.hz, 125e6);
  EXPECT_EQ(d.inner.lines, 8u);
}

TEST(Fields, ValuesOutsideTheDescriptionAreRefused) {
  const ParamRegistry r = registry();
  Config c(r);
  EXPECT_THROW(c.set("top.inner.lines=12"), ConfigError);  // not a power of two
  EXPECT_THROW(c.set("top.inner.lines=128"), ConfigError);
  EXPECT_THROW(c.set("top.inner.policy=third"), ConfigError);
  EXPECT_THROW(c.set("top.size_kb=17"), ConfigError);
}

TEST(Fields, ADefaultOutsideItsOwnRangeIsADeclarationError) {
  struct Bad {
    int n = 100;
  };
  const Fields<Bad> f = {number<Bad>("n", &Bad::n, "", 0, 10, "n")};
  ParamRegistry r;
  EXPECT_THROW(r.add(specsOf(f)), std::logic_error);
  struct Unnamed {
    Policy p = static_cast<Policy>(7);
  };
  const Fields<Unnamed> g = {choice<Unnamed>("p", &Unnamed::p, {{"first", Policy::kFirst}}, "p")};
  EXPECT_THROW(r.add(specsOf(g)), std::logic_error);
}

TEST(Fields, TheReferenceTableHasOneRowPerKey) {
  const ParamRegistry r = registry();
  std::ostringstream os;
  Config(r).printMarkdown(os);
  const std::string page = os.str();
  EXPECT_NE(page.find("| `top.inner.lines` | integer, power of two | `8` | lines | [1, 64] |  | "
                      "line count |"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("| `top.inner.policy` | string | `second` |  | {first, second} |  | policy |"),
            std::string::npos)
      << page;
  std::size_t rows = 0;
  for (std::size_t p = page.find("\n| `"); p != std::string::npos; p = page.find("\n| `", p + 1))
    ++rows;
  EXPECT_EQ(rows, 5u);
}

}  // namespace
TEST(Fields, APlausibleRangeIsDeclaredWithItsReasonAndShown) {
  struct Unit {
    int lanes = 2;
  };
  const Fields<Unit> f = {number<Unit>("lanes", &Unit::lanes, "lanes", 1, 64, "box-test lanes")
                              .plausible(1, 8, "one node's entries")};
  ParamRegistry r;
  r.add(specsOf(f, Unit{}, "u."));
  const ParamSpec* s = r.find("u.lanes");
  ASSERT_TRUE(s->hasPlausibleRange());
  EXPECT_EQ(s->plausible_min, 1);
  EXPECT_EQ(s->plausible_max, 8);
  std::ostringstream text, page;
  Config(r).print(text);
  Config(r).printMarkdown(page);
  EXPECT_NE(text.str().find("{plausible 1..8}"), std::string::npos) << text.str();
  EXPECT_NE(page.str().find("| [1, 64] | 1..8: one node's entries | box-test lanes |"),
            std::string::npos)
      << page.str();
  EXPECT_FALSE(r.find("u.lanes") == nullptr);
}

TEST(Fields, APlausibleRangeOutsideTheValidRangeOrMissingTheDefaultIsRefused) {
  struct Unit {
    int lanes = 2;
  };
  auto declare = [](double lo, double hi, std::string why) {
    const Fields<Unit> f = {
        number<Unit>("lanes", &Unit::lanes, "", 1, 64, "lanes").plausible(lo, hi, why)};
    ParamRegistry r;
    r.add(specsOf(f));
  };
  EXPECT_NO_THROW(declare(1, 8, "why"));
  EXPECT_THROW(declare(0, 8, "why"), std::logic_error);   // below the valid range
  EXPECT_THROW(declare(4, 8, "why"), std::logic_error);   // the default is outside
  EXPECT_THROW(declare(8, 1, "why"), std::logic_error);   // not ordered
  EXPECT_THROW(declare(1, 8, ""), std::logic_error);      // no reason
}

}  // namespace gleanmer::config
