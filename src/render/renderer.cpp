// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "render/egl_context.h"
#include "render/gl.h"
#include "render/shaders.h"
#include "wsm/core/format.h"

namespace wsm::render {

namespace {

struct GpuMesh {
  gl::VertexArray vao;
  gl::Buffer vertices, indices;
  gl::Texture texture;
  GLsizei index_count = 0;
  // The unique edges as GL_LINES, for the line pass: drawn as lines they take the rasterizer's
  // line path, much cheaper on llvmpipe than the polygon-mode LINE stage, and each shared
  // edge is drawn once rather than twice.
  gl::VertexArray edge_vao;
  gl::Buffer edge_indices;
  GLsizei edge_index_count = 0;
};

// The triangles' edges, each once (as vertex index pairs, smaller index first).
std::vector<std::uint32_t> unique_edges(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<std::uint64_t> keys;
  keys.reserve(triangles.size() * 3);
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      keys.push_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b));
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::uint32_t> out;
  out.reserve(keys.size() * 2);
  for (const std::uint64_t k : keys) {
    out.push_back(static_cast<std::uint32_t>(k >> 32));
    out.push_back(static_cast<std::uint32_t>(k & 0xffffffffu));
  }
  return out;
}

// Interleaved vertex layout: position, colour, uv, normal.
struct Vertex {
  float p[3], c[3], uv[2], n[3];
};

Eigen::Matrix4f to_gl(const Eigen::Matrix4d& m) { return m.cast<float>(); }

}  // namespace

struct Renderer::Impl {
  EglContext context;
  gl::Program program;
  GLint u_camera_from_object = -1, u_clip_from_camera = -1, u_has_texture = -1, u_shading = -1,
        u_orthographic = -1, u_label = -1, u_albedo = -1, u_channel_sign = -1;
  std::map<MeshId, GpuMesh> meshes;
  MeshId next_id = 1;

  // Offscreen framebuffer: colour RGBA8, metric depth R32F, labels R32UI, depth groups
  // RGBA32F, depth+stencil.
  gl::Framebuffer fbo;
  gl::Renderbuffer color_rb, depth_rb, label_rb, channels_rb, zs_rb;
  std::vector<float> channels_scratch;  // read-back of the depth groups
  bool depth_only = false;              // the current pass writes no colour
  int fb_width = 0, fb_height = 0;

  // Visibility state: the view and params of the last set_occluders.
  bool have_occluders = false;
  View occluder_view;
  VisibilityParams visibility;
  gl::Query query;

  Impl() {
    program = gl::make_program(shaders::kVertex, shaders::kFragment);
    const GLuint p = program.get();
    u_camera_from_object = glGetUniformLocation(p, "camera_from_object");
    u_clip_from_camera = glGetUniformLocation(p, "clip_from_camera");
    u_has_texture = glGetUniformLocation(p, "has_texture");
    u_shading = glGetUniformLocation(p, "shading");
    u_orthographic = glGetUniformLocation(p, "orthographic");
    u_label = glGetUniformLocation(p, "label");
    u_albedo = glGetUniformLocation(p, "albedo");
    u_channel_sign = glGetUniformLocation(p, "channel_sign");
    GLuint q = 0;
    glGenQueries(1, &q);
    query = gl::Query(q);
    gl::check("renderer set-up");
  }

