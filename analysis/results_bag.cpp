#include "analysis/results_bag.hpp"

#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "replay/bag_output.hpp"
#include "replay/point_field.hpp"

namespace pccbf::analysis {
namespace {

constexpr const char* kFrame = "odom";

ros::Time RosTime(TimeNs time_ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(time_ns));
  return t;
}

std_msgs::Header Header(TimeNs stamp_ns, std::uint32_t seq) {
  std_msgs::Header header;
  header.seq = seq;
  header.stamp = RosTime(stamp_ns);
  header.frame_id = kFrame;
  return header;
}

nav_msgs::Path PathOf(const pipeline::PlanResult& plan, const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  for (const pipeline::UnicycleState& x : plan.states) {
    geometry_msgs::PoseStamped pose;
    pose.header = header;
    pose.pose.position.x = x.x_m;
    pose.pose.position.y = x.y_m;
    pose.pose.orientation.z = std::sin(0.5 * x.theta_rad);
    pose.pose.orientation.w = std::cos(0.5 * x.theta_rad);
    path.poses.push_back(pose);
  }
  return path;
}

visualization_msgs::Marker Marker(const std_msgs::Header& header, const char* ns, int id, int type, double r, double g,
                                  double b) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = static_cast<float>(r);
  m.color.g = static_cast<float>(g);
  m.color.b = static_cast<float>(b);
  m.color.a = 1.0f;
  return m;
}

visualization_msgs::MarkerArray MarkersOf(const PlannerTick& tick, const std_msgs::Header& header) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  // The paper's colours: static risk points blue, dynamic purple.
  visualization_msgs::Marker stat = Marker(header, "static_risk", 0, visualization_msgs::Marker::CUBE_LIST, 0, 0, 1);
  visualization_msgs::Marker dyn =
      Marker(header, "dynamic_risk", 0, visualization_msgs::Marker::CUBE_LIST, 0.5, 0, 0.5);
  for (visualization_msgs::Marker* m : {&stat, &dyn}) m->scale.x = m->scale.y = m->scale.z = 0.1;
  for (const pipeline::RiskPoint& point : tick.plan.risk_points) {
    geometry_msgs::Point p;
    p.x = point.position_m.x();
    p.y = point.position_m.y();
    (point.kind == pipeline::RiskKind::kStatic ? stat : dyn).points.push_back(p);
  }
  array.markers.push_back(stat);
  array.markers.push_back(dyn);
  if (tick.perception != nullptr) {
    for (const pipeline::DynamicObstacle& obstacle : tick.perception->dynamic_obstacles) {
      visualization_msgs::Marker box =
          Marker(header, "tracks", obstacle.track_id, visualization_msgs::Marker::CUBE, 0.9, 0, 0);
      box.color.a = 0.5f;
      box.pose.position.x = obstacle.box.center_m.x();
      box.pose.position.y = obstacle.box.center_m.y();
      box.pose.position.z = obstacle.box.center_m.z();
      box.scale.x = obstacle.box.size_m.x();
      box.scale.y = obstacle.box.size_m.y();
      box.scale.z = obstacle.box.size_m.z();
      array.markers.push_back(box);
    }
  }
  return array;
}

sensor_msgs::PointCloud2 CloudsOf(const pipeline::FtdMap& ftd, const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  using replay::PointFieldOf;
  using sensor_msgs::PointField;
  cloud.fields = {PointFieldOf("x", 0, PointField::FLOAT32), PointFieldOf("y", 4, PointField::FLOAT32),
                  PointFieldOf("z", 8, PointField::FLOAT32), PointFieldOf("step", 12, PointField::INT32)};
  cloud.point_step = 16;
  cloud.height = 1;
  cloud.is_bigendian = false;
  cloud.is_dense = true;
  for (int k = 0; k < ftd.num_steps(); ++k) {
    for (const Eigen::Vector3d& p : ftd.dynamic_cloud(k).points_m) {
      std::uint8_t bytes[16];
      const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      const std::int32_t step = k;
      std::memcpy(bytes, xyz, sizeof(xyz));
      std::memcpy(bytes + 12, &step, sizeof(step));
      cloud.data.insert(cloud.data.end(), bytes, bytes + sizeof(bytes));
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.data.size() / cloud.point_step);
  cloud.row_step = cloud.point_step * cloud.width;
  return cloud;
}

}  // namespace

struct ResultsBagWriter::Impl {
  explicit Impl(std::string path) : partial(std::move(path)), bag(partial.path(), partial.target(), false) {}
  PartialFile partial;  // Declared first: removed, unless committed, after the bag is closed.
  replay::BagOutput bag;
  std::uint32_t seq = 0;
};

ResultsBagWriter::ResultsBagWriter(std::string path) : impl_(std::make_unique<Impl>(std::move(path))) {}

ResultsBagWriter::~ResultsBagWriter() = default;

void ResultsBagWriter::Write(const PlannerTick& tick) {
  if (!tick.planned) return;
  Impl& s = *impl_;
  const std_msgs::Header header = Header(tick.time_ns, s.seq++);
  s.bag.Write("/pccbf/path_predict", tick.time_ns, PathOf(tick.plan, header));
  s.bag.Write("/pccbf/markers", tick.time_ns, MarkersOf(tick, header));
  s.bag.Write("/pccbf/ftd_clouds", tick.time_ns, CloudsOf(tick.stage->ftd_map(), header));
}

void ResultsBagWriter::Close() {
  impl_->bag.Close();
  impl_->partial.Commit();
}

}  // namespace pccbf::analysis
