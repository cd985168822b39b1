#pragma once

/// @file
/// Who drives the simulated robot: a Driver turns the time and the robot's planar state into a
/// velocity command (linear speed along x_B, turn rate about z_B), and the field run
/// integrates that command with unicycle kinematics (IntegrateUnicycle).
///
/// Unicycle model, pose (x, y, yaw) in W, command (v, w), held over a step dt:
///   w = 0:  x += v cos(yaw) dt,  y += v sin(yaw) dt
///   w != 0: x += v/w (sin(yaw + w dt) - sin(yaw)),  y -= v/w (cos(yaw + w dt) - cos(yaw)),
///           yaw += w dt (wrapped to (-pi, pi]).
///
/// Drivers read no clock and no global RNG: the same inputs give the same commands.
///
/// Usage:
/// @code
///   std::unique_ptr<samples::Driver> driver = samples::MakeDriver("scripted", scenario);
///   const VelocityCommand cmd = driver->Command(t_s, pose);
///   pose = samples::IntegrateUnicycle(pose, cmd, 0.001);
/// @endcode

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/inputs.hpp"
#include "samples/scenario.hpp"

namespace pccbf::samples {

/// Speed limits of a robot platform.
struct RobotLimits {
  double max_linear_mps = 1.2;    ///< |v| limit, m/s, > 0.
  double max_angular_radps = 1.2; ///< |w| limit, rad/s, > 0.
};

/// The paper's limits: jackal 1.2 m/s and 1.2 rad/s, turtlebot4 0.3 m/s and 1.2 rad/s.
RobotLimits LimitsOf(RobotProfile profile);

/// One pose of the unicycle model advanced by `dt_s` (>= 0) seconds under `command`, exactly
/// (see the file comment). The command's stamp is ignored.
Pose2D IntegrateUnicycle(const Pose2D& pose, const VelocityCommand& command, double dt_s);

/// Turns (time, robot state) into a velocity command. Configured once at construction;
/// Command() is the one per-tick method. Move-only.
class Driver {
 public:
  virtual ~Driver() = default;
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// The command to apply from time t_s (seconds from the run's start) with the robot at
  /// `pose` (in W). The returned command's stamp_ns is t_s in nanoseconds; its speeds lie
  /// within the driver's limits.
  VelocityCommand Command(double t_s, const Pose2D& pose);

 protected:
  Driver() = default;

 private:
  virtual VelocityCommand DoCommand(double t_s, const Pose2D& pose) = 0;
};

/// A point to drive to and the speed to drive there with.
struct Waypoint {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< In W.
  double speed_mps = 0.3;                                ///< Cruise speed, > 0 (clamped to the limit).
};

/// Settings of the scripted driver.
struct ScriptedDriverConfig {
  std::vector<Waypoint> waypoints;     ///< Visited in order; at least one.
  RobotLimits limits;                  ///< The platform's limits; commands never exceed them.
  double heading_gain_per_s = 2.0;     ///< k in w = k * heading error, 1/s, > 0.
  /// Heading error beyond which the robot turns on the spot (v = 0), rad, in (0, pi].
  double turn_in_place_rad = 0.8;
  double arrive_tolerance_m = 0.05;    ///< The last waypoint is reached within this distance, m, > 0.
  /// Waypoints before the last are passed within this distance, m, >= arrive_tolerance_m: a
  /// robot at speed cannot stop on a point it only drives through.
  double pass_radius_m = 0.3;
  /// Distance before the last waypoint over which the speed ramps down linearly, m, >= 0.
  double slow_down_m = 0.3;

  /// @throws pccbf::Error (kConfig) naming the field and the rule broken.
  void Validate() const;
};

/// Drives through waypoints: turns toward the current one with a proportional heading law
/// (w = k e, e the heading error wrapped to (-pi, pi], clamped to the angular limit); drives
/// at the waypoint's speed scaled by cos(e) (zero when |e| > turn_in_place_rad), slowing down
/// before the last one; moves on from a waypoint within pass_radius_m (the last one:
/// arrive_tolerance_m); stops (zero command) once the last is reached.
class ScriptedDriver final : public Driver {
 public:
  /// @throws pccbf::Error (kConfig) for an invalid config.
  explicit ScriptedDriver(ScriptedDriverConfig config);

  /// Index of the waypoint being driven to; waypoints.size() once all are reached.
  std::size_t current_waypoint() const { return next_; }

 private:
  VelocityCommand DoCommand(double t_s, const Pose2D& pose) final;

  ScriptedDriverConfig config_;
  std::size_t next_ = 0;
};

/// The scripted driver's script for a scenario: through the scenario's route points at their
/// speeds, then straight to the goal at the profile's top speed, with the profile's limits.
ScriptedDriverConfig DefaultScript(const Scenario& scenario);

/// The driver name of the closed loop: the planner of the replay run drives the robot
/// (samples/closed_loop.hpp). It is no Driver: its commands come from the bag being written.
inline constexpr const char* kPlannerDriver = "pccbf";

/// The names a field run accepts: "scripted" (MakeDriver) and kPlannerDriver.
std::vector<std::string> DriverNames();

/// The driver called `name` for `scenario`.
/// @throws pccbf::Error (kConfig) for an unknown name, listing the known ones, and for
///   kPlannerDriver, which is not a Driver.
std::unique_ptr<Driver> MakeDriver(const std::string& name, const Scenario& scenario);

}  // namespace pccbf::samples
