#include "common/params/dump.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "common/params/yaml_layer.hpp"
#include "tests/common/params/test_config.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::params {
namespace {

using testing::Shape;
using testing::TestTree;

TEST(FormatText, OneAlignedLinePerKey) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplySetAssignment("plan.steps=20", &table);
  const std::vector<std::string> lines = pccbf::testing::SplitLines(FormatText(table));
  ASSERT_EQ(lines.size(), 7u);
  // Keys are padded to the longest, "plan.inner.offset_m" (19 characters).
  EXPECT_EQ(lines[0], "plan.steps          = 20  [steps]  (--set)  \u2014 Number of steps");
  EXPECT_EQ(lines[1], "plan.gain           = 0.7  (default)  \u2014 Gain");
  EXPECT_EQ(lines[3], "plan.label          = \"alpha\"  (default)  \u2014 A label");
  EXPECT_EQ(lines[4], "plan.shape          = round  (default)  \u2014 Shape");
  EXPECT_EQ(lines[5], "plan.inner.offset_m = 0.25  [m]  (default)  \u2014 Offset");
}

TEST(FormatJson, KeyedByDottedKeyWithEverythingAboutEachValue) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlText("plan:\n  gain: 0.5\n", LayerOrigin{"f.yaml", "file:f.yaml", true}, &table);
  const nlohmann::json json = nlohmann::json::parse(FormatJson(table, {"paper", "jackal"}));
  EXPECT_EQ(json.at("profiles"), nlohmann::json({"paper", "jackal"}));
  const nlohmann::json& steps = json.at("plan.steps");
  EXPECT_EQ(steps.at("value"), 30);
  EXPECT_TRUE(steps.at("value").is_number_integer());
  EXPECT_EQ(steps.at("type"), "integer");
  EXPECT_EQ(steps.at("unit"), "steps");
  EXPECT_EQ(steps.at("min"), 1);
  EXPECT_TRUE(steps.at("min").is_number_integer());
  EXPECT_EQ(steps.at("max"), 200);
  EXPECT_EQ(steps.at("doc"), "Number of steps");
  EXPECT_EQ(steps.at("source"), "default");
  const nlohmann::json& gain = json.at("plan.gain");
  EXPECT_DOUBLE_EQ(gain.at("value").get<double>(), 0.5);
  EXPECT_EQ(gain.at("min_exclusive"), true);
  EXPECT_EQ(gain.at("max_exclusive"), false);
  EXPECT_EQ(gain.at("source"), "file:f.yaml:2");
  EXPECT_EQ(json.at("plan.use_brake").at("value"), true);
  EXPECT_TRUE(json.at("plan.use_brake").at("min").is_null());
  EXPECT_EQ(json.at("plan.shape").at("choices"), nlohmann::json({"round", "square"}));
  EXPECT_EQ(json.at("plan.label").at("value"), "alpha");
  EXPECT_EQ(json.size(), 8u);  // Seven keys plus "profiles".
}

TEST(FormatYaml, LoadsBackToTheSameValues) {
  TestTree changed;
  changed.plan.steps = 7;
  changed.plan.gain = 0.1 + 0.2;  // 0.30000000000000004 must survive the trip exactly.
  changed.plan.use_brake = false;
  changed.plan.label = "true";    // A string that looks like a bool stays a string.
  changed.plan.shape = Shape::kSquare;
  changed.plan.inner.offset_m = -0.75;
  changed.rate.period_s = 1e-3;
  const std::string yaml = FormatYaml(ParamTable::Of(&changed));
  TestTree loaded;
  ParamTable table = ParamTable::Of(&loaded);
  ApplyYamlText(yaml, LayerOrigin{"dump", "file:dump", true}, &table);
  EXPECT_EQ(loaded.plan.steps, 7);
  EXPECT_EQ(loaded.plan.gain, changed.plan.gain);
  EXPECT_FALSE(loaded.plan.use_brake);
  EXPECT_EQ(loaded.plan.label, "true");
  EXPECT_EQ(loaded.plan.shape, Shape::kSquare);
  EXPECT_EQ(loaded.plan.inner.offset_m, -0.75);
  EXPECT_EQ(loaded.rate.period_s, 1e-3);
  EXPECT_NE(yaml.find("# Number of steps"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace pccbf::params
