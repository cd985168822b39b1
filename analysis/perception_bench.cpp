#include "analysis/perception_bench.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "analysis/replay_run.hpp"
#include "common/error.hpp"
#include "pipeline/perception/occupancy_map.hpp"
#include "pipeline/perception/voxel_raycast.hpp"

namespace pccbf::analysis {
namespace {

using pipeline::OccupancyMap;
using pipeline::VoxelState;
using replay::GroundTruth;
using replay::GroundTruthSolidShape;
using replay::PedestrianTruthSample;
using replay::SolidKind;

constexpr double kPi = 3.14159265358979323846;

// A voxel's key in the map's grid, wherever the map's window is: 21 bits per axis.
std::int64_t KeyOf(const Eigen::Vector3i& v) {
  constexpr std::int64_t kBias = std::int64_t{1} << 20, kMask = (std::int64_t{1} << 21) - 1;
  return (((v.z() + kBias) & kMask) << 42) | (((v.y() + kBias) & kMask) << 21) | ((v.x() + kBias) & kMask);
}

// A point of W in the depth image: its pixel and its depth along the optical axis.
struct Projection {
  int u = 0;
  int v = 0;
  double z_m = 0.0;
};

std::optional<Projection> Project(const Eigen::Isometry3d& X_CW, const CameraIntrinsics& k,
                                  const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = X_CW * p_W;
  if (p_C.z() <= 1e-6) return std::nullopt;
  const int u = static_cast<int>(std::floor(k.fx_px * p_C.x() / p_C.z() + k.cx_px));
  const int v = static_cast<int>(std::floor(k.fy_px * p_C.y() / p_C.z() + k.cy_px));
  if (u < 0 || v < 0 || u >= k.width_px || v >= k.height_px) return std::nullopt;
  return Projection{u, v, p_C.z()};
}

// True when the recorded depth at the point's pixel is within `tolerance_m` of its depth.
bool DepthAgrees(const DepthFrame& depth, const Projection& projection, double tolerance_m) {
  if (projection.u >= depth.width_px || projection.v >= depth.height_px) return false;
  const float recorded = depth.at(projection.u, projection.v);
  return std::isfinite(recorded) && std::abs(recorded - projection.z_m) <= tolerance_m;
}

// A sampled point of a solid's surface with its outward normal, in W.
struct SurfacePoint {
  Eigen::Vector3d p_W;
  Eigen::Vector3d n_W;
  const GroundTruthSolidShape* solid;  // Points into the ground truth.
};

// Evenly spaced values covering [-half, half] at most `step` apart, ends included.
std::vector<double> Grid(double half, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * half / step)));
  std::vector<double> values;
  for (int i = 0; i <= n; ++i) values.push_back(-half + 2.0 * half * i / n);
  return values;
}

void SampleSurface(const GroundTruthSolidShape& solid, double step, std::vector<SurfacePoint>* out) {
  const Eigen::Vector3d half = 0.5 * solid.size_m;
  auto add = [&](const Eigen::Vector3d& p_S, const Eigen::Vector3d& n_S) {
    out->push_back({solid.X_WS * p_S, solid.X_WS.linear() * n_S, &solid});
  };
  if (solid.kind == SolidKind::kBox) {
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3;
      const int b = (axis + 2) % 3;
      for (double sign : {-1.0, 1.0}) {
        for (double s : Grid(half[a], step)) {
          for (double t : Grid(half[b], step)) {
            Eigen::Vector3d p = Eigen::Vector3d::Zero();
            p[axis] = sign * half[axis];
            p[a] = s;
            p[b] = t;
            add(p, sign * Eigen::Vector3d::Unit(axis));
          }
        }
      }
    }
    return;
  }
  const double radius = half.x();
  const int num_around = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * radius / step)));
  for (int i = 0; i < num_around; ++i) {
    const double angle = 2.0 * kPi * i / num_around;
    const Eigen::Vector3d n(std::cos(angle), std::sin(angle), 0.0);
    for (double z : Grid(half.z(), step)) add(radius * n + Eigen::Vector3d(0, 0, z), n);
  }
  for (double sign : {-1.0, 1.0}) {
    for (double x : Grid(radius, step)) {
      for (double y : Grid(radius, step)) {
        if (std::hypot(x, y) <= radius) add({x, y, sign * half.z()}, {0, 0, sign});
      }
    }
  }
}