  void ensure_framebuffer(int w, int h) {
    if (w == fb_width && h == fb_height && fbo.get() != 0) return;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w <= 0 || h <= 0 || w > max_size || h > max_size) {
      throw std::invalid_argument(core::format_message("wsm::render::Renderer", "image size ", w, "x", h,
                                                       " must be between 1 and ", max_size));
    }
    auto make_rb = [&](GLenum format) {
      GLuint id = 0;
      glGenRenderbuffers(1, &id);
      glBindRenderbuffer(GL_RENDERBUFFER, id);
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      return gl::Renderbuffer(id);
    };
    color_rb = make_rb(GL_RGBA8);
    depth_rb = make_rb(GL_R32F);
    label_rb = make_rb(GL_R32UI);
    channels_rb = make_rb(GL_RGBA32F);
    zs_rb = make_rb(GL_DEPTH32F_STENCIL8);
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    fbo = gl::Framebuffer(id);
    glBindFramebuffer(GL_FRAMEBUFFER, id);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, depth_rb.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_RENDERBUFFER, label_rb.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT3, GL_RENDERBUFFER, channels_rb.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, zs_rb.get());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("[wsm::render] framebuffer incomplete (status " + std::to_string(status) + ")");
    }
    fb_width = w;
    fb_height = h;
    gl::check("framebuffer creation");
  }

  void begin_pass(const View& view) {
    context.make_current();
    depth_only = false;  // set by the passes that write no colour, after this
    ensure_framebuffer(view.width(), view.height());
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.get());
    glViewport(0, 0, fb_width, fb_height);
    glUseProgram(program.get());
    const Eigen::Matrix4f clip = to_gl(clip_from_camera(view));
    glUniformMatrix4fv(u_clip_from_camera, 1, GL_FALSE, clip.data());  // Eigen is column-major
    glUniform1i(u_orthographic, std::holds_alternative<OrthographicCamera>(view.camera) ? 1 : 0);
    glUniform1i(u_albedo, 0);
    glDisable(GL_CULL_FACE);  // meshes need not be closed or consistently wound
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_STENCIL_TEST);  // only the passes that use it enable it (even after a throw)
    glStencilMask(0xFF);
  }

  const GpuMesh& mesh(MeshId id) const {
    const auto it = meshes.find(id);
    if (it == meshes.end()) {
      throw std::invalid_argument(core::format_message("wsm::render::Renderer", "mesh id ", id, " is not uploaded"));
    }
    return it->second;
  }

  // Draws one instance with the current state; `lines` adds the edge pass.
  void draw(const View& view, const Instance& inst, bool lines) {
    if (!inst.T_world_object.matrix().allFinite()) {
      throw std::invalid_argument("[wsm::render::Renderer] instance pose is not finite");
    }
    const GpuMesh& m = mesh(inst.mesh);
    const Eigen::Matrix4f camera_from_object =
        (view.T_world_camera.inverse() * inst.T_world_object).matrix().cast<float>();
    glUniformMatrix4fv(u_camera_from_object, 1, GL_FALSE, camera_from_object.data());
    glUniform1ui(u_label, inst.label);
    // Depth-only passes never read the colour: skip the texture fetch (with no depth test every
    // fragment runs the shader).
    glUniform1i(u_has_texture, m.texture.get() != 0 && !depth_only ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.texture.get());
    glBindVertexArray(m.vao.get());
    glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    if (lines && inst.outline) {
      ensure_edges(meshes.find(inst.mesh)->second);
      glBindVertexArray(m.edge_vao.get());
      glDrawElements(GL_LINES, m.edge_index_count, GL_UNSIGNED_INT, nullptr);
    }
  }

  // The edge list of a mesh, built when a line pass first draws it (most meshes never are: the
  // sim's views, the access module's octree columns): the triangles read back from the index
  // buffer, each edge once, sharing the mesh's vertex buffer.
  void ensure_edges(GpuMesh& g) {
    if (g.edge_vao.get() != 0) return;
    std::vector<std::array<std::uint32_t, 3>> triangles(static_cast<std::size_t>(g.index_count / 3));
    glGetNamedBufferSubData(g.indices.get(), 0, static_cast<GLsizeiptr>(triangles.size() * 12), triangles.data());
    const std::vector<std::uint32_t> edges = unique_edges(triangles);
    GLuint vao = 0, ids = 0;
    glGenVertexArrays(1, &vao);
    g.edge_vao = gl::VertexArray(vao);
    glGenBuffers(1, &ids);
    g.edge_indices = gl::Buffer(ids);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.vertices.get());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(edges.size() * sizeof(std::uint32_t)), edges.data(),
                 GL_STATIC_DRAW);
    attach_vertex_attributes();
    g.edge_index_count = static_cast<GLsizei>(edges.size());
  }

  // The interleaved Vertex layout on the bound VAO and GL_ARRAY_BUFFER.
  static void attach_vertex_attributes() {
    const auto attrib = [](GLuint loc, GLint n, std::size_t offset) {
      glEnableVertexAttribArray(loc);
      glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offset));
    };
    attrib(0, 3, offsetof(Vertex, p));
    attrib(1, 3, offsetof(Vertex, c));
    attrib(2, 2, offsetof(Vertex, uv));
    attrib(3, 3, offsetof(Vertex, n));
  }

  // Counts the pixels of `target` that pass the current depth test, each pixel once: the
  // stencil marks a pixel at its first passing fragment and rejects later ones.
  std::uint64_t count(const Instance& target, bool depth_test) {
    begin_pass(occluder_view);
    glColorMaski(0, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glColorMaski(2, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_FALSE);
    if (depth_test) {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
    } else {
      glDisable(GL_DEPTH_TEST);
    }
    glStencilMask(0xFF);
    glClearStencil(0);
    glClear(GL_STENCIL_BUFFER_BIT);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glBeginQuery(GL_SAMPLES_PASSED, query.get());
    draw(occluder_view, target, visibility.line_pass);
    glEndQuery(GL_SAMPLES_PASSED);
    GLuint64 samples = 0;
    glGetQueryObjectui64v(query.get(), GL_QUERY_RESULT, &samples);
    glDisable(GL_STENCIL_TEST);
    glDepthMask(GL_TRUE);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glColorMaski(2, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl::check("visibility query");
    return samples;
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() {
  impl_->context.make_current();  // GL objects are freed with the context current
}

std::string Renderer::description() const {
  return impl_->context.platform() + ": " + impl_->context.gl_renderer();
}

MeshId Renderer::add_mesh(const core::Mesh& mesh) {
  mesh.check_consistent("wsm::render::Renderer::add_mesh");
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument("[wsm::render::Renderer::add_mesh] mesh has no triangles");
  }
  impl_->context.make_current();
  std::vector<Vertex> verts(mesh.vertices.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    Vertex& v = verts[i];
    for (int k = 0; k < 3; ++k) v.p[k] = mesh.vertices[i][k];
    const core::Rgb8 c = mesh.has_colors() ? mesh.colors[i] : core::Rgb8{204, 204, 204};
    v.c[0] = c.r / 255.f;
    v.c[1] = c.g / 255.f;
    v.c[2] = c.b / 255.f;
    v.uv[0] = mesh.uvs.empty() ? 0.f : mesh.uvs[i].x();
    v.uv[1] = mesh.uvs.empty() ? 0.f : mesh.uvs[i].y();
    for (int k = 0; k < 3; ++k) v.n[k] = mesh.has_normals() ? mesh.normals[i][k] : 0.f;
  }
  GpuMesh g;
  GLuint ids[2] = {0, 0};
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  g.vao = gl::VertexArray(vao);
  glGenBuffers(2, ids);
  g.vertices = gl::Buffer(ids[0]);
  g.indices = gl::Buffer(ids[1]);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, ids[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)), verts.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.triangles.size() * 12),
               mesh.triangles.data(), GL_STATIC_DRAW);
  Impl::attach_vertex_attributes();
  g.index_count = static_cast<GLsizei>(mesh.triangles.size() * 3);
  glBindVertexArray(0);
  if (mesh.has_texture()) {
    GLuint tex = 0;
    glGenTextures(1, &tex);
    g.texture = gl::Texture(tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, mesh.texture.width, mesh.texture.height, 0, GL_RGB,
                 GL_UNSIGNED_BYTE, mesh.texture.data.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
  gl::check("mesh upload");
  const MeshId id = impl_->next_id++;
  impl_->meshes.emplace(id, std::move(g));
  return id;
}

void Renderer::remove_mesh(MeshId id) {
  impl_->context.make_current();
  if (impl_->meshes.erase(id) == 0) {
    throw std::invalid_argument(core::format_message("wsm::render::Renderer::remove_mesh", "mesh id ", id, " is not uploaded"));
  }
}

RenderResult Renderer::render(const View& view, std::span<const Instance> instances,
                              const RenderParams& params) {
  Impl& s = *impl_;
  s.begin_pass(view);
  s.have_occluders = false;  // the framebuffer's depth now holds this render
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, buffers);
  const float bg[4] = {params.background.r / 255.f, params.background.g / 255.f, params.background.b / 255.f, 1.f};
  const float nan[4] = {std::numeric_limits<float>::quiet_NaN(), 0, 0, 0};
  const GLuint zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, bg);
  glClearBufferfv(GL_COLOR, 1, nan);
  glClearBufferuiv(GL_COLOR, 2, zero);
  glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glUniform1i(s.u_shading, params.shading ? 1 : 0);
  for (const Instance& inst : instances) s.draw(view, inst, false);
  gl::check("render");

  RenderResult r;
  const int w = s.fb_width, h = s.fb_height;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  r.color = core::ImageU8(w, h, 3);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, r.color.data.data());
  r.depth = core::ImageF32(w, h, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, r.depth.data.data());
  r.labels = core::Image<std::uint32_t>(w, h, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, r.labels.data.data());
  gl::check("read-back");
  return r;
}

