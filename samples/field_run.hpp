#pragma once

/// @file
/// A synthetic field run: a scenario simulated over time, the robot moved by a Driver, the
/// simulated ZED2i rendering depth and colour, and everything written into a bag as a real
/// robot records it (bag_writer.hpp lists the topics).
///
/// Timing, in run time t (seconds from 0) and bag time (epoch_ns + t):
/// - the scripted driver is asked for a command at cmd_vel_rate_hz (10 Hz); a command holds
///   until the next (zero-order hold) and is published on /cmd_vel with a predicted path on
///   /path_predict (the command held for 3 s, 31 poses at 0.1 s);
/// - with the `pccbf` driver (closed_loop.hpp) the planner of a replay session fed with the bag
///   being written commands at its ticks (scheduler.planner_period_s from the first depth
///   frame's receive time); each tick's command holds from the tick on and is published on
///   /cmd_vel, its plan's states on /path_predict and its risk points on /risk_points, all
///   received at the tick's time. Before making any message stamped t the run advances the
///   session to t, so the robot's state at t includes every command of a tick before t;
/// - the unicycle state advances in steps of at most physics_step_s (1 ms), and exactly to
///   every event time; after each step the robot's footprint (scene.hpp DefaultFootprint) is
///   checked against the scene. A collision start is recorded on /sim/collisions, and with
///   stop_on_collision the robot stops there for the rest of the run (it has hit something);
/// - odometry, the pose and /tf (odom -> base_link) at odom_rate_hz (30 Hz);
/// - depth and colour at the scenario's camera rates (15 Hz) with both camera_infos, person
///   detections and /sim/pedestrians at the colour rate, /sim/objects at t = 0 and at each
///   colour frame while a pedestrian exists; /tf_static once at t = 0.
/// Event k of a stream at rate f is at t = k / f (rounded to the ns). Every message's receive
/// time is its stamp plus a seeded transport delay (images 5-25 ms, other topics 1-5 ms), made
/// monotonic per topic.
///
/// Person detections, per colour frame: the box of each pedestrian's visible part
/// (Scene::SeePedestrian: the projected body box, cut where static parts or other pedestrians
/// hide it, as a detector on the image boxes the person it sees), for each pedestrian at least
/// min_visible_share visible, farther than 0.3 m and nearer than the simulator's max range;
/// each side moved by N(0, side_sigma_px), clipped to the image, dropped with miss_rate; then
/// with false_positive_rate one box of a random person-like size at a random place. Scores lie
/// in [0.5, 1) (false positives below 0.6).
///
/// Determinism: every random draw comes from a std::mt19937_64 seeded from (seed, purpose,
/// index) alone, so the same scenario, config and seed give a byte-identical bag.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "pipeline/inputs.hpp"
#include "samples/bag_writer.hpp"
#include "samples/scenario.hpp"
#include "samples/zed2i_simulator.hpp"

namespace pccbf::samples {

/// Simulated 2-D person detector errors.
struct DetectionNoiseConfig {
  double side_sigma_px = 2.0;         ///< Pixel noise per box side, px, >= 0.
  double miss_rate = 0.05;            ///< Chance a visible person is not detected, [0, 1].
  double false_positive_rate = 0.02;  ///< Chance of one false box per frame, [0, 1].
  /// A person less visible than this share of the body's silhouette is not seen, (0, 1]:
  /// with 0.2 a head and shoulders above a desk are, a head alone is not.
  double min_visible_share = 0.2;
};

/// Settings of a run.
struct FieldRunConfig {
  double seconds = 0.0;               ///< Length of the run, s; 0 = the scenario's duration_s.
  std::uint64_t seed = 1;             ///< Seeds every random draw.
  std::string driver = "scripted";    ///< A name of DriverNames().
  /// The user's parameter layers for the `pccbf` driver (ClosedLoopParameters adds the
  /// scenario's robot profile and goal).
  analysis::ParameterRequest planner;
  BagWriterOptions bag;               ///< Raw or compressed images.
  DetectionNoiseConfig detections;
  double physics_step_s = 0.001;      ///< Largest integration step, s, (0, 0.1].
  double odom_rate_hz = 30.0;         ///< > 0.
  double cmd_vel_rate_hz = 10.0;      ///< > 0.
  TimeNs epoch_ns = 1700000000LL * 1000000000LL;  ///< Bag time of t = 0.
  bool stop_on_collision = true;      ///< The robot stops at its first collision.
  /// >= 0: the run ends this long after its outcome is known, the goal first reached (within
  /// 0.2 m) or the first collision, s; < 0: the run lasts `seconds` whatever happens.
  double end_after_outcome_s = -1.0;
  /// The simulated camera; its seed is replaced by one derived from `seed`.
  Zed2iSimulatorConfig simulator;

  /// @throws pccbf::Error (kConfig) naming the field and the rule broken.
  void Validate() const;
};

/// One collision start.
struct CollisionRecord {
  double t_s = 0.0;      ///< Run time of the first step in contact.
  Pose2D pose;           ///< The robot's pose then.
  std::string what;      ///< What was hit: "<type> <index>" or "pedestrian <name>".
};

/// What a run did.
struct FieldRunSummary {
  double seconds = 0.0;                   ///< Simulated duration, s (shorter with end_after_outcome_s).
  std::int64_t num_depth_frames = 0;
  std::int64_t num_color_frames = 0;
  std::int64_t num_messages = 0;
  std::int64_t num_detections = 0;        ///< Boxes written, false positives included.
  std::vector<CollisionRecord> collisions;
  Pose2D final_pose;
  bool reached_goal = false;              ///< Within 0.2 m of the goal at the end.
  /// Run time the robot first came within 0.2 m of the goal, s; -1 if it never did.
  double goal_time_s = -1.0;
  /// The smallest ground-truth clearance between the robot's footprint and any obstacle or
  /// pedestrian part, over the odometry times, m (to 1 cm; 0 in contact; capped at 2 m), and
  /// the run time it happened.
  double min_clearance_m = 2.0;
  double min_clearance_t_s = 0.0;
  /// The same for the robot's centre alone (the base origin, as a point from the floor to the
  /// footprint's height): the least distance from it to any obstacle or pedestrian part, m.
  double min_centre_clearance_m = 2.0;
  /// The `pccbf` driver's parameter layers (a replay with them repeats the run's planner),
  /// and its planner ticks: all, those that could not plan and those that fell back.
  analysis::ParameterRequest planner_parameters;
  std::int64_t planner_ticks = 0;
  std::int64_t planner_ticks_skipped = 0;
  std::int64_t planner_fallbacks = 0;
};

/// Runs `scenario` and writes the bag at `bag_path` (created or overwritten; the caller picks
/// a temporary name if it must not be seen half-written). `progress`, if set, is called with
/// the run time done after each colour frame.
/// @throws pccbf::Error (kConfig) for an invalid config or driver name; (kInput) when the bag
///   cannot be written or no OpenGL context can be had.
FieldRunSummary RunFieldRun(const Scenario& scenario, const FieldRunConfig& config,
                            const std::string& bag_path,
                            const std::function<void(double t_s)>& progress = {});

/// A 64-bit seed for (seed, purpose, index): splitmix64 over the three, so that streams of
/// different purposes or indices are independent.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index);

}  // namespace pccbf::samples