// The static solids' surface voxels, for recall.
struct SurfaceVoxel {
  Eigen::Vector3i voxel;                     // Holds the surface points (just inside the solid).
  std::vector<Eigen::Vector3i> outside;      // Half a voxel outward along each point's normal.
  std::vector<Eigen::Vector3d> points_W;
  std::vector<Eigen::Vector3d> normals_W;    // Outward, one per point.
  std::string type;                          // "<type> box|cylinder" of the first solid sampled into it.
  bool seen = false;
  int ticks_seen = 0;                        // Ticks at which at least one of its points was seen.
  bool seen_away_from_people = false;        // Seen at least once farther than beside_person_m from every pedestrian.
  double nearest_view_m = 0.0;               // Once seen: the nearest distance it was seen from.
  double best_view_cos = 0.0;                // Once seen: cos of the smallest viewing angle.
};

std::vector<SurfaceVoxel> SurfaceVoxelsOf(const GroundTruth& truth, const OccupancyMap& map) {
  const double resolution = map.resolution_m();
  const double z_min = map.config().ground_height_m;
  const double z_max = z_min + map.config().size_z_m;
  std::vector<SurfacePoint> points;
  for (const GroundTruthSolidShape& solid : truth.static_solids()) SampleSurface(solid, 0.5 * resolution, &points);
  std::map<std::int64_t, SurfaceVoxel> voxels;
  for (const SurfacePoint& point : points) {
    if (point.p_W.z() < z_min || point.p_W.z() > z_max) continue;
    const Eigen::Vector3i inside = map.VoxelOf(point.p_W - 1e-3 * point.n_W);
    SurfaceVoxel& voxel = voxels[KeyOf(inside)];
    if (voxel.points_W.empty()) {
      voxel.type = point.solid->type + (point.solid->kind == SolidKind::kBox ? " box" : " cylinder");
    }
    voxel.voxel = inside;
    voxel.outside.push_back(map.VoxelOf(point.p_W + 0.5 * resolution * point.n_W));
    voxel.points_W.push_back(point.p_W);
    voxel.normals_W.push_back(point.n_W);
  }
  std::vector<SurfaceVoxel> out;
  for (auto& entry : voxels) out.push_back(std::move(entry.second));
  return out;
}

// A pedestrian's body as the bench scores it, around his true centre from the floor to his
// head, reaching half his width-depth diagonal out: a square for the sweep, a circle for the
// beside-a-person test.
struct UprightBody {
  Eigen::Vector2d centre_m;
  double radius_m;
  double top_m;
};

UprightBody BodyOf(const PedestrianTruthSample& sample, const Eigen::Vector3d& size) {
  return {sample.position_m.head<2>(), 0.5 * std::hypot(size.x(), size.y()),
          std::max(size.z(), 2.0 * sample.position_m.z())};
}

// The voxels of every pedestrian's swept body: `centres` holds those whose centre lies in a
// body box; `near` those within `margin_m` of one.
struct PedestrianSweep {
  std::unordered_set<std::int64_t> centres;
  std::unordered_set<std::int64_t> near;
};

