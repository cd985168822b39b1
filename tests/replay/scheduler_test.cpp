#include "replay/scheduler.hpp"

#include <gtest/gtest.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <string>
#include <vector>

#include "common/error.hpp"
#include "replay/bag_reader.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using pccbf::testing::FixtureBag;
using pccbf::testing::TempDir;

ros::Time Seconds(double s) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(SecondsToNs(s)));
  return time;
}

// Records each event as "time_ns kind source sequence [flags]".
class RecordingSink final : public EventSink {
 public:
  explicit RecordingSink(const std::vector<TimerSpec>& timers) : timers_(timers) {}
  void OnEvent(const ScheduledEvent& event) override {
    std::string line = std::to_string(event.time_ns) + " ";
    if (event.kind == ScheduledEvent::Kind::kTimer) {
      line += "timer " + timers_[event.timer_index].name;
    } else {
      line += "message " + event.message->topic;
    }
    line += " " + std::to_string(event.sequence);
    if (event.stamp_check == StampCheck::kDuplicate) line += " duplicate";
    if (event.stamp_check == StampCheck::kBackward) line += " backward";
    if (event.latched_from_before) line += " latched";
    lines.push_back(line);
  }
  std::vector<std::string> lines;

 private:
  const std::vector<TimerSpec>& timers_;
};

void WriteDepth(rosbag::Bag& bag, double receive_s, double stamp_s) {
  sensor_msgs::Image image;
  image.header.stamp = Seconds(stamp_s);
  image.header.frame_id = "optical";
  image.encoding = "32FC1";
  image.width = 3;
  image.height = 2;
  image.step = 12;
  image.data.assign(24, 0);
  bag.write("/depth", Seconds(receive_s), image);
}

void WriteOdom(rosbag::Bag& bag, double receive_s) {
  nav_msgs::Odometry odom;
  odom.header.stamp = Seconds(receive_s);
  odom.pose.pose.orientation.w = 1.0;
  bag.write("/odom", Seconds(receive_s), odom);
}

void WriteCmdVel(rosbag::Bag& bag, double receive_s) {
  geometry_msgs::Twist twist;
  twist.linear.x = 0.3;
  bag.write("/cmd_vel", Seconds(receive_s), twist);
}

// A bag with known receive times: depth at 10 Hz, odometry in between, one /cmd_vel.
std::string WriteKnownBag(const TempDir& dir) {
  const std::string path = (dir / "known.bag").string();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(rosbag::compression::LZ4);
  tf2_msgs::TFMessage tf_static;
  tf_static.transforms.resize(1);
  tf_static.transforms[0].header.frame_id = "base_link";
  tf_static.transforms[0].child_frame_id = "optical";
  tf_static.transforms[0].transform.rotation.w = 1.0;
  bag.write("/tf_static", Seconds(100.5), tf_static);
  WriteOdom(bag, 101.0);
  WriteDepth(bag, 101.0, 100.99);
  WriteOdom(bag, 101.05);
  WriteDepth(bag, 101.1, 101.09);
  WriteCmdVel(bag, 101.12);
  WriteOdom(bag, 101.15);
  WriteDepth(bag, 101.2, 101.19);
  bag.close();
  return path;
}

std::vector<std::string> RunOn(const std::string& path, const std::vector<TimerSpec>& timers,
                               const ScheduleOptions& options, ScheduleSummary* summary = nullptr) {
  BagReader reader(path);
  auto source = reader.Messages({});
  RecordingSink sink(timers);
  ScheduleSummary result = Scheduler(timers, options).Run(*source, sink);
  if (summary != nullptr) *summary = result;
  return sink.lines;
}

