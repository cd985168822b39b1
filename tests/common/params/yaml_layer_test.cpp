#include "common/params/yaml_layer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/common/params/test_config.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::params {
namespace {

using testing::ConfigErrorOf;
using testing::Shape;
using testing::TestTree;

const LayerOrigin kProfile{"profile demo", "profile:demo", false};
const LayerOrigin kFile{"f.yaml", "file:f.yaml", true};

TEST(ApplyYamlText, SetsNestedAndDottedKeysWithTheirSources) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlText("plan:\n"
                "  steps: 12\n"
                "  shape: square\n"
                "  inner: {offset_m: -0.5}\n"
                "rate.period_s: 0.05\n",
                kFile, &table);
  EXPECT_EQ(tree.plan.steps, 12);
  EXPECT_EQ(tree.plan.shape, Shape::kSquare);
  EXPECT_DOUBLE_EQ(tree.plan.inner.offset_m, -0.5);
  EXPECT_DOUBLE_EQ(tree.rate.period_s, 0.05);
  EXPECT_EQ(table.Find("plan.steps")->source(), "file:f.yaml:2");
  EXPECT_EQ(table.Find("plan.shape")->source(), "file:f.yaml:3");
  EXPECT_EQ(table.Find("plan.inner.offset_m")->source(), "file:f.yaml:4");
  EXPECT_EQ(table.Find("rate.period_s")->source(), "file:f.yaml:5");
  EXPECT_EQ(table.Find("plan.gain")->source(), "default");
}

TEST(ApplyYamlText, ProfileSourcesHaveNoLine) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlText("plan: {gain: 0.5, label: 'x: y'}\n", kProfile, &table);
  EXPECT_DOUBLE_EQ(tree.plan.gain, 0.5);
  EXPECT_EQ(tree.plan.label, "x: y");
  EXPECT_EQ(table.Find("plan.gain")->source(), "profile:demo");
}

TEST(ApplyYamlText, LaterLayersWin) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlText("plan: {steps: 5, gain: 0.5}\n", kProfile, &table);
  ApplyYamlText("\nplan: {steps: 6}\n", kFile, &table);
  ApplySetAssignment("plan.gain=0.25", &table);
  EXPECT_EQ(tree.plan.steps, 6);
  EXPECT_EQ(table.Find("plan.steps")->source(), "file:f.yaml:2");
  EXPECT_DOUBLE_EQ(tree.plan.gain, 0.25);
  EXPECT_EQ(table.Find("plan.gain")->source(), "--set");
}

TEST(ApplyYamlText, EmptyDocumentsAndEmptySectionsSetNothing) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlText("", kFile, &table);
  ApplyYamlText("# only a comment\n", kFile, &table);
  ApplyYamlText("plan:\n", kFile, &table);
  EXPECT_EQ(tree.plan.steps, 30);
  EXPECT_EQ(table.Find("plan.steps")->source(), "default");
}

TEST(ApplyYamlText, MalformedYamlNamesTheLine) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  const std::string message =
      ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps: 3\n  gain: [0.5\n", kFile, &table); });
  EXPECT_EQ(message.rfind("f.yaml:4: malformed YAML: ", 0), 0u) << message;
  const std::string tab = ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps: 3\n   gain: 1\n", kFile, &table); });
  EXPECT_EQ(tab.rfind("f.yaml:3: malformed YAML: ", 0), 0u) << tab;
}

TEST(ApplyYamlText, UnknownKeysAreErrorsWithTheNearestKey) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps: 3\n  stpes: 4\n", kFile, &table); }),
            "f.yaml:3: unknown key 'plan.stpes'; did you mean 'plan.steps'?");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plna:\n  gain: 0.5\n", kProfile, &table); }),
            "profile demo:2: unknown key 'plna.gain'; did you mean 'plan.gain'?");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("rate: {period: 1}\n", kFile, &table); }),
            "f.yaml:1: unknown key 'rate.period'; did you mean 'rate.period_s'?");
}

