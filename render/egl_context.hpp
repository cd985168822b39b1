#pragma once

/// @file
/// A headless OpenGL context with its own offscreen framebuffer, for machines with no display
/// and often no GPU (Mesa's llvmpipe renders in software there).
///
/// The context comes from EGL with no window system and no environment variable: a hardware
/// EGL device first (`EGL_EXT_platform_device`; a GPU such as NVIDIA's EGL device), else the
/// Mesa surfaceless platform (`EGL_PLATFORM_SURFACELESS_MESA`, llvmpipe without a GPU), else
/// any other EGL device. Pixels are byte-identical run to run on one renderer; another
/// renderer (a GPU) draws the same scene with small differences. It is an OpenGL 3.3
/// core-profile context that draws into a framebuffer object of its own (RGBA8 colour plus
/// 32-bit float depth renderbuffers), never into a window surface.
///
/// Usage:
/// @code
///   render::EglContext context;               // throws when no context can be had
///   context.MakeCurrent();
///   context.BindFramebuffer(640, 360);        // now draw with OpenGL
/// @endcode
///
/// Threads: an OpenGL context is current in one thread at a time. Call MakeCurrent() in the
/// thread that draws; every function below that touches GL makes the context current itself.

#include <memory>
#include <string>

namespace pccbf::render {

/// Owns one EGL display connection, one OpenGL 3.3+ core context and one offscreen
/// framebuffer. Move-only; the destructor releases all of them.
class EglContext {
 public:
  /// Creates the display, the context and makes it current in the calling thread.
  /// @throws pccbf::Error (kInput) naming the step that failed (no EGL display on either
  ///   platform, eglInitialize, no RGBA8/depth-24 config, eglBindAPI, no 3.3 core context,
  ///   eglMakeCurrent) with the EGL error code.
  EglContext();
  ~EglContext();
  EglContext(EglContext&&) noexcept;
  EglContext& operator=(EglContext&&) noexcept;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current in the calling thread (cheap when it already is).
  /// @throws pccbf::Error (kInput) when eglMakeCurrent fails.
  void MakeCurrent() const;

  /// Makes the context current and binds its offscreen framebuffer at the given size,
  /// (re)allocating the renderbuffers when the size changed, and sets the viewport to it.
  /// @param width_px, height_px  size in pixels, each in [1, GL_MAX_RENDERBUFFER_SIZE].
  /// @throws pccbf::Error (kConfig) for a size out of range, (kInput) when the framebuffer
  ///   is incomplete.
  void BindFramebuffer(int width_px, int height_px);

  /// Width and height of the framebuffer last bound (0 before the first BindFramebuffer).
  int framebuffer_width_px() const;
  int framebuffer_height_px() const;

  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const;
  /// GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& version() const;
  /// Which EGL platform gave the display: "surfaceless" or "device".
  const std::string& platform() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::render
