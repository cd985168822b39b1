// The malformed-bag corpus: bags broken the ways field recordings break (cut by a crash,
// damaged chunks, a missing or wrong index, forged image sizes, wrong encodings, NaN and inf,
// stamps out of order, missing topics, bad camera_info, colour on the depth topic, a million
// tiny messages, definitions that disagree with their MD5), each generated here with the real
// rosbag C++ API and run through `pccbf info`, `replay` and `regress` as binaries. For every
// case each command ends within its bound, by exit code 0, 1 or 2 and never by a signal; an
// error is one line naming the bag; a replay that read only part of the bag says so and marks
// report.json incomplete; a replay that could use no depth frame is an error naming the bag.

#include <gtest/gtest.h>
#include <std_msgs/UInt8.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "replay/internal/bag_index.hpp"
#include "replay/internal/bag_records.hpp"
#include "samples/internal/detection_array_message.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

// Each command on these small bags takes about a second; far past this it hangs.
constexpr double kBoundS = 60.0;

constexpr char kDepthTopic[] = "/zed2i/zed_node/depth/depth_registered";

// The intact recording every byte-level case damages: 12 frames of 64x36 in lz4 chunks of
// about 4 KB, so that cuts and damage hit many chunks.
ZedBagOptions IntactOptions() {
  ZedBagOptions options;
  options.num_frames = 12;
  options.cmd_vel = true;
  options.compression = rosbag::compression::LZ4;
  options.chunk_threshold = 4096;
  return options;
}

// What a replay of a case must end with.
enum class Outcome {
  kComplete,    // Exit 0, report.json "complete": true.
  kIncomplete,  // Exit 0 with the unread parts named, report.json "complete": false; or, when
                // what remains holds no usable depth frame, exit 1 naming the bag.
  kRefused,     // Exit 1, one line naming the bag and `message`.
};

struct CorpusCase {
  std::string name;
  std::function<void(const fs::path& bag, const fs::path& intact)> write;
  Outcome outcome;
  std::string message;  // Expected in the error line (kRefused) or on stderr (otherwise).
};

ZedBagOptions With(std::function<void(ZedBagOptions*)> edit) {
  ZedBagOptions options = IntactOptions();
  edit(&options);
  return options;
}

void WriteWith(const fs::path& bag, std::function<void(ZedBagOptions*)> edit) { WriteZedBag(bag, With(edit)); }

// The intact bag's bytes with the 16 bytes in the middle of every third chunk's data replaced
// by bytes from a seeded generator: lz4's content checksums catch every such change.
std::string WithDamagedChunks(const fs::path& intact) {
  std::string bytes = ReadBytes(intact);
  const replay::internal::FileRecordSource file(intact.string());
  const std::vector<replay::internal::BagChunk> chunks = replay::internal::BuildBagIndex(file).chunks;
  std::mt19937 random(19);
  for (std::size_t i = 1; i < chunks.size(); i += 3) {
    for (int b = 0; b < 16; ++b)
      bytes[chunks[i].data_offset + chunks[i].data_len / 2 + b] = static_cast<char>(random());
  }
  return bytes;
}

// The bag header's index_pos set to `index_pos`.
std::string WithIndexPos(std::string bytes, std::uint64_t index_pos) {
  const std::size_t field = bytes.find("index_pos=");
  for (int i = 0; i < 8; ++i) bytes[field + 10 + i] = static_cast<char>((index_pos >> (8 * i)) & 0xff);
  return bytes;
}