DepthSpan Renderer::render_depth_span(const View& view, std::span<const Instance> instances) {
  constexpr std::size_t kMaxInstances = 255;  // stencil values 1..255 name the instances
  if (instances.size() > kMaxInstances) {
    throw std::invalid_argument(core::format_message("wsm::render::Renderer::render_depth_span", "instances=",
                                                     instances.size(), " must be at most ", kMaxInstances));
  }
  for (const Instance& inst : instances) {  // throw before any state changes
    static_cast<void>(impl_->mesh(inst.mesh));
    if (!inst.T_world_object.matrix().allFinite()) {
      throw std::invalid_argument("[wsm::render::Renderer::render_depth_span] instance pose is not finite");
    }
  }
  Impl& s = *impl_;
  s.begin_pass(view);
  s.have_occluders = false;  // the framebuffer's depth now holds this render
  const float nan[4] = {std::numeric_limits<float>::quiet_NaN(), 0, 0, 0};
  const GLuint zero[4] = {0, 0, 0, 0};
  const int w = s.fb_width, h = s.fb_height;
  DepthSpan r;
  r.near_depth = core::ImageF32(w, h, 1);
  r.far_depth = core::ImageF32(w, h, 1);
  r.labels = core::Image<std::uint32_t>(w, h, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glUniform1i(s.u_shading, 0);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glEnable(GL_STENCIL_TEST);
  glStencilMask(0xFF);

  // Pass 1, the nearest surface: the stencil takes the index of the instance whose fragment
  // passed the depth test last, which is the nearest one.
  const GLenum near_buffers[] = {GL_NONE, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, near_buffers);
  glClearBufferfv(GL_COLOR, 1, nan);
  glClearBufferuiv(GL_COLOR, 2, zero);
  glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  glDepthFunc(GL_LESS);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  for (std::size_t i = 0; i < instances.size(); ++i) {
    glStencilFunc(GL_ALWAYS, static_cast<GLint>(i + 1), 0xFF);
    s.draw(view, instances[i], false);
  }
  gl::check("depth span: near pass");
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, r.near_depth.data.data());
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, r.labels.data.data());

  // Pass 2, the farthest surface of that same instance: depth cleared to 0 (the stencil kept),
  // test GREATER, each instance limited to the pixels whose stencil holds its index.
  const GLenum far_buffers[] = {GL_NONE, GL_COLOR_ATTACHMENT1, GL_NONE};
  glDrawBuffers(3, far_buffers);
  glClearBufferfv(GL_COLOR, 1, nan);
  const float depth_zero = 0.0f;
  glClearBufferfv(GL_DEPTH, 0, &depth_zero);
  glDepthFunc(GL_GREATER);
  glStencilMask(0x00);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  for (std::size_t i = 0; i < instances.size(); ++i) {
    glStencilFunc(GL_EQUAL, static_cast<GLint>(i + 1), 0xFF);
    s.draw(view, instances[i], false);
  }
  gl::check("depth span: far pass");
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, r.far_depth.data.data());

  glDisable(GL_STENCIL_TEST);
  glStencilMask(0xFF);
  glDepthFunc(GL_LESS);
  const GLenum all_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, all_buffers);
  gl::check("depth span: read-back");
  return r;
}

