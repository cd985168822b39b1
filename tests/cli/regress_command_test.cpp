// Golden regression as CI runs it: `pccbf replay --save-golden` on a closed-loop bag written by
// `pccbf sample`, then `pccbf regress` against it, with --golden-dir over several bags and a
// JUnit summary read back by Python's XML parser.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

class Regress : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const ProcessResult sample = RunPccbf({"sample", "comparison", "--driver", "pccbf", "--seconds", "2", "--out",
                                           (*dir_ / "run.bag").string(), "--quiet"});
    ASSERT_EQ(sample.exit_code, 0) << sample.err;
    const ProcessResult save = RunPccbf({"replay", (*dir_ / "run.bag").string(), "--out", (*dir_ / "out").string(),
                                         "--save-golden", (*dir_ / "run.json").string(), "--quiet"});
    ASSERT_EQ(save.exit_code, 0) << save.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(Regress, AReplayMatchesItsOwnGoldenAndAnotherGammaDoesNot) {
  const ProcessResult same = RunPccbf({"regress", Path("run.bag"), "--golden", Path("run.json")});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.err.find("run.bag: matches"), std::string::npos) << same.err;

  const ProcessResult other =
      RunPccbf({"regress", Path("run.bag"), "--golden", Path("run.json"), "--set", "cbf.gamma=0.3", "--quiet"});
  EXPECT_EQ(other.exit_code, 1) << other.err;
  // The first diverging tick, its quantity and the size of the difference.
  EXPECT_NE(other.err.find("run.bag: differs from " + Path("run.json") + " at tick "), std::string::npos) << other.err;
  EXPECT_NE(other.err.find(", difference "), std::string::npos) << other.err;
}

TEST_F(Regress, SeveralBagsWithAGoldenDirWriteValidJunit) {
  const fs::path goldens = *dir_ / "goldens";
  fs::create_directories(goldens);
  fs::copy_file(Path("run.bag"), Path("copy.bag"), fs::copy_options::overwrite_existing);
  fs::copy_file(Path("run.json"), goldens / "run.json", fs::copy_options::overwrite_existing);
  fs::copy_file(Path("run.json"), goldens / "copy.json", fs::copy_options::overwrite_existing);
  const std::string junit = Path("junit.xml");
  const ProcessResult run = RunPccbf({"regress", Path("run.bag"), Path("copy.bag"), "--golden-dir", goldens.string(),
                                      "--junit", junit, "--set", "cbf.gamma=0.3", "--quiet"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const ProcessResult parsed = RunProcess(
      {"/usr/bin/python3", "-c",
       "import sys, xml.etree.ElementTree as E\n"
       "r = E.parse(sys.argv[1]).getroot()\n"
       "s = r.find('testsuite')\n"
       "cases = s.findall('testcase')\n"
       "print(r.tag, s.get('tests'), s.get('failures'), len(cases), sum(c.find('failure') is not None for c in cases))",
       junit});
  ASSERT_EQ(parsed.exit_code, 0) << parsed.err;
  EXPECT_EQ(parsed.out, "testsuites 2 2 2 2\n");

  const ProcessResult same =
      RunPccbf({"regress", Path("run.bag"), Path("copy.bag"), "--golden-dir", goldens.string(), "--junit", junit});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(ReadBytes(junit).find("failures=\"0\""), std::string::npos);
}

TEST_F(Regress, AGoldenIsNeverOverwrittenWithoutUpdateAndAMissingOneIsAUsageError) {
  const std::string before = ReadBytes(Path("run.json"));
  const ProcessResult again = RunPccbf(
      {"replay", Path("run.bag"), "--out", Path("again"), "--save-golden", Path("run.json"), "--set", "cbf.gamma=0.3"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("exists; pass --update to overwrite the golden"), std::string::npos) << again.err;
  EXPECT_EQ(ReadBytes(Path("run.json")), before);
  const ProcessResult updated = RunPccbf({"replay", Path("run.bag"), "--out", Path("again"), "--save-golden",
                                          Path("updated.json"), "--update", "--quiet"});
  EXPECT_EQ(updated.exit_code, 0) << updated.err;
  EXPECT_EQ(ReadBytes(Path("updated.json")), before) << "the same replay gives the same golden bytes";

  const ProcessResult missing = RunPccbf({"regress", Path("run.bag"), "--golden", Path("none.json")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("does not exist; write it with `pccbf replay"), std::string::npos) << missing.err;
  const ProcessResult both = RunPccbf({"regress", Path("run.bag")});
  EXPECT_EQ(both.exit_code, 2);
}

}  // namespace
}  // namespace pccbf::testing
