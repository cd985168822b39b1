// `pccbf sweep` end to end on closed-loop bags written by `pccbf sample`: one manifest run by
// the local cores, by GNU parallel and by a real one-node Slurm cluster (scripts/local-slurm),
// each merged into the same sweep.json byte for byte; an item killed midway is finished by
// submitting again.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

class Sweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    for (const char* seed : {"1", "2"}) {
      const ProcessResult sample = RunPccbf({"sample", "comparison", "--driver", "pccbf", "--seconds", "2", "--seed",
                                             seed, "--out", Path(std::string("run") + seed + ".bag"), "--quiet"});
      ASSERT_EQ(sample.exit_code, 0) << sample.err;
    }
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }

  // Plans the sweep of both bags x gamma 0.9 (the baseline's own) and 0.3 into `name`.
  static void PlanInto(const std::string& name) {
    const ProcessResult plan = RunPccbf({"sweep", "plan", Path("run1.bag"), Path("run2.bag"), "--sweep",
                                         "cbf.gamma=0.9,0.3", "--timing", "recorded", "--out", Path(name)});
    ASSERT_EQ(plan.exit_code, 0) << plan.err;
  }

  static std::string MergedOf(const std::string& name) {
    const ProcessResult merge = RunPccbf({"sweep", "merge", Path(name)});
    EXPECT_EQ(merge.exit_code, 0) << merge.err;
    return ReadBytes(Path(name + "/sweep.json"));
  }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(Sweep, LocalParallelAndSlurmRunTheSameManifestIntoTheSameReport) {
  PlanInto("local");
  const nlohmann::json manifest = nlohmann::json::parse(ReadBytes(Path("local/manifest.json")));
  ASSERT_EQ(manifest["items"].size(), 6u);  // 2 bags x (baseline + 2 variants)
  EXPECT_EQ(manifest["items"][4]["bag_name"], "run2");
  EXPECT_EQ(manifest["items"][4]["variant"], "variant-1");
  EXPECT_NE(ReadBytes(Path("local/slurm.sbatch")).find("#SBATCH --array=0-5%"), std::string::npos);

  const ProcessResult local = RunPccbf({"sweep", "submit", Path("local")}, 300.0);
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const std::string merged = MergedOf("local");
  const nlohmann::json m = nlohmann::json::parse(merged);
  EXPECT_EQ(m["finished"], 6);
  EXPECT_TRUE(m["missing"].empty());
  // gamma 0.9 is the baseline again; gamma 0.3 changes the commands on both bags.
  EXPECT_EQ(m["variants"][1]["bags_diverging"], 0);
  EXPECT_EQ(m["variants"][2]["bags_diverging"], 2);
  EXPECT_GT(m["variants"][2]["max_domega_radps"].get<double>(), 1e-3);

  PlanInto("parallel");
  const ProcessResult parallel = RunPccbf({"sweep", "submit", Path("parallel"), "--engine", "parallel"}, 300.0);
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  EXPECT_EQ(MergedOf("parallel"), merged);

  ASSERT_TRUE(fs::exists("/usr/sbin/slurmctld")) << "install slurm-wlm and munge (scripts/debian-packages.txt)";
  const std::string slurm_dir = Path("slurm-cluster");
  const std::string script = SourcePath("scripts/local-slurm").string();
  ProcessResult up = RunProcess({"/usr/bin/env", "PCCBF_SLURM_DIR=" + slurm_dir, script, "start"}, 90.0);
  ASSERT_EQ(up.exit_code, 0) << up.out << up.err;
  const std::string conf = up.out.substr(up.out.find("SLURM_CONF=") + 11);
  PlanInto("slurm");
  const ProcessResult slurm =
      RunProcess({"/usr/bin/env", "SLURM_CONF=" + conf.substr(0, conf.find('\n')), PccbfBinary().string(), "sweep",
                  "submit", Path("slurm"), "--engine", "slurm", "--wait"},
                 300.0);
  RunProcess({"/usr/bin/env", "PCCBF_SLURM_DIR=" + slurm_dir, script, "stop"}, 30.0);
  ASSERT_EQ(slurm.exit_code, 0) << slurm.err;
  EXPECT_NE(slurm.err.find("Submitted batch job"), std::string::npos) << slurm.err;
  EXPECT_EQ(MergedOf("slurm"), merged);
}

TEST_F(Sweep, AnItemKilledMidwayIsFinishedBySubmittingAgain) {
  PlanInto("killed");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setpgid(0, 0);
    const std::string binary = PccbfBinary().string(), dir = Path("killed");
    execl(binary.c_str(), binary.c_str(), "sweep", "run-item", dir.c_str(), "0", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Killed as soon as run-item opens the replay's log, just before it starts the replay: a
  // fixed delay would race the replay of these 2 s bags, which can finish in well under 1 s.
  const fs::path log = *dir_ / "killed" / "items" / "run1" / "baseline" / "replay.log";
  for (int i = 0; i < 30000 && !fs::exists(log); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(fs::exists(log));
  // The whole group: run-item and the replay it started.
  kill(-child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(fs::exists(*dir_ / "killed" / "items" / "run1" / "baseline" / "item.json"));

  const ProcessResult missing = RunPccbf({"sweep", "merge", Path("killed")});
  EXPECT_EQ(missing.exit_code, 1) << "items are missing";
  EXPECT_NE(ReadBytes(Path("killed/junit.xml")).find("failures=\"6\""), std::string::npos);

  const ProcessResult again = RunPccbf({"sweep", "submit", Path("killed"), "--quiet"}, 300.0);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json m = nlohmann::json::parse(MergedOf("killed"));
  EXPECT_EQ(m["finished"], 6);
  // A finished item is skipped when it runs again.
  const ProcessResult rerun = RunPccbf({"sweep", "run-item", Path("killed"), "0"});
  EXPECT_EQ(rerun.exit_code, 0);
  EXPECT_NE(rerun.err.find("has finished already"), std::string::npos) << rerun.err;
}

TEST_F(Sweep, ABadBagOrKeyIsFoundWhenPlanning) {
  const ProcessResult key =
      RunPccbf({"sweep", "plan", Path("run1.bag"), "--sweep", "cbf.gama=0.3", "--out", Path("bad1")});
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.err.find("cbf.gama"), std::string::npos) << key.err;
  const ProcessResult bag =
      RunPccbf({"sweep", "plan", Path("none.bag"), "--set", "cbf.gamma=0.3", "--out", Path("bad2")});
  EXPECT_EQ(bag.exit_code, 1);
  EXPECT_NE(bag.err.find("none.bag"), std::string::npos) << bag.err;
  const ProcessResult index = RunPccbf({"sweep", "run-item", Path("bad2"), "0"});
  EXPECT_NE(index.exit_code, 0);
  EXPECT_NE(index.err.find("manifest.json"), std::string::npos) << index.err;
}

}  // namespace
}  // namespace pccbf::testing
