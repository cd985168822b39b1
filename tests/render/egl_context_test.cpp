#include "render/egl_context.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>

#include "common/error.hpp"

namespace pccbf::render {
namespace {

// Parses "MAJOR.MINOR ..." from a GL_VERSION string.
std::pair<int, int> GlVersion(const std::string& text) {
  int major = 0;
  int minor = 0;
  std::sscanf(text.c_str(), "%d.%d", &major, &minor);
  return {major, minor};
}

TEST(EglContext, CreatesHeadlessCoreContextOfAtLeast33) {
  EglContext context;
  EXPECT_FALSE(context.renderer().empty());
  const auto [major, minor] = GlVersion(context.version());
  EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << context.version();
  EXPECT_NE(context.version().find("Core Profile"), std::string::npos) << context.version();
  // No X and no /dev/dri here: the display must come from a headless platform.
  EXPECT_TRUE(context.platform() == "surfaceless" || context.platform() == "device")
      << context.platform();
}

TEST(EglContext, FramebufferTakesAtypicalSizesAndRemembersThem) {
  EglContext context;
  EXPECT_EQ(context.framebuffer_width_px(), 0);
  context.BindFramebuffer(161, 97);
  EXPECT_EQ(context.framebuffer_width_px(), 161);
  EXPECT_EQ(context.framebuffer_height_px(), 97);
  context.BindFramebuffer(1, 3);
  EXPECT_EQ(context.framebuffer_width_px(), 1);
  EXPECT_EQ(context.framebuffer_height_px(), 3);
}

TEST(EglContext, RejectsEmptyFramebufferWithItsSize) {
  EglContext context;
  try {
    context.BindFramebuffer(0, 97);
    FAIL() << "a 0-pixel framebuffer was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_NE(std::string(e.what()).find("size 0x97 px is outside [1, "), std::string::npos)
        << e.what();
  }
}

TEST(EglContext, TwoContextsAndAMovedOneStayUsable) {
  EglContext first;
  EglContext second;
  first.BindFramebuffer(8, 8);
  second.BindFramebuffer(16, 4);
  EglContext moved = std::move(first);
  moved.BindFramebuffer(5, 7);
  EXPECT_EQ(moved.framebuffer_width_px(), 5);
  EXPECT_EQ(second.framebuffer_width_px(), 16);
}

}  // namespace
}  // namespace pccbf::render
