#include "samples/top_view.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace pccbf::samples {
namespace {

// The part's footprint corners in W (a box's rectangle; a cylinder's bounding square).
std::vector<Eigen::Vector2d> FootprintCorners(const SolidPart& part) {
  const Eigen::Vector2d half = 0.5 * part.size_m.head<2>();
  std::vector<Eigen::Vector2d> corners;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(half.x(), half.y()), Eigen::Vector2d(-half.x(), half.y()),
                                   Eigen::Vector2d(-half.x(), -half.y()), Eigen::Vector2d(half.x(), -half.y())}) {
    corners.push_back((part.X_WP * Eigen::Vector3d(c.x(), c.y(), 0.0)).head<2>());
  }
  return corners;
}

cv::Scalar Bgr(const render::ColorRgb& c) { return cv::Scalar(c.b, c.g, c.r); }

}  // namespace

ColorFrame DrawTopView(const Scene& scene, const std::vector<TopViewPaths>& groups, const TopViewConfig& config) {
  const Scenario& scenario = scene.scenario();
  // The view's extent.
  Eigen::Vector2d lo(scenario.robot.start.x_m, scenario.robot.start.y_m);
  Eigen::Vector2d hi = lo;
  const auto extend = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  extend(scenario.robot.goal_m);
  for (const SolidPart& part : scene.static_parts()) {
    for (const Eigen::Vector2d& c : FootprintCorners(part)) extend(c);
  }
  for (const TopViewPaths& g : groups) {
    for (const auto& path : g.paths_m) {
      for (const Eigen::Vector2d& p : path) extend(p);
    }
  }
  lo -= Eigen::Vector2d::Constant(config.margin_m);
  hi += Eigen::Vector2d::Constant(config.margin_m);
  const double s = config.pixels_per_m;
  const int legend_px = 28 * static_cast<int>(groups.size()) + 16;
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) * s));
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) * s)) + legend_px;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(250, 250, 250));
  const auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x()) * s)),
                     static_cast<int>(std::lround((hi.y() - p.y()) * s)) + legend_px);
  };

  // A 1 m grid.
  for (double x = std::ceil(lo.x()); x <= hi.x(); x += 1.0) {
    cv::line(image, px({x, lo.y()}), px({x, hi.y()}), cv::Scalar(228, 228, 228), 1);
  }
  for (double y = std::ceil(lo.y()); y <= hi.y(); y += 1.0) {
    cv::line(image, px({lo.x(), y}), px({hi.x(), y}), cv::Scalar(228, 228, 228), 1);
  }
  // Static parts: the ones above the robot outlined first, then the blocking ones filled.
  for (const bool blocking : {false, true}) {
    for (const SolidPart& part : scene.static_parts()) {
      const double bottom_m = part.X_WP.translation().z() - 0.5 * part.size_m.z();
      if ((bottom_m < config.robot_height_m) != blocking) continue;
      const cv::Scalar color = Bgr(part.color);
      if (part.shape == SolidPart::Shape::kCylinder) {
        const cv::Point centre = px(part.X_WP.translation().head<2>());
        const int radius = std::max(3, static_cast<int>(std::lround(0.5 * part.size_m.x() * s)));
        cv::circle(image, centre, radius, color, blocking ? cv::FILLED : 1, cv::LINE_AA);
        continue;
      }
      std::vector<cv::Point> polygon;
      for (const Eigen::Vector2d& c : FootprintCorners(part)) polygon.push_back(px(c));
      if (blocking) {
        cv::fillConvexPoly(image, polygon, color, cv::LINE_AA);
      } else {
        cv::polylines(image, polygon, true, color, 1, cv::LINE_AA);
      }
    }
  }
  // Pedestrian walks, dashed.
  for (const Pedestrian& p : scenario.pedestrians) {
    for (std::size_t i = 0; i + 1 < p.waypoints_m.size(); ++i) {
      const Eigen::Vector2d a = p.waypoints_m[i];
      const Eigen::Vector2d b = p.waypoints_m[i + 1];
      const int dashes = std::max(1, static_cast<int>((b - a).norm() / 0.3));
      for (int d = 0; d < dashes; d += 2) {
        cv::line(image, px(a + (b - a) * d / dashes), px(a + (b - a) * (d + 1) / dashes), Bgr(p.color), 2, cv::LINE_AA);
      }
    }
  }
  // Paths, then contacts, start and goal on top.
  for (const TopViewPaths& g : groups) {
    for (const auto& path : g.paths_m) {
      std::vector<cv::Point> line;
      for (const Eigen::Vector2d& p : path) line.push_back(px(p));
      if (line.size() >= 2) cv::polylines(image, line, false, Bgr(g.color), 2, cv::LINE_AA);
    }
  }
  for (const TopViewPaths& g : groups) {
    for (const Eigen::Vector2d& c : g.contacts_m) {
      cv::circle(image, px(c), 7, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
      cv::circle(image, px(c), 4, Bgr(g.color), cv::FILLED, cv::LINE_AA);
    }
  }
  cv::circle(image, px({scenario.robot.start.x_m, scenario.robot.start.y_m}), 8, cv::Scalar(40, 40, 40), 2,
             cv::LINE_AA);
  const cv::Point goal = px(scenario.robot.goal_m);
  cv::drawMarker(image, goal, cv::Scalar(40, 40, 40), cv::MARKER_CROSS, 18, 3, cv::LINE_AA);
  // Legend.
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const int y = 22 + 28 * static_cast<int>(i);
    cv::line(image, {12, y - 5}, {52, y - 5}, Bgr(groups[i].color), 4, cv::LINE_AA);
    cv::putText(image, groups[i].label, {62, y}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  }

  ColorFrame frame;
  frame.width_px = width;
  frame.height_px = height;
  frame.bgr.assign(image.data, image.data + image.total() * 3);
  return frame;
}

}  // namespace pccbf::samples
