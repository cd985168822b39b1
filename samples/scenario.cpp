#include "samples/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "samples/internal/yaml_field.hpp"

namespace pccbf::samples {
namespace {

using internal::Range;
using internal::YamlField;

render::ColorRgb ReadColor(const YamlField& map, const render::ColorRgb& fallback) {
  if (!map.Has("color_rgb")) return fallback;
  const YamlField field = map.Child("color_rgb", "");
  const std::vector<double> rgb = field.Numbers(3, Range::kNonNegative);
  for (double channel : rgb) {
    if (channel > 255.0 || channel != std::floor(channel)) field.Fail("3 whole numbers in 0..255");
  }
  return {static_cast<std::uint8_t>(rgb[0]), static_cast<std::uint8_t>(rgb[1]),
          static_cast<std::uint8_t>(rgb[2])};
}

// The optional `texture` of an obstacle, a pedestrian or the floor; `index` is the default seed.
render::SurfaceTexture ReadTexture(const YamlField& map, render::SurfaceTexture texture,
                                   std::size_t index) {
  texture.seed = index;
  if (!map.Has("texture")) return texture;
  const YamlField f = map.Child("texture", "a mapping with pattern, scale_m and seed");
  f.RequireMap();
  f.RejectUnknown({"pattern", "scale_m", "seed"});
  if (f.Has("pattern")) {
    const YamlField pattern = f.Child("pattern", "");
    const std::string name = pattern.Text();
    if (!render::ParseTexturePattern(name, &texture.pattern)) {
      pattern.Fail("plain, noise, wood, fabric or checker, got " + name);
    }
  }
  texture.scale_m = f.Number("scale_m", texture.scale_m, Range::kPositive);
  if (f.Has("seed")) {
    const YamlField seed = f.Child("seed", "");
    const double value = seed.Number(Range::kNonNegative);
    if (value != std::floor(value) || value > 4294967295.0) {
      seed.Fail("a whole number in 0..4294967295");
    }
    texture.seed = static_cast<std::uint64_t>(value);
  }
  return texture;
}

BoxObstacle ReadBox(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"type", "centre_m", "size_m", "yaw_rad", "elevation_m", "color_rgb", "texture"});
  BoxObstacle box;
  box.centre_m = f.Child("centre_m", "2 numbers").Vector2(Range::kAny);
  box.size_m = f.Child("size_m", "3 numbers > 0").Vector3(Range::kPositive);
  box.yaw_rad = f.Number("yaw_rad", box.yaw_rad, Range::kAny);
  box.elevation_m = f.Number("elevation_m", box.elevation_m, Range::kNonNegative);
  box.color = ReadColor(f, box.color);
  box.texture = ReadTexture(f, box.texture, index);
  return box;
}

CylinderObstacle ReadCylinder(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"type", "centre_m", "radius_m", "height_m", "elevation_m", "color_rgb", "texture"});
  CylinderObstacle cylinder;
  cylinder.centre_m = f.Child("centre_m", "2 numbers").Vector2(Range::kAny);
  cylinder.radius_m = f.Child("radius_m", "a number > 0").Number(Range::kPositive);
  cylinder.height_m = f.Child("height_m", "a number > 0").Number(Range::kPositive);
  cylinder.elevation_m = f.Number("elevation_m", cylinder.elevation_m, Range::kNonNegative);
  cylinder.color = ReadColor(f, cylinder.color);
  cylinder.texture = ReadTexture(f, cylinder.texture, index);
  return cylinder;
}

WallObstacle ReadWall(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"type", "from_m", "to_m", "height_m", "thickness_m", "color_rgb", "texture"});
  WallObstacle wall;
  wall.from_m = f.Child("from_m", "2 numbers").Vector2(Range::kAny);
  const YamlField to = f.Child("to_m", "2 numbers");
  wall.to_m = to.Vector2(Range::kAny);
  if ((wall.to_m - wall.from_m).norm() <= 0.0) to.Fail("an end point other than from_m");
  wall.height_m = f.Number("height_m", wall.height_m, Range::kPositive);
  wall.thickness_m = f.Number("thickness_m", wall.thickness_m, Range::kPositive);
  wall.color = ReadColor(f, wall.color);
  wall.texture = ReadTexture(f, wall.texture, index);
  return wall;
}

