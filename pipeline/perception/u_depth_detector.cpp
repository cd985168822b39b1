#include "pipeline/perception/u_depth_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/perception/depth_projection.hpp"

namespace pccbf::pipeline {
namespace {

// The depth image in metres, quantised to depth_scale counts per metre (0: as it is) and
// resized to the U-map's width: by nearest neighbour with NaN for no return, or as upstream
// resizes its uint16 image, linearly with no return as 0.
cv::Mat ResizedDepth(const DepthFrame& depth, const DetectorConfig& config, double depth_scale) {
  cv::Mat full(depth.height_px, depth.width_px, CV_32F, const_cast<float*>(depth.depth_m.data()));
  if (depth_scale > 0.0 || config.uv_resize_linear) {
    full = full.clone();
    const float hole = config.uv_resize_linear ? 0.0f : std::numeric_limits<float>::quiet_NaN();
    for (float& d : cv::Mat_<float>(full)) {
      if (!std::isfinite(d) || d <= 0.0f) {
        d = hole;
      } else {
        d = static_cast<float>(QuantiseDepth(d, depth_scale));
      }
    }
  }
  const int cols = std::max(1, static_cast<int>(std::lround(depth.width_px * config.uv_col_scale)));
  cv::Mat resized;
  cv::resize(full, resized, cv::Size(cols, depth.height_px), 0, 0,
             config.uv_resize_linear ? cv::INTER_LINEAR : cv::INTER_NEAREST);
  return resized;
}

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

struct Segment {
  int row, col_begin, col_end;  // [col_begin, col_end)
};

std::vector<UMapBox> BoxesOfUMap(const cv::Mat& umap, const DetectorConfig& config) {
  const int interesting = config.uv_threshold_point * config.uv_threshold_point;
  std::vector<Segment> segments;
  std::vector<int> parent;
  std::size_t previous_begin = 0, previous_end = 0;  // segments of the previous row
  for (int r = 0; r < umap.rows; ++r) {
    const std::uint8_t* row = umap.ptr<std::uint8_t>(r);
    const std::size_t row_begin = segments.size();
    for (int c = 0; c < umap.cols;) {
      if (row[c] < interesting) {
        ++c;
        continue;
      }
      int end = c, sum = 0, max = 0;
      while (end < umap.cols && row[end] >= interesting) {
        sum += row[end];
        max = std::max<int>(max, row[end]);
        ++end;
      }
      if (end - c > config.uv_min_line_length && sum > config.uv_threshold_line * max) {
        const int id = static_cast<int>(segments.size());
        segments.push_back({r, c, end});
        parent.push_back(id);
        for (std::size_t p = previous_begin; p < previous_end; ++p) {
          if (segments[p].col_begin < end && c < segments[p].col_end) {
            parent[FindRoot(parent, id)] = FindRoot(parent, static_cast<int>(p));
          }
        }
      }
      c = end;
    }
    previous_begin = row_begin;
    previous_end = segments.size();
  }
  std::vector<int> root_slot(segments.size(), -1);
  std::vector<UMapBox> boxes;
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    const int root = FindRoot(parent, i);
    const Segment& s = segments[i];
    if (root_slot[root] < 0) {
      root_slot[root] = static_cast<int>(boxes.size());
      boxes.push_back({s.col_begin, s.col_end - 1, s.row, s.row});
    }
    UMapBox& b = boxes[root_slot[root]];
    b.col_min = std::min(b.col_min, s.col_begin);
    b.col_max = std::max(b.col_max, s.col_end - 1);
    b.bin_min = std::min(b.bin_min, s.row);
    b.bin_max = std::max(b.bin_max, s.row);
  }
  boxes.erase(std::remove_if(boxes.begin(), boxes.end(),
                             [&](const UMapBox& b) {
                               const int edge = config.uv_area_from_edges ? 0 : 1;
                               return (b.col_max - b.col_min + edge) * (b.bin_max - b.bin_min + edge) <
                                      config.uv_min_box_area;
                             }),
              boxes.end());
  return boxes;
}

std::vector<UMapBox> UMapBoxesOf(const cv::Mat& resized, const DetectorConfig& config, double* bin_size_m) {
  const int bins = std::max(1, resized.rows / config.uv_row_downsample);
  const double range = config.uv_max_depth_m - config.uv_min_depth_m;
  // Upstream uses whole millimetres per bin: ceil(4990 mm / 120) = 42 mm.
  const double bin = std::ceil(range * 1000.0 / bins) / 1000.0;
  *bin_size_m = bin;
  cv::Mat umap(bins, resized.cols, CV_8U, cv::Scalar(0));
  for (int r = 0; r < resized.rows; ++r) {
    const float* row = resized.ptr<float>(r);
    for (int c = 0; c < resized.cols; ++c) {
      const double d = row[c];
      if (!(d > config.uv_min_depth_m && d < config.uv_max_depth_m)) continue;
      const int b = std::min(bins - 1, static_cast<int>((d - config.uv_min_depth_m) / bin));
      std::uint8_t& cell = umap.at<std::uint8_t>(b, c);
      if (cell < 255) ++cell;
    }
  }
  cv::GaussianBlur(umap, umap, cv::Size(config.uv_blur_cols, config.uv_blur_rows), config.uv_blur_sigma,
                   config.uv_blur_sigma);
  return BoxesOfUMap(umap, config);
}

}  // namespace