PedestrianSweep SweepOf(const GroundTruth& truth, const OccupancyMap& map, double margin_m) {
  PedestrianSweep sweep;
  for (const std::string& name : truth.pedestrian_names()) {
    const Eigen::Vector3d size = truth.BodySizeOf(name);
    for (const PedestrianTruthSample& sample : truth.SamplesOf(name)) {
      const UprightBody upright = BodyOf(sample, size);
      const Eigen::Vector2d& c = upright.centre_m;
      const Eigen::Vector3d lo(c.x() - upright.radius_m, c.y() - upright.radius_m, 0.0);
      const Eigen::Vector3d hi(c.x() + upright.radius_m, c.y() + upright.radius_m, upright.top_m);
      const pipeline::Box3 body = pipeline::BoxFromCorners(lo, hi);
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(margin_m);
      const Eigen::Vector3i v_lo = map.VoxelOf(lo - margin);
      const Eigen::Vector3i v_hi = map.VoxelOf(hi + margin);
      for (int z = v_lo.z(); z <= v_hi.z(); ++z) {
        for (int y = v_lo.y(); y <= v_hi.y(); ++y) {
          for (int x = v_lo.x(); x <= v_hi.x(); ++x) {
            const Eigen::Vector3i v(x, y, z);
            sweep.near.insert(KeyOf(v));
            if (body.Contains(map.CentreOf(v))) sweep.centres.insert(KeyOf(v));
          }
        }
      }
    }
  }
  return sweep;
}

// Everything the hook gathers over the run.
class BenchRecorder {
 public:
  BenchRecorder(const GroundTruth& truth, const PerceptionBenchOptions& options)
      : truth_(truth), options_(options) {}

  void OnTick(const PerceptionTick& tick) {
    const OccupancyMap& map = tick.stage.map();
    if (!surface_ready_) {
      surface_ = SurfaceVoxelsOf(truth_, map);
      sweep_ = SweepOf(truth_, map, options_.false_occupied_margin_m);
      grid_origin_m_ = map.origin_m();
      resolution_m_ = map.resolution_m();
      surface_ready_ = true;
    }
    width_px_ = tick.depth.width_px;
    height_px_ = tick.depth.height_px;
    map_costs_.push_back(tick.map_cost_s);
    // YOLO inference is reported apart from the stages it feeds.
    const pipeline::DetectionSummary& parts = tick.stage.last_detection();
    detection_costs_.push_back(parts.detection_cost_s);
    tracking_costs_.push_back(parts.tracking_cost_s);
    classification_costs_.push_back(parts.classification_cost_s);
    person_detector_costs_.push_back(parts.person_detector_cost_s);
    total_costs_.push_back(tick.map_cost_s + tick.detect_cost_s - parts.person_detector_cost_s);
    // Visibility is judged with the bag's true camera where it has one, so that every profile
    // is measured against the same views.
    const CameraModel& camera = truth_.camera() ? *truth_.camera() : tick.camera;
    const Eigen::Isometry3d X_CW = (tick.pose.X_WB * camera.X_BC).inverse();
    const CameraIntrinsics& k = camera.intrinsics;
    const std::vector<PedestrianTruthSample> people = truth_.PedestriansAt(tick.depth.stamp_ns);
    MatchPedestrians(tick, people, X_CW, k);
    const Eigen::Vector3d p_WC = X_CW.inverse().translation();
    std::vector<UprightBody> bodies;
    for (const PedestrianTruthSample& person : people) bodies.push_back(BodyOf(person, truth_.BodySizeOf(person.name)));
    const double reach_m = options_.beside_person_m;
    const auto beside_person = [&](const Eigen::Vector3d& p_W) {
      return std::any_of(bodies.begin(), bodies.end(), [&](const UprightBody& body) {
        return (p_W.head<2>() - body.centre_m).norm() <= body.radius_m + reach_m && p_W.z() <= body.top_m + reach_m;
      });
    };
    for (SurfaceVoxel& voxel : surface_) {
      bool seen_now = false;
      for (std::size_t i = 0; i < voxel.points_W.size(); ++i) {
        const Eigen::Vector3d to_camera = p_WC - voxel.points_W[i];
        const double distance_m = to_camera.norm();
        const double view_cos = voxel.normals_W[i].dot(to_camera) / distance_m;
        if (distance_m > options_.surface_view_range_m || !(view_cos > 0.0)) continue;
        const auto projection = Project(X_CW, k, voxel.points_W[i]);
        if (!projection || !DepthAgrees(tick.depth, *projection, options_.surface_depth_tolerance_m)) continue;
        voxel.nearest_view_m = voxel.seen ? std::min(voxel.nearest_view_m, distance_m) : distance_m;
        voxel.best_view_cos = voxel.seen ? std::max(voxel.best_view_cos, view_cos) : view_cos;
        voxel.seen = true;
        seen_now = true;
        voxel.seen_away_from_people = voxel.seen_away_from_people || !beside_person(voxel.points_W[i]);
      }
      voxel.ticks_seen += seen_now ? 1 : 0;
    }
    RecordMap(map);
  }