std::vector<CorpusCase> Corpus() {
  std::vector<CorpusCase> corpus;
  // Cut by a crash or a full disk, from inside the magic line to just short of the end.
  for (const double fraction : {0.0005, 0.002, 0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 0.999}) {
    corpus.push_back({"cut_at_" + std::to_string(static_cast<int>(fraction * 1000)) + "_permille",
                      [fraction](const fs::path& bag, const fs::path& intact) {
                        CopyPrefix(intact, bag, static_cast<std::size_t>(fraction * fs::file_size(intact)));
                      },
                      Outcome::kIncomplete, ""});
  }
  corpus.push_back({"damaged_chunks",
                    [](const fs::path& bag, const fs::path& intact) { WriteBytes(bag, WithDamagedChunks(intact)); },
                    Outcome::kIncomplete, "unreadable part(s)"});
  corpus.push_back(
      {"no_index",
       [](const fs::path& bag, const fs::path& intact) { WriteBytes(bag, WithoutIndexPos(ReadBytes(intact))); },
       Outcome::kComplete, ""});
  corpus.push_back({"index_pos_into_a_chunk",
                    [](const fs::path& bag, const fs::path& intact) {
                      WriteBytes(bag, WithIndexPos(ReadBytes(intact), fs::file_size(intact) / 2));
                    },
                    Outcome::kComplete, ""});
  corpus.push_back({"index_pos_past_the_end",
                    [](const fs::path& bag, const fs::path& intact) {
                      WriteBytes(bag, WithIndexPos(ReadBytes(intact), std::uint64_t{1} << 40));
                    },
                    Outcome::kComplete, ""});
  corpus.push_back({"zero_size_depth",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_depth = [](int, sensor_msgs::Image* d) {
                          d->width = d->height = d->step = 0;
                          d->data.clear();
                        };
                      });
                    },
                    Outcome::kRefused, "no usable depth frame on " + std::string(kDepthTopic)});
  // The known case of issue 19: every depth frame forged, camera_info all NaN.
  corpus.push_back({"forged_depth_size_and_nan_camera_info",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_depth = [](int, sensor_msgs::Image* d) {
                          d->width = d->height = 100000;
                          d->step = 400000;
                          d->data.assign(10, 0);
                        };
                        o->edit_camera_info = [](int, sensor_msgs::CameraInfo* info) {
                          info->K.fill(std::numeric_limits<double>::quiet_NaN());
                        };
                      });
                    },
                    Outcome::kRefused, "no usable depth frame on " + std::string(kDepthTopic)});
  corpus.push_back({"depth_encoding_mono16",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_depth = [](int, sensor_msgs::Image* d) { d->encoding = "mono16"; };
                      });
                    },
                    Outcome::kRefused, "encoding mono16"});
  corpus.push_back({"colour_on_the_depth_topic",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_depth = [](int, sensor_msgs::Image* d) {
                          d->encoding = "bgra8";
                          d->data.assign(d->data.size(), 128);
                        };
                      });
                    },
                    Outcome::kRefused, "encoding bgra8 is a colour encoding"});
  corpus.push_back({"nan_and_inf_depth",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_depth = [](int k, sensor_msgs::Image* d) {
                          const float values[] = {std::numeric_limits<float>::quiet_NaN(),
                                                  std::numeric_limits<float>::infinity(),
                                                  -std::numeric_limits<float>::infinity(), 1.5f};
                          auto* depth = reinterpret_cast<float*>(d->data.data());
                          for (std::size_t i = 0; i < d->data.size() / 4; ++i) depth[i] = values[(i + k) % 4];
                        };
                      });
                    },
                    Outcome::kComplete, ""});
  corpus.push_back({"backward_and_duplicate_stamps",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        // Header stamps 0, 1, 1, 0, 3, 4, 4, 3, ... frames apart: some repeat, some go back.
                        const ZedBagOptions timing = *o;
                        o->edit_depth = [timing](int k, sensor_msgs::Image* d) {
                          const int order[] = {0, 1, 1, 0};
                          d->header.stamp = ZedFrameTime(timing, k - k % 4 + order[k % 4]);
                        };
                        o->edit_camera_info = [timing](int k, sensor_msgs::CameraInfo* info) {
                          info->header.stamp = ZedFrameTime(timing, k / 2);
                        };
                      });
                    },
                    Outcome::kComplete, ""});
  corpus.push_back(
      {"no_depth_topic",
       [](const fs::path& bag, const fs::path&) { WriteWith(bag, [](ZedBagOptions* o) { o->depth = false; }); },
       Outcome::kRefused, "depth"});
  corpus.push_back(
      {"no_odometry",
       [](const fs::path& bag, const fs::path&) { WriteWith(bag, [](ZedBagOptions* o) { o->odom = false; }); },
       Outcome::kRefused, "pose"});
  corpus.push_back(
      {"no_camera_info",
       [](const fs::path& bag, const fs::path&) { WriteWith(bag, [](ZedBagOptions* o) { o->camera_info = false; }); },
       // The configured intrinsics are the ZED2i's 640x360, the frames 64x36.
       Outcome::kRefused, "record camera_info at the depth resolution or set camera.* to match"});
  corpus.push_back({"camera_info_all_zero",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_camera_info = [](int, sensor_msgs::CameraInfo* info) { info->K.fill(0.0); };
                      });
                    },
                    // The camera model waits for a camera_info that never decodes, and says so.
                    Outcome::kRefused,
                    "waited for the camera model (/zed2i/zed_node/depth/camera_info: 12 received, 0 decoded; first "
                    "failure: /zed2i/zed_node/depth/camera_info at 100.000000000 s: "});
  corpus.push_back({"camera_info_nan",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions* o) {
                        o->edit_camera_info = [](int, sensor_msgs::CameraInfo* info) {
                          info->K[0] = std::numeric_limits<double>::quiet_NaN();
                        };
                      });
                    },
                    Outcome::kRefused,
                    "waited for the camera model (/zed2i/zed_node/depth/camera_info: 12 received, 0 decoded; first "
                    "failure: /zed2i/zed_node/depth/camera_info at 100.000000000 s: "});
  corpus.push_back({"depth_md5_disagrees_with_its_definition",
                    [](const fs::path& bag, const fs::path& intact) {
                      // The depth frames of the intact bag re-declared with another MD5.
                      WriteWith(bag, [](ZedBagOptions* o) { o->depth = false; });
                      rosbag::Bag out(bag.string(), rosbag::bagmode::Append);
                      const ZedBagOptions options = IntactOptions();
                      for (int k = 0; k < options.num_frames; ++k) {
                        const ros::Time stamp = ZedFrameTime(options, k);
                        HandMadeMessage forged = WithBytes<sensor_msgs::Image>(
                            Serialize(MakeImage(stamp, "32FC1", 64, 36, 0, "zed2i_left_camera_optical_frame")));
                        forged.md5sum = "0123456789abcdef0123456789abcdef";
                        out.write(kDepthTopic, stamp, forged);
                      }
                      static_cast<void>(intact);
                    },
                    Outcome::kRefused, "no usable depth frame on " + std::string(kDepthTopic)});
  corpus.push_back({"detections_definition_disagrees_with_its_md5",
                    [](const fs::path& bag, const fs::path&) {
                      // Person boxes whose stored definition hashes to another MD5 than the one
                      // declared: skipped and named, the run goes on without them.
                      WriteWith(bag, [](ZedBagOptions*) {});
                      rosbag::Bag out(bag.string(), rosbag::bagmode::Append);
                      const ZedBagOptions options = IntactOptions();
                      namespace detections = samples::internal;
                      for (int k = 0; k < options.num_frames; ++k) {
                        Detections2D boxes;
                        boxes.stamp_ns = static_cast<TimeNs>(ZedFrameTime(options, k).toNSec());
                        boxes.boxes.push_back({10.0, 5.0, 8.0, 20.0, 0.9, 0});
                        const HandMadeMessage forged{
                            detections::kDetection2DArrayType, "00000000000000000000000000000000",
                            detections::Detection2DArrayDefinition(),
                            detections::SerializeDetections(boxes, "zed2i_left_camera_frame", 0).bytes};
                        out.write("/yolo_detector/detected_bounding_boxes", ZedFrameTime(options, k), forged);
                      }
                    },
                    Outcome::kComplete,
                    "MD5 00000000000000000000000000000000 does not match the stored definition of "
                    "vision_msgs/Detection2DArray"});
  corpus.push_back({"a_million_tiny_messages",
                    [](const fs::path& bag, const fs::path&) {
                      WriteWith(bag, [](ZedBagOptions*) {});
                      rosbag::Bag out(bag.string(), rosbag::bagmode::Append);
                      out.setCompression(rosbag::compression::LZ4);
                      const ZedBagOptions options = IntactOptions();
                      const std::uint64_t begin_ns = ZedFrameTime(options, 0).toNSec();
                      const std::uint64_t span_ns = ZedFrameTime(options, options.num_frames - 1).toNSec() - begin_ns;
                      std_msgs::UInt8 tiny;
                      constexpr int kCount = 1000000;
                      for (int i = 0; i < kCount; ++i) {
                        ros::Time stamp;
                        stamp.fromNSec(begin_ns + span_ns * static_cast<std::uint64_t>(i) / kCount);
                        tiny.data = static_cast<std::uint8_t>(i);
                        out.write("/tiny", stamp, tiny);
                      }
                    },
                    Outcome::kComplete, ""});
  return corpus;
}

