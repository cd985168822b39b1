#pragma once

/// @file
/// Depth images into DepthFrame (metres; NaN = no return, +inf = too far, -inf = too close).
///
/// Accepted:
/// - `sensor_msgs/Image` 32FC1 in metres: NaN, 0 and negative values mean no return; the ZED
///   wrapper's +inf ("beyond the maximum range": nothing there up to it) and -inf ("nearer than
///   the minimum range": something is right in front) are kept, since they say opposite things
///   about the space along the ray (see pipeline/perception/depth_projection.hpp);
/// - `sensor_msgs/Image` 16UC1 in millimetres (openni mode): d = value / 1000 m, 0 = no return;
///   big-endian data (is_bigendian = 1) is swapped;
/// - `sensor_msgs/CompressedImage` in compressedDepth format (compressed_depth.hpp).
/// The frame's stamp is the header stamp and its frame_id the header's.
///
/// Everything else fails with a message "<topic> at <receive time> s: <what>": a wrong
/// datatype or MD5, bytes that do not hold the type, a colour encoding ("encoding bgra8 is a
/// colour encoding, expected 32FC1 or 16UC1"), a size of 0 or over 16384 per side, a step less
/// than width x bytes per pixel, step x height not equal to the data size, and the
/// compressedDepth failures.

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// Decodes a `sensor_msgs/Image` depth message.
DecodeResult<DepthFrame> DecodeDepthImage(const RawMessage& message);

/// Decodes a `sensor_msgs/CompressedImage` in compressedDepth format.
DecodeResult<DepthFrame> DecodeCompressedDepthImage(const RawMessage& message);

/// Picks DecodeDepthImage or DecodeCompressedDepthImage by the connection's datatype; any
/// other datatype fails as kWrongType.
DecodeResult<DepthFrame> DecodeDepth(const RawMessage& message);

/// DecodeDepth for a run that uses no depth values (a replay without stages): the same checks,
/// with the stamp, frame_id and size, but `depth_m` stays empty and a compressedDepth PNG is
/// checked up to its header only (CheckCompressedDepthPayload).
DecodeResult<DepthFrame> CheckDepth(const RawMessage& message);

}  // namespace pccbf::replay
