// SPDX-License-Identifier: BSD-3-Clause
#include "render/egl_context.h"

#include <EGL/eglext.h>

#include <stdexcept>
#include <vector>

#include "render/gl.h"

namespace wsm::render {

namespace {

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

[[noreturn]] void fail(const std::string& step) {
  throw std::runtime_error("[wsm::render] " + step + " failed: " + egl_error_name(eglGetError()) +
                           " (is Mesa's EGL installed? apt-get install libegl-mesa0 libgl1-mesa-dri)");
}

template <typename F>
F load(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

EGLDisplay open_display(std::string& platform) {
  const auto get_platform_display = load<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!get_platform_display) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) {
    platform = "surfaceless";
    return d;
  }
  // Fall back to the first EGL device (e.g. a GPU driver without the Mesa surfaceless platform).
  const auto query_devices = load<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  if (query_devices) {
    EGLint n = 0;
    if (query_devices(0, nullptr, &n) && n > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
      query_devices(n, devices.data(), &n);
      for (EGLDeviceEXT dev : devices) {
        d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) {
          platform = "device";
          return d;
        }
      }
    }
  }
  fail("opening a headless EGL display (surfaceless and device platforms)");
}

}  // namespace

EglContext::EglContext() {
  display_ = open_display(platform_);
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
  // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which headless displays do not offer; ask
  // for pbuffer-capable configs, and fall back to a config-less context (EGL_KHR_no_config_context).
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
    config = nullptr;  // EGL_NO_CONFIG_KHR
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
  if (context_ == EGL_NO_CONTEXT) {
    eglTerminate(display_);
    fail("eglCreateContext (OpenGL 4.5 core)");
  }
  make_current();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl_renderer_ = renderer ? renderer : "unknown";
}

EglContext::~EglContext() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  // The display is shared by every context of the process: EGL reference-counts nothing, so
  // terminating it here would break other live renderers. It is released at process exit.
}

void EglContext::make_current() const {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    fail("eglMakeCurrent (is the renderer used from two threads at once?)");
  }
}

}  // namespace wsm::render
