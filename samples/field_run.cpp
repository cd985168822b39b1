#include "samples/field_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "common/error.hpp"
#include "samples/closed_loop.hpp"
#include "samples/driver.hpp"
#include "samples/scene.hpp"

namespace pccbf::samples {
namespace {

constexpr double kNsPerS = 1e9;
constexpr double kGoalToleranceM = 0.2;
constexpr double kPathStepS = 0.1;
constexpr int kPathSteps = 30;
constexpr double kNearestDetectionM = 0.3;
constexpr double kMaxClearanceM = 2.0;

// Purposes of the random streams (DeriveSeed's second argument).
enum Purpose : std::uint64_t { kDepthNoise = 1, kDetectionNoise = 2, kTransportDelay = 100 };

// The topics that get their own transport delay stream, and the delay ranges.
enum DelayTopic : std::uint64_t {
  kDelayDepth, kDelayColor, kDelayDepthInfo, kDelayColorInfo, kDelayOdom, kDelayTf,
  kDelayTfStatic, kDelayCmdVel, kDelayPath, kDelayDetections, kDelayPedestrians, kDelayObjects,
  kDelayCollisions, kNumDelayTopics
};

const char* ObstacleTypeName(const Obstacle& obstacle) {
  static constexpr std::array<const char*, 5> kNames = {"box", "cylinder", "wall", "table",
                                                        "blackboard"};
  static_assert(std::variant_size_v<Obstacle> == kNames.size());
  return kNames[obstacle.index()];
}

TimeNs ToNs(double t_s) { return static_cast<TimeNs>(std::llround(t_s * kNsPerS)); }

Eigen::Isometry3d PoseInWorld(const Pose2D& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  return X;
}

// A periodic stream of events at k / rate.
struct Stream {
  double rate_hz = 1.0;
  std::int64_t index = 0;
  TimeNs next_ns() const { return ToNs(static_cast<double>(index) / rate_hz); }
};

// Receive times: stamp + a seeded delay, strictly increasing per topic.
class TransportDelays {
 public:
  explicit TransportDelays(std::uint64_t seed) : seed_(seed) {
    last_ns_.fill(-1);
    counts_.fill(0);
  }

  TimeNs Receive(DelayTopic topic, TimeNs stamp_ns) {
    const bool is_image = topic == kDelayDepth || topic == kDelayColor;
    const double min_s = is_image ? 0.005 : 0.001;
    const double max_s = is_image ? 0.025 : 0.005;
    std::mt19937_64 rng(DeriveSeed(seed_, kTransportDelay + topic, counts_[topic]++));
    const double delay_s = std::uniform_real_distribution<double>(min_s, max_s)(rng);
    const TimeNs receive_ns = std::max(stamp_ns + ToNs(delay_s), last_ns_[topic] + 1);
    last_ns_[topic] = receive_ns;
    return receive_ns;
  }

