#pragma once

#include <string>

namespace pccbf::pipeline {

/// The name of a class of the 80-class COCO label space that FastestDet and the ROS YOLO
/// detectors report (the order of models/fastestdet/coco.names), e.g. 0 "person", 9 "traffic
/// light"; "class N" for an index outside it.
std::string CocoClassName(int class_id);

}  // namespace pccbf::pipeline
