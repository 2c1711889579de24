// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <EGL/egl.h>

#include <string>

namespace wsm::render {

/// A headless OpenGL 4.5 core context: EGL's surfaceless platform (Mesa), else the first EGL
/// device. No window, no DISPLAY. Throws std::runtime_error naming the EGL step and error.
class EglContext {
 public:
  EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext();

  /// Makes the context current on the calling thread (a no-op when it already is).
  void make_current() const;

  /// "surfaceless" or "device", and the GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  [[nodiscard]] const std::string& platform() const { return platform_; }
  [[nodiscard]] const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_;
  std::string gl_renderer_;
};

}  // namespace wsm::render
