#include "common/params/param_table.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "tests/common/params/test_config.hpp"

namespace pccbf::params {
namespace {

using testing::ConfigErrorOf;
using testing::Shape;
using testing::TestTree;

TEST(ParamTable, ListsFullKeysInSerializeOrder) {
  TestTree tree;
  const ParamTable table = ParamTable::Of(&tree);
  const std::vector<std::string> expected = {"plan.steps", "plan.gain", "plan.use_brake", "plan.label", "plan.shape",
                                             "plan.inner.offset_m", "rate.period_s"};
  EXPECT_EQ(table.Keys(), expected);
}

TEST(ParamTable, DescribesEachEntry) {
  TestTree tree;
  const ParamTable table = ParamTable::Of(&tree);
  const ParamEntry* steps = table.Find("plan.steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->type(), ParamType::kInt);
  EXPECT_EQ(steps->unit(), Unit::kSteps);
  EXPECT_EQ(steps->doc(), "Number of steps");
  EXPECT_EQ(steps->source(), "default");
  const ParamEntry* shape = table.Find("plan.shape");
  ASSERT_NE(shape, nullptr);
  EXPECT_EQ(shape->choices(), (std::vector<std::string>{"round", "square"}));
  EXPECT_FALSE(shape->has_range());
  EXPECT_EQ(table.Find("plan"), nullptr);
  EXPECT_EQ(table.Find("plan.inner"), nullptr);
}

TEST(ParamTable, ValueTextIsShortestForm) {
  TestTree tree;
  tree.rate.period_s = 1e-8;
  const ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(table.Find("plan.steps")->ValueText(), "30");
  EXPECT_EQ(table.Find("plan.gain")->ValueText(), "0.7");
  EXPECT_EQ(table.Find("plan.use_brake")->ValueText(), "true");
  EXPECT_EQ(table.Find("plan.label")->ValueText(), "alpha");
  EXPECT_EQ(table.Find("plan.shape")->ValueText(), "round");
  EXPECT_EQ(table.Find("plan.inner.offset_m")->ValueText(), "0.25");
  EXPECT_EQ(table.Find("rate.period_s")->ValueText(), "1e-08");
}

TEST(ParamTable, SetFromTextWritesTheField) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  table.Find("plan.steps")->SetFromText("17", "test");
  table.Find("plan.gain")->SetFromText("0.125", "test");
  table.Find("plan.use_brake")->SetFromText("false", "test");
  table.Find("plan.label")->SetFromText("two words", "test");
  table.Find("plan.shape")->SetFromText("square", "test");
  table.Find("plan.inner.offset_m")->SetFromText("-1", "test");  // The closed bound itself.
  EXPECT_EQ(tree.plan.steps, 17);
  EXPECT_DOUBLE_EQ(tree.plan.gain, 0.125);
  EXPECT_FALSE(tree.plan.use_brake);
  EXPECT_EQ(tree.plan.label, "two words");
  EXPECT_EQ(tree.plan.shape, Shape::kSquare);
  EXPECT_DOUBLE_EQ(tree.plan.inner.offset_m, -1.0);
}

TEST(ParamTable, WrongTypeNamesKeyAndExpectedType) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.steps")->SetFromText("2.5", "f.yaml:3"); }),
            "f.yaml:3: plan.steps expects an integer, got '2.5'");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.gain")->SetFromText("abc", "w"); }),
            "w: plan.gain expects a number, got 'abc'");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.gain")->SetFromText("", "w"); }),
            "w: plan.gain expects a number, got ''");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.gain")->SetFromText("nan", "w"); }),
            "w: plan.gain expects a number, got 'nan'");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.use_brake")->SetFromText("yes", "w"); }),
            "w: plan.use_brake expects true or false, got 'yes'");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.shape")->SetFromText("oval", "w"); }),
            "w: plan.shape expects one of round|square, got 'oval'");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.steps")->SetFromText("99999999999", "w"); }),
            "w: plan.steps expects an integer, got '99999999999'");
  // A rejected value leaves the field as it was.
  EXPECT_EQ(tree.plan.steps, 30);
  EXPECT_DOUBLE_EQ(tree.plan.gain, 0.7);
}

TEST(ParamTable, OutOfRangeNamesKeyValueAndRange) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.steps")->SetFromText("-3", "--set plan.steps=-3"); }),
            "--set plan.steps=-3: plan.steps = -3 is out of range [1, 200]");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.gain")->SetFromText("0", "w"); }),
            "w: plan.gain = 0 is out of range (0, 1]");
  EXPECT_EQ(ConfigErrorOf([&] { table.Find("plan.inner.offset_m")->SetFromText("1.0001", "w"); }),
            "w: plan.inner.offset_m = 1.0001 is out of range [-1, 1]");
  EXPECT_EQ(tree.plan.steps, 30);
}

TEST(ParamTable, UnknownKeySuggestsTheNearest) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { table.FindOrThrow("plan.stesp", "--set plan.stesp=3"); }),
            "--set plan.stesp=3: unknown key 'plan.stesp'; did you mean 'plan.steps'?");
  EXPECT_EQ(ConfigErrorOf([&] { table.FindOrThrow("rate.period", "x"); }),
            "x: unknown key 'rate.period'; did you mean 'rate.period_s'?");
  EXPECT_EQ(&table.FindOrThrow("plan.steps", "x"), table.Find("plan.steps"));
}

TEST(ParamTable, KnowsItsSections) {
  TestTree tree;
  const ParamTable table = ParamTable::Of(&tree);
  EXPECT_TRUE(table.IsSection("plan"));
  EXPECT_TRUE(table.IsSection("plan.inner"));
  EXPECT_TRUE(table.IsSection("rate"));
  EXPECT_FALSE(table.IsSection("pla"));       // A prefix of a name is not a section.
  EXPECT_FALSE(table.IsSection("plan.steps"));
  EXPECT_FALSE(table.IsSection("planet"));
}

TEST(ParamTable, CheckRangesCatchesValuesSetInCode) {
  TestTree tree;
  EXPECT_NO_THROW(ParamTable::Of(&tree).CheckRanges());
  tree.plan.steps = 0;
  EXPECT_EQ(ConfigErrorOf([&] { ParamTable::Of(&tree).CheckRanges(); }),
            "invalid parameter: plan.steps = 0 is out of range [1, 200]");
}

TEST(ParamTable, RangeAndUnitText) {
  EXPECT_EQ(RangeText(Range(1, 200)), "[1, 200]");
  EXPECT_EQ(RangeText(Range::AboveTo(0, 1)), "(0, 1]");
  EXPECT_EQ(RangeText(Range::Open(0, 0.5)), "(0, 0.5)");
  EXPECT_EQ(RangeText(Range::AtLeast(-2.5)), "[-2.5, +inf)");
  EXPECT_EQ(std::string(UnitSymbol(Unit::kMps)), "m/s");
  EXPECT_EQ(std::string(UnitSymbol(Unit::kNone)), "");
}

TEST(Range, ContainsHonoursOpenEndsAndRejectsNan) {
  EXPECT_TRUE(Range(1, 2).Contains(1));
  EXPECT_TRUE(Range(1, 2).Contains(2));
  EXPECT_FALSE(Range::AboveTo(1, 2).Contains(1));
  EXPECT_FALSE(Range::Open(1, 2).Contains(2));
  EXPECT_TRUE(Range::AtLeast(0).Contains(1e300));
  EXPECT_FALSE(Range::AtLeast(0).Contains(std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace pccbf::params
