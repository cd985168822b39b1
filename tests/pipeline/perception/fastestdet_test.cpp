#include "pipeline/perception/fastestdet.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/data_dir.hpp"
#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::pipeline {
namespace {

using pccbf::testing::SourcePath;

FastestDetOptions ModelOptions() {
  FastestDetOptions options;
  // The copy that ships in the build tree, found as an installed pccbf finds its own.
  options.model_path = ShippedFastestDetModel().string();
  return options;
}

ColorFrame LoadImage(const std::string& name) {
  const cv::Mat image = cv::imread(SourcePath("models/fastestdet/images/" + name).string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << name;
  ColorFrame frame;
  frame.stamp_ns = 123;
  frame.width_px = image.cols;
  frame.height_px = image.rows;
  frame.bgr.assign(image.data, image.data + image.total() * 3);
  return frame;
}

TEST(FastestDet, FindsPeopleInImageTwo) {
  const FastestDet detector(ModelOptions());
  const Detections2D result = detector.Detect(LoadImage("fastestdet-2.jpg"));
  EXPECT_EQ(result.stamp_ns, 123);
  // Three people stand in this 640x480 picture.
  ASSERT_EQ(result.boxes.size(), 3u);
  for (const Detection2D& box : result.boxes) {
    EXPECT_EQ(box.class_id, 0);
    EXPECT_GT(box.score, 0.65);
    // A person is taller than wide and lies inside the 640x480 image.
    EXPECT_GT(box.height_px, box.width_px);
    EXPECT_GE(box.x_min_px, 0.0);
    EXPECT_LE(box.x_min_px + box.width_px, 640.0);
    EXPECT_LE(box.y_min_px + box.height_px, 480.0);
  }
}

TEST(FastestDet, FindsPeopleInImageThree) {
  const FastestDet detector(ModelOptions());
  const Detections2D result = detector.Detect(LoadImage("fastestdet-3.jpg"));
  // Four people in this 500x335 picture, found above the 0.65 threshold.
  ASSERT_EQ(result.boxes.size(), 4u);
  for (const Detection2D& box : result.boxes) {
    EXPECT_EQ(box.class_id, 0);
    EXPECT_LE(box.x_min_px + box.width_px, 500.0);
    EXPECT_LE(box.y_min_px + box.height_px, 335.0);
  }
}

TEST(FastestDet, FindsNoPersonInImageOne) {
  const FastestDet detector(ModelOptions());
  EXPECT_TRUE(detector.Detect(LoadImage("fastestdet-1.jpg")).boxes.empty());
}

TEST(FastestDet, MissingModelNamesThePath) {
  FastestDetOptions options;
  options.model_path = "/nonexistent/fd.onnx";
  try {
    FastestDet detector(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_STREQ(e.what(), "FastestDet model '/nonexistent/fd.onnx': no such file");
  }
}

TEST(FastestDet, AnInputSizeTheModelDoesNotTakeNamesTheKey) {
  FastestDetOptions options = ModelOptions();
  options.input_size_px = 480;  // The shipped model is exported for 352.
  try {
    FastestDet detector(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_NE(std::string(e.what()).find("detector.model_input_px"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("480 x 480"), std::string::npos) << e.what();
  }
}

TEST(FastestDet, RejectsScoreThresholdOutsideUnitInterval) {
  FastestDetOptions options = ModelOptions();
  options.score_threshold = 1.5;
  EXPECT_THROW(FastestDet detector(options), Error);
}

TEST(FastestDetDecode, DecodesOneCellIntoPixels) {
  // 2 classes, 3 x 4 grid: only cell (gx = 2, gy = 1) has objectness and class 1 wins.
  const int channels = 7, gh = 3, gw = 4;
  std::vector<float> out(channels * gh * gw, 0.0f);
  const auto set = [&](int c, int gy, int gx, float v) { out[(c * gh + gy) * gw + gx] = v; };
  set(0, 1, 2, 1.0f);    // obj
  set(1, 1, 2, 0.0f);    // tanh(0) = 0 -> cx = 2 / 4 = 0.5
  set(2, 1, 2, 0.0f);    // cy = 1 / 3
  set(3, 1, 2, 0.0f);    // w = sigmoid(0) = 0.5
  set(4, 1, 2, 0.0f);    // h = 0.5
  set(5, 1, 2, 0.2f);
  set(6, 1, 2, 0.8f);
  const auto all = DecodeFastestDetOutput(out.data(), channels, gh, gw, 200, 90, 0.5, -1);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].class_id, 1);
  EXPECT_NEAR(all[0].score, std::pow(0.8, 0.4), 1e-6);
  EXPECT_NEAR(all[0].x_min_px, 50.0, 1e-9);   // (0.5 - 0.25) * 200
  EXPECT_NEAR(all[0].width_px, 100.0, 1e-9);
  EXPECT_NEAR(all[0].y_min_px, 7.5, 1e-9);    // (1/3 - 0.25) * 90
  EXPECT_NEAR(all[0].height_px, 45.0, 1e-9);
  EXPECT_TRUE(DecodeFastestDetOutput(out.data(), channels, gh, gw, 200, 90, 0.5, 0).empty());
}

TEST(FastestDetDecode, NmsKeepsBestOfOverlappingSameClass) {
  Detection2D a{0, 0, 10, 10, 0.9, 0}, b{1, 1, 10, 10, 0.8, 0}, c{1, 1, 10, 10, 0.7, 3};
  Detection2D far{50, 50, 10, 10, 0.6, 0};
  const auto kept = NonMaximumSuppression({b, far, a, c}, 0.45);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_DOUBLE_EQ(kept[0].score, 0.9);
  EXPECT_EQ(kept[1].class_id, 3);  // other class is not suppressed
  EXPECT_DOUBLE_EQ(kept[2].score, 0.6);
}

}  // namespace
}  // namespace pccbf::pipeline
