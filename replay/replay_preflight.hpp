#pragma once

/// @file
/// The checks a replay makes on a bag's inputs, made up front on their first messages, so
/// that `pccbf info` saying "can run" means a replay will find usable frames: the first depth
/// message decodes with the replay's depth decoder (a 32FC1 or 16UC1 image or compressedDepth,
/// with consistent sizes), and the first depth camera_info decodes, is for the depth frames'
/// size and has no distortion (replay/decode_camera_info.hpp, DistortionProblem); without a
/// depth camera_info, the configured intrinsics must be for the depth frames' size. Later
/// messages are not read: a bag whose first frame is good and every later one bad passes here
/// and fails the replay itself.
///
/// Usage:
/// @code
///   for (const std::string& problem : PreflightProblems("run.bag", profile, configured)) print(problem);
/// @endcode

#include <string>
#include <vector>

#include "pipeline/inputs.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::replay {

/// One line per check the bag's first depth and depth camera_info messages fail, each naming
/// the topic, its receive time and what was expected; empty when none fails (or the roles are
/// missing, which ReplayConsequences reports). `configured` holds the intrinsics a replay uses
/// when the bag has no depth camera_info (camera.width_px, camera.height_px, ...).
/// @throws pccbf::Error (kInput) when the bag cannot be opened (check it with ReadBagInfo first).
std::vector<std::string> PreflightProblems(const std::string& bag_path, const TopicProfile& profile,
                                           const CameraIntrinsics& configured);

}  // namespace pccbf::replay