  PerceptionBenchResult Finish(TimeNs window_begin_ns) const {
    PerceptionBenchResult result;
    MeasureMap(&result);
    result.num_pedestrians = static_cast<int>(truth_.pedestrian_names().size());
    result.alive_pedestrian_frames = alive_frames_;
    result.visible_pedestrian_frames = visible_frames_;
    result.matched_pedestrian_frames = static_cast<int>(position_errors_.size());
    result.position_error_m = Summarize(position_errors_);
    result.velocity_error_mps = Summarize(velocity_errors_);
    std::vector<double> delays;
    for (const std::string& name : truth_.pedestrian_names()) {
      PedestrianDelay delay;
      delay.name = name;
      const auto visible = first_visible_.find(name);
      const auto tracked = first_tracked_.find(name);
      auto since_begin = [window_begin_ns](TimeNs t) { return 1e-9 * static_cast<double>(t - window_begin_ns); };
      if (visible != first_visible_.end()) {
        delay.visible = true;
        delay.first_visible_s = since_begin(visible->second);
      }
      if (tracked != first_tracked_.end()) {
        delay.tracked = true;
        delay.first_tracked_s = since_begin(tracked->second);
      }
      if (delay.visible && delay.tracked) {
        delay.delay_s = std::max(0.0, delay.first_tracked_s - delay.first_visible_s);
        delays.push_back(delay.delay_s);
      }
      result.delays.push_back(delay);
    }
    result.detection_delay_s = Summarize(delays);
    result.num_dynamic_tracks = static_cast<int>(tracks_.size());
    for (const auto& [id, record] : tracks_) {
      if (matched_ids_.count(id) > 0) continue;
      ++result.num_false_dynamic_tracks;
      FalseTrack track;
      track.track_id = id;
      track.first_s = 1e-9 * static_cast<double>(record.first_ns - window_begin_ns);
      track.last_s = 1e-9 * static_cast<double>(record.last_ns - window_begin_ns);
      track.first_position_m = record.first_position_m;
      track.is_human = record.is_human;
      for (const GroundTruthSolidShape& solid : truth_.static_solids()) {
        const double d = solid.DistanceTo(record.first_centre_m);
        if (track.nearest_solid.empty() || d < track.nearest_solid_m) {
          track.nearest_solid = solid.name;
          track.nearest_solid_m = d;
        }
      }
      result.false_tracks.push_back(std::move(track));
    }
    result.map_cost_s = Summarize(map_costs_);
    result.detection_cost_s = Summarize(detection_costs_);
    result.tracking_cost_s = Summarize(tracking_costs_);
    result.classification_cost_s = Summarize(classification_costs_);
    result.total_cost_s = Summarize(total_costs_);
    result.person_detector_cost_s = Summarize(person_detector_costs_);
    result.frame_width_px = width_px_;
    result.frame_height_px = height_px_;
    return result;
  }

