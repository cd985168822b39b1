#include "render/png_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::render {
namespace {

// A 37x23 image whose bytes are all different along a row.
ColorFrame Gradient() {
  ColorFrame image;
  image.width_px = 37;
  image.height_px = 23;
  image.bgr.resize(37 * 23 * 3);
  for (std::size_t i = 0; i < image.bgr.size(); ++i) image.bgr[i] = static_cast<std::uint8_t>(i * 7);
  return image;
}

TEST(WritePng, WritesThePixelsOpenCvReadsBack) {
  pccbf::testing::TempDir dir;
  const std::string path = (dir / "frame.png").string();
  const ColorFrame image = Gradient();
  WritePng(path, image, 3);
  const cv::Mat read = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_EQ(read.cols, 37);
  ASSERT_EQ(read.rows, 23);
  ASSERT_TRUE(read.isContinuous());
  EXPECT_TRUE(std::equal(image.bgr.begin(), image.bgr.end(), read.data));
  // The atomic writer leaves only the target behind.
  int num_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++num_files;
    EXPECT_EQ(entry.path().filename(), "frame.png");
  }
  EXPECT_EQ(num_files, 1);
}

TEST(EncodePng, EqualImagesGiveEqualBytes) {
  EXPECT_EQ(EncodePng(Gradient(), 6), EncodePng(Gradient(), 6));
}

TEST(EncodePng, AnImageWhoseBufferDoesNotMatchItsSizeIsRejected) {
  ColorFrame image = Gradient();
  image.bgr.pop_back();
  try {
    EncodePng(image, 3);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "PNG frame: the image is 37x23 px with 2552 bytes; expected a non-empty BGR8 image "
              "of width * height * 3 bytes");
  }
}

}  // namespace
}  // namespace pccbf::render