 private:
  std::uint64_t seed_;
  std::array<TimeNs, kNumDelayTopics> last_ns_;
  std::array<std::uint64_t, kNumDelayTopics> counts_;
};

// The scene split per obstacle and per pedestrian, to name what a collision hit and to list
// each obstacle's parts as ground truth.
struct SceneItem {
  std::string name;
  std::string type;
  std::unique_ptr<Scene> scene;
};

std::vector<SceneItem> SplitScene(const Scenario& scenario) {
  std::vector<SceneItem> items;
  Scenario alone = scenario;
  alone.pedestrians.clear();
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    alone.obstacles = {scenario.obstacles[i]};
    const std::string type = ObstacleTypeName(scenario.obstacles[i]);
    items.push_back({type + " " + std::to_string(i), type, std::make_unique<Scene>(alone)});
  }
  alone.obstacles.clear();
  for (const Pedestrian& pedestrian : scenario.pedestrians) {
    alone.pedestrians = {pedestrian};
    items.push_back({"pedestrian " + pedestrian.name, "pedestrian", std::make_unique<Scene>(alone)});
  }
  return items;
}

void SetRgb(const render::ColorRgb& color, GroundTruthSolid* solid) {
  solid->rgb[0] = color.r;
  solid->rgb[1] = color.g;
  solid->rgb[2] = color.b;
}

std::vector<GroundTruthSolid> StaticSolids(const std::vector<SceneItem>& items) {
  std::vector<GroundTruthSolid> solids;
  std::map<std::string, int> next_id;
  for (const SceneItem& item : items) {
    for (const SolidPart& part : item.scene->static_parts()) {
      GroundTruthSolid solid;
      solid.is_cylinder = part.shape == SolidPart::Shape::kCylinder;
      solid.type = item.type;
      solid.name = item.name;
      solid.id = next_id[item.type]++;
      solid.X_WS = part.X_WP;
      solid.size_m = part.size_m;
      SetRgb(part.color, &solid);
      solids.push_back(solid);
    }
  }
  return solids;
}

std::string WhatWasHit(const std::vector<SceneItem>& items, const Pose2D& pose,
                       const RobotFootprint& footprint, double t_s) {
  for (const SceneItem& item : items) {
    if (item.scene->FootprintCollides(pose, footprint, t_s)) return item.name;
  }
  return "unknown";
}

// The simulated person detector on one colour frame.
Detections2D DetectPeople(const Scene& scene, const CameraModel& camera,
                          const Eigen::Isometry3d& X_WC, double t_s, double max_range_m,
                          const DetectionNoiseConfig& noise, std::uint64_t seed,
                          std::int64_t frame_index) {
  std::mt19937_64 rng(DeriveSeed(seed, kDetectionNoise, static_cast<std::uint64_t>(frame_index)));
  std::normal_distribution<double> side(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const CameraIntrinsics& k = camera.intrinsics;
  Detections2D detections;
  detections.stamp_ns = ToNs(t_s);
  for (std::size_t i = 0; i < scene.num_pedestrians(); ++i) {
    // Every draw is made for every pedestrian, so one person's visibility does not shift
    // another's noise.
    const double draws[4] = {side(rng), side(rng), side(rng), side(rng)};
    const double miss = unit(rng);
    const double score = 0.6 + 0.39 * unit(rng);
    const Eigen::Vector3d p_W(scene.PedestrianAt(i, t_s).position_m.x(),
                              scene.PedestrianAt(i, t_s).position_m.y(), 0.0);
    const double range_m = (X_WC.inverse() * p_W).z();
    if (range_m < kNearestDetectionM || range_m > max_range_m || miss < noise.miss_rate) continue;
    // The ray casts last: only for a person in range and not missed.
    const std::optional<PedestrianSighting> sighting = scene.SeePedestrian(i, t_s, k, X_WC);
    if (!sighting || sighting->visible_share < noise.min_visible_share) continue;
    const Detection2D* box = &sighting->box;
    const double sigma = noise.side_sigma_px;
    const double u0 = std::clamp(box->x_min_px + sigma * draws[0], 0.0, double(k.width_px));
    const double u1 = std::clamp(box->x_min_px + box->width_px + sigma * draws[1], 0.0, double(k.width_px));
    const double v0 = std::clamp(box->y_min_px + sigma * draws[2], 0.0, double(k.height_px));
    const double v1 = std::clamp(box->y_min_px + box->height_px + sigma * draws[3], 0.0, double(k.height_px));
    if (u1 - u0 < 1.0 || v1 - v0 < 1.0) continue;
    detections.boxes.push_back(Detection2D{u0, v0, u1 - u0, v1 - v0, score, 0});
  }
  if (unit(rng) < noise.false_positive_rate) {
    const double height = (0.15 + 0.5 * unit(rng)) * k.height_px;
    const double width = height * (0.3 + 0.2 * unit(rng));
    const double u = unit(rng) * (k.width_px - width);
    const double v = unit(rng) * (k.height_px - height);
    detections.boxes.push_back(Detection2D{u, v, width, height, 0.5 + 0.1 * unit(rng), 0});
  }
  return detections;
}

PlannedPath PredictPath(const Pose2D& pose, const VelocityCommand& command, TimeNs stamp_ns) {
  PlannedPath path;
  path.stamp_ns = stamp_ns;
  path.poses.push_back(pose);
  for (int i = 0; i < kPathSteps; ++i) {
    path.poses.push_back(IntegrateUnicycle(path.poses.back(), command, kPathStepS));
  }
  return path;
}

// The clearance of the footprint at `pose`: the largest inflation, to 1 cm, at which it still
// touches nothing (0 in contact, kMaxClearanceM at most).
double Clearance(const Scene& scene, const Pose2D& pose, const RobotFootprint& footprint, double t_s) {
  const auto touches = [&](double inflation_m) {
    RobotFootprint inflated = footprint;
    inflated.radius_m += inflation_m;
    inflated.size_m += Eigen::Vector2d::Constant(2.0 * inflation_m);
    return scene.FootprintCollides(pose, inflated, t_s);
  };
  if (!touches(kMaxClearanceM)) return kMaxClearanceM;
  if (touches(0.0)) return 0.0;
  double free_m = 0.0;
  double touching_m = kMaxClearanceM;
  while (touching_m - free_m > 0.01) {
    const double mid_m = 0.5 * (free_m + touching_m);
    (touches(mid_m) ? touching_m : free_m) = mid_m;
  }
  return free_m;
}

// base_link -> zed2i_camera_center -> zed2i_left_camera_frame -> optical frame, as the ZED
// wrapper names them; the chain composes to the camera's X_BC exactly.
std::vector<NamedTransform> CameraChain(const CameraSetup& camera, const CameraModel& model) {
  Eigen::Isometry3d X_B_center = Eigen::Isometry3d::Identity();
  X_B_center.translation() =
      Eigen::Vector3d(camera.mount_position_m.x(), 0.0, camera.mount_position_m.z());
  X_B_center.linear() =
      Eigen::AngleAxisd(camera.mount_pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d X_center_left = Eigen::Isometry3d::Identity();
  X_center_left.translation() = Eigen::Vector3d(0.0, camera.mount_position_m.y(), 0.0);
  const Eigen::Isometry3d X_left_optical = (X_B_center * X_center_left).inverse() * model.X_BC;
  return {{"base_link", "zed2i_camera_center", X_B_center},
          {"zed2i_camera_center", "zed2i_left_camera_frame", X_center_left},
          {"zed2i_left_camera_frame", model.frame_id, X_left_optical}};
}

}  // namespace

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index) {
  const auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(seed) ^ purpose) ^ index);
}