 private:
  void MatchPedestrians(const PerceptionTick& tick, const std::vector<PedestrianTruthSample>& people,
                        const Eigen::Isometry3d& X_CW, const CameraIntrinsics& k) {
    const std::vector<pipeline::DynamicObstacle>& obstacles = tick.output.dynamic_obstacles;
    for (const pipeline::DynamicObstacle& obstacle : obstacles) {
      TrackRecord& record = tracks_[obstacle.track_id];
      if (record.last_ns == 0) {
        record.first_ns = tick.time_ns;
        record.first_position_m = obstacle.position_m;
        record.first_centre_m = obstacle.box.center_m;
      }
      record.last_ns = tick.time_ns;
      record.is_human = record.is_human || obstacle.is_human;
    }
    struct Pair {
      double distance_m;
      std::size_t person;
      std::size_t obstacle;
    };
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < people.size(); ++i) {
      ++alive_frames_;
      const auto projection = Project(X_CW, k, people[i].position_m);
      if (projection && projection->z_m <= options_.visible_range_m &&
          DepthAgrees(tick.depth, *projection, options_.visible_depth_tolerance_m)) {
        ++visible_frames_;
        first_visible_.emplace(people[i].name, tick.time_ns);
      }
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        const double d = (obstacles[j].position_m - people[i].position_m.head<2>()).norm();
        if (d <= options_.max_match_distance_m) pairs.push_back({d, i, j});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      return std::tie(a.distance_m, a.person, a.obstacle) < std::tie(b.distance_m, b.person, b.obstacle);
    });
    std::vector<bool> person_used(people.size(), false);
    std::vector<bool> obstacle_used(obstacles.size(), false);
    for (const Pair& pair : pairs) {
      if (person_used[pair.person] || obstacle_used[pair.obstacle]) continue;
      person_used[pair.person] = obstacle_used[pair.obstacle] = true;
      const pipeline::DynamicObstacle& obstacle = obstacles[pair.obstacle];
      position_errors_.push_back(pair.distance_m);
      velocity_errors_.push_back((obstacle.velocity_mps - people[pair.person].velocity_W_mps).norm());
      matched_ids_.insert(obstacle.track_id);
      first_tracked_.emplace(people[pair.person].name, tick.time_ns);
    }
  }

  // The map lives inside the replay and its window forgets what it leaves, so the bench keeps
  // the occupied voxels after the latest tick and those that were occupied when the window
  // left them: each voxel is scored by what the map held when it last held it.
  void RecordMap(const OccupancyMap& map) {
    std::vector<Eigen::Vector3d> occupied = map.OccupiedCentres();
    if (map.window_min_voxel() != window_min_voxel_) {
      for (const Eigen::Vector3d& centre : occupied_now_) {
        const Eigen::Vector3i v = map.VoxelOf(centre);
        if (!map.Contains(v)) occupied_forgotten_.emplace(KeyOf(v), centre);
      }
      for (auto it = occupied_forgotten_.begin(); it != occupied_forgotten_.end();) {
        it = map.Contains(map.VoxelOf(it->second)) ? occupied_forgotten_.erase(it) : std::next(it);
      }
      window_min_voxel_ = map.window_min_voxel();
    }
    occupied_now_ = std::move(occupied);
  }

  void MeasureMap(PerceptionBenchResult* result) const {
    const PedestrianSweep& sweep = sweep_;
    const auto near_solid = [&](const Eigen::Vector3d& centre) {
      for (const GroundTruthSolidShape& solid : truth_.static_solids()) {
        if (solid.DistanceTo(centre) <= options_.false_occupied_margin_m) return true;
      }
      return false;
    };
    std::unordered_set<std::int64_t> occupied_keys;
    const auto count = [&](const Eigen::Vector3d& centre) {
      const std::int64_t key = KeyOf(pipeline::VoxelOf(centre, grid_origin_m_, resolution_m_));
      occupied_keys.insert(key);
      ++result->occupied_voxels;
      if (sweep.centres.count(key) > 0 && !near_solid(centre)) ++result->footprint_voxels;
      if (sweep.near.count(key) > 0) return;
      if (!near_solid(centre)) ++result->false_occupied_voxels;
    };
    for (const Eigen::Vector3d& centre : occupied_now_) count(centre);
    for (const auto& entry : occupied_forgotten_) count(entry.second);
    const auto is_occupied = [&](const Eigen::Vector3i& v) { return occupied_keys.count(KeyOf(v)) > 0; };
    result->surface_voxels = static_cast<int>(surface_.size());
    std::map<std::string, RecallGroup> by_type;
    const int num_distance_bands = static_cast<int>(std::ceil(options_.surface_view_range_m));
    std::vector<RecallGroup> by_distance(num_distance_bands);
    for (int b = 0; b < num_distance_bands; ++b) by_distance[b].label = std::to_string(b) + "-" + std::to_string(b + 1) + " m";
    std::vector<RecallGroup> by_angle = {{"0-30 deg"}, {"30-60 deg"}, {"60-90 deg"}};
    std::vector<RecallGroup> by_ticks = {{"1 tick"}, {"2-3 ticks"}, {"4-9 ticks"}, {"10+ ticks"}};
    std::vector<RecallGroup> by_sighting = {{"away from people"}, {"only beside people"}};
    for (const SurfaceVoxel& voxel : surface_) {
      if (!voxel.seen) continue;
      ++result->surface_voxels_seen;
      bool occupied = is_occupied(voxel.voxel);
      for (const Eigen::Vector3i& outside : voxel.outside) occupied = occupied || is_occupied(outside);
      if (occupied) ++result->surface_voxels_occupied;
      const double angle_deg = std::acos(std::min(1.0, voxel.best_view_cos)) * 180.0 / kPi;
      const int distance_band = std::min(num_distance_bands - 1, static_cast<int>(voxel.nearest_view_m));
      const int angle_band = std::min(2, static_cast<int>(angle_deg / 30.0));
      const int ticks_band = TicksSeenBand(voxel.ticks_seen);
      RecallGroup& type = by_type[voxel.type];
      type.label = voxel.type;
      RecallGroup& sighting = by_sighting[voxel.seen_away_from_people ? 0 : 1];
      for (RecallGroup* group :
           {&type, &by_distance[distance_band], &by_angle[angle_band], &by_ticks[ticks_band], &sighting}) {
        ++group->seen;
        group->occupied += occupied ? 1 : 0;
      }
    }
    for (auto& entry : by_type) result->recall_by_type.push_back(std::move(entry.second));
    result->recall_by_distance = std::move(by_distance);
    result->recall_by_view_angle = std::move(by_angle);
    result->recall_by_ticks_seen = std::move(by_ticks);
    result->recall_by_sighting = std::move(by_sighting);
    auto ratio = [](int num, int den) { return den > 0 ? static_cast<double>(num) / den : 0.0; };
    result->static_recall = ratio(result->surface_voxels_occupied, result->surface_voxels_seen);
    result->false_occupied_rate = ratio(result->false_occupied_voxels, result->occupied_voxels);
  }

  const GroundTruth& truth_;
  PerceptionBenchOptions options_;
  bool surface_ready_ = false;
  std::vector<SurfaceVoxel> surface_;
  PedestrianSweep sweep_;
  std::vector<Eigen::Vector3d> occupied_now_;  // After the latest tick.
  // Voxels occupied when the window left them, by KeyOf.
  std::unordered_map<std::int64_t, Eigen::Vector3d> occupied_forgotten_;
  Eigen::Vector3i window_min_voxel_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d grid_origin_m_ = Eigen::Vector3d::Zero();
  double resolution_m_ = 1.0;
  int width_px_ = 0;
  int height_px_ = 0;
  int alive_frames_ = 0;
  int visible_frames_ = 0;
  std::vector<double> position_errors_, velocity_errors_;
  std::vector<double> map_costs_, detection_costs_, tracking_costs_, classification_costs_;
  std::vector<double> total_costs_, person_detector_costs_;
  std::map<std::string, TimeNs> first_visible_, first_tracked_;
  std::set<int> matched_ids_;
  struct TrackRecord {
    TimeNs first_ns = 0, last_ns = 0;
    Eigen::Vector2d first_position_m = Eigen::Vector2d::Zero();
    Eigen::Vector3d first_centre_m = Eigen::Vector3d::Zero();
    bool is_human = false;
  };
  std::map<int, TrackRecord> tracks_;
};

