#include "render/surface_texture.hpp"

namespace pccbf::render {
namespace {

constexpr const char* kNames[] = {"plain", "noise", "wood", "fabric", "checker"};

// splitmix64's output function.
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

const char* TexturePatternName(SurfaceTexture::Pattern pattern) { return kNames[static_cast<int>(pattern)]; }

bool ParseTexturePattern(const std::string& name, SurfaceTexture::Pattern* pattern) {
  for (int i = 0; i < 5; ++i) {
    if (name == kNames[i]) {
      *pattern = static_cast<SurfaceTexture::Pattern>(i);
      return true;
    }
  }
  return false;
}

std::array<float, 3> TextureOffset(std::uint64_t seed) {
  std::array<float, 3> offset{};
  std::uint64_t state = seed;
  for (float& coordinate : offset) {
    state += 0x9e3779b97f4a7c15ULL;
    // The top 16 bits as a whole number, then 8 fractional bits: exact in a float.
    coordinate = static_cast<float>(Mix(state) >> 40) / 65536.0f;
  }
  return offset;
}

}  // namespace pccbf::render