std::vector<UMapBox> FindUMapBoxes(const DepthFrame& depth, const DetectorConfig& config, double depth_scale,
                                   double* bin_size_m) {
  return UMapBoxesOf(ResizedDepth(depth, config, depth_scale), config, bin_size_m);
}

std::vector<DetectedBox> DetectUDepthBoxes(const DepthFrame& depth, const CameraIntrinsics& intrinsics,
                                           const Eigen::Isometry3d& X_WC, const DetectorConfig& config,
                                           double depth_scale) {
  const cv::Mat resized = ResizedDepth(depth, config, depth_scale);
  double bin = 0.0;
  const std::vector<UMapBox> blobs = UMapBoxesOf(resized, config, &bin);
  if (blobs.empty()) return {};
  const double col_scale = double(resized.cols) / depth.width_px;
  const int run = config.uv_vertical_run_px;
  std::vector<DetectedBox> result;
  std::vector<int> in_range_run;  // Per blob column: in-range rows ending at the row.
  for (const UMapBox& blob : blobs) {
    const double near = config.uv_min_depth_m + blob.bin_min * bin;
    const double extent = (blob.bin_max - blob.bin_min) * bin;
    const double far = near + config.uv_occlusion_factor * extent;
    // The rows r where rows r..r + run of a blob column are all in [near, far]: top is the
    // least such r, bottom the greatest (or its run's end). A run of in-range rows ending at
    // row e covers r = e - run once it is run + 1 long.
    int top = resized.rows, bottom = -1;
    in_range_run.assign(blob.col_max - blob.col_min + 1, 0);
    for (int e = 0; e < resized.rows; ++e) {
      const float* row = resized.ptr<float>(e);
      for (int c = blob.col_min; c <= blob.col_max; ++c) {
        int& length = in_range_run[c - blob.col_min];
        length = row[c] >= near && row[c] <= far ? length + 1 : 0;
        if (length <= run) continue;
        top = std::min(top, e - run);
        bottom = std::max(bottom, config.uv_bottom_below_run ? e : e - run);
      }
    }
    if (bottom < top) continue;
    const double Y = 0.5 * (near + far);
    const double u_min = blob.col_min / col_scale, u_max = (blob.col_max + 1) / col_scale;
    const double x0 = (u_min - intrinsics.cx_px) * Y / intrinsics.fx_px;
    const double x1 = (u_max - intrinsics.cx_px) * Y / intrinsics.fx_px;
    const double y0 = (top - intrinsics.cy_px) * Y / intrinsics.fy_px;
    const double y1 = (bottom + 1 - intrinsics.cy_px) * Y / intrinsics.fy_px;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p_C((corner & 1) ? x1 : x0, (corner & 2) ? y1 : y0, (corner & 4) ? far : near);
      const Eigen::Vector3d p_W = X_WC * p_C;
      lo = lo.cwiseMin(p_W);
      hi = hi.cwiseMax(p_W);
    }
    // A blob wholly below the detector's floor height is the floor near the camera, whose
    // returns pile up in the nearest bins of every column.
    if (hi.z() < config.ground_height_m) continue;
    DetectedBox box;
    box.box = BoxFromCorners(lo, hi);
    box.point_mean_m = box.box.center_m;
    box.detectors = kDetectorUDepth;
    result.push_back(std::move(box));
  }
  return result;
}

}  // namespace pccbf::pipeline
