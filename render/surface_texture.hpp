#pragma once

/// @file
/// Procedural surface textures for the scene renderer, so that a stereo matcher has
/// something to match on the surfaces it sees.
///
/// A texture is a solid (3-D) pattern evaluated in the fragment shader at the surface point's
/// position in its mesh frame M, p_M (metres), so it needs no texture coordinates, covers every
/// face of a box or cylinder without seams and moves with the mesh. The pattern multiplies the
/// mesh colour (the albedo) before shading:
///     albedo = color * m(p_M / scale_m + o(seed)),
/// where m is the pattern's brightness factor (in [0.3, 1.7]; plain is 1) and o(seed) is an
/// offset in [0, 256)^3 of the pattern's own space drawn from the seed by splitmix64 on the
/// CPU (TextureOffset), so two seeds give unrelated looks of the same pattern. The patterns:
/// - plain: m = 1, no texture (a painted wall: stereo cannot match it);
/// - noise: band-limited fractal value noise (lattice noise from an integer hash): octaves of
///   equal amplitude with cells from 16 scale_m down to scale_m / 32, each faded out where its
///   cells are under two pixels wide (no aliasing), so the contrast a matcher sees is about the
///   same from near and far;
/// - wood: bands of growth rings bent by that noise, stretched along the mesh's z, with grain;
/// - fabric: a woven grid of threads scale_m / 8 apart (faded out when too fine) over the noise;
/// - checker: cubes of edge scale_m alternately dark and light (not band-limited).
/// The shader uses only integer hashing and float arithmetic, so one machine renders the same
/// bytes for the same scene every time.

#include <array>
#include <cstdint>
#include <string>

namespace pccbf::render {

/// One surface's texture.
struct SurfaceTexture {
  /// The patterns above, in the order of their shader codes (0..4).
  enum class Pattern { kPlain, kNoise, kWood, kFabric, kChecker };
  Pattern pattern = Pattern::kPlain;
  double scale_m = 0.1;    ///< Size of the pattern's features, metres, > 0.
  std::uint64_t seed = 0;  ///< Picks one look of the pattern (TextureOffset).
};

/// "plain", "noise", "wood", "fabric" or "checker".
const char* TexturePatternName(SurfaceTexture::Pattern pattern);

/// The pattern named `name` (one of TexturePatternName's), or false if there is none.
bool ParseTexturePattern(const std::string& name, SurfaceTexture::Pattern* pattern);

/// The seed's offset o(seed) of the pattern space, each coordinate in [0, 256).
std::array<float, 3> TextureOffset(std::uint64_t seed);

}  // namespace pccbf::render
