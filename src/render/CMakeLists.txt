# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(render
  SOURCES egl_context.cpp gl.cpp renderer.cpp view.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS OpenGL::EGL OpenGL::OpenGL)
