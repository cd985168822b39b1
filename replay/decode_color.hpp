#pragma once

/// @file
/// Colour images into ColorFrame (8-bit BGR, 3 bytes per pixel).
///
/// Accepted:
/// - `sensor_msgs/Image` bgra8 (the ZED2i default; alpha dropped), bgr8, rgb8, rgba8 and mono8
///   (grey copied to B, G and R);
/// - `sensor_msgs/CompressedImage` jpeg or png: format "jpeg", "png", or as
///   compressed_image_transport writes it, "bgr8; jpeg compressed bgr8", "rgb8; png compressed
///   rgb8" and so on. The payload is decoded by OpenCV to BGR whatever the original encoding.
/// The frame's stamp is the header stamp and its frame_id the header's.
///
/// Failures ("<topic> at <receive time> s: <what>"): a wrong datatype or MD5, bytes that do not
/// hold the type, a depth or other unsupported encoding, a size of 0 or over 16384 per side, a
/// step less than width x bytes per pixel, step x height not equal to the data size, an unknown
/// compressed format (compressedDepth on a colour topic included), a JPEG or PNG payload that
/// does not decode (a JPEG without its end-of-image marker counts as truncated).

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// Decodes a raw `sensor_msgs/Image` colour message.
DecodeResult<ColorFrame> DecodeColorImage(const RawMessage& message);

/// Decodes a `sensor_msgs/CompressedImage` jpeg or png message.
DecodeResult<ColorFrame> DecodeCompressedColorImage(const RawMessage& message);

/// Picks DecodeColorImage or DecodeCompressedColorImage by the connection's datatype; any
/// other datatype fails as kWrongType.
DecodeResult<ColorFrame> DecodeColor(const RawMessage& message);

/// DecodeColor for a run that uses no pixels (a replay without stages): the same checks of
/// the type, the bytes and a raw image's encoding and layout, with the stamp, frame_id and a
/// raw image's size, but `bgr` stays empty. A compressed payload is not decoded: only its
/// format and a JPEG's end-of-image marker are checked, and its size reads 0 x 0.
DecodeResult<ColorFrame> CheckColor(const RawMessage& message);

}  // namespace pccbf::replay