std::string LabelOf(const ParameterRequest& request) {
  std::string label;
  for (const std::string& profile : request.profiles) label += (label.empty() ? "" : "+") + profile;
  if (label.empty()) label = "paper";
  for (const std::string& set : request.sets) label += " --set " + set;
  return label;
}

}  // namespace

Distribution Summarize(std::vector<double> values) {
  Distribution d;
  d.count = static_cast<int>(values.size());
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  auto quantile = [&values](double q) {
    const double rank = q * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  d.median = quantile(0.5);
  d.p95 = quantile(0.95);
  d.max = values.back();
  return d;
}

int TicksSeenBand(int ticks) { return ticks >= 10 ? 3 : ticks >= 4 ? 2 : ticks >= 2 ? 1 : 0; }

std::vector<BenchGoal> EvaluateGoals(const PerceptionBenchResult& r) {
  const bool tracked = r.position_error_m.count > 0;
  return {
      {"position error median", r.position_error_m.median, "m", "<= 0.15", tracked && r.position_error_m.median <= 0.15},
      {"velocity error median", r.velocity_error_mps.median, "m/s", "<= 0.25",
       tracked && r.velocity_error_mps.median <= 0.25},
      {"pedestrian footprint in static map", static_cast<double>(r.footprint_voxels), "voxels", "= 0",
       r.footprint_voxels == 0},
      {"static recall", 100.0 * r.static_recall, "%", ">= 90", r.surface_voxels_seen > 0 && r.static_recall >= 0.9},
      {"false occupied", 100.0 * r.false_occupied_rate, "%", "< 2", r.false_occupied_rate < 0.02},
      {"false dynamic tracks", static_cast<double>(r.num_false_dynamic_tracks), "tracks", "= 0",
       r.num_false_dynamic_tracks == 0},
      {"all stages per frame, median", 1e3 * r.total_cost_s.median, "ms", "<= 4",
       r.total_cost_s.count > 0 && r.total_cost_s.median <= 0.004},
      {"all stages per frame, p95", 1e3 * r.total_cost_s.p95, "ms", "<= 6",
       r.total_cost_s.count > 0 && r.total_cost_s.p95 <= 0.006},
  };
}

PerceptionBenchResult RunPerceptionBench(const std::string& bag_path, const std::string& out_dir,
                                         const ParameterRequest& request, const GroundTruth& truth,
                                         const PerceptionBenchOptions& options,
                                         const std::function<void(double, double)>& progress) {
  PCCBF_THROW_UNLESS(options.max_match_distance_m > 0.0 && options.surface_view_range_m > 0.0 && options.visible_range_m > 0.0 &&
                         options.visible_depth_tolerance_m > 0.0 && options.surface_depth_tolerance_m > 0.0 &&
                         options.false_occupied_margin_m >= 0.0,
                     kConfig, "perception bench: distances and tolerances must be positive");
  const ResolvedParameters resolved = ResolveParameters(request);
  const Parameters& parameters = resolved.values();
  BenchRecorder recorder(truth, options);
  ReplayRequest replay;
  replay.bag_path = bag_path;
  replay.out_dir = out_dir;
  replay.camera_ns = options.camera_ns;
  ReplayHooks hooks;
  hooks.progress = progress;
  hooks.perception = [&recorder](const PerceptionTick& tick) { recorder.OnTick(tick); };
  const ReplaySummary summary = RunReplay(replay, parameters, hooks);
  PerceptionBenchResult result = recorder.Finish(summary.window_begin_ns);
  result.label = LabelOf(request);
  result.profiles = resolved.profiles();
  result.sets = request.sets;
  result.perception_ticks = summary.perception_ticks;
  result.replayed_s = 1e-9 * static_cast<double>(summary.window_end_ns - summary.window_begin_ns);
  result.fastestdet = summary.person_source.source == pipeline::PersonSource::kFastestDet;
  return result;
}

}  // namespace pccbf::analysis