// The intact bag and the golden of its replay, shared by every case.
class MalformedBags : public ::testing::TestWithParam<CorpusCase> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    WriteZedBag(Intact(), IntactOptions());
    const ProcessResult saved = RunPccbf({"replay", Intact().string(), "--out", (*dir_ / "intact").string(),
                                          "--save-golden", Golden().string(), "--quiet"});
    ASSERT_EQ(saved.exit_code, 0) << saved.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Intact() { return *dir_ / "intact.bag"; }
  static fs::path Golden() { return *dir_ / "intact.json"; }

  // Runs pccbf and checks what every command on every case must do: end within the bound by an
  // exit code, not a signal.
  static ProcessResult Run(const std::vector<std::string>& args) {
    const auto begin = std::chrono::steady_clock::now();
    ProcessResult run = RunPccbf(args, kBoundS);
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    EXPECT_FALSE(run.timed_out) << args[0] << " ran past " << kBoundS << " s";
    EXPECT_EQ(run.signal, 0) << args[0] << ": " << run.err;
    EXPECT_GE(run.exit_code, 0) << args[0];
    EXPECT_LE(run.exit_code, 2) << args[0] << ": " << run.err;
    RecordProperty(args[0] + "_s", std::to_string(took_s));
    return run;
  }

  // An error: exactly one line, "pccbf: error: BAG: ...".
  static void ExpectOneLineErrorNaming(const ProcessResult& run, const fs::path& bag) {
    const std::vector<std::string> lines = SplitLines(run.err);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.back().rfind("pccbf: error: " + bag.string() + ": ", 0), 0u) << run.err;
  }

  static TempDir* dir_;
};

