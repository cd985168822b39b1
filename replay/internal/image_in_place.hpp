#pragma once

// A sensor_msgs/Image read without copying its pixels: image decoders convert straight from
// the message's bytes, and a check that needs no pixels never touches them. Only replay/ .cpp
// files include this header.

#include <sensor_msgs/Image.h>

#include <cstddef>
#include <cstdint>

#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay::internal {

/// Every field of a sensor_msgs/Image, with `data` left in the message it came from.
struct ImageInPlace {
  sensor_msgs::Image fields;           ///< `fields.data` stays empty.
  const std::uint8_t* data = nullptr;  ///< The pixel bytes, inside the RawMessage's bytes.
  std::size_t data_size = 0;           ///< Their count.
};

/// `message` as an ImageInPlace, or DeserializeRos's failure (kWrongType, kMalformed). The
/// result points into `message`, which must outlive it and stay unchanged.
DecodeResult<ImageInPlace> ReadImageInPlace(const RawMessage& message);

}  // namespace pccbf::replay::internal
