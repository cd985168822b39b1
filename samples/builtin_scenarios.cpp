#include "samples/builtin_scenarios.hpp"

#include <utility>

#include "common/error.hpp"

namespace pccbf::samples {
namespace {

// upstream-algorithms.md §8.1. The table's legs sit at table-frame (+-0.68, +-0.38) under a
// 1.5 x 0.8 top: inset (0.07, 0.02). The top's upper surface is at 1.015 m (0.03 m thick,
// centred at 1.0 m). The pedestrian's walk starts at y = 10.8 so that, at 1.0 m/s, it crosses
// y = 0 at t = 10.8 s, when a robot at 1.2 m/s reaches x = 13.
constexpr const char* kComparison = R"(name: comparison
description: "The paper's comparison world (Table I): table, cylinder, two boxes with a 3 m gap, a pedestrian at 1.0 m/s"
duration_s: 20
floor: {size_m: [40, 30], centre_m: [7, 0]}
# The scripted route passes right of the table's legs and the cylinder, then through the gap.
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [15, 0],
        route: [[1.5, -0.8, 1.2], [3.5, -0.9, 1.2], [6.0, -0.95, 1.2], [7.2, 0.0, 1.2]]}
obstacles:
  - {type: table, centre_m: [2.5, 0.5], yaw_rad: -1.0177, top_size_m: [1.5, 0.8],
     top_height_m: 1.015, top_thickness_m: 0.03, leg_radius_m: 0.02, leg_inset_m: [0.07, 0.02]}
  - {type: cylinder, centre_m: [5, 0], radius_m: 0.5, height_m: 1.0}
  - {type: box, centre_m: [8.15, 2.06], size_m: [1.01, 1.0, 2.0]}
  - {type: box, centre_m: [8.15, -1.94], size_m: [1.01, 1.0, 2.0]}
pedestrians:
  - {name: actor2, waypoints_m: [[13, 10.8], [13, -2.5]], speed_mps: 1.0, loop: true,
     size_m: [0.5, 0.4, 1.8]}
)";

// The hollow obstacle of the paper's Fig. 7: the board (0.6 to 1.6 m) is above the
// TurtleBot4 (0.351 m); its legs are 1.6 m apart across the path.
constexpr const char* kBlackboard = R"(name: blackboard
description: "The paper's hollow obstacle: a blackboard on two legs across the path of a TurtleBot4"
duration_s: 20
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [5, 0]}
obstacles:
  - {type: blackboard, centre_m: [2.5, 0], yaw_rad: 1.5708, board_width_m: 1.6,
     board_height_m: 1.0, board_thickness_m: 0.05, bottom_height_m: 0.6, leg_radius_m: 0.03}
  - {type: wall, from_m: [-1, 2.5], to_m: [7, 2.5], height_m: 1.5, thickness_m: 0.1}
)";

// The robot reaches x = 2.5 at about 8.3 s; the pedestrian needs 2.5 s from y = 3 to y = 0.
constexpr const char* kCrossing = R"(name: crossing
description: "A pedestrian crossing diagonally at 1.2 m/s, on a collision course with a TurtleBot4 at 0.3 m/s"
duration_s: 30
floor: {size_m: [20, 20], centre_m: [3, 0]}
# The pedestrian waits until the robot is 1.05 m short of (2.5, 0), whatever drives the robot,
# then walks from 5 m away, 36 deg to the right (in the camera's view), and reaches that point
# 3.5 s later: with the robot there too if it kept going at 0.3 m/s. (A perpendicular crosser
# on a collision course would stay at a bearing of atan(1.2 / 0.3) = 76 deg, outside the
# camera's half-angle of 50 deg, until it hit.) The scripted route creeps at 0.05 m/s from
# 1 m on, so the pedestrian passes ahead of it, 0.23 m from its body at the closest.
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [6, 0], route: [[1.2, 0, 0.3], [2.0, 0, 0.05]]}
obstacles:
  - {type: table, centre_m: [3.5, 1.1], yaw_rad: 0, top_size_m: [1.2, 0.7], top_height_m: 0.75,
     leg_radius_m: 0.025, leg_inset_m: [0.06, 0.05]}
