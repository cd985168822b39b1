#include "replay/decode_ground_truth.hpp"

#include <nav_msgs/Odometry.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/error.hpp"
#include "replay/bag_reader.hpp"
#include "replay/decode_camera_info.hpp"
#include "replay/internal/ros_decode.hpp"
#include "replay/internal/ros_geometry.hpp"
#include "replay/tf_tree.hpp"

namespace pccbf::replay {
namespace {

constexpr char kPedestriansTopic[] = "/sim/pedestrians";
constexpr char kObjectsTopic[] = "/sim/objects";
constexpr char kCollisionsTopic[] = "/sim/collisions";
constexpr char kPedestrianType[] = "pedestrian";
constexpr char kTfStaticTopic[] = "/tf_static";
constexpr char kBaseFrame[] = "base_link";
constexpr char kDepthInfoSuffix[] = "depth/camera_info";

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double WrapAngle(double angle_rad) { return std::atan2(std::sin(angle_rad), std::cos(angle_rad)); }

std::string MarkerName(const visualization_msgs::Marker& marker) {
  return "marker ns '" + marker.ns + "' id " + std::to_string(marker.id);
}

}  // namespace

double GroundTruthSolidShape::DistanceTo(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_S = X_WS.inverse() * p_W;
  const Eigen::Vector3d half = 0.5 * size_m;
  if (kind == SolidKind::kBox) {
    return (p_S.cwiseAbs() - half).cwiseMax(0.0).norm();
  }
  const double radial = std::max(0.0, p_S.head<2>().norm() - half.x());
  const double axial = std::max(0.0, std::abs(p_S.z()) - half.z());
  return std::hypot(radial, axial);
}

DecodeResult<PedestrianTruthSample> DecodePedestrianTruth(const RawMessage& message) {
  auto ros = internal::DeserializeRos<nav_msgs::Odometry>(message);
  if (!ros.ok()) return DecodeResult<PedestrianTruthSample>::FailureOf(ros);
  const nav_msgs::Odometry& odometry = ros.value();
  auto fail = [&](const std::string& what) {
    return internal::FailAt<PedestrianTruthSample>(message, DecodeFailure::kInvalid, what);
  };
  if (odometry.child_frame_id.empty()) return fail("child_frame_id (the pedestrian's name) is empty");
  Eigen::Isometry3d X_WP;
  const std::string error = internal::ToIsometry(odometry.pose.pose.position, odometry.pose.pose.orientation, &X_WP);
  if (!error.empty()) return fail(error);
  const auto& linear = odometry.twist.twist.linear;
  const Eigen::Vector3d v_P(linear.x, linear.y, linear.z);
  if (!v_P.allFinite()) return fail("twist is not finite");
  PedestrianTruthSample sample;
  sample.name = odometry.child_frame_id;
  sample.stamp_ns = internal::ToTimeNs(odometry.header.stamp);
  sample.position_m = X_WP.translation();
  sample.yaw_rad = internal::YawOf(X_WP);
  sample.velocity_W_mps = (X_WP.linear() * v_P).head<2>();
  return DecodeResult<PedestrianTruthSample>::Success(sample);
}

namespace {

// Decodes a MarkerArray into one T per ADD marker with `convert`, which fills a T from a
// marker and returns the failure text, or empty; the first failure fails the message.
template <typename T, typename Convert>
DecodeResult<std::vector<T>> DecodeAddMarkers(const RawMessage& message, const Convert& convert) {
  auto ros = internal::DeserializeRos<visualization_msgs::MarkerArray>(message);
  if (!ros.ok()) return DecodeResult<std::vector<T>>::FailureOf(ros);
  std::vector<T> values;
  for (const visualization_msgs::Marker& marker : ros.value().markers) {
    if (marker.action != visualization_msgs::Marker::ADD) continue;
    T value;
    const std::string error = convert(marker, &value);
    if (!error.empty()) {
      return internal::FailAt<std::vector<T>>(message, DecodeFailure::kInvalid, MarkerName(marker) + ": " + error);
    }
    values.push_back(std::move(value));
  }
  return DecodeResult<std::vector<T>>::Success(std::move(values));
}

std::string ToSolid(const visualization_msgs::Marker& marker, GroundTruthSolidShape* solid) {
  if (marker.type == visualization_msgs::Marker::CUBE) {
    solid->kind = SolidKind::kBox;
  } else if (marker.type == visualization_msgs::Marker::CYLINDER) {
    solid->kind = SolidKind::kCylinder;
  } else {
    return "type " + std::to_string(marker.type) + ", expected CUBE (1) or CYLINDER (3)";
  }
  solid->size_m = Eigen::Vector3d(marker.scale.x, marker.scale.y, marker.scale.z);
  if (!solid->size_m.allFinite() || solid->size_m.minCoeff() <= 0.0) return "scale must be finite and positive";
  const std::string error = internal::ToIsometry(marker.pose.position, marker.pose.orientation, &solid->X_WS);
  if (!error.empty()) return error;
  solid->type = marker.ns;
  solid->name = marker.text;
  solid->id = marker.id;
  return "";
}

std::string ToCollision(const visualization_msgs::Marker& marker, CollisionTruth* collision) {
  collision->stamp_ns = internal::ToTimeNs(marker.header.stamp);
  collision->position_m = Eigen::Vector3d(marker.pose.position.x, marker.pose.position.y, marker.pose.position.z);
  if (!collision->position_m.allFinite()) return "position is not finite";
  collision->what = marker.text;
  return "";
}

}  // namespace

DecodeResult<std::vector<GroundTruthSolidShape>> DecodeObjectMarkers(const RawMessage& message) {
  return DecodeAddMarkers<GroundTruthSolidShape>(message, ToSolid);
}

DecodeResult<std::vector<CollisionTruth>> DecodeCollisions(const RawMessage& message) {
  return DecodeAddMarkers<CollisionTruth>(message, ToCollision);
}

void GroundTruth::AddPedestrian(const PedestrianTruthSample& sample) {
  std::vector<PedestrianTruthSample>& samples = pedestrians_[sample.name];
  const auto later = std::upper_bound(samples.begin(), samples.end(), sample.stamp_ns,
                                      [](TimeNs t, const PedestrianTruthSample& s) { return t < s.stamp_ns; });
  samples.insert(later, sample);
}

void GroundTruth::AddObjects(const std::vector<GroundTruthSolidShape>& solids) {
  for (const GroundTruthSolidShape& solid : solids) {
    if (solid.type == kPedestrianType) {
      body_sizes_[solid.name] = solid.size_m;
    } else if (!have_static_) {
      static_solids_.push_back(solid);
    }
  }
  have_static_ = true;
}

std::vector<PedestrianTruthSample> GroundTruth::PedestriansAt(TimeNs t_ns) const {
  std::vector<PedestrianTruthSample> states;
  for (const auto& [name, samples] : pedestrians_) {
    if (samples.empty() || t_ns < samples.front().stamp_ns || t_ns > samples.back().stamp_ns) continue;
    const auto after = std::lower_bound(samples.begin(), samples.end(), t_ns,
                                        [](const PedestrianTruthSample& s, TimeNs t) { return s.stamp_ns < t; });
    if (after->stamp_ns == t_ns || after == samples.begin()) {
      states.push_back(*after);
      continue;
    }
    const PedestrianTruthSample& a = *(after - 1);
    const PedestrianTruthSample& b = *after;
    const double w = static_cast<double>(t_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    PedestrianTruthSample state = a;
    state.stamp_ns = t_ns;
    state.position_m = a.position_m + w * (b.position_m - a.position_m);
    state.velocity_W_mps = a.velocity_W_mps + w * (b.velocity_W_mps - a.velocity_W_mps);
    state.yaw_rad = WrapAngle(a.yaw_rad + w * WrapAngle(b.yaw_rad - a.yaw_rad));
    states.push_back(state);
  }
  return states;
}

const std::vector<PedestrianTruthSample>& GroundTruth::SamplesOf(const std::string& name) const {
  static const std::vector<PedestrianTruthSample> kNone;
  const auto found = pedestrians_.find(name);
  return found == pedestrians_.end() ? kNone : found->second;
}

std::vector<std::string> GroundTruth::pedestrian_names() const {
  std::vector<std::string> names;
  for (const auto& entry : pedestrians_) names.push_back(entry.first);
  return names;
}

Eigen::Vector3d GroundTruth::BodySizeOf(const std::string& name) const {
  const auto found = body_sizes_.find(name);
  return found == body_sizes_.end() ? Eigen::Vector3d::Zero() : found->second;
}

bool HasGroundTruth(const std::vector<BagTopicType>& topics) {
  return std::any_of(topics.begin(), topics.end(), [](const BagTopicType& topic) {
    return topic.name == kPedestriansTopic || topic.name == kObjectsTopic;
  });
}

GroundTruth LoadGroundTruth(const std::string& bag_path) {
  const BagReader reader(bag_path);
  std::string depth_info_topic;
  for (const BagTopicType& topic : reader.topics()) {
    if (depth_info_topic.empty() && EndsWith(topic.name, kDepthInfoSuffix)) depth_info_topic = topic.name;
  }
  PCCBF_THROW_UNLESS(HasGroundTruth(reader.topics()), kInput,
                     bag_path +
                         " has no /sim/ ground truth (/sim/pedestrians, /sim/objects); it "
                         "was not written by `pccbf sample`");
  GroundTruth truth;
  const std::unique_ptr<MessageSource> source =
      reader.Messages({kPedestriansTopic, kObjectsTopic, kCollisionsTopic, kTfStaticTopic, depth_info_topic});
  RawMessage message;
  TfTree tf;
  std::optional<CameraInfoSample> depth_info;
  // Adds a decoded value, or counts the failure by topic and reason.
  auto take = [&truth, &message](const auto& result, const auto& add) {
    if (result.ok()) {
      add(result.value());
    } else {
      truth.CountSkipped(message.topic + ": " + DecodeFailureName(result.failure()));
    }
  };
  while (source->Next(&message)) {
    if (message.topic == kTfStaticTopic) {
      take(tf.AddMessage(message, true), [](int) {});
    } else if (message.topic == depth_info_topic) {
      if (!depth_info) take(DecodeCameraInfo(message), [&](const CameraInfoSample& info) { depth_info = info; });
    } else if (message.topic == kPedestriansTopic) {
      take(DecodePedestrianTruth(message), [&](const PedestrianTruthSample& s) { truth.AddPedestrian(s); });
    } else if (message.topic == kObjectsTopic) {
      take(DecodeObjectMarkers(message), [&](const std::vector<GroundTruthSolidShape>& s) { truth.AddObjects(s); });
    } else {
      take(DecodeCollisions(message), [&](const std::vector<CollisionTruth>& collisions) {
        for (const CollisionTruth& c : collisions) truth.AddCollision(c);
      });
    }
  }
  if (depth_info) {
    const DecodeResult<Eigen::Isometry3d> X_BC = tf.Lookup(kBaseFrame, depth_info->frame_id, depth_info->stamp_ns);
    if (X_BC.ok()) {
      CameraModel camera;
      camera.intrinsics = depth_info->intrinsics;
      camera.X_BC = X_BC.value();
      camera.frame_id = depth_info->frame_id;
      camera.extrinsic_from_tf = true;
      truth.SetCamera(camera);
    }
  }
  return truth;
}

}  // namespace pccbf::replay
