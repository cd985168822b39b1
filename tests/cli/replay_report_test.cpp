// The report of `pccbf replay` finding a near-collision where it happened: on a bag written by
// Debian's python3-rosbag (tests/cli/crossing_pedestrian_bag.py, not `pccbf sample`) with a
// pedestrian's closest approach at a known time, and on a closed-loop run whose pedestrian hits
// the robot from beside the camera's view, judged by the bag's ground truth.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/analysis/python_bag.hpp"
#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPlannerPeriodS = 0.1;
// ticks.csv: the four truth_* columns come last.
constexpr std::size_t kTruthColumns = 4;

// The fields of one CSV line (no quoted commas in these files' numbers and names).
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// The truth_* fields of every tick of ticks.csv.
std::vector<std::vector<std::string>> TruthColumns(const fs::path& ticks_csv) {
  const std::vector<std::string> lines = SplitLines(ReadBytes(ticks_csv));
  EXPECT_EQ(Fields(lines.at(0)).back(), "truth_pedestrian");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = Fields(lines[i]);
    rows.emplace_back(fields.end() - kTruthColumns, fields.end());
  }
  return rows;
}

TEST(ReplayReport, ABagFromAnotherToolHasItsEventAtThePedestriansClosestApproach) {
  TempDir dir;
  json types = json::object();
  AddDefinition<sensor_msgs::Image>(&types);
  AddDefinition<sensor_msgs::CameraInfo>(&types);
  AddDefinition<nav_msgs::Odometry>(&types);
  AddDefinition<tf2_msgs::TFMessage>(&types);
  std::ofstream(dir / "types.json") << types.dump();
  // The pedestrian crosses 0.6 m ahead of the robot's centre, nearest 3.3 s into the bag.
  const double closest_s = 3.3;
  const fs::path bag = dir / "crossing.bag";
  const ProcessResult write = RunProcess(
      {"/usr/bin/python3", SourcePath("tests/cli/crossing_pedestrian_bag.py").string(), (dir / "types.json").string(),
       bag.string(), "--closest-s", std::to_string(closest_s), "--path-x-m", "0.6"});
  ASSERT_EQ(write.exit_code, 0) << write.err;

  const fs::path out = dir / "out";
  const ProcessResult run = RunPccbf({"replay", bag.string(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json report = json::parse(ReadBytes(out / "report.json"));
  EXPECT_EQ(report["summary"]["clearance_source"], "map");  // No /sim/ ground truth.
  ASSERT_EQ(report["events"].size(), 1u) << report.dump(2);
  const json& event = report["events"][0];
  EXPECT_EQ(event["clearance_source"], "map");
  // The depth frame shows the pedestrian 20 ms after its exposure; the planner ticks every
  // 0.1 s: the worst tick is within two ticks of the closest approach.
  EXPECT_NEAR(event["worst_s"].get<double>(), closest_s, 2 * kPlannerPeriodS) << event.dump(2);
  EXPECT_LT(event["start_s"].get<double>(), event["worst_s"].get<double>());
  // Its body's near side passes 0.4 m from the robot's centre, 0.07 m outside the circle
  // around the footprint; the map's voxels are 0.1 m.
  EXPECT_NEAR(event["min_clearance_m"].get<double>(), 0.4 - 0.332, 0.1);
  EXPECT_EQ(report["summary"]["min_clearance_m"], event["min_clearance_m"]);

  // No ground truth: its columns are empty, its metrics unknown.
  for (const std::vector<std::string>& truth : TruthColumns(out / "ticks.csv")) {
    EXPECT_EQ(truth, std::vector<std::string>(kTruthColumns, ""));
  }
  const json& metrics = report["summary"]["metrics"];
  EXPECT_EQ(metrics["ground_truth"], false);
  EXPECT_TRUE(metrics["min_obstacle_distance_m"].is_null());
  EXPECT_TRUE(metrics["success"].is_null());
  EXPECT_EQ(metrics["path_length_m"], 0.0);  // It stood still.
}

// The first line of `text` matching `pattern`, its first group; "" when none does.
std::string Match(const std::string& text, const std::string& pattern) {
  std::smatch match;
  return std::regex_search(text, match, std::regex(pattern)) ? match[1].str() : std::string();
}

// Once the robot passes x = 0.4 m at its top speed of 0.3 m/s, the crosser walks at 1.2 m/s
// from 0.65 m ahead and 2.4 m to the left: on a collision course at a constant bearing of
// 76 deg, outside the camera's half-angle of 50 deg, until it hits 2 s later.
constexpr const char* kBlindSideWorld = R"(name: blind_side
description: "A pedestrian on a collision course from beside the camera's view"
duration_s: 10
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [6, 0]}
obstacles:
  - {type: table, centre_m: [3.5, 1.1], yaw_rad: 0, top_size_m: [1.2, 0.7], top_height_m: 0.75,
     leg_radius_m: 0.025, leg_inset_m: [0.06, 0.05]}
pedestrians:
  - {name: crosser, waypoints_m: [[1.05, 2.4], [1.05, -3.0]], speed_mps: 1.2,
     start_when: {robot_within_m: 0.3, of_m: [0.7, 0]}, size_m: [0.5, 0.35, 1.75]}
)";

TEST(ReplayReport, ABlindSidePedestrianHitIsFoundAtItsContactFromGroundTruthAndNotTrackedIsTheCause) {
  TempDir dir;
  const std::string world = (dir / "blind_side.yaml").string();
  std::ofstream(world) << kBlindSideWorld;
  const std::string bag = (dir / "blind_side.bag").string();
  const ProcessResult sample =
      RunPccbf({"sample", world, "--driver", "pccbf", "--seconds", "6", "--out", bag, "--seed", "1"}, 300);
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  // The simulator's own contact test says when the crosser hit the robot.
  const std::string contact = Match(sample.err, "collision at t = ([0-9.]+) s, \\([^)]*\\): pedestrian crosser");
  ASSERT_FALSE(contact.empty()) << sample.err;
  const double contact_s = std::stod(contact);
  // The replay repeats the run's planner with the layers it prints, and a smaller delta (the
  // turtlebot4's delta_d = delta_s = 0.271 m; delta_d >= delta_s, eq. (12)).
  std::vector<std::string> args = {"replay", bag, "--out", (dir / "out").string(), "--quiet"};
  std::istringstream layers(Match(sample.err, "replay it with: pccbf replay \\S+ --out DIR (.*)"));
  for (std::string word; layers >> word;) args.push_back(word);
  ASSERT_GT(args.size(), 5u) << sample.err;
  args.insert(args.end(), {"--set", "cbf.delta_s_m=0.2", "--set", "cbf.delta_d_m=0.2"});
  const ProcessResult run = RunPccbf(args, 300);
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const json report = json::parse(ReadBytes(dir / "out" / "report.json"));
  EXPECT_EQ(report["summary"]["clearance_source"], "ground_truth");
  ASSERT_EQ(report["events"].size(), 1u) << report.dump(2);
  const json& event = report["events"][0];
  EXPECT_EQ(event["clearance_source"], "ground_truth");
  EXPECT_EQ(event["obstacle"]["kind"], "dynamic");
  EXPECT_EQ(event["obstacle"]["name"], "crosser");
  EXPECT_EQ(event["min_clearance_m"], 0.0);  // In contact.
  // The report judges the pedestrian's body box, the simulator the legs, torso and head inside
  // it: the box may touch first. At 1.2 m/s the two are within a tick of each other.
  const double worst_s = event["worst_s"].get<double>();
  EXPECT_GT(worst_s, contact_s - kPlannerPeriodS) << event.dump(2);
  EXPECT_LT(worst_s, contact_s + kPlannerPeriodS) << event.dump(2);
  // It walked in from beside the camera's view: no track ever matched it.
  ASSERT_FALSE(event["causes"].empty());
  EXPECT_EQ(event["causes"][0]["code"], "not_tracked") << event.dump(2);

  const json& metrics = report["summary"]["metrics"];
  EXPECT_EQ(metrics["ground_truth"], true);
  EXPECT_EQ(metrics["min_obstacle_distance_m"], 0.0);
  EXPECT_EQ(metrics["contacts"], 1);
  EXPECT_EQ(metrics["goal_reached"], false);
  EXPECT_EQ(metrics["success"], false);
  EXPECT_GT(metrics["path_length_m"].get<double>(), 0.8);  // Up to x = 1 m at the hit.

  // ticks.csv has the table as the nearest static solid at every tick, and the crosser at
  // every tick its ground-truth samples span (all but perhaps the first and the last).
  const std::vector<std::vector<std::string>> truth = TruthColumns(dir / "out" / "ticks.csv");
  std::size_t with_pedestrian = 0;
  for (const std::vector<std::string>& row : truth) {
    EXPECT_FALSE(row[0].empty());
    EXPECT_EQ(row[1].rfind("table", 0), 0u) << row[1];
    if (row[3].empty()) continue;
    EXPECT_EQ(row[3], "crosser");
    EXPECT_FALSE(row[2].empty());
    ++with_pedestrian;
  }
  EXPECT_GE(with_pedestrian + 2, truth.size());
  EXPECT_GT(truth.size(), 50u);  // 6 s at 10 Hz.

  // Ground truth keeps the replay deterministic: a second run writes the same bytes.
  args[3] = (dir / "again").string();
  ASSERT_EQ(RunPccbf(args, 300).exit_code, 0);
  for (const char* file : {"report.json", "ticks.csv"}) {
    EXPECT_EQ(ReadBytes(dir / "out" / file), ReadBytes(dir / "again" / file)) << file;
  }
}

}  // namespace
}  // namespace pccbf::testing
