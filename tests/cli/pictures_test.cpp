// `pccbf replay --frames --video` and `pccbf render --at` as a user runs them,
// on a closed-loop bag of `comparison` written by `pccbf sample`: PNG frames
// per planner tick, an H.264 video of the replayed span checked with ffprobe,
// identical frames on two runs, and a picture on demand that is the replay's
// frame of its tick.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>
#include <vector>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kBagSeconds = 3.0;
constexpr double kPlannerPeriodS = 0.1;

std::vector<std::string> SortedFiles(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// ffprobe's value of `entry` (e.g. "stream=codec_name") of the video stream.
std::string Probe(const fs::path& video, const std::string& entry) {
  const ProcessResult result =
      RunProcess({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries", entry,
                  "-of", "default=nokey=1:noprint_wrappers=1", video.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.out.substr(0, result.out.find('\n'));
}

// The sum of the per-channel standard deviations of the PNG at `path`; -1 if unreadable.
double ColourSpread(const fs::path& path) {
  const cv::Mat picture = cv::imread(path.string());
  if (picture.empty()) return -1.0;
  cv::Scalar mean, stddev;
  cv::meanStdDev(picture, mean, stddev);
  return stddev[0] + stddev[1] + stddev[2];
}

class Pictures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const ProcessResult sample = RunPccbf({"sample", "comparison", "--driver", "pccbf", "--seconds",
                                           std::to_string(kBagSeconds), "--out", Bag(), "--quiet"});
    ASSERT_EQ(sample.exit_code, 0) << sample.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::string Bag() { return (*dir_ / "loop.bag").string(); }
  static fs::path Out(const std::string& name) { return *dir_ / name; }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(Pictures, ReplayWritesOnePngPerTickAndAVideoOfTheSpanAtRealSpeed) {
  const fs::path out = Out("pictures");
  const ProcessResult run = RunPccbf({"replay", Bag(), "--out", out.string(), "--frames", "--video"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::size_t ticks = SplitLines(ReadBytes(out / "ticks.csv")).size() - 1;
  ASSERT_GT(ticks, 20u);
  const std::vector<std::string> frames = SortedFiles(out / "frames");
  ASSERT_EQ(frames.size(), ticks);
  EXPECT_EQ(frames.front(), "000000.png");
  EXPECT_FALSE(fs::exists(out / ".frames.partial"));
  const cv::Mat first = cv::imread((out / "frames" / frames.front()).string());
  EXPECT_EQ(first.cols, 1280);
  EXPECT_EQ(first.rows, 720);

  const fs::path video = out / "video.mp4";
  EXPECT_EQ(Probe(video, "stream=codec_name"), "h264");
  EXPECT_EQ(Probe(video, "stream=pix_fmt"), "yuv420p");
  EXPECT_EQ(Probe(video, "stream=nb_read_frames"), std::to_string(ticks));
  EXPECT_EQ(Probe(video, "stream=r_frame_rate"), "10/1");
  // One frame per tick at the planner's rate: the video lasts the replayed span
  // (the ticks start with the first depth frame, a few ms into the bag).
  const double duration_s = std::stod(Probe(video, "format=duration"));
  EXPECT_NEAR(duration_s, ticks * kPlannerPeriodS, 1e-6);
  EXPECT_NEAR(duration_s, kBagSeconds, kPlannerPeriodS);
  // +faststart: the index (moov) comes before the media data (mdat).
  const std::string bytes = ReadBytes(video);
  ASSERT_NE(bytes.find("mdat"), std::string::npos);
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));

  // The middle frame, decoded by ffmpeg, is a picture: many colours, not one.
  const fs::path middle = out / "middle.png";
  const ProcessResult decode =
      RunProcess({"/usr/bin/ffmpeg", "-v", "error", "-i", video.string(), "-vf",
                  "select=eq(n\\," + std::to_string(ticks / 2) + ")", "-frames:v", "1", middle.string()});
  ASSERT_EQ(decode.exit_code, 0) << decode.err;
  EXPECT_GT(ColourSpread(middle), 30.0) << "a picture has many colours, a blank one few";
}

TEST_F(Pictures, TwoReplaysGiveIdenticalPngFiles) {
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", Out("a").string(), "--frames", "--quiet"}).exit_code, 0);
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", Out("b").string(), "--frames", "--quiet"}).exit_code, 0);
  const std::vector<std::string> frames = SortedFiles(Out("a") / "frames");
  ASSERT_EQ(frames, SortedFiles(Out("b") / "frames"));
  ASSERT_FALSE(frames.empty());
  for (const std::string& frame : frames) {
    ASSERT_EQ(ReadBytes(Out("a") / "frames" / frame), ReadBytes(Out("b") / "frames" / frame)) << frame;
  }
  // The report too, and each event's frame is one of the frames.
  const std::string report = ReadBytes(Out("a") / "report.json");
  EXPECT_EQ(report, ReadBytes(Out("b") / "report.json"));
  std::smatch frame;
  for (auto at = report.cbegin(); std::regex_search(at, report.cend(), frame, std::regex("\"(frames/[0-9]+\\.png)\""));
       at = frame.suffix().first) {
    EXPECT_TRUE(fs::exists(Out("a") / frame[1].str())) << frame[1];
  }
}

// The DOM of `page` after its scripts ran, from Debian's headless Chromium.
std::string DumpDom(const std::string& url) {
  const ProcessResult run = RunProcess({"/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu",
                                        "--virtual-time-budget=5000", "--dump-dom", url},
                                       120.0);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return run.out;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST_F(Pictures, ReportHtmlOpensOfflineWithItsPlotsFramesAndAScrubberThatChangesTheTick) {
  const fs::path out = Out("html");
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", out.string(), "--frames", "--quiet"}).exit_code, 0);
  const std::string page = ReadBytes(out / "report.html");
  // Nothing is loaded from the network: no remote script, style, image or CSS url.
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "@import"}) {
    EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  }
  const std::string url = "file://" + (out / "report.html").string();

  const std::string at5 = DumpDom(url + "#tick=5");
  EXPECT_NE(at5.find("data-ready=\"yes\""), std::string::npos) << "the page's script ran to its end";
  // uPlot drew the five plots (one canvas each) and the summary table is filled.
  EXPECT_EQ(Count(at5, "<canvas"), 5u);
  EXPECT_NE(at5.find("planner ticks"), std::string::npos);
  // The sample bag has ground truth: the summary says so and gives the Table I metrics.
  EXPECT_NE(at5.find("minimum clearance (ground truth)"), std::string::npos);
  EXPECT_NE(at5.find("minimum distance to obstacles"), std::string::npos);
  EXPECT_NE(at5.find("smoothness"), std::string::npos);
  EXPECT_NE(at5.find("tick 5 at "), std::string::npos);
  EXPECT_NE(at5.find("src=\"frames/000005.png\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "frames" / "000005.png"));

  const std::string at20 = DumpDom(url + "#tick=20");
  EXPECT_NE(at20.find("tick 20 at "), std::string::npos);
  EXPECT_NE(at20.find("src=\"frames/000020.png\""), std::string::npos);
  EXPECT_EQ(at20.find("tick 5 at "), std::string::npos);

  // A screenshot is a picture, not a blank page.
  const fs::path shot = out / "screenshot.png";
  const ProcessResult run =
      RunProcess({"/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                  "--window-size=1280,1800", "--virtual-time-budget=5000", "--screenshot=" + shot.string(), url},
                 120.0);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_GT(ColourSpread(shot), 30.0) << "a picture has many colours, a blank one few";
}

TEST_F(Pictures, ResultsBagHoldsOneMessagePerTopicAndPlannedTickForRosbagInfo) {
  const fs::path out = Out("results");
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", out.string(), "--results-bag", "--quiet"}).exit_code, 0);
  std::size_t planned = 0;
  const std::vector<std::string> rows = SplitLines(ReadBytes(out / "ticks.csv"));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    // The third column, `planned`, is 1 or the reason the tick could not plan.
    const std::size_t second_comma = rows[i].find(',', rows[i].find(',') + 1);
    planned += rows[i].compare(second_comma + 1, 2, "1,") == 0;
  }
  ASSERT_GT(planned, 20u);
  EXPECT_FALSE(fs::exists(out / ".results.bag.partial"));
  // ROS's own tool reads it.
  const ProcessResult info = RunProcess({"/usr/bin/rosbag", "info", (out / "results.bag").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  for (const auto& [topic, type] : {std::pair{"/pccbf/path_predict", "nav_msgs/Path"},
                                    std::pair{"/pccbf/markers", "visualization_msgs/MarkerArray"},
                                    std::pair{"/pccbf/ftd_clouds", "sensor_msgs/PointCloud2"}}) {
    std::smatch match;
    ASSERT_TRUE(std::regex_search(info.out, match, std::regex(std::string(topic) + " +([0-9]+) msgs +: " + type)))
        << info.out;
    EXPECT_EQ(std::stoul(match[1]), planned) << topic;
  }
}

TEST_F(Pictures, HalfSpeedVideoLastsTwiceAsLong) {
  const fs::path out = Out("slow");
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", out.string(), "--video", "--video-speed", "0.5", "--quiet"}).exit_code,
            0);
  const std::size_t ticks = SplitLines(ReadBytes(out / "ticks.csv")).size() - 1;
  EXPECT_FALSE(fs::exists(out / "frames"));
  EXPECT_EQ(Probe(out / "video.mp4", "stream=r_frame_rate"), "5/1");
  EXPECT_NEAR(std::stod(Probe(out / "video.mp4", "format=duration")), 2.0 * ticks * kPlannerPeriodS, 1e-6);
}

TEST_F(Pictures, RenderAtTIsTheReplaysFrameOfTheLastTickBeforeT) {
  const fs::path replay = Out("frames-for-render");
  ASSERT_EQ(RunPccbf({"replay", Bag(), "--out", replay.string(), "--frames", "--quiet"}).exit_code, 0);
  const fs::path picture = Out("at.png");
  const ProcessResult render = RunPccbf({"render", Bag(), "--at", "2.05", "--out", picture.string()});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(render.err, match, std::regex("planner tick ([0-9]+) at bag time ([0-9.]+) s")))
      << render.err;
  const int tick = std::stoi(match[1]);
  // Ticks every 0.1 s from the first depth frame near the bag's start: 2.05 s
  // is just after tick 20.
  EXPECT_EQ(tick, 20);
  char name[16];
  std::snprintf(name, sizeof(name), "%06d.png", tick);
  EXPECT_EQ(ReadBytes(picture), ReadBytes(replay / "frames" / name));

  const fs::path top = Out("top.png");
  ASSERT_EQ(RunPccbf({"render", Bag(), "--at", "2.05", "--view", "top", "--out", top.string(), "--quiet"}).exit_code,
            0);
  const cv::Mat view = cv::imread(top.string());
  EXPECT_EQ(view.cols, 640);
  EXPECT_EQ(view.rows, 720 - 56);
  const cv::Mat full = cv::imread((replay / "frames" / name).string());
  EXPECT_EQ(cv::norm(view, full(cv::Rect(640, 0, 640, 664)), cv::NORM_INF), 0.0);
}

TEST_F(Pictures, RenderBeforeTheFirstTickAndFramesWithoutStagesAreClearErrors) {
  const ProcessResult early = RunPccbf({"render", Bag(), "--at", "0.001", "--out", Out("early.png").string()});
  EXPECT_EQ(early.exit_code, 1);
  EXPECT_NE(early.err.find("no depth frame on /zed2i/zed_node/depth/depth_registered "
                           "between 0.000000000 and 0.001"),
            std::string::npos)
      << early.err;
  EXPECT_FALSE(fs::exists(Out("early.png")));

  const ProcessResult view = RunPccbf({"render", Bag(), "--at", "1", "--view", "side", "--out", Out("x.png").string()});
  EXPECT_EQ(view.exit_code, 2);
  EXPECT_NE(view.err.find("--view"), std::string::npos) << view.err;

  const ProcessResult stages = RunPccbf({"replay", Bag(), "--out", Out("c").string(), "--no-stages", "--frames"});
  EXPECT_NE(stages.exit_code, 0);
  EXPECT_NE(stages.err.find("not --no-stages"), std::string::npos) << stages.err;
}

}  // namespace
}  // namespace pccbf::testing
