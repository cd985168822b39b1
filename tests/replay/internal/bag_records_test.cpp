#include "replay/internal/bag_records.hpp"

#include <bzlib.h>
#include <gtest/gtest.h>
#include <lz4frame.h>

#include <string>
#include <vector>

namespace pccbf::replay::internal {
namespace {

// `size` bytes of a pattern that compresses well but not to nothing.
std::string Pattern(std::size_t size) {
  std::string bytes(size, '\0');
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<char>((i / 7) % 13);
  return bytes;
}

std::string Lz4Frame(const std::string& bytes) {
  LZ4F_preferences_t preferences{};
  preferences.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
  std::string frame(LZ4F_compressFrameBound(bytes.size(), &preferences), '\0');
  frame.resize(LZ4F_compressFrame(frame.data(), frame.size(), bytes.data(), bytes.size(), &preferences));
  return frame;
}

std::string Bz2(std::string bytes) {
  unsigned int size = static_cast<unsigned int>(bytes.size() + bytes.size() / 100 + 600);
  std::string out(size, '\0');
  EXPECT_EQ(BZ2_bzBuffToBuffCompress(out.data(), &size, bytes.data(), static_cast<unsigned int>(bytes.size()), 9, 0, 0),
            BZ_OK);
  out.resize(size);
  return out;
}

TEST(DecompressChunk, GivesBackWhatWasCompressed) {
  const std::string original = Pattern(70001);
  for (const auto& [compression, data] :
       std::vector<std::pair<std::string, std::string>>{{"lz4", Lz4Frame(original)}, {"bz2", Bz2(original)}}) {
    SCOPED_TRACE(compression);
    ChunkBytes chunk;
    std::string why;
    ASSERT_TRUE(DecompressChunk(compression, data, 70001, &chunk, &why)) << why;
    EXPECT_EQ(chunk.view(), original);
  }
}

// A chunk header is a number from the file: a forged uncompressed size must be refused or
// found out, not allocated. Each refusal names the numbers.
TEST(DecompressChunk, AForgedUncompressedSizeIsRefusedNotAllocated) {
  const std::string original = Pattern(70001);
  const std::string lz4 = Lz4Frame(original);
  ChunkBytes chunk;
  std::string why;
  EXPECT_FALSE(DecompressChunk("lz4", lz4, 4000000000u, &chunk, &why));
  EXPECT_EQ(why, "a chunk that says it holds 4000000000 bytes, over the limit of 1073741824 bytes");
  // 255 times the frame, plus its headers, is all that lz4 can give.
  const std::uint32_t too_much = static_cast<std::uint32_t>(255 * lz4.size() + 65);
  EXPECT_FALSE(DecompressChunk("lz4", lz4, too_much, &chunk, &why));
  EXPECT_EQ(why, "an lz4 chunk of " + std::to_string(lz4.size()) + " bytes that says it holds " +
                     std::to_string(too_much) + ", more than lz4 can expand to");
  // bz2 has no such bound: it grows its output as it decompresses and finds the data short.
  const std::string bz2 = Bz2(original);
  EXPECT_FALSE(DecompressChunk("bz2", bz2, 900000000u, &chunk, &why));
  EXPECT_EQ(why, "a bz2 chunk that does not decompress (70001 bytes where the chunk says 900000000)");
  EXPECT_FALSE(DecompressChunk("bz2", bz2, 70000, &chunk, &why));
  EXPECT_EQ(why, "a bz2 chunk that does not decompress (70001+ bytes where the chunk says 70000)");
  EXPECT_FALSE(DecompressChunk("bz2", bz2.substr(0, bz2.size() / 2), 70001, &chunk, &why));
  EXPECT_EQ(why.rfind("a bz2 chunk that does not decompress (", 0), 0u) << why;
}

}  // namespace
}  // namespace pccbf::replay::internal
