#include "replay/internal/bag_index.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include <fstream>
#include <string>

#include "replay/internal/bag_records.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay::internal {
namespace {

// This process's resident pages of mapped files (RssFile in /proc/self/status), kB.
long ResidentFileKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("RssFile:", 0) == 0) return std::stol(line.substr(8));
  }
  return -1;
}

// Reading the index touches each chunk twice, its header and the index records after it; the
// kernel maps 64 KB around each touch. Kept, that made a replay's resident size grow with the
// bag (a 120 s sample: 155 MB against 51 MB for 20 s); the index build lets them go.
TEST(BuildBagIndex, LeavesNoChunkResidentInMemory) {
  testing::TempDir dir;
  const std::string path = (dir / "chunks.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.setChunkThreshold(48 * 1024);
    std_msgs::String text;
    text.data.assign(10000, 'x');
    for (int i = 0; i < 1600; ++i) {
      ros::Time stamp;
      stamp.fromNSec(1000000000ull + 10000000ull * static_cast<std::uint64_t>(i));
      bag.write("/text", stamp, text);
    }
  }
  const FileRecordSource file(path);
  ASSERT_TRUE(file.is_open());
  const long before_kb = ResidentFileKb();
  const BagIndex index = BuildBagIndex(file);
  const long after_kb = ResidentFileKb();
  ASSERT_TRUE(index.from_index_section);
  ASSERT_GT(index.chunks.size(), 250u);  // 16 MB in chunks of some 60 KB.
  EXPECT_LT(after_kb - before_kb, 1024) << "of a " << file.size() / 1024 << " kB file";
}

}  // namespace
}  // namespace pccbf::replay::internal