std::vector<core::ImageF32> Renderer::render_depth_groups(const View& view, std::span<const DepthGroup> groups,
                                                          const VisibilityParams& params) {
  std::vector<core::ImageF32> out;
  render_depth_groups(view, groups, out, params);
  return out;
}

void Renderer::render_depth_groups(const View& view, std::span<const DepthGroup> groups,
                                   std::vector<core::ImageF32>& out, const VisibilityParams& params) {
  constexpr const char* kWhere = "wsm::render::Renderer::render_depth_groups";
  if (groups.empty() || groups.size() > 4) {
    throw std::invalid_argument(core::format_message(kWhere, "groups=", groups.size(), " must be 1 to 4"));
  }
  for (const DepthGroup& g : groups) {  // throw before any state changes
    for (const Instance& inst : g.instances) {
      static_cast<void>(impl_->mesh(inst.mesh));
      if (!inst.T_world_object.matrix().allFinite()) {
        throw std::invalid_argument(core::format_message(kWhere, "instance pose is not finite"));
      }
    }
  }
  Impl& s = *impl_;
  s.begin_pass(view);
  s.have_occluders = false;
  const GLenum buffers[] = {GL_NONE, GL_NONE, GL_NONE, GL_COLOR_ATTACHMENT3};
  glDrawBuffers(4, buffers);
  const float inf = std::numeric_limits<float>::infinity();
  const float clear[4] = {inf, inf, inf, inf};
  glClearBufferfv(GL_COLOR, 3, clear);
  glDisable(GL_DEPTH_TEST);  // every fragment reaches the blend, which keeps the extreme
  glDepthMask(GL_FALSE);
  glEnablei(GL_BLEND, 3);
  glBlendEquationi(3, GL_MIN);
  s.depth_only = true;
  glUniform1i(s.u_shading, 0);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    float sign[4] = {0, 0, 0, 0};
    sign[k] = groups[k].farthest ? -1.f : 1.f;
    glUniform4fv(s.u_channel_sign, 1, sign);
    for (const Instance& inst : groups[k].instances) s.draw(view, inst, params.line_pass);
  }
  s.depth_only = false;
  const float none[4] = {0, 0, 0, 0};
  glUniform4fv(s.u_channel_sign, 1, none);
  glDisablei(GL_BLEND, 3);
  glBlendEquationi(3, GL_FUNC_ADD);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  gl::check("depth groups");
  const int w = s.fb_width, h = s.fb_height;
  std::vector<float>& rgba = s.channels_scratch;  // kept: fresh pages cost more than the copy
  rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT3);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  const GLenum all_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, all_buffers);
  gl::check("depth groups: read-back");
  out.resize(groups.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < groups.size(); ++k) {
    core::ImageF32& img = out[k];
    img.width = w;
    img.height = h;
    img.channels = 1;
    img.data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const float sign = groups[k].farthest ? -1.f : 1.f;
    for (std::size_t i = 0; i < img.data.size(); ++i) {
      const float v = rgba[i * 4 + k];
      img.data[i] = v == inf ? nan : sign * v;
    }
  }
}

bool Renderer::has_mesh(MeshId id) const { return impl_->meshes.count(id) != 0; }

void Renderer::set_occluders(const View& view, std::span<const Instance> occluders,
                             const VisibilityParams& params) {
  Impl& s = *impl_;
  s.begin_pass(view);
  glColorMaski(0, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glColorMaski(2, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  for (const Instance& inst : occluders) s.draw(view, inst, params.line_pass);
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glColorMaski(2, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl::check("occluder pass");
  s.occluder_view = view;
  s.visibility = params;
  s.have_occluders = true;
}

std::uint64_t Renderer::count_visible(const Instance& target) {
  if (!impl_->have_occluders) {
    throw std::logic_error("[wsm::render::Renderer::count_visible] call set_occluders first");
  }
  return impl_->count(target, true);
}

std::uint64_t Renderer::count_unoccluded(const Instance& target) {
  if (!impl_->have_occluders) {
    throw std::logic_error("[wsm::render::Renderer::count_unoccluded] call set_occluders first");
  }
  return impl_->count(target, false);
}

}  // namespace wsm::render