TableObstacle ReadTable(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"type", "centre_m", "yaw_rad", "top_size_m", "top_height_m",
                   "top_thickness_m", "leg_radius_m", "leg_inset_m", "color_rgb", "texture"});
  TableObstacle table;
  table.centre_m = f.Child("centre_m", "2 numbers").Vector2(Range::kAny);
  table.yaw_rad = f.Number("yaw_rad", table.yaw_rad, Range::kAny);
  table.top_size_m = f.Vector2("top_size_m", table.top_size_m, Range::kPositive);
  table.top_thickness_m = f.Number("top_thickness_m", table.top_thickness_m, Range::kPositive);
  table.top_height_m = f.Number("top_height_m", table.top_height_m, Range::kPositive);
  if (table.top_height_m <= table.top_thickness_m) {
    f.Child("top_height_m", "").Fail("a number > top_thickness_m (" +
                                     std::to_string(table.top_thickness_m) + ")");
  }
  table.leg_radius_m = f.Number("leg_radius_m", table.leg_radius_m, Range::kPositive);
  table.leg_inset_m = f.Vector2("leg_inset_m", table.leg_inset_m, Range::kNonNegative);
  if (2.0 * table.leg_inset_m.x() >= table.top_size_m.x() ||
      2.0 * table.leg_inset_m.y() >= table.top_size_m.y()) {
    (f.Has("leg_inset_m") ? f.Child("leg_inset_m", "") : f)
        .Fail("leg insets less than half the top size on each axis");
  }
  table.color = ReadColor(f, table.color);
  table.texture = ReadTexture(f, table.texture, index);
  return table;
}

BlackboardObstacle ReadBlackboard(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"type", "centre_m", "yaw_rad", "board_width_m", "board_height_m",
                   "board_thickness_m", "bottom_height_m", "leg_radius_m", "color_rgb", "texture"});
  BlackboardObstacle board;
  board.centre_m = f.Child("centre_m", "2 numbers").Vector2(Range::kAny);
  board.yaw_rad = f.Number("yaw_rad", board.yaw_rad, Range::kAny);
  board.board_width_m = f.Number("board_width_m", board.board_width_m, Range::kPositive);
  board.board_height_m = f.Number("board_height_m", board.board_height_m, Range::kPositive);
  board.board_thickness_m =
      f.Number("board_thickness_m", board.board_thickness_m, Range::kPositive);
  board.bottom_height_m = f.Number("bottom_height_m", board.bottom_height_m, Range::kNonNegative);
  board.leg_radius_m = f.Number("leg_radius_m", board.leg_radius_m, Range::kPositive);
  board.color = ReadColor(f, board.color);
  board.texture = ReadTexture(f, board.texture, index);
  return board;
}

Obstacle ReadObstacle(const YamlField& f, std::size_t index) {
  f.RequireMap();
  const YamlField type_field = f.Child("type", "box, cylinder, wall, table or blackboard");
  const std::string type = type_field.Text();
  if (type == "box") return ReadBox(f, index);
  if (type == "cylinder") return ReadCylinder(f, index);
  if (type == "wall") return ReadWall(f, index);
  if (type == "table") return ReadTable(f, index);
  if (type == "blackboard") return ReadBlackboard(f, index);
  type_field.Fail("box, cylinder, wall, table or blackboard, got " + type);
}

// Clothes for pedestrians whose scenario sets no colour, by their index: a crowd in one shirt
// is not what a person detector is trained on.
constexpr std::array<render::ColorRgb, 6> kShirtColors = {{
    {70, 110, 175}, {130, 130, 135}, {70, 120, 80}, {150, 50, 50}, {190, 170, 130}, {210, 210, 205}}};
constexpr std::array<render::ColorRgb, 4> kTrousersColors = {{{45, 55, 85}, {35, 35, 40}, {150, 130, 95}, {90, 90, 95}}};

Pedestrian ReadPedestrian(const YamlField& f, std::size_t index) {
  f.RejectUnknown({"name", "waypoints_m", "speed_mps", "start_time_s", "start_when", "loop",
                   "size_m", "color_rgb", "texture"});
  Pedestrian person;
  person.name = f.Text("name", "pedestrian" + std::to_string(index));
  const YamlField waypoints = f.Child("waypoints_m", "a list of >= 2 points [x, y]");
  for (const YamlField& point : waypoints.Elements()) {
    person.waypoints_m.push_back(point.Vector2(Range::kAny));
    const std::size_t n = person.waypoints_m.size();
    if (n >= 2 && person.waypoints_m[n - 1] == person.waypoints_m[n - 2]) {
      point.Fail("a point other than the one before it");
    }
  }
  if (person.waypoints_m.size() < 2) waypoints.Fail("a list of >= 2 points [x, y]");
  person.speed_mps = f.Child("speed_mps", "a number > 0").Number(Range::kPositive);
  person.start_time_s = f.Number("start_time_s", person.start_time_s, Range::kNonNegative);
  if (f.Has("start_when")) {
    const YamlField trigger = f.Child("start_when", "{robot_within_m: D, of_m: [x, y]}");
    trigger.RequireMap();
    trigger.RejectUnknown({"robot_within_m", "of_m"});
    PedestrianTrigger when;
    when.robot_within_m = trigger.Child("robot_within_m", "a number > 0").Number(Range::kPositive);
    when.point_m = trigger.Child("of_m", "2 numbers").Vector2(Range::kAny);
    person.start_when = when;
  }
  person.loop = f.Flag("loop", person.loop);
  person.size_m = f.Vector3("size_m", person.size_m, Range::kPositive);
  person.color = ReadColor(f, kShirtColors[index % kShirtColors.size()]);
  person.trousers_color = kTrousersColors[index % kTrousersColors.size()];
  person.texture = ReadTexture(f, person.texture, index);
  return person;
}