void FieldRunConfig::Validate() const {
  const auto check = [](bool ok, const std::string& what) {
    PCCBF_THROW_UNLESS(ok, kConfig, "field run: " + what);
  };
  check(seconds >= 0.0 && std::isfinite(seconds),
        "seconds must be >= 0 (0 = the scenario's duration), got " + std::to_string(seconds));
  check(physics_step_s > 0.0 && physics_step_s <= 0.1,
        "physics_step_s must be in (0, 0.1], got " + std::to_string(physics_step_s));
  check(odom_rate_hz > 0.0, "odom_rate_hz must be > 0, got " + std::to_string(odom_rate_hz));
  check(cmd_vel_rate_hz > 0.0, "cmd_vel_rate_hz must be > 0, got " + std::to_string(cmd_vel_rate_hz));
  check(detections.side_sigma_px >= 0.0,
        "detections.side_sigma_px must be >= 0, got " + std::to_string(detections.side_sigma_px));
  check(detections.min_visible_share > 0.0 && detections.min_visible_share <= 1.0,
        "detections.min_visible_share must be in (0, 1], got " +
            std::to_string(detections.min_visible_share));
  check(detections.miss_rate >= 0.0 && detections.miss_rate <= 1.0,
        "detections.miss_rate must be in [0, 1], got " + std::to_string(detections.miss_rate));
  check(detections.false_positive_rate >= 0.0 && detections.false_positive_rate <= 1.0,
        "detections.false_positive_rate must be in [0, 1], got " +
            std::to_string(detections.false_positive_rate));
  check(epoch_ns > 0, "epoch_ns must be > 0");
}

