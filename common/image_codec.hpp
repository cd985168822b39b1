#pragma once

/// @file
/// PNG and JPEG in memory, through libpng and libjpeg-turbo.
///
/// pccbf decodes compressed camera images and compressedDepth PNGs, and writes both into
/// sample bags. OpenCV's imgcodecs would do it too, but on Debian it drags in GDAL and about
/// 120 shared libraries, which cost every pccbf command ~0.12 s of start-up; these two
/// libraries cost nothing measurable.
///
/// Pixels are rows without padding; 16-bit samples are in the machine's byte order (PNG stores
/// them big-endian; the codec swaps). Colour images are BGR, as everywhere in pccbf.
///
/// @code
///   Image image;
///   std::string why;
///   if (!DecodeImage(bytes.data(), bytes.size(), ImageLayout::kBgr8, &image, &why)) Fail(why);
///   std::vector<std::uint8_t> png = EncodePng(image, /*compression_level=*/1);
/// @endcode

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pccbf {

/// A decoded image.
struct Image {
  int width_px = 0;
  int height_px = 0;
  int channels = 0;       ///< 1 (grey), 3 (BGR) or 4 (BGRA).
  int bit_depth = 8;      ///< 8 or 16 bits per sample.
  std::vector<std::uint8_t> pixels;  ///< height_px rows of width_px * channels samples.

  std::size_t bytes_per_sample() const { return bit_depth == 16 ? 2 : 1; }
};

/// What a decoder should give.
enum class ImageLayout {
  kAsStored,  ///< The stored channels and depth (grey 16-bit stays grey 16-bit); palettes expanded.
  kBgr8,      ///< 3-channel 8-bit BGR whatever was stored (grey repeated, alpha dropped, 16 bits >> 8).
};

/// The largest image a decoder allocates for. A compressed image's size is a claim of its
/// header: a forged one on a few bytes of payload must not allocate gigabytes, nor take seconds
/// to decode into (a 710-byte JPEG claiming 9720x11714 px took 3.8 s and 340 MB).
struct ImageSizeLimit {
  int max_side_px = 16384;                            ///< Per side, > 0.
  std::uint64_t max_pixels = std::uint64_t{1} << 24;  ///< Width x height (16.8 Mpx, 48 MB as BGR).
};

/// Decodes a PNG or a JPEG (told apart by their signatures) into `image`. An image whose header
/// is over `limit` is refused before any pixel memory is allocated; a JPEG whose data ends
/// early or is corrupt is refused at libjpeg's first warning.
/// @return false with `why` (one line) when the bytes are neither, do not decode, or are too
///   large ("a PNG of 100000x100000 px, over 16384 px per side"); never throws.
bool DecodeImage(const std::uint8_t* data, std::size_t size, ImageLayout layout, const ImageSizeLimit& limit,
                 Image* image, std::string* why);

/// True when the bytes start with the PNG signature.
bool IsPng(const std::uint8_t* data, std::size_t size);

/// Encodes `image` (grey, BGR or BGRA; 8 or 16 bits) as a PNG; zlib `compression_level` 0-9.
/// Deterministic: the same image and level give the same bytes.
std::vector<std::uint8_t> EncodePng(const Image& image, int compression_level);

/// Encodes an 8-bit BGR `image` as a baseline JPEG with 4:2:0 chroma at `quality` (1-100).
std::vector<std::uint8_t> EncodeJpeg(const Image& image, int quality);

}  // namespace pccbf