pedestrians:
  - {name: crosser, waypoints_m: [[5.47, -2.97], [1.0, 1.5]], speed_mps: 1.2,
     start_when: {robot_within_m: 1.05, of_m: [2.5, 0]}, size_m: [0.5, 0.35, 1.75]}
)";

// Tables (1.2 x 0.7) and chairs (a 0.42 m seat on four legs) in a 10 x 5 m room.
constexpr const char* kDense = R"(name: dense
description: "A room of tables and chairs: many thin legs around a TurtleBot4's path"
duration_s: 70
floor: {size_m: [20, 12], centre_m: [5, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [10, 0]}
obstacles:
  - {type: wall, from_m: [-1, 2.6], to_m: [11, 2.6], height_m: 2.0, thickness_m: 0.1}
  - {type: wall, from_m: [-1, -2.6], to_m: [11, -2.6], height_m: 2.0, thickness_m: 0.1}
  - {type: table, centre_m: [2.0, 1.2], yaw_rad: 0.1, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [3.5, -0.9], yaw_rad: -0.2, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [5.5, 0.3], yaw_rad: 1.5708, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [7.2, -1.3], yaw_rad: 0.0, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [8.4, 1.5], yaw_rad: 0.4, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [1.0, -1.6], yaw_rad: 0.0, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [1.5, 0.0], yaw_rad: 0.3, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [2.9, 0.6], yaw_rad: -0.5, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [4.3, -0.2], yaw_rad: 0.8, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [4.6, 1.4], yaw_rad: 0.1, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [6.4, -0.4], yaw_rad: -0.9, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [6.6, 1.0], yaw_rad: 0.4, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [8.0, 0.2], yaw_rad: 1.2, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [9.1, -0.8], yaw_rad: 0.2, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
)";

// A 3.2 m hallway (issue 15's kind of world): long plain walls, each obstacle kind, and
// three pedestrians: head-on from the start, diagonal and stop-and-go once the robot is near.
constexpr const char* kHallway = R"yaml(name: hallway
description: "A 3.2 m hallway between two long walls: a small box, a cylinder, a table, a blackboard, and three pedestrians (head-on, diagonal, standing then walking)"
duration_s: 20
floor: {size_m: [30, 12], centre_m: [8, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [18, 0],
        route: [[2.0, -0.6, 0.8], [6.0, -0.7, 0.8], [9.0, 0.5, 0.8], [13.0, 0.6, 0.8], [18.0, 0.0, 0.8]]}
obstacles:
  - {type: wall, from_m: [-2, 1.6], to_m: [22, 1.6], height_m: 2.5, thickness_m: 0.1}
  - {type: wall, from_m: [-2, -1.6], to_m: [22, -1.6], height_m: 2.5, thickness_m: 0.1}
  - {type: box, centre_m: [3.0, 0.6], size_m: [0.3, 0.3, 0.3]}
  - {type: cylinder, centre_m: [5.5, 0.5], radius_m: 0.25, height_m: 0.9}
  - {type: table, centre_m: [8.0, -1.0], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: blackboard, centre_m: [12.0, -0.9], yaw_rad: 0, board_width_m: 1.2,
     board_height_m: 0.9, board_thickness_m: 0.05, bottom_height_m: 0.7, leg_radius_m: 0.03}
pedestrians:
  - {name: head_on, waypoints_m: [[14, 0.9], [-1, 0.9]], speed_mps: 1.0, size_m: [0.5, 0.4, 1.8]}
  - {name: diagonal, waypoints_m: [[10, 1.4], [7, -1.4]], speed_mps: 0.8,
     start_when: {robot_within_m: 3.0, of_m: [8, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: stop_and_go, waypoints_m: [[15, -1.2], [15, 1.2]], speed_mps: 0.7,
     start_when: {robot_within_m: 3.5, of_m: [15, 0]}, size_m: [0.5, 0.35, 1.7]}
)yaml";

// A 100 m corridor for 120 s (issue 15): the run a map fixed around the start cannot hold.
// Obstacles of every kind on alternating sides, four pedestrians: head-on from the start,
// diagonal and stop-and-go once the robot is near, and a second head-on near the end.
constexpr const char* kCorridor = R"yaml(name: corridor
description: "A 100 m corridor, 120 s: obstacles of every kind on alternating sides and four pedestrians (two head-on, diagonal, standing then walking)"
duration_s: 120
floor: {size_m: [112, 8], centre_m: [51, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [100, 0],
        route: [[6.0, -0.1, 0.9], [16.0, 0.1, 0.9], [24.0, 0.2, 0.9], [30.0, -0.3, 0.9], [36.0, -0.5, 0.9],
                [42.0, -0.6, 0.9], [46.0, -0.4, 0.9], [51.7, 0.0, 0.9], [58.0, -0.5, 0.9], [62.0, -0.5, 0.9],
                [70.0, 0.3, 0.9], [76.0, -0.4, 0.9], [84.0, -0.6, 0.9], [90.0, 0.1, 0.9]]}
obstacles:
  - {type: wall, from_m: [-3, 1.8], to_m: [104, 1.8], height_m: 2.5, thickness_m: 0.1}
  - {type: wall, from_m: [-3, -1.8], to_m: [104, -1.8], height_m: 2.5, thickness_m: 0.1}
  - {type: box, centre_m: [8.0, -1.2], size_m: [0.5, 0.5, 1.0]}
  - {type: cylinder, centre_m: [16.0, -0.9], radius_m: 0.3, height_m: 1.0}
  - {type: table, centre_m: [24.0, -1.2], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: blackboard, centre_m: [33.0, 1.2], yaw_rad: 0, board_width_m: 1.2,
     board_height_m: 0.9, board_thickness_m: 0.05, bottom_height_m: 0.7, leg_radius_m: 0.03}
  - {type: box, centre_m: [42.0, 0.4], size_m: [0.3, 0.3, 0.3]}
  - {type: table, centre_m: [51.0, -1.25], yaw_rad: 0.3, top_size_m: [0.45, 0.45], top_height_m: 0.45,
     top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [52.5, 1.25], yaw_rad: -0.4, top_size_m: [0.45, 0.45], top_height_m: 0.45,
     top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: cylinder, centre_m: [60.0, 0.5], radius_m: 0.2, height_m: 0.9}
  - {type: box, centre_m: [70.0, -1.3], size_m: [1.0, 0.6, 0.8]}
  - {type: table, centre_m: [80.0, 1.2], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: cylinder, centre_m: [90.0, -0.9], radius_m: 0.4, height_m: 1.2}
pedestrians:
  - {name: head_on, waypoints_m: [[30, 1.0], [-2, 1.0]], speed_mps: 1.0, size_m: [0.5, 0.4, 1.8]}
  - {name: diagonal, waypoints_m: [[44, -1.4], [48, 1.4]], speed_mps: 0.8,
     start_when: {robot_within_m: 4.0, of_m: [46, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: stop_and_go, waypoints_m: [[65, -1.3], [65, 1.3]], speed_mps: 0.7,
     start_when: {robot_within_m: 4.0, of_m: [65, 0]}, size_m: [0.5, 0.35, 1.7]}
  - {name: head_on_late, waypoints_m: [[100, 0.4], [70, 0.4]], speed_mps: 1.0,
     start_when: {robot_within_m: 15.0, of_m: [85, 0]}, size_m: [0.5, 0.4, 1.75]}
)yaml";

// An L-shaped corridor (issue 15's field worlds beyond straight runs): the robot turns left at
// the corner; a walker comes round it towards the robot, one overtakes the robot and walks on
// ahead, and one waits beyond the corner and walks off ahead of it, 4 m and more away, where
// the U-depth map no longer boxes a lone walker.
constexpr const char* kCorner = R"yaml(name: corner
description: "An L-shaped corridor, 26 s: the robot turns left at the corner; a walker comes round it towards the robot, one overtakes the robot and walks on ahead, one waits beyond the corner and walks off ahead of it"
duration_s: 26
floor: {size_m: [22, 22], centre_m: [6, 6]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [10.0, 12.0],
        route: [[5.0, 0.0, 0.8], [8.9, -0.1, 0.6], [9.8, 0.6, 0.5], [10.0, 2.0, 0.6], [10.0, 6.0, 0.8]]}
obstacles:
  - {type: wall, from_m: [-2, -1.2], to_m: [12.0, -1.2], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [12.0, -1.2], to_m: [12.0, 16], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [-2, 1.2], to_m: [8.8, 1.2], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [8.8, 1.2], to_m: [8.8, 16], height_m: 2.4, thickness_m: 0.1}
  - {type: cylinder, centre_m: [11.6, -0.8], radius_m: 0.25, height_m: 0.9}
  - {type: box, centre_m: [11.75, 3.2], size_m: [0.3, 0.6, 1.1]}
  - {type: table, centre_m: [9.1, 7.0], yaw_rad: 1.5708, top_size_m: [1.2, 0.4], top_height_m: 0.75,
     top_thickness_m: 0.03, leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: box, centre_m: [9.1, 10.5], size_m: [0.4, 0.4, 0.5]}
pedestrians:
  - {name: around_corner, waypoints_m: [[10.7, 9.0], [10.7, -0.6], [1.0, -0.6]], speed_mps: 1.0,
     start_when: {robot_within_m: 2.5, of_m: [6.5, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: overtaker, waypoints_m: [[-1.5, 0.7], [8.4, 0.7], [9.65, 1.8], [9.65, 25]], speed_mps: 1.4,
     start_when: {robot_within_m: 1.5, of_m: [2.0, 0]}, size_m: [0.5, 0.4, 1.8]}
  - {name: waiter, waypoints_m: [[11.4, 4.5], [11.4, 25]], speed_mps: 0.8,
     start_when: {robot_within_m: 2.2, of_m: [10.0, 2.5]}, size_m: [0.45, 0.35, 1.7]}
)yaml";

const std::vector<std::pair<std::string, std::string>>& Builtins() {
  static const std::vector<std::pair<std::string, std::string>> builtins = {
      {"comparison", kComparison},
      {"blackboard", kBlackboard},
      {"crossing", kCrossing},
      {"dense", kDense},
      {"hallway", kHallway},
      {"corridor", kCorridor},
      {"corner", kCorner}};
  return builtins;
}

bool IsFileSpec(const std::string& spec) {
  const auto ends_with = [&](const std::string& suffix) {
    return spec.size() >= suffix.size() &&
           spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return spec.find('/') != std::string::npos || ends_with(".yaml") || ends_with(".yml");
}

}  // namespace

std::vector<std::string> BuiltinScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, text] : Builtins()) names.push_back(name);
  return names;
}

const std::string& BuiltinScenarioText(const std::string& name) {
  for (const auto& entry : Builtins()) {
    if (entry.first == name) return entry.second;
  }
  std::string known;
  for (const std::string& n : BuiltinScenarioNames()) known += (known.empty() ? "" : ", ") + n;
  ThrowConfigError("scenario '" + name + "' is not a built-in scenario (known: " + known +
                   ") nor a .yaml file");
}

Scenario LoadBuiltinScenario(const std::string& name) {
  return ParseScenario(BuiltinScenarioText(name), "builtin:" + name);
}

Scenario LoadScenarioByNameOrFile(const std::string& spec) {
  return IsFileSpec(spec) ? LoadScenarioFile(spec) : LoadBuiltinScenario(spec);
}

}  // namespace pccbf::samples