FieldRunSummary RunFieldRun(const Scenario& scenario, const FieldRunConfig& config,
                            const std::string& bag_path,
                            const std::function<void(double t_s)>& progress) {
  config.Validate();
  const bool closed_loop = config.driver == kPlannerDriver;
  std::unique_ptr<Driver> driver = closed_loop ? nullptr : MakeDriver(config.driver, scenario);
  Scene scene(scenario);
  const std::vector<SceneItem> items = SplitScene(scenario);
  const std::vector<GroundTruthSolid> static_solids = StaticSolids(items);
  Zed2iSimulatorConfig simulator_config = config.simulator;
  simulator_config.seed = DeriveSeed(config.seed, kDepthNoise, 0);
  Zed2iSimulator zed(&scene, simulator_config);
  const CameraModel camera = zed.camera_model();
  const RobotFootprint footprint = DefaultFootprint(scenario.robot.profile);
  BagWriter writer(bag_path, config.bag);
  TransportDelays delays(config.seed);
  FieldRunSummary summary;
  std::optional<ClosedLoop> loop;
  if (closed_loop) {
    summary.planner_parameters = ClosedLoopParameters(scenario, config.planner);
    loop.emplace(bag_path, BagWriter::TopicsWritten(config.bag), config.epoch_ns, summary.planner_parameters);
    writer.SetTap([&loop](replay::RawMessage message) { loop->Take(std::move(message)); });
  }

  const double duration_s = config.seconds > 0.0 ? config.seconds : scenario.duration_s;
  const TimeNs end_ns = ToNs(duration_s);
  const TimeNs epoch = config.epoch_ns;
  const TimeNs physics_step_ns = std::max<TimeNs>(1, ToNs(config.physics_step_s));
  Stream cmd_stream{config.cmd_vel_rate_hz};
  Stream odom_stream{config.odom_rate_hz};
  Stream depth_stream{scenario.camera.depth_rate_hz};
  Stream color_stream{scenario.camera.color_rate_hz};

  Pose2D pose = scenario.robot.start;
  // The robot's centre as a footprint: a disc of 1 mm.
  RobotFootprint centre = footprint;
  centre.shape = RobotFootprint::Shape::kDisc;
  centre.radius_m = 0.001;
  VelocityCommand command;
  bool colliding = false;
  bool stopped = false;
  TimeNs t_ns = 0;
  DepthFrame depth;
  ColorFrame color;
  // A depth frame's stamp and receive times. A scripted run writes each depth frame at the
  // next one's tick, so that its stereo matching overlaps the next frame's rendering; the
  // closed loop needs it at once.
  struct DepthWrite {
    TimeNs stamp_ns;
    TimeNs receive_ns;
    TimeNs info_receive_ns;
  };
  std::optional<DepthWrite> held_write;
  const auto write_depth = [&](const DepthWrite& write, DepthFrame* frame) {
    frame->stamp_ns = write.stamp_ns;
    writer.WriteDepth(*frame, write.receive_ns);
    writer.WriteCameraInfo(true, camera.intrinsics, camera.frame_id, write.stamp_ns, write.info_receive_ns);
  };

  writer.WriteTransforms(true, CameraChain(scenario.camera, camera), epoch,
                         delays.Receive(kDelayTfStatic, epoch));
  writer.WriteObjects(static_solids, epoch, delays.Receive(kDelayObjects, epoch));

  // The pedestrians that wait for the robot see it in the whole scene and in the parts.
  const auto update_triggers = [&](double t_s) {
    scene.UpdateTriggers(pose, t_s);
    for (const SceneItem& item : items) item.scene->UpdateTriggers(pose, t_s);
  };
  update_triggers(0.0);
  // Advances the robot to run time `to_ns`, checking for collisions after each step.
  const auto advance_robot = [&](TimeNs to_ns) {
    while (t_ns < to_ns) {
      const TimeNs step_ns = std::min(physics_step_ns, to_ns - t_ns);
      if (!stopped) pose = IntegrateUnicycle(pose, command, static_cast<double>(step_ns) / kNsPerS);
      t_ns += step_ns;
      const double t_s = static_cast<double>(t_ns) / kNsPerS;
      update_triggers(t_s);
      const bool collides = scene.FootprintCollides(pose, footprint, t_s);
      if (collides && !colliding) {
        const CollisionRecord record{t_s, pose, WhatWasHit(items, pose, footprint, t_s)};
        summary.collisions.push_back(record);
        writer.WriteCollision(Eigen::Vector3d(pose.x_m, pose.y_m, 0.0), record.what, epoch + t_ns,
                              delays.Receive(kDelayCollisions, epoch + t_ns));
        if (config.stop_on_collision) stopped = true;
      }
      colliding = collides;
    }
  };
  // A planner tick: its command drives the robot from its time on (when `drive`), and the bag
  // records it as received then, so that --timing recorded ticks at the same times.
  const auto apply_tick = [&](const ClosedLoopTick& tick, bool drive) {
    if (drive) {
      advance_robot(tick.time_ns - epoch);
      command = tick.command;
    }
    writer.WriteCmdVel(tick.command, tick.time_ns);
    if (tick.planned) {
      writer.WritePath(tick.path, tick.time_ns);
      writer.WriteRiskPoints(tick.risk_points, tick.time_ns, tick.time_ns);
    }
    ++summary.planner_ticks;
  };
  const TimeNs kNoCommands = std::numeric_limits<TimeNs>::max();
  bool ended_early = false;

  while (true) {
    const TimeNs next_ns = std::min({closed_loop ? kNoCommands : cmd_stream.next_ns(), odom_stream.next_ns(),
                                     depth_stream.next_ns(), color_stream.next_ns()});
    if (next_ns >= end_ns) break;
    if (config.end_after_outcome_s >= 0.0) {
      double outcome_s = summary.goal_time_s;
      if (!summary.collisions.empty() && (outcome_s < 0.0 || summary.collisions.front().t_s < outcome_s)) {
        outcome_s = summary.collisions.front().t_s;
      }
      if (outcome_s >= 0.0 && static_cast<double>(next_ns) / kNsPerS > outcome_s + config.end_after_outcome_s) {
        ended_early = true;
        break;
      }
    }
    if (loop) {
      for (const ClosedLoopTick& tick : loop->AdvanceTo(epoch + next_ns)) apply_tick(tick, true);
    }
    advance_robot(next_ns);
    const double t_s = static_cast<double>(t_ns) / kNsPerS;
    const TimeNs stamp_ns = epoch + t_ns;
    if (!closed_loop && cmd_stream.next_ns() == t_ns) {
      command = stopped ? VelocityCommand{} : driver->Command(t_s, pose);
      writer.WriteCmdVel(command, delays.Receive(kDelayCmdVel, stamp_ns));
      writer.WritePath(PredictPath(pose, command, stamp_ns), delays.Receive(kDelayPath, stamp_ns));
      ++cmd_stream.index;
    }
    const Eigen::Isometry3d X_WB = PoseInWorld(pose);
    if (odom_stream.next_ns() == t_ns) {
      const double clearance_m = Clearance(scene, pose, footprint, t_s);
      if (clearance_m < summary.min_clearance_m) {
        summary.min_clearance_m = clearance_m;
        summary.min_clearance_t_s = t_s;
      }
      summary.min_centre_clearance_m =
          std::min(summary.min_centre_clearance_m, Clearance(scene, pose, centre, t_s));
      const bool at_goal =
          (Eigen::Vector2d(pose.x_m, pose.y_m) - scenario.robot.goal_m).norm() <= kGoalToleranceM;
      if (at_goal && summary.goal_time_s < 0.0) summary.goal_time_s = t_s;
      OdometrySample odometry;
      odometry.stamp_ns = stamp_ns;
      odometry.X_WB = X_WB;
      odometry.v_B_mps.x() = stopped ? 0.0 : command.linear_mps;
      odometry.w_B_radps.z() = stopped ? 0.0 : command.angular_radps;
      odometry.has_twist = true;
      writer.WriteOdometry(odometry, delays.Receive(kDelayOdom, stamp_ns));
      writer.WriteTransforms(false, {{"odom", "base_link", X_WB}}, stamp_ns,
                             delays.Receive(kDelayTf, stamp_ns));
      ++odom_stream.index;
    }
    const bool depth_due = depth_stream.next_ns() == t_ns;
    const bool color_due = color_stream.next_ns() == t_ns;
    if (!depth_due && !color_due) continue;
    const std::int64_t frame_index = depth_due ? depth_stream.index : color_stream.index;
    ColorFrame* color_out = color_due ? &color : nullptr;
    if (depth_due) {
      const DepthWrite write{stamp_ns, delays.Receive(kDelayDepth, stamp_ns), delays.Receive(kDelayDepthInfo, stamp_ns)};
      if (closed_loop) {
        zed.Render(X_WB, t_s, frame_index, &depth, color_out);
        write_depth(write, &depth);
      } else if (zed.RenderOverlapped(X_WB, t_s, frame_index, true, color_out, &depth)) {
        write_depth(*held_write, &depth);
      }
      held_write = write;
      ++depth_stream.index;
      ++summary.num_depth_frames;
    } else {
      zed.Render(X_WB, t_s, frame_index, nullptr, color_out);
    }
    if (!color_due) continue;
    color.stamp_ns = stamp_ns;
    const TimeNs color_receive_ns = delays.Receive(kDelayColor, stamp_ns);
    writer.WriteColor(color, color_receive_ns);
    writer.WriteCameraInfo(false, camera.intrinsics, camera.frame_id, stamp_ns,
                           delays.Receive(kDelayColorInfo, stamp_ns));
    const Eigen::Isometry3d X_WC = X_WB * camera.X_BC;
    Detections2D detections = DetectPeople(scene, camera, X_WC, t_s, simulator_config.max_range_m,
                                           config.detections, config.seed, color_stream.index);
    detections.stamp_ns = stamp_ns;
    summary.num_detections += static_cast<std::int64_t>(detections.boxes.size());
    // The detector sees the frame after it arrives, so its output follows the image.
    writer.WriteDetections(detections, camera.frame_id,
                           delays.Receive(kDelayDetections, color_receive_ns));
    if (scene.num_pedestrians() > 0) {
      std::vector<GroundTruthSolid> solids = static_solids;
      for (std::size_t i = 0; i < scene.num_pedestrians(); ++i) {
        const Pedestrian& spec = scenario.pedestrians[i];
        const PedestrianState state = scene.PedestrianAt(i, t_s);
        writer.WritePedestrianTruth(
            PedestrianTruth{spec.name, stamp_ns,
                            Eigen::Vector3d(state.position_m.x(), state.position_m.y(),
                                            0.5 * spec.size_m.z()),
                            state.yaw_rad, state.velocity_mps.norm()},
            delays.Receive(kDelayPedestrians, stamp_ns));
        GroundTruthSolid body;
        body.type = "pedestrian";
        body.name = spec.name;
        body.id = static_cast<int>(i);
        body.X_WS = scene.PedestrianBodyPose(i, t_s);
        body.size_m = Eigen::Vector3d(spec.size_m.y(), spec.size_m.x(), spec.size_m.z());
        SetRgb(spec.color, &body);
        solids.push_back(body);
      }
      writer.WriteObjects(solids, stamp_ns, delays.Receive(kDelayObjects, stamp_ns));
    }
    ++color_stream.index;
    ++summary.num_color_frames;
    if (progress) progress(t_s);
  }
  if (zed.FinishOverlapped(&depth)) write_depth(*held_write, &depth);
  if (loop) {
    // The last ticks fall after the last event: recorded, but the run is over.
    for (const ClosedLoopTick& tick : loop->Finish()) apply_tick(tick, false);
    summary.planner_ticks_skipped = static_cast<std::int64_t>(loop->summary().planner_ticks_skipped);
    summary.planner_fallbacks = static_cast<std::int64_t>(loop->summary().planner_fallbacks);
  }
  writer.Close();
  summary.seconds = ended_early ? static_cast<double>(t_ns) / kNsPerS : duration_s;
  summary.num_messages = writer.num_messages();
  summary.final_pose = pose;
  summary.reached_goal =
      (Eigen::Vector2d(pose.x_m, pose.y_m) - scenario.robot.goal_m).norm() <= kGoalToleranceM;
  return summary;
}

}  // namespace pccbf::samples
