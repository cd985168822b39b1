#include "common/image_codec.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <csetjmp>
#include <cstring>
#include <memory>

#include "common/error.hpp"

namespace pccbf {
namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool IsJpeg(const std::uint8_t* data, std::size_t size) {
  return size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff;
}

// libpng reports errors through a longjmp; the message is kept for `why`.
struct PngErrorState {
  std::string message;
};

void PngError(png_structp png, png_const_charp message) {
  static_cast<PngErrorState*>(png_get_error_ptr(png))->message = message;
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

struct PngMemoryReader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t offset;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<PngMemoryReader*>(png_get_io_ptr(png));
  if (length > reader->size - reader->offset) png_error(png, "the PNG data ends early");
  std::memcpy(out, reader->data + reader->offset, length);
  reader->offset += length;
}

void WriteToVector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void FlushNothing(png_structp) {}

// The libpng transforms that turn what is stored into `layout`; returns the channels and depth
// the rows will then have.
void SetPngTransforms(png_structp png, png_infop info, ImageLayout layout, Image* image) {
  const int color_type = png_get_color_type(png, info);
  const int stored_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && stored_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS) && layout == ImageLayout::kAsStored) png_set_tRNS_to_alpha(png);
  if (layout == ImageLayout::kBgr8) {
    if (stored_depth == 16) png_set_strip_16(png);
    png_set_strip_alpha(png);
    if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  } else if (stored_depth == 16) {
    png_set_swap(png);  // Big-endian in the file, the machine's order in memory.
  }
  png_set_bgr(png);
  png_read_update_info(png, info);
  image->channels = png_get_channels(png, info);
  image->bit_depth = png_get_bit_depth(png, info);
}

// "" when a `kind` image of this size is within `limit`, else the reason.
std::string SizeProblem(const char* kind, std::uint64_t width_px, std::uint64_t height_px, const ImageSizeLimit& limit) {
  const std::string image = std::string("a ") + kind + " of " + std::to_string(width_px) + "x" +
                            std::to_string(height_px) + " px, over ";
  const auto max_side = static_cast<std::uint64_t>(limit.max_side_px);
  if (width_px > max_side || height_px > max_side) return image + std::to_string(max_side) + " px per side";
  if (width_px * height_px > limit.max_pixels) return image + std::to_string(limit.max_pixels) + " px in all";
  return "";
}

bool DecodePng(const std::uint8_t* data, std::size_t size, ImageLayout layout, const ImageSizeLimit& limit,
               Image* image, std::string* why) {
  PngErrorState errors;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, PngError, PngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    *why = "libpng cannot start";
    return false;
  }
  PngMemoryReader reader{data, size, 0};
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    *why = "a PNG that does not decode (" + errors.message + ")";
    return false;
  }
  png_set_read_fn(png, &reader, ReadFromMemory);
  png_read_info(png, info);
  *why = SizeProblem("PNG", png_get_image_width(png, info), png_get_image_height(png, info), limit);
  if (!why->empty()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  image->width_px = static_cast<int>(png_get_image_width(png, info));
  image->height_px = static_cast<int>(png_get_image_height(png, info));
  SetPngTransforms(png, info, layout, image);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  image->pixels.resize(row_bytes * static_cast<std::size_t>(image->height_px));
  rows.resize(static_cast<std::size_t>(image->height_px));
  for (std::size_t v = 0; v < rows.size(); ++v) rows[v] = image->pixels.data() + v * row_bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

// A TurboJPEG handle that frees itself.
using TjHandle = std::unique_ptr<void, int (*)(tjhandle)>;

bool DecodeJpeg(const std::uint8_t* data, std::size_t size, ImageLayout layout, const ImageSizeLimit& limit,
                Image* image, std::string* why) {
  TjHandle handle(tjInitDecompress(), tjDestroy);
  int width = 0;
  int height = 0;
  int subsampling = 0;
  int colorspace = 0;
  if (!handle || tjDecompressHeader3(handle.get(), data, static_cast<unsigned long>(size), &width, &height,
                                     &subsampling, &colorspace) != 0) {
    *why = std::string("a JPEG whose header does not decode (") + tjGetErrorStr2(handle.get()) + ")";
    return false;
  }
  *why = SizeProblem("JPEG", static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height), limit);
  if (!why->empty()) return false;
  const bool grey = layout == ImageLayout::kAsStored && colorspace == TJCS_GRAY;
  image->width_px = width;
  image->height_px = height;
  image->channels = grey ? 1 : 3;
  image->bit_depth = 8;
  image->pixels.resize(static_cast<std::size_t>(width) * height * image->channels);
  if (tjDecompress2(handle.get(), data, static_cast<unsigned long>(size), image->pixels.data(), width, 0, height,
                    grey ? TJPF_GRAY : TJPF_BGR, TJFLAG_STOPONWARNING) != 0) {
    *why = std::string("a JPEG that does not decode (") + tjGetErrorStr2(handle.get()) + ")";
    return false;
  }
  return true;
}

}  // namespace

