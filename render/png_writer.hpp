#pragma once

/// @file
/// PNG frames (DESIGN.md §5, `frames/`): one BGR8 image to one PNG file, written atomically
/// (common/atomic_file.hpp), so a frame file is whole or absent. The bytes depend only on the
/// pixels and the compression level (no timestamps or text chunks), so equal panels give equal
/// files.

#include <string>
#include <vector>

#include "pipeline/inputs.hpp"

namespace pccbf::render {

/// Encodes `image` (BGR8, width_px x height_px, both >= 1) as PNG with zlib level
/// `compression` in [0, 9] (render.png_compression).
/// @throws pccbf::Error (kInput) if the image is empty or its buffer does not match its size,
///   or if the compression level is outside [0, 9].
std::vector<unsigned char> EncodePng(const ColorFrame& image, int compression);

/// Writes EncodePng(image, compression) to `path` through an AtomicFile.
/// @throws as EncodePng, and pccbf::Error (kInput) naming the path when it cannot be written.
void WritePng(const std::string& path, const ColorFrame& image, int compression);

}  // namespace pccbf::render