RobotSetup ReadRobot(const YamlField& f) {
  f.RejectUnknown({"profile", "start_pose", "goal_m", "route"});
  RobotSetup robot;
  const YamlField profile = f.Child("profile", "jackal or turtlebot4");
  const std::string name = profile.Text();
  if (name == "jackal") {
    robot.profile = RobotProfile::kJackal;
  } else if (name == "turtlebot4") {
    robot.profile = RobotProfile::kTurtlebot4;
  } else {
    profile.Fail("jackal or turtlebot4, got " + name);
  }
  if (f.Has("start_pose")) {
    const std::vector<double> pose =
        f.Child("start_pose", "").Numbers(3, Range::kAny);
    robot.start = Pose2D{pose[0], pose[1], pose[2]};
  }
  robot.goal_m = f.Child("goal_m", "2 numbers").Vector2(Range::kAny);
  if (f.Has("route")) {
    for (const YamlField& point : f.Child("route", "a list of points [x_m, y_m, speed_mps]").Elements()) {
      const std::vector<double> values = point.Numbers(3, Range::kAny);
      if (!(values[2] > 0.0)) point.Fail("a point [x_m, y_m, speed_mps] with speed_mps > 0");
      robot.route.emplace_back(values[0], values[1], values[2]);
    }
  }
  return robot;
}

CameraIntrinsics ReadIntrinsics(const YamlField& f) {
  f.RejectUnknown({"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px"});
  CameraIntrinsics k;
  const auto read_size = [&f](const char* key) {
    const YamlField field = f.Child(key, "a whole number in 1..16384");
    const double value = field.Number(Range::kPositive);
    if (value != std::floor(value) || value > 16384.0) field.Fail("a whole number in 1..16384");
    return static_cast<int>(value);
  };
  k.width_px = read_size("width_px");
  k.height_px = read_size("height_px");
  k.fx_px = f.Child("fx_px", "a number > 0").Number(Range::kPositive);
  k.fy_px = f.Child("fy_px", "a number > 0").Number(Range::kPositive);
  k.cx_px = f.Child("cx_px", "a number").Number(Range::kAny);
  k.cy_px = f.Child("cy_px", "a number").Number(Range::kAny);
  k.distortion_model = "plumb_bob";
  k.distortion.assign(5, 0.0);
  return k;
}

CameraSetup ReadCamera(const YamlField& f) {
  f.RejectUnknown(
      {"preset", "intrinsics", "mount", "depth_rate_hz", "color_rate_hz", "depth_model"});
  CameraSetup camera;
  if (f.Has("intrinsics")) {
    if (f.Has("preset")) f.Child("preset", "").Fail("either preset or intrinsics, not both");
    camera.preset = "custom";
    camera.intrinsics = ReadIntrinsics(f.Child("intrinsics", ""));
  } else {
    const std::string preset = f.Text("preset", camera.preset);
    if (preset != "zed2i_640x360" && preset != "upstream_sim_110deg") {
      f.Child("preset", "").Fail("zed2i_640x360 or upstream_sim_110deg, got " + preset);
    }
    camera.preset = preset;
    camera.intrinsics = CameraPresetIntrinsics(preset);
  }
  if (f.Has("mount")) {
    const YamlField mount = f.Child("mount", "");
    mount.RejectUnknown({"position_m", "pitch_rad"});
    camera.mount_position_m = mount.Vector3("position_m", camera.mount_position_m, Range::kAny);
    camera.mount_pitch_rad = mount.Number("pitch_rad", camera.mount_pitch_rad, Range::kAny);
    if (std::abs(camera.mount_pitch_rad) >= M_PI / 2.0) {
      mount.Child("pitch_rad", "").Fail("a number in (-pi/2, pi/2)");
    }
  }
  camera.depth_rate_hz = f.Number("depth_rate_hz", camera.depth_rate_hz, Range::kPositive);
  camera.color_rate_hz = f.Number("color_rate_hz", camera.color_rate_hz, Range::kPositive);
  if (f.Has("depth_model")) {
    const YamlField model = f.Child("depth_model", "");
    const std::string name = model.Text();
    if (!ParseDepthModel(name, &camera.depth_model)) {
      model.Fail("exact_noise or stereo, got " + name);
    }
  }
  return camera;
}

