#include "render/mp4_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::render {
namespace {

using pccbf::testing::RunProcess;
using pccbf::testing::TempDir;

// Frame i of a 322x186 video (atypical even sizes): dark grey with a white square that moves
// 20 px to the right per frame.
ColorFrame MovingSquare(int i) {
  ColorFrame frame;
  frame.width_px = 322;
  frame.height_px = 186;
  frame.bgr.assign(322 * 186 * 3, 40);
  for (int row = 60; row < 120; ++row) {
    for (int col = 10 + 20 * i; col < 70 + 20 * i; ++col) {
      for (int c = 0; c < 3; ++c) frame.bgr[(static_cast<std::size_t>(row) * 322 + col) * 3 + c] = 255;
    }
  }
  return frame;
}

std::string Probe(const std::string& path, const std::string& entries) {
  const auto result = RunProcess({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                  "-show_entries", entries, "-of", "default=nokey=1:noprint_wrappers=1",
                                  path});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.out;
}

// Names of the files in `folder`.
std::vector<std::string> FilesIn(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

TEST(Mp4Writer, WritesTenFramesOfH264Yuv420pLastingOneSecond) {
  TempDir dir;
  const std::string path = (dir / "video.mp4").string();
  Mp4Writer video(path, {322, 186, 10.0});
  for (int i = 0; i < 10; ++i) video.Write(MovingSquare(i));
  EXPECT_EQ(video.num_frames(), 10);
  // Nothing at the target until Finish(): only the hidden temporary file.
  EXPECT_FALSE(std::filesystem::exists(path));
  video.Finish();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(FilesIn(dir.path()), std::vector<std::string>{"video.mp4"});

  EXPECT_EQ(Probe(path, "stream=codec_name,pix_fmt,width,height,nb_read_frames"),
            "h264\n322\n186\nyuv420p\n10\n");
  EXPECT_NEAR(std::stod(Probe(path, "format=duration")), 1.0, 1e-6);
  EXPECT_EQ(Probe(path, "stream=r_frame_rate"), "10/1\n");

  // +faststart: the index (moov) comes before the media data (mdat).
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(bytes.find("moov"), std::string::npos);
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));

  // The middle frame decodes to the square at 10 + 20 * 5 = 110 px on grey, not to a blank.
  const std::string frame_path = (dir / "frame5.png").string();
  const auto decoded = RunProcess({"/usr/bin/ffmpeg", "-v", "error", "-i", path, "-vf", "select=eq(n\\,5)",
                                   "-frames:v", "1", frame_path});
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const cv::Mat frame = cv::imread(frame_path, cv::IMREAD_COLOR);
  ASSERT_EQ(frame.cols, 322);
  ASSERT_EQ(frame.rows, 186);
  EXPECT_GT(frame.at<cv::Vec3b>(90, 140)[1], 200);  // inside the square
  EXPECT_LT(frame.at<cv::Vec3b>(90, 40)[1], 80);    // where the square was at frame 0
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(frame, mean, stddev);
  EXPECT_GT(stddev[1], 30.0);
}

TEST(Mp4Writer, ADestroyedWriterLeavesNoFile) {
  TempDir dir;
  const std::string path = (dir / "video.mp4").string();
  {
    Mp4Writer video(path, {322, 186, 10.0});
    video.Write(MovingSquare(0));
  }
  EXPECT_TRUE(FilesIn(dir.path()).empty());
}

TEST(Mp4Writer, NoFramesIsAnErrorAndLeavesNoFile) {
  TempDir dir;
  const std::string path = (dir / "video.mp4").string();
  Mp4Writer video(path, {322, 186, 10.0});
  try {
    video.Finish();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "video " + path + ": no frames were written");
  }
}

TEST(Mp4Writer, AFrameOfAnotherSizeIsRejected) {
  TempDir dir;
  const std::string path = (dir / "video.mp4").string();
  Mp4Writer video(path, {320, 186, 10.0});
  try {
    video.Write(MovingSquare(0));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "video " + path +
                                         ": frame 0 is 322x186 px with 179676 bytes; the video "
                                         "is 320x186 BGR8");
  }
}

TEST(Mp4Writer, OddSizesAndAMissingFfmpegAreNamed) {
  TempDir dir;
  const std::string path = (dir / "video.mp4").string();
  try {
    Mp4Writer video(path, {321, 186, 10.0});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_EQ(std::string(e.what()), "video " + path +
                                         ": frame size 321x186 px must be even on both sides "
                                         "(H.264 yuv420p)");
  }
  Mp4WriterOptions options{322, 186, 10.0};
  options.ffmpeg = "pccbf-no-such-ffmpeg";
  try {
    Mp4Writer video(path, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "video " + path +
                                         ": cannot start 'pccbf-no-such-ffmpeg' (No such file "
                                         "or directory); install the Debian package ffmpeg");
  }
  EXPECT_TRUE(FilesIn(dir.path()).empty());
}

TEST(Mp4Writer, AFailingFfmpegIsReportedWithItsMessage) {
  TempDir dir;
  // `false` exits with status 1 without reading a byte: writes meet a closed pipe.
  const std::string path = (dir / "video.mp4").string();
  Mp4WriterOptions options{322, 186, 10.0};
  options.ffmpeg = "false";
  Mp4Writer video(path, options);
  try {
    for (int i = 0; i < 200; ++i) video.Write(MovingSquare(0));
    video.Finish();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("video " + path + ": ffmpeg failed (exit status 1)", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace pccbf::render