TEST(ApplyYamlText, StructureMistakesAreErrors) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan: 3\n", kFile, &table); }),
            "f.yaml:1: plan is a section; expected a mapping of its keys, got a value");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps: [1, 2]\n", kFile, &table); }),
            "f.yaml:2: plan.steps expects an integer, got a sequence");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps:\n", kFile, &table); }),
            "f.yaml:2: plan.steps expects an integer, got no value");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("- plan\n- rate\n", kFile, &table); }),
            "f.yaml:1: expected a mapping of parameter sections at the top level, got a sequence");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan:\n  gain: 1.5\n", kFile, &table); }),
            "f.yaml:2: plan.gain = 1.5 is out of range (0, 1]");
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlText("plan:\n  steps: 2.5\n", kFile, &table); }),
            "f.yaml:2: plan.steps expects an integer, got '2.5'");
}

TEST(ApplyYamlFile, ReadsARealFile) {
  pccbf::testing::TempDir dir;
  const std::string path = (dir / "what-if.yaml").string();
  std::ofstream(path) << "# what if\nplan:\n  use_brake: false\n";
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplyYamlFile(path, &table);
  EXPECT_FALSE(tree.plan.use_brake);
  EXPECT_EQ(table.Find("plan.use_brake")->source(), "file:" + path + ":3");
  std::ofstream(path) << "plan:\n  use_brake: maybe\n";
  EXPECT_EQ(ConfigErrorOf([&] { ApplyYamlFile(path, &table); }),
            path + ":2: plan.use_brake expects true or false, got 'maybe'");
}

// Like a missing bag, a missing file is an input error (exit 1); its content is config (exit 2).
TEST(ApplyYamlFile, MissingFileOrFolderIsAnInputError) {
  pccbf::testing::TempDir dir;
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  const auto input_error_of = [&](const std::string& path) -> std::string {
    try {
      ApplyYamlFile(path, &table);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << path;
      return e.what();
    }
    return "<no error>";
  };
  const std::string missing = (dir / "missing.yaml").string();
  EXPECT_EQ(input_error_of(missing), missing + ": no such config file; check the path");
  EXPECT_EQ(input_error_of(dir.path().string()), dir.path().string() + ": cannot read the config file");
}

TEST(ApplySetAssignment, ParsesKeyEqualsValue) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  ApplySetAssignment("plan.label=a=b c", &table);  // Only the first '=' splits.
  EXPECT_EQ(tree.plan.label, "a=b c");
  ApplySetAssignment("plan.shape=square", &table);
  EXPECT_EQ(tree.plan.shape, Shape::kSquare);
  EXPECT_EQ(table.Find("plan.shape")->source(), "--set");
}

TEST(ApplySetAssignment, ErrorsNameTheArgument) {
  TestTree tree;
  ParamTable table = ParamTable::Of(&tree);
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan.steps", &table); }),
            "--set plan.steps: expected key=value, e.g. --set mpc.horizon=20");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("=3", &table); }),
            "--set =3: expected key=value, e.g. --set mpc.horizon=20");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan.step=3", &table); }),
            "--set plan.step=3: unknown key 'plan.step'; did you mean 'plan.steps'?");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan.steps=abc", &table); }),
            "--set plan.steps=abc: plan.steps expects an integer, got 'abc'");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan.steps=0", &table); }),
            "--set plan.steps=0: plan.steps = 0 is out of range [1, 200]");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan=3", &table); }),
            "--set plan=3: plan is a section; set one of its keys, e.g. plan.steps=...");
  EXPECT_EQ(ConfigErrorOf([&] { ApplySetAssignment("plan.inner=3", &table); }),
            "--set plan.inner=3: plan.inner is a section; set one of its keys, e.g. plan.inner.offset_m=...");
}

}  // namespace
}  // namespace pccbf::params