bool IsPng(const std::uint8_t* data, std::size_t size) {
  return size >= sizeof(kPngSignature) && std::memcmp(data, kPngSignature, sizeof(kPngSignature)) == 0;
}

bool DecodeImage(const std::uint8_t* data, std::size_t size, ImageLayout layout, const ImageSizeLimit& limit,
                 Image* image, std::string* why) {
  *image = Image();
  if (IsPng(data, size)) return DecodePng(data, size, layout, limit, image, why);
  if (IsJpeg(data, size)) return DecodeJpeg(data, size, layout, limit, image, why);
  *why = "neither a PNG nor a JPEG (" + std::to_string(size) + " bytes without either signature)";
  return false;
}

std::vector<std::uint8_t> EncodePng(const Image& image, int compression_level) {
  PCCBF_DEMAND(image.channels == 1 || image.channels == 3 || image.channels == 4);
  PCCBF_DEMAND(image.bit_depth == 8 || image.bit_depth == 16);
  const std::size_t row_bytes = static_cast<std::size_t>(image.width_px) * image.channels * image.bytes_per_sample();
  PCCBF_DEMAND(image.pixels.size() == row_bytes * static_cast<std::size_t>(image.height_px));
  PngErrorState errors;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, PngError, PngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  PCCBF_DEMAND(info != nullptr);
  std::vector<std::uint8_t> out;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height_px));
  for (std::size_t v = 0; v < rows.size(); ++v) {
    rows[v] = const_cast<png_bytep>(image.pixels.data() + v * row_bytes);
  }
  // Writing to memory fails only on our own bugs (bad sizes are checked above).
  if (setjmp(png_jmpbuf(png)) != 0) PCCBF_DEMAND(errors.message.empty());
  png_set_write_fn(png, &out, WriteToVector, FlushNothing);
  const int color_type = image.channels == 1   ? PNG_COLOR_TYPE_GRAY
                         : image.channels == 3 ? PNG_COLOR_TYPE_RGB
                                               : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width_px), static_cast<png_uint_32>(image.height_px),
               image.bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression_level);
  png_write_info(png, info);
  if (image.channels >= 3) png_set_bgr(png);
  if (image.bit_depth == 16) png_set_swap(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<std::uint8_t> EncodeJpeg(const Image& image, int quality) {
  PCCBF_DEMAND(image.channels == 3 && image.bit_depth == 8);
  PCCBF_DEMAND(image.pixels.size() == static_cast<std::size_t>(image.width_px) * image.height_px * 3);
  TjHandle handle(tjInitCompress(), tjDestroy);
  PCCBF_DEMAND(handle != nullptr);
  unsigned char* jpeg = nullptr;
  unsigned long jpeg_size = 0;
  PCCBF_DEMAND(tjCompress2(handle.get(), image.pixels.data(), image.width_px, 0, image.height_px, TJPF_BGR, &jpeg,
                           &jpeg_size, TJSAMP_420, quality, 0) == 0);
  std::vector<std::uint8_t> out(jpeg, jpeg + jpeg_size);
  tjFree(jpeg);
  return out;
}

}  // namespace pccbf
