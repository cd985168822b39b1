#pragma once

// The GLSL of the procedural textures (render/surface_texture.hpp), pasted into the scene
// renderer's fragment shader. Only render/ .cpp files include this header.
//
// TextureFactor(code, q) is the brightness factor m of pattern `code` (SurfaceTexture::Pattern
// as an int) at the pattern-space point q = p_M / scale_m + o(seed).

namespace pccbf::render::internal {

inline constexpr const char* kSurfaceTextureGlsl = R"(
// A 3-D integer hash (a PCG-style mix of the three coordinates).
uint TextureHash(ivec3 cell) {
  uvec3 v = uvec3(cell) * 1664525u + 1013904223u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  v ^= v >> 16u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  return v.x ^ v.y ^ v.z;
}
float Lattice(ivec3 cell) { return float(TextureHash(cell) >> 8u) / 16777216.0; }
// Smoothly interpolated lattice noise in [0, 1).
float ValueNoise(vec3 p) {
  vec3 base = floor(p);
  vec3 f = p - base;
  vec3 w = f * f * (3.0 - 2.0 * f);
  ivec3 c = ivec3(base);
  float x00 = mix(Lattice(c), Lattice(c + ivec3(1, 0, 0)), w.x);
  float x10 = mix(Lattice(c + ivec3(0, 1, 0)), Lattice(c + ivec3(1, 1, 0)), w.x);
  float x01 = mix(Lattice(c + ivec3(0, 0, 1)), Lattice(c + ivec3(1, 0, 1)), w.x);
  float x11 = mix(Lattice(c + ivec3(0, 1, 1)), Lattice(c + ivec3(1, 1, 1)), w.x);
  return mix(mix(x00, x10, w.y), mix(x01, x11, w.y), w.z);
}
// Band-limited fractal noise, roughly zero-mean: octaves of equal amplitude from cells of 16
// units of p down to 1/32, each faded out as its cells shrink below two pixels (footprint is
// the change of p across one pixel), so that no octave aliases and the contrast at the pixel
// scale is about the same at every distance.
float Fractal(vec3 p, float footprint) {
  float sum = 0.0;
  float frequency = 1.0 / 16.0;
  for (int octave = 0; octave < 10; ++octave) {
    float fade = clamp(1.0 / (frequency * footprint) - 1.5, 0.0, 1.0);
    if (fade <= 0.0) break;
    sum += fade * (ValueNoise(p * frequency + vec3(float(octave) * 17.0)) - 0.5);
    frequency *= 2.0;
  }
  return sum;
}
float TextureFactor(int code, vec3 q) {
  float footprint = max(max(fwidth(q.x), fwidth(q.y)), fwidth(q.z));
  if (code == 1) return clamp(1.0 + 0.6 * Fractal(q, footprint), 0.3, 1.7);
  if (code == 2) {
    vec3 stretch = vec3(1.0, 1.0, 0.15);
    float ring = fract(1.5 * (q.x + 0.6 * q.y) + 1.5 * Fractal(q * stretch, footprint));
    float grain = Fractal(q * vec3(4.0, 4.0, 0.3), 4.0 * footprint);
    return clamp(0.6 + 0.5 * smoothstep(0.0, 0.5, ring) * smoothstep(1.0, 0.6, ring) + 0.4 * grain,
                 0.3, 1.7);
  }
  if (code == 3) {
    vec3 t = abs(fract(q * 8.0) - 0.5) * 2.0;
    float thread = max(max(min(t.x, t.y), min(t.y, t.z)), min(t.x, t.z));
    float weave = clamp(1.0 / (8.0 * footprint) - 1.5, 0.0, 1.0) * (thread - 0.5);
    return clamp(1.0 + 0.4 * weave + 0.5 * Fractal(q, footprint), 0.3, 1.7);
  }
  if (code == 4) {
    ivec3 c = ivec3(floor(q));
    return ((c.x + c.y + c.z) & 1) == 0 ? 0.45 : 1.25;
  }
  return 1.0;
}
)";

}  // namespace pccbf::render::internal
