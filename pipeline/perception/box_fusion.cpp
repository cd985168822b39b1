#include "pipeline/perception/box_fusion.hpp"

#include <algorithm>

namespace pccbf::pipeline {

double Iou3D(const Box3& a, const Box3& b) {
  const Eigen::Vector3d lo = a.min_m().cwiseMax(b.min_m());
  const Eigen::Vector3d hi = a.max_m().cwiseMin(b.max_m());
  const Eigen::Vector3d overlap = hi - lo;
  if ((overlap.array() <= 0.0).any()) return 0.0;
  const double inter = overlap.prod();
  const double uni = a.size_m.prod() + b.size_m.prod() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

Box3 UnionBox(const Box3& a, const Box3& b) {
  return BoxFromCorners(a.min_m().cwiseMin(b.min_m()), a.max_m().cwiseMax(b.max_m()));
}

int BestIouMatch(const Box3& box, const std::vector<DetectedBox>& candidates) {
  int best = -1;
  double best_iou = 0.0;
  for (int j = 0; j < static_cast<int>(candidates.size()); ++j) {
    const double iou = Iou3D(box, candidates[j].box);
    if (iou > best_iou) {
      best_iou = iou;
      best = j;
    }
  }
  return best;
}

namespace {

// Index of the mutual best match of a[i] in b with an IoU above the threshold, or -1.
int MutualMatch(const std::vector<DetectedBox>& a, int i, const std::vector<DetectedBox>& b, double iou_threshold) {
  const int j = BestIouMatch(a[i].box, b);
  if (j < 0 || BestIouMatch(b[j].box, a) != i) return -1;
  return Iou3D(a[i].box, b[j].box) > iou_threshold ? j : -1;
}

// The DBSCAN boxes of `unpaired` that continue a mover (see the header), moved out of it.
std::vector<DetectedBox> TakeMoverBoxes(const std::vector<Box3>& mover_boxes, const DetectorConfig& config,
                                        std::vector<DetectedBox>* unpaired) {
  std::vector<DetectedBox> movers(mover_boxes.size());
  for (std::size_t i = 0; i < mover_boxes.size(); ++i) movers[i].box = mover_boxes[i];
  std::vector<DetectedBox> taken, left;
  for (int i = 0; i < static_cast<int>(unpaired->size()); ++i) {
    const DetectedBox& box = (*unpaired)[i];
    const int j = (box.detectors & kDetectorDbscan) != 0 ? MutualMatch(*unpaired, i, movers, config.iou_threshold) : -1;
    const bool fits =
        j >= 0 && (box.box.size_m.head<2>().array() <= movers[j].box.size_m.head<2>().array() + config.mover_box_margin_m).all();
    if (!fits) {
      left.push_back(box);
      continue;
    }
    taken.push_back(box);
    taken.back().continues_mover = true;
  }
  *unpaired = std::move(left);
  return taken;
}

}  // namespace

std::vector<DetectedBox> FuseDetections(const std::vector<DetectedBox>& u_depth_boxes,
                                        const std::vector<DetectedBox>& dbscan_boxes,
                                        const std::vector<DetectedBox>& yolo_boxes, const Eigen::Vector3d& camera_W,
                                        const DetectorConfig& config, const std::vector<Box3>& mover_boxes) {
  std::vector<DetectedBox> fused;
  std::vector<bool> dbscan_paired(dbscan_boxes.size(), false);
  std::vector<DetectedBox> unpaired_u_depth;
  for (int i = 0; i < static_cast<int>(u_depth_boxes.size()); ++i) {
    const int j = MutualMatch(u_depth_boxes, i, dbscan_boxes, config.iou_threshold);
    if (j < 0) {
      unpaired_u_depth.push_back(u_depth_boxes[i]);
      continue;
    }
    dbscan_paired[j] = true;
    DetectedBox pair = dbscan_boxes[j];
    pair.box = UnionBox(u_depth_boxes[i].box, dbscan_boxes[j].box);
    pair.detectors = u_depth_boxes[i].detectors | dbscan_boxes[j].detectors;
    fused.push_back(std::move(pair));
  }
  // Single depth boxes a near YOLO box may confirm: DBSCAN's first (they carry points).
  std::vector<DetectedBox> unpaired;
  for (std::size_t j = 0; j < dbscan_boxes.size(); ++j) {
    if (!dbscan_paired[j]) unpaired.push_back(dbscan_boxes[j]);
  }
  unpaired.insert(unpaired.end(), unpaired_u_depth.begin(), unpaired_u_depth.end());
  if (config.movers_confirm_single_depth_box && !mover_boxes.empty()) {
    for (DetectedBox& box : TakeMoverBoxes(mover_boxes, config, &unpaired)) fused.push_back(std::move(box));
  }

  // The person that `yolo` and the depth box `depth` both found.
  const auto person = [&config](const DetectedBox& yolo, const DetectedBox& depth) {
    DetectedBox merged = config.person_box_from_yolo ? yolo : depth;
    if (!config.person_box_from_yolo) merged.box = UnionBox(depth.box, yolo.box);
    merged.detectors = depth.detectors | yolo.detectors;
    merged.is_human = true;
    return merged;
  };
  const auto without_points = [&config](DetectedBox box) {
    if (config.person_boxes_without_points) {
      box.points_W.clear();
      box.point_std_m.setZero();
    }
    return box;
  };
  const std::vector<DetectedBox> depth_fused = fused;
  for (int i = 0; i < static_cast<int>(yolo_boxes.size()); ++i) {
    const DetectedBox& yolo = yolo_boxes[i];
    const double distance = (yolo.box.center_m - camera_W).norm();
    if (distance >= config.yolo_max_distance_m) continue;
    const int j = BestIouMatch(yolo.box, depth_fused);
    if (j < 0) {
      if (distance >= config.yolo_overwrite_distance_m) {
        DetectedBox far_person = yolo;
        far_person.is_human = true;
        fused.push_back(without_points(std::move(far_person)));
      } else if (config.yolo_confirms_single_depth_box) {
        const int k = MutualMatch(yolo_boxes, i, unpaired, config.iou_threshold);
        if (k >= 0) fused.push_back(without_points(person(yolo, unpaired[k])));
      }
      continue;
    }
    if (MutualMatch(yolo_boxes, i, depth_fused, config.iou_threshold) != j) continue;
    fused[j] = without_points(person(yolo, fused[j]));
  }
  return fused;
}

}  // namespace pccbf::pipeline
