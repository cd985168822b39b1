#include "render/egl_context.hpp"

#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "common/error.hpp"

namespace pccbf::render {
namespace {

std::string EglErrorText() {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%04X", static_cast<unsigned>(eglGetError()));
  return std::string("EGL error ") + buffer;
}

[[noreturn]] void ThrowEglFailure(const std::string& step) {
  ThrowInputError("headless OpenGL: " + step + " failed (" + EglErrorText() + ")");
}

// True when EGL lists `device` as a software renderer (Mesa's llvmpipe device).
bool IsSoftwareDevice(EGLDeviceEXT device) {
  const auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query_string == nullptr) return false;
  const char* extensions = query_string(device, EGL_EXTENSIONS);
  return extensions != nullptr && std::strstr(extensions, "EGL_MESA_device_software") != nullptr;
}

// The first display that initialises, in this order: a hardware EGL device (a GPU, e.g.
// NVIDIA's EGL device, with no display server and no environment variable), Mesa's
// surfaceless platform (llvmpipe on a machine without a GPU), then any other EGL device.
EGLDisplay OpenDisplay(std::string* platform) {
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) {
    ThrowInputError(
        "headless OpenGL: eglGetPlatformDisplayEXT is missing (EGL_EXT_platform_base "
        "unsupported by this EGL)");
  }
  EGLint major = 0;
  EGLint minor = 0;
  const auto open = [&](EGLenum kind, void* native) {
    EGLDisplay display = get_platform_display(kind, native, nullptr);
    return display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor) == EGL_TRUE ? display
                                                                                           : EGL_NO_DISPLAY;
  };
  constexpr EGLint kMaxDevices = 16;
  EGLDeviceEXT devices[kMaxDevices] = {};
  EGLint num_devices = 0;
  const auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (query_devices == nullptr || query_devices(kMaxDevices, devices, &num_devices) != EGL_TRUE) num_devices = 0;
  for (EGLint i = 0; i < num_devices; ++i) {
    if (IsSoftwareDevice(devices[i])) continue;
    if (EGLDisplay display = open(EGL_PLATFORM_DEVICE_EXT, devices[i]); display != EGL_NO_DISPLAY) {
      *platform = "device";
      return display;
    }
  }
  if (EGLDisplay display = open(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY); display != EGL_NO_DISPLAY) {
    *platform = "surfaceless";
    return display;
  }
  const std::string surfaceless_error = EglErrorText();
  for (EGLint i = 0; i < num_devices; ++i) {
    if (EGLDisplay display = open(EGL_PLATFORM_DEVICE_EXT, devices[i]); display != EGL_NO_DISPLAY) {
      *platform = "device";
      return display;
    }
  }
  ThrowInputError(
      "headless OpenGL: no EGL display: the surfaceless Mesa platform failed (" +
      surfaceless_error + ") and the device platform gave none (" + EglErrorText() + ")");
}

}  // namespace

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint framebuffer = 0;
  GLuint color_buffer = 0;
  GLuint depth_buffer = 0;
  int width_px = 0;
  int height_px = 0;
  std::string renderer;
  std::string version;
  std::string platform;

  ~Impl() {
    if (display == EGL_NO_DISPLAY) return;
    if (context != EGL_NO_CONTEXT &&
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE) {
      if (framebuffer != 0) glDeleteFramebuffers(1, &framebuffer);
      if (color_buffer != 0) glDeleteRenderbuffers(1, &color_buffer);
      if (depth_buffer != 0) glDeleteRenderbuffers(1, &depth_buffer);
    }
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    // eglTerminate is not called: the display is shared by every context in the process,
    // and terminating it would pull the rug from under the others.
  }
};

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
  impl_->display = OpenDisplay(&impl_->platform);
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) ThrowEglFailure("eglBindAPI(EGL_OPENGL_API)");
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                      EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(impl_->display, config_attributes, &config, 1, &num_configs) != EGL_TRUE ||
      num_configs < 1) {
    ThrowEglFailure("eglChooseConfig (an OpenGL config with RGBA8 and depth 24)");
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3,
                                       EGL_CONTEXT_MINOR_VERSION, 3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, context_attributes);
  if (impl_->context == EGL_NO_CONTEXT) {
    ThrowEglFailure("eglCreateContext (OpenGL 3.3 core profile)");
  }
  MakeCurrent();
  impl_->renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  impl_->version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

EglContext::~EglContext() = default;
EglContext::EglContext(EglContext&&) noexcept = default;
EglContext& EglContext::operator=(EglContext&&) noexcept = default;

void EglContext::MakeCurrent() const {
  if (eglGetCurrentContext() == impl_->context) return;
  if (eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context) !=
      EGL_TRUE) {
    ThrowEglFailure("eglMakeCurrent (no surface)");
  }
}

void EglContext::BindFramebuffer(int width_px, int height_px) {
  MakeCurrent();
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  PCCBF_THROW_UNLESS(width_px >= 1 && height_px >= 1 && width_px <= max_size &&
                         height_px <= max_size,
                     kConfig,
                     "offscreen framebuffer: size " + std::to_string(width_px) + "x" +
                         std::to_string(height_px) + " px is outside [1, " +
                         std::to_string(max_size) + "] per side");
  Impl& impl = *impl_;
  if (impl.framebuffer == 0) {
    glGenFramebuffers(1, &impl.framebuffer);
    glGenRenderbuffers(1, &impl.color_buffer);
    glGenRenderbuffers(1, &impl.depth_buffer);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, impl.framebuffer);
  if (width_px != impl.width_px || height_px != impl.height_px) {
    glBindRenderbuffer(GL_RENDERBUFFER, impl.color_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              impl.color_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, impl.depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width_px, height_px);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              impl.depth_buffer);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char code[16];
      std::snprintf(code, sizeof(code), "0x%04X", static_cast<unsigned>(status));
      ThrowInputError(std::string("headless OpenGL: offscreen framebuffer incomplete (status ") +
                      code + ")");
    }
    impl.width_px = width_px;
    impl.height_px = height_px;
  }
  glViewport(0, 0, width_px, height_px);
}

int EglContext::framebuffer_width_px() const { return impl_->width_px; }
int EglContext::framebuffer_height_px() const { return impl_->height_px; }
const std::string& EglContext::renderer() const { return impl_->renderer; }
const std::string& EglContext::version() const { return impl_->version; }
const std::string& EglContext::platform() const { return impl_->platform; }

}  // namespace pccbf::render