TEST(Scheduler, OrdersMessagesAndTimersByTheDocumentedRules) {
  TempDir dir;
  const std::string path = WriteKnownBag(dir);
  const std::vector<TimerSpec> timers{{"map", SecondsToNs(0.05), ""}, {"planner", SecondsToNs(0.1), ""}};
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  ScheduleSummary summary;
  const std::vector<std::string> lines = RunOn(path, timers, options, &summary);
  // Equal times: messages first (by topic name), then timers in the given order. Timers are
  // phase-locked to the first depth frame at 101.0 s and tick at exact multiples of the period.
  const std::vector<std::string> expected{
      "100500000000 message /tf_static 0",
      "101000000000 message /depth 0",
      "101000000000 message /odom 0",
      "101000000000 timer map 0",
      "101000000000 timer planner 0",
      "101050000000 message /odom 1",
      "101050000000 timer map 1",
      "101100000000 message /depth 1",
      "101100000000 timer map 2",
      "101100000000 timer planner 1",
      "101120000000 message /cmd_vel 0",
      "101150000000 message /odom 2",
      "101150000000 timer map 3",
      "101200000000 message /depth 2",
      "101200000000 timer map 4",
      "101200000000 timer planner 2",
  };
  EXPECT_EQ(lines, expected);
  EXPECT_EQ(summary.anchor_ns, 101000000000);
  EXPECT_EQ(summary.timer_ticks, (std::vector<std::uint64_t>{5, 3}));
  EXPECT_EQ(summary.topics.at("/odom").messages, 3u);
  EXPECT_EQ(summary.events, expected.size());
}

TEST(Scheduler, RecordedTimingTicksThePlannerAtTheFieldCommands) {
  TempDir dir;
  const std::string path = WriteKnownBag(dir);
  const std::vector<TimerSpec> timers{{"planner", 0, "/cmd_vel"}};
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  const std::vector<std::string> lines = RunOn(path, timers, options);
  const auto command = std::find(lines.begin(), lines.end(), "101120000000 message /cmd_vel 0");
  ASSERT_NE(command, lines.end());
  ASSERT_NE(command + 1, lines.end());
  EXPECT_EQ(*(command + 1), "101120000000 timer planner 0");
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& line) { return line.find("timer") != std::string::npos; }),
            1);
}

TEST(Scheduler, AWindowStartingMidBagStillDeliversLatchedTfStatic) {
  TempDir dir;
  const std::string path = WriteKnownBag(dir);
  const std::vector<TimerSpec> timers{{"planner", SecondsToNs(0.1), ""}};
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  options.window_begin_ns = SecondsToNs(101.06);
  options.latched_topics = {"/tf_static"};
  const std::vector<std::string> lines = RunOn(path, timers, options);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "101060000000 message /tf_static 0 latched");
  // The first depth frame inside the window anchors the timer.
  EXPECT_EQ(lines[1], "101100000000 message /depth 0");
  EXPECT_EQ(lines[2], "101100000000 timer planner 0");
  EXPECT_EQ(lines.back(), "101200000000 timer planner 1");
}

TEST(Scheduler, AWindowEndStopsMessagesAndTimers) {
  TempDir dir;
  const std::string path = WriteKnownBag(dir);
  const std::vector<TimerSpec> timers{{"map", SecondsToNs(0.05), ""}};
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  options.window_end_ns = SecondsToNs(101.11);
  const std::vector<std::string> lines = RunOn(path, timers, options);
  EXPECT_EQ(lines.back(), "101100000000 timer map 2");
}

TEST(Scheduler, CountsDuplicateAndBackwardHeaderStampsAndGaps) {
  TempDir dir;
  const std::string path = (dir / "stamps.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    // Receive times every 0.1 s with one 0.5 s hole; stamps: ok, ok, duplicate, backward, ok.
    const double receive[] = {1.0, 1.1, 1.2, 1.3, 1.4, 1.9};
    const double stamp[] = {0.95, 1.05, 1.05, 1.0, 1.35, 1.85};
    for (int i = 0; i < 6; ++i) WriteDepth(bag, receive[i], stamp[i]);
  }
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  ScheduleSummary summary;
  const std::vector<std::string> lines = RunOn(path, {}, options, &summary);
  EXPECT_EQ(lines[2], "1200000000 message /depth 2 duplicate");
  EXPECT_EQ(lines[3], "1300000000 message /depth 3 backward");
  const TopicCounts& counts = summary.topics.at("/depth");
  EXPECT_EQ(counts.duplicates, 1u);
  EXPECT_EQ(counts.backward, 1u);
  EXPECT_EQ(counts.gaps, 1u);
  EXPECT_EQ(counts.largest_gap_ns, SecondsToNs(0.5));
}

