#include "navbench/common/params.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "navbench/common/types.hpp"

namespace params = navbench::params;
using navbench::Vec2;

namespace {

enum class Areas { kOwn, kOpponent, kBoth };

const params::Codec<Vec2>& vec2Codec() {
  static const params::Codec<Vec2> codec{
      [](const params::Node& node) {
        if (!node.isList() || node.items.size() != 2) {
          throw std::invalid_argument("expected a position [x, y], got " + node.describe());
        }
        return Vec2(params::detail::parseNumber(node.items[0]),
                    params::detail::parseNumber(node.items[1]));
      },
      [](const Vec2& p) {
        return "[" + params::detail::formatNumber(p.x()) + ", " +
               params::detail::formatNumber(p.y()) + "]";
      }};
  return codec;
}

struct Rule {
  bool enabled = true;
  double speed_mps = 1.5;
  Areas areas = Areas::kBoth;
  std::optional<int> keeper;
  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    v.number("speed_mps", speed_mps, "m/s", params::atLeast(0.0), "foul above this speed");
    v.choice("areas", areas,
             params::Choices<Areas>{
                 {"own", Areas::kOwn}, {"opponent", Areas::kOpponent}, {"both", Areas::kBoth}},
             "which areas");
    v.optional("keeper", keeper, "", params::between(0, 15), "keeper id, or null");
  }
};

struct Waypoint {
  Vec2 at_m = Vec2::Zero();
  double after_s = 0.0;
  template <class V>
  void declare(V& v) {
    v.value("at", at_m, vec2Codec(), "where", params::kRequired);
    v.number("after_s", after_s, "s", params::atLeast(0.0), "when");
  }
};

struct Config {
  std::string name = "demo";
  int cards = 3;
  Rule rule;
  std::vector<Waypoint> route;
  double lo_m = 0.1;
  double hi_m = 0.5;
  template <class V>
  void declare(V& v) {
    v.text("name", name, "what it is called");
    v.integer("cards", cards, "", params::above(0), "fouls per card");
    v.section("rule", rule, "the rule");
    v.list("route", route, "the waypoints");
    v.number("lo_m", lo_m, "m", params::any(), "inner radius");
    v.number("hi_m", hi_m, "m", params::any(), "outer radius");
  }
  void validate() const {
    if (!(hi_m > lo_m)) throw std::invalid_argument("hi_m must exceed lo_m");
  }
};

Config readText(const std::string& text) {
  Config config;
  params::read(config, params::parseYaml(text, "c.yaml"));
  return config;
}

std::string errorOf(const std::string& text) {
  try {
    readText(text);
  } catch (const params::Error& error) {
    return error.what();
  }
  return "no error";
}

}  // namespace

TEST(Params, ReadsEveryKindOfField) {
  const Config c = readText(
      "name: test\ncards: 2\nrule:\n  enabled: false\n  speed_mps: 2.5\n  areas: own\n"
      "  keeper: 1\nroute:\n  - at: [1, 2]\n    after_s: 3\n  - at: [-1, 0.5]\n");
  EXPECT_EQ(c.name, "test");
  EXPECT_EQ(c.cards, 2);
  EXPECT_FALSE(c.rule.enabled);
  EXPECT_DOUBLE_EQ(c.rule.speed_mps, 2.5);
  EXPECT_EQ(c.rule.areas, Areas::kOwn);
  EXPECT_EQ(c.rule.keeper, 1);
  ASSERT_EQ(c.route.size(), 2u);
  EXPECT_EQ(c.route[0].at_m, Vec2(1, 2));
  EXPECT_DOUBLE_EQ(c.route[0].after_s, 3.0);
  EXPECT_EQ(c.route[1].at_m, Vec2(-1, 0.5));
  EXPECT_DOUBLE_EQ(c.route[1].after_s, 0.0);  // the item's default
}

TEST(Params, AnEmptyFileGivesTheDefaults) {
  const Config c = readText("");
  EXPECT_EQ(c.name, "demo");
  EXPECT_EQ(c.cards, 3);
  EXPECT_TRUE(c.route.empty());
}