FloorSetup ReadFloor(const YamlField& f) {
  f.RejectUnknown({"size_m", "centre_m", "color_rgb", "texture"});
  FloorSetup floor;
  floor.size_m = f.Vector2("size_m", floor.size_m, Range::kPositive);
  floor.centre_m = f.Vector2("centre_m", floor.centre_m, Range::kAny);
  floor.color = ReadColor(f, floor.color);
  floor.texture = ReadTexture(f, floor.texture, 0);
  return floor;
}

Scenario ReadScenario(const YamlField& root) {
  root.RejectUnknown({"name", "description", "duration_s", "floor", "robot", "camera",
                      "obstacles", "pedestrians"});
  Scenario scenario;
  const YamlField name = root.Child("name", "a name made of letters, digits, '_' and '-'");
  scenario.name = name.Text();
  bool word = !scenario.name.empty();
  for (char c : scenario.name) {
    word = word && (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-');
  }
  if (!word) name.Fail("a name made of letters, digits, '_' and '-', got '" + scenario.name + "'");
  scenario.description = root.Text("description", "");
  scenario.duration_s = root.Number("duration_s", scenario.duration_s, Range::kPositive);
  if (root.Has("floor")) scenario.floor = ReadFloor(root.Child("floor", ""));
  scenario.robot = ReadRobot(root.Child("robot", "a mapping with profile and goal_m"));
  if (root.Has("camera")) {
    scenario.camera = ReadCamera(root.Child("camera", ""));
  } else {
    scenario.camera.intrinsics = CameraPresetIntrinsics(scenario.camera.preset);
  }
  if (root.Has("obstacles")) {
    const YamlField list = root.Child("obstacles", "");
    if (!list.IsNull()) {
      for (const YamlField& item : list.Elements()) {
        scenario.obstacles.push_back(ReadObstacle(item, scenario.obstacles.size()));
      }
    }
  }
  if (root.Has("pedestrians")) {
    const YamlField list = root.Child("pedestrians", "");
    if (!list.IsNull()) {
      for (const YamlField& item : list.Elements()) {
        scenario.pedestrians.push_back(ReadPedestrian(item, scenario.pedestrians.size()));
      }
    }
  }
  return scenario;
}

}  // namespace

Eigen::Isometry3d CameraSetup::X_BC() const {
  Eigen::Matrix3d R_level;  // Columns: x_C, y_C, z_C expressed in B.
  R_level << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,        //
      0.0, -1.0, 0.0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(mount_pitch_rad, Eigen::Vector3d::UnitY()) * R_level;
  X.translation() = mount_position_m;
  return X;
}

CameraIntrinsics Zed2iIntrinsics640x360() {
  CameraIntrinsics k;
  k.width_px = 640;
  k.height_px = 360;
  k.fx_px = 264.0;
  k.fy_px = 264.0;
  k.cx_px = 320.0;
  k.cy_px = 180.0;
  k.distortion_model = "plumb_bob";
  k.distortion.assign(5, 0.0);
  return k;
}

CameraIntrinsics UpstreamSimIntrinsics110Deg() {
  CameraIntrinsics k = Zed2iIntrinsics640x360();
  k.fx_px = 320.0 / std::tan(55.0 * M_PI / 180.0);
  k.fy_px = k.fx_px;
  return k;
}

CameraIntrinsics CameraPresetIntrinsics(const std::string& preset) {
  if (preset == "zed2i_640x360") return Zed2iIntrinsics640x360();
  if (preset == "upstream_sim_110deg") return UpstreamSimIntrinsics110Deg();
  ThrowConfigError("camera preset '" + preset +
                   "' is unknown (expected zed2i_640x360 or upstream_sim_110deg)");
}

const char* DepthModelName(DepthModel model) {
  return model == DepthModel::kStereo ? "stereo" : "exact_noise";
}

bool ParseDepthModel(const std::string& name, DepthModel* model) {
  if (name != "exact_noise" && name != "stereo") return false;
  *model = name == "stereo" ? DepthModel::kStereo : DepthModel::kExactNoise;
  return true;
}

const char* RobotProfileName(RobotProfile profile) {
  return profile == RobotProfile::kJackal ? "jackal" : "turtlebot4";
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    ThrowInputError(source_name + ":" + std::to_string(e.mark.line + 1) +
                    ": not valid YAML: " + e.msg);
  }
  if (!document.IsMap()) {
    ThrowInputError(source_name + ":1: expected a scenario (a mapping with name, robot, ...)");
  }
  return ReadScenario(YamlField(&source_name, document, ""));
}

Scenario LoadScenarioFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) ThrowInputError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) ThrowInputError(path + ": cannot read the scenario file");
  return ParseScenario(text.str(), path);
}

}  // namespace pccbf::samples
