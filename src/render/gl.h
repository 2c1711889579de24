// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// OpenGL 4.5 core declarations and small RAII owners of GL objects. GL entry points come from
// GLVND's libOpenGL, which dispatches to the driver of the current EGL context (Mesa llvmpipe
// here, a GPU driver where one exists).

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>
#include <utility>

namespace wsm::render::gl {

/// Throws std::runtime_error naming `what` and the GL error when glGetError reports one.
void check(const char* what);

/// Owns one GL object name; `Deleter` frees it.
template <void (*Deleter)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ != 0) Deleter(id_);
    id_ = 0;
  }
  [[nodiscard]] GLuint get() const { return id_; }

 private:
  GLuint id_ = 0;
};

inline void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
inline void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void delete_program(GLuint id) { glDeleteProgram(id); }
inline void delete_query(GLuint id) { glDeleteQueries(1, &id); }

using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Texture = Handle<delete_texture>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;
using Program = Handle<delete_program>;
using Query = Handle<delete_query>;

/// Compiles and links a vertex + fragment program; throws with the compiler's log on failure.
Program make_program(const char* vertex_source, const char* fragment_source);

}  // namespace wsm::render::gl