TEST(Params, ErrorsNameFileLineKeyAndWhat) {
  EXPECT_EQ(errorOf("rule:\n  speed_mps: -1\n"),
            "c.yaml:2: rule.speed_mps: must be >= 0 m/s, got -1");
  EXPECT_EQ(errorOf("rule:\n  sped_mps: 1\n"),
            "c.yaml:2: rule.sped_mps: unknown key (known here: enabled, speed_mps, areas, "
            "keeper)");
  EXPECT_EQ(errorOf("cards: 0\n"), "c.yaml:1: cards: must be > 0, got 0");
  EXPECT_EQ(errorOf("cards: two\n"), "c.yaml:1: cards: expected an integer, got 'two'");
  EXPECT_EQ(errorOf("rule:\n  areas: mine\n"),
            "c.yaml:2: rule.areas: expected one of own, opponent, both, got 'mine'");
  EXPECT_EQ(errorOf("rule:\n  enabled: maybe\n"),
            "c.yaml:2: rule.enabled: expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf("rule: 3\n"), "c.yaml:1: rule: expected a map of key: value, got '3'");
  EXPECT_EQ(errorOf("route:\n  - after_s: 1\n"), "c.yaml:2: route[0].at: missing (required)");
  EXPECT_EQ(errorOf("route:\n  - at: [1]\n"),
            "c.yaml:2: route[0].at: expected a position [x, y], got a list");
  EXPECT_EQ(errorOf("route: 5\n"), "c.yaml:1: route: expected a list, got '5'");
  EXPECT_EQ(errorOf("rule:\n  speed_mps: .nan\n"),
            "c.yaml:2: rule.speed_mps: must be finite, got .nan");
  EXPECT_EQ(errorOf("rule:\n  keeper: 16\n"), "c.yaml:2: rule.keeper: must be in [0, 15], got 16");
  EXPECT_EQ(errorOf("lo_m: 2\n"), "c.yaml:1: hi_m must exceed lo_m");
  EXPECT_EQ(errorOf("cards: [1\n"), errorOf("cards: [1\n"));  // stable
  EXPECT_NE(errorOf("cards: [1\n").find("c.yaml:"), std::string::npos);
  EXPECT_NE(errorOf("cards: [1\n").find("not valid YAML"), std::string::npos);
  EXPECT_EQ(errorOf("a: 1\na: 2\n"), "c.yaml:2: a: given twice");
}

TEST(Params, NullClearsAnOptional) {
  Config c;
  c.rule.keeper = 4;
  params::read(c, params::parseYaml("rule:\n  keeper: null\n", "x"));
  EXPECT_FALSE(c.rule.keeper);
}

TEST(Params, DefaultsYamlDocumentsEveryFieldAndReadsBack) {
  Config c;
  c.route = {Waypoint{Vec2(1, 2), 0.5}};
  const std::string yaml = params::defaultsYaml(c);
  EXPECT_NE(yaml.find("rule:  # the rule\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  speed_mps: 1.5  # foul above this speed [m/s] (>= 0)\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("  areas: both  # which areas (own|opponent|both)\n"), std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("  keeper: null"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("- at: [1.0, 2.0]  # where (required)\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  # at: [0.0, 0.0]"), std::string::npos) << yaml;  // the blank item
  Config back;
  params::read(back, params::parseYaml(yaml, "defaults"));
  EXPECT_EQ(params::configHash(back), params::configHash(c));
  ASSERT_EQ(back.route.size(), 1u);
  EXPECT_EQ(back.route[0].at_m, Vec2(1, 2));
}

TEST(Params, TheHashFollowsTheValues) {
  Config a, b;
  EXPECT_EQ(params::configHash(a), params::configHash(b));
  EXPECT_EQ(params::configHash(a).size(), 16u);
  b.rule.speed_mps = 1.6;
  EXPECT_NE(params::configHash(a), params::configHash(b));
}

TEST(Params, DescribeListsPathsUnitsAndRanges) {
  const auto fields = params::describe(Config{});
  const auto it = std::find_if(fields.begin(), fields.end(),
                               [](const auto& f) { return f.path == "rule.speed_mps"; });
  ASSERT_NE(it, fields.end());
  EXPECT_EQ(it->unit, "m/s");
  EXPECT_EQ(it->range, ">= 0");
  EXPECT_EQ(it->default_text, "1.5");
  EXPECT_EQ(it->kind, "number");
  EXPECT_TRUE(std::any_of(fields.begin(), fields.end(),
                          [](const auto& f) { return f.path == "route[].at" && f.required; }));
}

TEST(Params, OverridesSetNestedKeysAndSayWhereTheyCameFrom) {
  params::Node tree = params::parseYaml("rule:\n  speed_mps: 2\n", "c.yaml");
  params::applyOverride(tree, "rule.areas=opponent");
  params::applyOverride(tree, "route=[{at: [3, 4]}]");
  Config c;
  params::read(c, tree);
  EXPECT_DOUBLE_EQ(c.rule.speed_mps, 2.0);
  EXPECT_EQ(c.rule.areas, Areas::kOpponent);
  ASSERT_EQ(c.route.size(), 1u);
  EXPECT_EQ(c.route[0].at_m, Vec2(3, 4));
  params::applyOverride(tree, "rule.speed_mps=-3");
  try {
    params::read(c, tree);
    FAIL();
  } catch (const params::Error& error) {
    EXPECT_STREQ(error.what(), "--set rule.speed_mps=-3: rule.speed_mps: must be >= 0 m/s, got -3");
  }
  EXPECT_THROW(params::applyOverride(tree, "no-equals"), params::Error);
  // speed_mps holds a number, not a section
  EXPECT_THROW(params::applyOverride(tree, "rule.speed_mps.x=1"), params::Error);
}

TEST(Params, MergeOverlaysMapsAndReplacesTheRest) {
  params::Node base = params::parseYaml("a: 1\nb:\n  c: 2\n  d: 3\nl: [1, 2]\n", "base");
  const params::Node top = params::parseYaml("b:\n  d: 4\nl: [9]\ne: 5\n", "top");
  params::merge(base, top);
  EXPECT_EQ(base.find("a")->scalar, "1");
  EXPECT_EQ(base.find("b")->find("c")->scalar, "2");
  EXPECT_EQ(base.find("b")->find("d")->scalar, "4");
  EXPECT_EQ(base.find("l")->items.size(), 1u);
  EXPECT_EQ(base.find("e")->where, "top:4");
}

TEST(Params, CheckAppliesTheDeclaredRangesToValuesSetInCode) {
  Config c;
  EXPECT_NO_THROW(params::check(c, "code"));
  c.rule.speed_mps = -1.0;
  EXPECT_THROW(params::check(c, "code"), params::Error);
  c.rule.speed_mps = 1.0;
  c.hi_m = 0.0;
  EXPECT_THROW(params::check(c, "code"), params::Error);
}

TEST(ParamsRange, Text) {
  EXPECT_EQ(params::any().text(), "");
  EXPECT_EQ(params::atLeast(0).text(), ">= 0");
  EXPECT_EQ(params::above(0.5).text(), "> 0.5");
  EXPECT_EQ(params::between(0, 1).text(), "in [0, 1]");
  EXPECT_TRUE(params::between(0, 1).contains(1.0));
  EXPECT_FALSE(params::above(0).contains(0.0));
}

TEST(ParamsFormat, NumbersReadBackExactly) {
  for (double v : {0.1, 0.5235987755982988, 1.0 / 3.0, 3.0, 1e-9, 123456.789}) {
    const std::string text = params::detail::formatNumber(v);
    EXPECT_EQ(std::stod(text), v) << text;
  }
  EXPECT_EQ(params::detail::formatNumber(0.1), "0.1");
  EXPECT_EQ(params::detail::formatNumber(3.0), "3.0");
}