// The median period is the latest 64 periods': a topic that slows from 100 Hz to 10 Hz counts
// gaps only until the window has the new rate (about 32 of them), not for as long as its whole
// history would keep the old median (200 and more here); and a long topic costs no more per
// message than a short one.
TEST(Scheduler, GapsAreJudgedAgainstTheRecentMedianPeriod) {
  TempDir dir;
  const std::string path = (dir / "rates.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    double t_s = 1.0;
    for (int i = 0; i < 400; ++i, t_s += 0.01) WriteDepth(bag, t_s, t_s);
    for (int i = 0; i < 300; ++i, t_s += 0.1) WriteDepth(bag, t_s, t_s);
  }
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  ScheduleSummary summary;
  RunOn(path, {}, options, &summary);
  const TopicCounts& counts = summary.topics.at("/depth");
  EXPECT_GE(counts.gaps, 30u);
  EXPECT_LE(counts.gaps, 33u);
}

// A sink that answers each timer tick the way the closed loop does: it records which messages
// had been pushed when the tick fired.
class PushCountingSink final : public EventSink {
 public:
  explicit PushCountingSink(const std::size_t* pushed) : pushed_(pushed) {}
  void OnEvent(const ScheduledEvent& event) override {
    if (event.kind == ScheduledEvent::Kind::kTimer) pushed_at_tick.push_back(*pushed_);
    else ++delivered;
  }
  std::vector<std::size_t> pushed_at_tick;
  std::size_t delivered = 0;

 private:
  const std::size_t* pushed_;
};

TEST(Scheduler, RunFedMessageByMessageGivesTheSameEventsAndFiresTicksBeforeLaterMessagesExist) {
  TempDir dir;
  const std::string path = WriteKnownBag(dir);
  const std::vector<TimerSpec> timers{{"map", SecondsToNs(0.05), ""}, {"planner", SecondsToNs(0.1), ""}};
  ScheduleOptions options;
  options.anchor_topic = "/depth";
  const std::vector<std::string> pulled = RunOn(path, timers, options);

  std::vector<RawMessage> messages;
  BagReader reader(path);
  auto source = reader.Messages({});
  for (RawMessage message; source->Next(&message);) messages.push_back(message);

  const Scheduler scheduler(timers, options);
  RecordingSink sink(timers);
  ScheduleRun run(scheduler, sink);
  for (RawMessage& message : messages) {
    run.AdvanceTo(message.receive_ns);
    run.Push(message);
  }
  run.Finish();
  EXPECT_EQ(sink.lines, pulled);

  // Each tick fires as soon as AdvanceTo passes it: before any later message is pushed.
  std::size_t pushed = 0;
  PushCountingSink counting(&pushed);
  ScheduleRun live(scheduler, counting);
  for (RawMessage& message : messages) {
    live.AdvanceTo(message.receive_ns);
    live.Push(message);
    ++pushed;
  }
  live.Finish();
  // Ticks at 101.0 (x2, after the two messages at 101.0 once 101.05 is announced), 101.05,
  // 101.1 (x2), 101.15 and 101.2 (x2, at Finish).
  EXPECT_EQ(counting.pushed_at_tick, (std::vector<std::size_t>{3, 3, 4, 5, 5, 7, 8, 8}));
  EXPECT_EQ(counting.delivered, messages.size());
}

TEST(Scheduler, ReadsUnsortedChunksInTimeOrder) {
  BagReader reader(FixtureBag("example-unsorted-chunks.bag"));
  auto source = reader.Messages({});
  RecordingSink sink({});
  const ScheduleSummary summary = Scheduler({}, ScheduleOptions{}).Run(*source, sink);
  EXPECT_EQ(summary.out_of_order_receive, 0u);
  EXPECT_GT(summary.events, 0u);
  TimeNs previous = 0;
  for (const std::string& line : sink.lines) {
    const TimeNs time = std::stoll(line.substr(0, line.find(' ')));
    EXPECT_GE(time, previous);
    previous = time;
  }
}

TEST(Scheduler, RejectsANonPositivePeriod) {
  try {
    Scheduler({{"planner", 0, ""}}, ScheduleOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_STREQ(e.what(), "timer 'planner': period must be > 0 s, got 0 ns");
  }
}

}  // namespace
}  // namespace pccbf::replay
