#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace {

struct InnerConfig {
  double radius = 0.02;  // m
  int k = 5;
  template <class V>
  void visit(V& v) {
    v.field("radius", radius, "m", "search radius", 0.001, 1.0);
    v.field("k", k, "", "neighbours", 1, 100);
  }
};

struct OuterConfig {
  bool enabled = true;
  std::string method = "point-based";
  InnerConfig inner;
  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "", "switch");
    v.choice("method", method, {"point-based", "segment-based"}, "method");
    v.section("inner", inner, "inner stage");
  }
};

std::string error_of(const nlohmann::json& j) {
  OuterConfig c;
  try {
    modelseg::apply_config(j, "cfg.json", c);
  } catch (const modelseg::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsSurviveEmptyOverride) {
  OuterConfig c;
  modelseg::apply_config(nlohmann::json::object(), "cfg.json", c);
  EXPECT_DOUBLE_EQ(c.inner.radius, 0.02);
  EXPECT_EQ(c.inner.k, 5);
  EXPECT_TRUE(c.enabled);
}

TEST(Config, OverridesASubset) {
  OuterConfig c;
  modelseg::apply_config(nlohmann::json::parse(R"({"inner": {"k": 7}})"), "cfg.json", c);
  EXPECT_EQ(c.inner.k, 7);
  EXPECT_DOUBLE_EQ(c.inner.radius, 0.02);
}

TEST(Config, UnknownKeyNamesFileAndKey) {
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"inner": {"kk": 7}})")),
            "cfg.json: inner.kk is not a known key");
}

TEST(Config, WrongTypeNamesRange) {
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"inner": {"k": "seven"}})")),
            "cfg.json: inner.k must be an integer in [1, 100]");
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"enabled": 1})")), "cfg.json: enabled must be true or false");
}

TEST(Config, OutOfRangeNamesRangeAndUnit) {
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"inner": {"radius": 2.5}})")),
            "cfg.json: inner.radius is 2.5, allowed range [0.001, 1] m");
  EXPECT_EQ(error_of(nlohmann::json::parse(R"({"method": "magic"})")),
            "cfg.json: method is \"magic\", allowed: point-based, segment-based");
}

TEST(Config, PrintsEffectiveConfiguration) {
  OuterConfig c;
  c.inner.k = 9;
  const auto j = modelseg::to_json(c);
  EXPECT_EQ(j["inner"]["k"], 9);
  EXPECT_EQ(j["method"], "point-based");
  const auto rows = modelseg::describe_config(c);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].key, "inner.radius");
  EXPECT_EQ(rows[2].range, "[0.001, 1]");
}

TEST(Config, FileErrorsNameTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "modelseg_test_config";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.json";
  std::ofstream(bad) << "{ not json";
  OuterConfig c;
  try {
    modelseg::load_config_file(bad, c);
    FAIL() << "expected an error";
  } catch (const modelseg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": invalid JSON"), std::string::npos);
  }
  EXPECT_THROW(modelseg::load_config_file(dir / "missing.json", c), modelseg::InputError);
}

}  // namespace
