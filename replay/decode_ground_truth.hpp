#pragma once

/// @file
/// The ground truth a synthetic bag carries under `/sim/` (samples/bag_writer.hpp), decoded
/// into plain types, and a small loader that answers "where was each pedestrian at time t"
/// and "what are the static obstacles".
///
/// - `/sim/pedestrians`, `nav_msgs/Odometry`, one per pedestrian per colour frame:
///   child_frame_id = the pedestrian's name, pose = body centre and heading in W, twist in the
///   pedestrian's frame (linear.x = walking speed). Decoded into PedestrianTruthSample with the
///   velocity rotated into W.
/// - `/sim/objects`, `visualization_msgs/MarkerArray`: every obstacle part and pedestrian body
///   as a CUBE or CYLINDER marker (ns = type, text = name, scale = size in metres).
/// - `/sim/collisions`, `visualization_msgs/MarkerArray`: a SPHERE per collision start, text =
///   what was hit.
///
/// Decoders never throw on bad content (replay/decode_result.hpp); the loader skips and counts.
///
/// Usage:
/// @code
///   GroundTruth truth = LoadGroundTruth("crossing.bag");
///   for (const PedestrianTruthSample& p : truth.PedestriansAt(t_ns)) Use(p.position_m);
///   for (const GroundTruthSolidShape& s : truth.static_solids()) Use(s.X_WS, s.size_m);
/// @endcode

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::replay {

/// One pedestrian's true state at one stamp.
struct PedestrianTruthSample {
  std::string name;                                          ///< child_frame_id.
  TimeNs stamp_ns = 0;                                       ///< Header stamp.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();      ///< Body centre in W.
  double yaw_rad = 0.0;                                      ///< Heading in W, (-pi, pi].
  Eigen::Vector2d velocity_W_mps = Eigen::Vector2d::Zero();  ///< Planar velocity in W.
};

/// The shape of a ground-truth marker.
enum class SolidKind { kBox, kCylinder };

/// One solid of /sim/objects: an obstacle part or a pedestrian body.
struct GroundTruthSolidShape {
  SolidKind kind = SolidKind::kBox;
  std::string type;                                        ///< Marker ns: "box", "table", "pedestrian", ...
  std::string name;                                        ///< Marker text: "<type> <index>" or the pedestrian's name.
  int id = 0;                                              ///< Marker id.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< Centre of the solid in W.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();        ///< Edge lengths (cylinder: 2r, 2r, h), > 0.

  /// Distance from p_W to the solid, m; 0 inside or on it.
  double DistanceTo(const Eigen::Vector3d& p_W) const;
};

/// One collision the simulator recorded.
struct CollisionTruth {
  TimeNs stamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Robot position in W.
  std::string what;                                      ///< "cylinder 1", "pedestrian actor2".
};

/// Decodes one `/sim/pedestrians` Odometry. Fails on a wrong type, an empty child_frame_id,
/// a non-finite pose or twist, or a quaternion far from unit norm.
DecodeResult<PedestrianTruthSample> DecodePedestrianTruth(const RawMessage& message);

/// Decodes one `/sim/objects` MarkerArray. DELETE markers are left out; a marker that is not
/// a CUBE or CYLINDER, or has a non-positive or non-finite scale or a bad pose, fails the
/// message (kInvalid) naming its ns and id.
DecodeResult<std::vector<GroundTruthSolidShape>> DecodeObjectMarkers(const RawMessage& message);

/// Decodes one `/sim/collisions` MarkerArray: one CollisionTruth per ADD marker.
DecodeResult<std::vector<CollisionTruth>> DecodeCollisions(const RawMessage& message);

/// The whole ground truth of a bag. Copyable.
class GroundTruth {
 public:
  /// Adds one decoded sample; samples of one pedestrian may come in any order.
  void AddPedestrian(const PedestrianTruthSample& sample);
  /// Takes the static solids (every solid whose type is not "pedestrian") from the first
  /// snapshot given, and each pedestrian's body size from every snapshot.
  void AddObjects(const std::vector<GroundTruthSolidShape>& solids);
  void AddCollision(const CollisionTruth& collision) { collisions_.push_back(collision); }

  /// Each pedestrian's state at t, linearly interpolated between its two samples around t
  /// (heading by the shorter arc); a pedestrian whose samples do not span t is left out.
  /// Sorted by name.
  std::vector<PedestrianTruthSample> PedestriansAt(TimeNs t_ns) const;
  /// Every sample of a pedestrian in stamp order (empty for an unknown name).
  const std::vector<PedestrianTruthSample>& SamplesOf(const std::string& name) const;
  /// Pedestrian names, sorted.
  std::vector<std::string> pedestrian_names() const;
  /// The body edge lengths of a pedestrian from /sim/objects (x, y across and along, z the
  /// height); zero when no marker named it.
  Eigen::Vector3d BodySizeOf(const std::string& name) const;
  /// The static obstacle parts, in marker order.
  const std::vector<GroundTruthSolidShape>& static_solids() const { return static_solids_; }
  const std::vector<CollisionTruth>& collisions() const { return collisions_; }
  /// The bag's true depth camera: intrinsics from the first `.../depth/camera_info`, X_BC from
  /// `/tf_static` (base_link to its frame); empty when the bag lacks either. The bench judges
  /// visibility with it, whatever camera model a profile makes the pipeline use.
  const std::optional<CameraModel>& camera() const { return camera_; }
  void SetCamera(const CameraModel& camera) { camera_ = camera; }
  /// Messages that failed to decode, by topic and reason: "/sim/objects: invalid".
  const std::map<std::string, int>& skipped() const { return skipped_; }
  void CountSkipped(const std::string& key) { ++skipped_[key]; }

 private:
  std::map<std::string, std::vector<PedestrianTruthSample>> pedestrians_;  // By stamp.
  std::map<std::string, Eigen::Vector3d> body_sizes_;
  std::vector<GroundTruthSolidShape> static_solids_;
  bool have_static_ = false;
  std::vector<CollisionTruth> collisions_;
  std::map<std::string, int> skipped_;
  std::optional<CameraModel> camera_;
};

/// True when `topics` (a bag's) hold `/sim/pedestrians` or `/sim/objects`: LoadGroundTruth
/// can read the bag.
bool HasGroundTruth(const std::vector<BagTopicType>& topics);

/// Reads `/sim/pedestrians`, `/sim/objects` and `/sim/collisions` of a bag, and its true
/// depth camera (GroundTruth::camera()).
/// @throws pccbf::Error (kInput) naming the bag when it cannot be opened or holds neither
///   `/sim/pedestrians` nor `/sim/objects` ("... has no /sim/ ground truth; it was not written
///   by `pccbf sample`").
GroundTruth LoadGroundTruth(const std::string& bag_path);

}  // namespace pccbf::replay
