#include "samples/driver.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace pccbf::samples {
namespace {

double WrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

double Clamp(double value, double limit) { return std::clamp(value, -limit, limit); }

void CheckPositive(double value, const char* field) {
  PCCBF_THROW_UNLESS(value > 0.0 && std::isfinite(value), kConfig,
                     std::string("scripted driver: ") + field + " must be > 0, got " +
                         std::to_string(value));
}

}  // namespace

RobotLimits LimitsOf(RobotProfile profile) {
  return profile == RobotProfile::kJackal ? RobotLimits{1.2, 1.2} : RobotLimits{0.3, 1.2};
}

Pose2D IntegrateUnicycle(const Pose2D& pose, const VelocityCommand& command, double dt_s) {
  const double v = command.linear_mps;
  const double w = command.angular_radps;
  Pose2D next = pose;
  if (std::abs(w) < 1e-9) {
    next.x_m += v * std::cos(pose.yaw_rad) * dt_s;
    next.y_m += v * std::sin(pose.yaw_rad) * dt_s;
  } else {
    const double yaw_end = pose.yaw_rad + w * dt_s;
    next.x_m += v / w * (std::sin(yaw_end) - std::sin(pose.yaw_rad));
    next.y_m -= v / w * (std::cos(yaw_end) - std::cos(pose.yaw_rad));
    next.yaw_rad = yaw_end;
  }
  next.yaw_rad = WrapAngle(next.yaw_rad);
  return next;
}

VelocityCommand Driver::Command(double t_s, const Pose2D& pose) {
  VelocityCommand command = DoCommand(t_s, pose);
  command.stamp_ns = static_cast<TimeNs>(std::llround(t_s * 1e9));
  return command;
}

void ScriptedDriverConfig::Validate() const {
  PCCBF_THROW_UNLESS(!waypoints.empty(), kConfig, "scripted driver: waypoints must not be empty");
  for (const Waypoint& waypoint : waypoints) CheckPositive(waypoint.speed_mps, "waypoint speed_mps");
  CheckPositive(limits.max_linear_mps, "max_linear_mps");
  CheckPositive(limits.max_angular_radps, "max_angular_radps");
  CheckPositive(heading_gain_per_s, "heading_gain_per_s");
  CheckPositive(arrive_tolerance_m, "arrive_tolerance_m");
  PCCBF_THROW_UNLESS(pass_radius_m >= arrive_tolerance_m, kConfig,
                     "scripted driver: pass_radius_m must be >= arrive_tolerance_m, got " +
                         std::to_string(pass_radius_m));
  PCCBF_THROW_UNLESS(turn_in_place_rad > 0.0 && turn_in_place_rad <= M_PI, kConfig,
                     "scripted driver: turn_in_place_rad must be in (0, pi], got " +
                         std::to_string(turn_in_place_rad));
  PCCBF_THROW_UNLESS(slow_down_m >= 0.0, kConfig,
                     "scripted driver: slow_down_m must be >= 0, got " + std::to_string(slow_down_m));
}

ScriptedDriver::ScriptedDriver(ScriptedDriverConfig config) : config_(std::move(config)) {
  config_.Validate();
}

VelocityCommand ScriptedDriver::DoCommand(double /*t_s*/, const Pose2D& pose) {
  const Eigen::Vector2d position(pose.x_m, pose.y_m);
  while (next_ < config_.waypoints.size()) {
    const bool is_last = next_ + 1 == config_.waypoints.size();
    const double radius_m = is_last ? config_.arrive_tolerance_m : config_.pass_radius_m;
    if ((config_.waypoints[next_].position_m - position).norm() > radius_m) break;
    ++next_;
  }
  VelocityCommand command;
  if (next_ == config_.waypoints.size()) return command;
  const Waypoint& target = config_.waypoints[next_];
  const Eigen::Vector2d to_target = target.position_m - position;
  const double error = WrapAngle(std::atan2(to_target.y(), to_target.x()) - pose.yaw_rad);
  command.angular_radps =
      Clamp(config_.heading_gain_per_s * error, config_.limits.max_angular_radps);
  if (std::abs(error) > config_.turn_in_place_rad) return command;
  double speed = std::min(target.speed_mps, config_.limits.max_linear_mps) * std::cos(error);
  const bool is_last = next_ + 1 == config_.waypoints.size();
  if (is_last && config_.slow_down_m > 0.0) {
    // Never slower than what reaches the tolerance circle in reasonable time.
    const double ramp = std::max(to_target.norm() / config_.slow_down_m, 0.2);
    speed *= std::min(ramp, 1.0);
  }
  command.linear_mps = Clamp(speed, config_.limits.max_linear_mps);
  return command;
}

ScriptedDriverConfig DefaultScript(const Scenario& scenario) {
  ScriptedDriverConfig config;
  config.limits = LimitsOf(scenario.robot.profile);
  for (const Eigen::Vector3d& point : scenario.robot.route) {
    config.waypoints.push_back(Waypoint{point.head<2>(), std::min(point.z(), config.limits.max_linear_mps)});
  }
  config.waypoints.push_back(Waypoint{scenario.robot.goal_m, config.limits.max_linear_mps});
  return config;
}

std::vector<std::string> DriverNames() { return {"scripted", std::string(kPlannerDriver)}; }

std::unique_ptr<Driver> MakeDriver(const std::string& name, const Scenario& scenario) {
  if (name == "scripted") return std::make_unique<ScriptedDriver>(DefaultScript(scenario));
  PCCBF_THROW_UNLESS(name != kPlannerDriver, kConfig,
                     "driver 'pccbf' is the closed loop of samples/closed_loop.hpp, not a Driver");
  ThrowConfigError("driver '" + name + "' is unknown (expected one of: scripted, pccbf)");
}

}  // namespace pccbf::samples