TempDir* MalformedBags::dir_ = nullptr;

TEST_P(MalformedBags, EveryCommandEndsInTimeWithAClearOutcome) {
  const CorpusCase& c = GetParam();
  const fs::path bag = *dir_ / (c.name + ".bag");
  c.write(bag, Intact());
  const fs::path out = *dir_ / c.name;

  const ProcessResult info = Run({"info", bag.string()});
  if (info.exit_code != 0) ExpectOneLineErrorNaming(info, bag);

  const ProcessResult replay = Run({"replay", bag.string(), "--out", out.string()});
  const std::string report = fs::exists(out / "report.json") ? ReadBytes(out / "report.json") : "";
  switch (c.outcome) {
    case Outcome::kComplete:
      EXPECT_EQ(replay.exit_code, 0) << replay.err;
      EXPECT_NE(report.find("\"complete\": true"), std::string::npos) << report;
      break;
    case Outcome::kIncomplete:
      if (replay.exit_code == 0) {
        EXPECT_NE(replay.err.find("warning: " + bag.string() + ": "), std::string::npos) << replay.err;
        EXPECT_NE(replay.err.find("incomplete:"), std::string::npos) << replay.err;
        EXPECT_NE(report.find("\"complete\": false"), std::string::npos) << report;
      } else {
        EXPECT_EQ(replay.exit_code, 1) << replay.err;
        ExpectOneLineErrorNaming(replay, bag);
      }
      break;
    case Outcome::kRefused:
      EXPECT_EQ(replay.exit_code, 1) << replay.err;
      ExpectOneLineErrorNaming(replay, bag);
      EXPECT_TRUE(report.empty()) << "a refused run leaves no report";
      break;
  }
  if (!c.message.empty()) EXPECT_NE(replay.err.find(c.message), std::string::npos) << replay.err;

  // A complete replay is deterministic: the same bytes again.
  if (replay.exit_code == 0) {
    const ProcessResult again = Run({"replay", bag.string(), "--out", out.string(), "--force", "--quiet"});
    EXPECT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(ReadBytes(out / "report.json"), report);
  }

  // regress: 0 only for the cases whose replay is the intact one's; else 1 naming the bag.
  const ProcessResult regress = Run({"regress", bag.string(), "--golden", Golden().string(), "--quiet"});
  EXPECT_NE(regress.exit_code, 2) << regress.err;
  if (regress.exit_code != 0) EXPECT_NE(regress.err.find(bag.string()), std::string::npos) << regress.err;
  if (c.outcome == Outcome::kRefused) EXPECT_EQ(regress.exit_code, 1) << regress.err;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedBags, ::testing::ValuesIn(Corpus()),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) { return info.param.name; });

}  // namespace
}  // namespace pccbf::testing
