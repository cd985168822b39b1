#include "replay/internal/image_in_place.hpp"

#include "replay/internal/ros_decode.hpp"

namespace pccbf::replay::internal {

DecodeResult<ImageInPlace> ReadImageInPlace(const RawMessage& message) {
  const DecodeResult<bool> checked = CheckRosMessage<sensor_msgs::Image>(message);
  if (!checked.ok()) return DecodeResult<ImageInPlace>::FailureOf(checked);
  // The layout is checked, so every field is there; the fields before `data` in wire order.
  ImageInPlace image;
  sensor_msgs::Image& fields = image.fields;
  ros::serialization::IStream stream(const_cast<std::uint8_t*>(message.bytes.data()),
                                     static_cast<std::uint32_t>(message.bytes.size()));
  stream.next(fields.header);
  stream.next(fields.height);
  stream.next(fields.width);
  stream.next(fields.encoding);
  stream.next(fields.is_bigendian);
  stream.next(fields.step);
  std::uint32_t data_size = 0;
  stream.next(data_size);
  image.data = stream.getData();
  image.data_size = data_size;
  return DecodeResult<ImageInPlace>::Success(std::move(image));
}

}  // namespace pccbf::replay::internal
