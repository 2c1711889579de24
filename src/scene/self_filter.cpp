// SPDX-License-Identifier: BSD-3-Clause
// The self filter, seed 002 §V-B: render the known bodies' depth intervals into the view, then
// label every measurement against them (see self_filter.h for the rules).
#include "wsm/scene/self_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wsm/core/format.h"

namespace wsm::scene {

namespace {

constexpr const char* kWhere = "wsm::scene::SelfFilter::filter";
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kMaxBodies = 255;  // the renderer's stencil names up to 255 instances
constexpr int kMaxPaddingPx = 32;
constexpr double kRigidTolerance = 1e-4;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool valid_depth(float z) { return std::isfinite(z) && z > 0.0f; }

PixelLabel label_of(MaskBody::Kind kind) {
  return kind == MaskBody::Kind::robot ? PixelLabel::robot : PixelLabel::object;
}

// The padding window (Chebyshev radius r): for a pixel outside every silhouette, the union of
// the intervals of the silhouette pixels within r of it, kept as its hull [smallest near,
// largest far], and the body of the smallest near. Separable: a row pass stores, for each pixel
// of the silhouettes' bounding box grown by r, the hull over its row window; the column part
// is taken per queried pixel over 2r + 1 rows of that.
class PaddingWindow {
 public:
  void build(const render::DepthSpan& span, int radius, std::vector<float>& near,
             std::vector<float>& far, std::vector<std::uint32_t>& body) {
    near_ = &near;
    far_ = &far;
    body_ = &body;
    radius_ = radius;
    const int w = span.labels.width, h = span.labels.height;
    int u0 = w, v0 = h, u1 = -1, v1 = -1;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (span.labels.at(u, v) == 0) continue;
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      }
    }
    if (u1 < 0 || radius == 0) {
      u0_ = 0, v0_ = 0, bw_ = 0, bh_ = 0;
      return;
    }
    u0_ = std::max(0, u0 - radius);
    v0_ = std::max(0, v0 - radius);
    bw_ = std::min(w - 1, u1 + radius) - u0_ + 1;
    bh_ = std::min(h - 1, v1 + radius) - v0_ + 1;
    const std::size_t n = static_cast<std::size_t>(bw_) * static_cast<std::size_t>(bh_);
    near.assign(n, kInf);
    far.assign(n, -kInf);
    body.assign(n, 0);
    for (int y = 0; y < bh_; ++y) {
      const int v = v0_ + y;
      for (int x = 0; x < bw_; ++x) {
        const int u = u0_ + x;
        float lo = kInf, hi = -kInf;
        std::uint32_t who = 0;
        for (int k = std::max(0, u - radius); k <= std::min(w - 1, u + radius); ++k) {
          const std::uint32_t l = span.labels.at(k, v);
          if (l == 0) continue;
          if (span.near_depth.at(k, v) < lo) {
            lo = span.near_depth.at(k, v);
            who = l;
          }
          hi = std::max(hi, span.far_depth.at(k, v));
        }
        const std::size_t j = static_cast<std::size_t>(y) * bw_ + x;
        near[j] = lo;
        far[j] = hi;
        body[j] = who;
      }
    }
  }

  struct Hull {
    float near = kInf, far = -kInf;
    std::uint32_t body = 0;  // 1-based instance index of the smallest near; 0 = no silhouette near
  };

  // The hull at pixel (u, v); body 0 when no silhouette pixel lies within the radius.
  [[nodiscard]] Hull at(int u, int v) const {
    Hull hull;
    const int x = u - u0_, y = v - v0_;
    if (x < 0 || y < 0 || x >= bw_ || y >= bh_) return hull;
    for (int k = std::max(0, y - radius_); k <= std::min(bh_ - 1, y + radius_); ++k) {
      const std::size_t j = static_cast<std::size_t>(k) * bw_ + x;
      if ((*body_)[j] == 0) continue;
      if ((*near_)[j] < hull.near) {
        hull.near = (*near_)[j];
        hull.body = (*body_)[j];
      }
      hull.far = std::max(hull.far, (*far_)[j]);
    }
    return hull;
  }

 private:
  const std::vector<float>* near_ = nullptr;
  const std::vector<float>* far_ = nullptr;
  const std::vector<std::uint32_t>* body_ = nullptr;
  int radius_ = 0, u0_ = 0, v0_ = 0, bw_ = 0, bh_ = 0;
};

void count(LabelCounts& c, PixelLabel l) {
  switch (l) {
    case PixelLabel::invalid:
      ++c.invalid;
      break;
    case PixelLabel::kept:
      ++c.kept;
      break;
    case PixelLabel::object:
      ++c.object;
      break;
    case PixelLabel::robot:
      ++c.robot;
      break;
    case PixelLabel::plane:
      ++c.plane;
      break;
    case PixelLabel::shadow:
      ++c.shadow;
      break;
  }
}

}  // namespace

const char* to_string(PixelLabel label) {
  switch (label) {
    case PixelLabel::invalid:
      return "invalid";
    case PixelLabel::kept:
      return "kept";
    case PixelLabel::object:
      return "object";
    case PixelLabel::robot:
      return "robot";
    case PixelLabel::plane:
      return "plane";
    case PixelLabel::shadow:
      return "shadow";
  }
  return "unknown";
}

SelfFilter::SelfFilter(render::Renderer& renderer, const SelfFilterParams& params)
    : renderer_(&renderer), params_(params) {
  const auto bad = [](const char* name, auto value, const char* rule) {
    throw std::invalid_argument(
        core::format_message("wsm::scene::SelfFilter", name, "=", value, " must be ", rule));
  };
  if (!(params.tolerance_m >= 0) || !std::isfinite(params.tolerance_m)) {
    bad("tolerance_m", params.tolerance_m, ">= 0");
  }
  if (!(params.tolerance_per_m2 >= 0) || !std::isfinite(params.tolerance_per_m2)) {
    bad("tolerance_per_m2", params.tolerance_per_m2, ">= 0");
  }
  if (params.padding_px < 0 || params.padding_px > kMaxPaddingPx) {
    bad("padding_px", params.padding_px, "in [0, 32]");
  }
  if (!(params.inconsistent_share > 0 && params.inconsistent_share <= 1)) {
    bad("inconsistent_share", params.inconsistent_share, "in (0, 1]");
  }
}

SelfFilterResult SelfFilter::filter(const core::ImageF32& depth, const core::PinholeCamera& camera,
                                    const core::Pose& T_world_camera,
                                    std::span<const MaskBody> bodies,
                                    const std::vector<std::uint8_t>* plane_inliers) {
  const auto t0 = std::chrono::steady_clock::now();
  camera.validate(kWhere);
  if (depth.channels != 1 || depth.width != camera.width || depth.height != camera.height ||
      depth.data.size() != depth.pixel_count()) {
    throw std::invalid_argument(core::format_message(
        kWhere, "depth ", depth.width, "x", depth.height, "x", depth.channels,
        " must be 1-channel and match the camera's ", camera.width, "x", camera.height));
  }
  if (!core::is_rigid(T_world_camera, kRigidTolerance)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "T_world_camera is not a finite rigid pose"));
  }
  if (bodies.size() > kMaxBodies) {
    throw std::invalid_argument(
        core::format_message(kWhere, "bodies=", bodies.size(), " must be at most ", kMaxBodies));
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const MaskBody& b = bodies[i];
    if (b.kind != MaskBody::Kind::object && b.kind != MaskBody::Kind::robot) {
      throw std::invalid_argument(core::format_message(kWhere, "bodies[", i,
                                                       "].kind=", static_cast<int>(b.kind),
                                                       " is neither object nor robot"));
    }
    if (!renderer_->has_mesh(b.mesh)) {
      throw std::invalid_argument(core::format_message(kWhere, "bodies[", i, "].mesh=", b.mesh,
                                                       " is not uploaded to the renderer"));
    }
    if (!core::is_rigid(b.T_world_body, kRigidTolerance)) {
      throw std::invalid_argument(
          core::format_message(kWhere, "bodies[", i, "].T_world_body is not a finite rigid pose"));
    }
  }
  const std::size_t n = depth.pixel_count();
  if (plane_inliers != nullptr && plane_inliers->size() != n) {
    throw std::invalid_argument(core::format_message(
        kWhere, "plane_inliers has ", plane_inliers->size(), " entries, the depth ", n, " pixels"));
  }

  SelfFilterResult r;
  const int w = depth.width, h = depth.height;
  r.labels = core::Image<std::uint8_t>(w, h, 1, static_cast<std::uint8_t>(PixelLabel::invalid));
  r.free_depth = core::ImageF32(w, h, 1, kNaN);
  r.keep.assign(n, 0);
  r.bodies.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    r.bodies[i].kind = bodies[i].kind;
    r.bodies[i].id = bodies[i].id;
  }

  // The artificial view (seed 002 §V-B): per pixel the nearest body (instance label = index + 1)
  // and the interval [near, far] it occupies on the ray.
  render::DepthSpan span;
  if (!bodies.empty()) {
    std::vector<render::Instance> instances(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      instances[i] = {bodies[i].mesh, bodies[i].T_world_body, static_cast<std::uint32_t>(i + 1)};
    }
    const auto t_render = std::chrono::steady_clock::now();
    span = renderer_->render_depth_span(render::View{camera, T_world_camera}, instances);
    r.timing.render_ms = ms_since(t_render);
  }
  const auto t1 = std::chrono::steady_clock::now();

  const bool padding = !bodies.empty() && params_.padding_px > 0;
  PaddingWindow window;
  if (padding) window.build(span, params_.padding_px, scratch_near_, scratch_far_, scratch_body_);
  const auto tolerance = [&](double near_m) {
    return params_.tolerance_m + params_.tolerance_per_m2 * near_m * near_m;
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      const float z = depth.data[p];
      if (!valid_depth(z)) continue;  // invalid; free depth NaN
      const bool on_plane = plane_inliers != nullptr && (*plane_inliers)[p] != 0;
      const std::uint32_t inst = bodies.empty() ? 0 : span.labels.data[p];
      PixelLabel label = on_plane ? PixelLabel::plane : PixelLabel::kept;
      float free_depth = z;
      if (inst != 0) {
        // On a body's ray: compare with the interval [near, far] it occupies there.
        const std::size_t b = inst - 1;
        BodyCheck& check = r.bodies[b];
        const double near = span.near_depth.data[p], far = span.far_depth.data[p];
        const double tol = tolerance(near);
        ++check.measured_px;
        // Measured more than half-way into the body: free space where its model is solid.
        if (z > near + std::max(tol, 0.5 * (far - near))) ++check.free_inside_px;
        if (z < near - tol) {
          ++check.occluded_px;  // kept (or plane): something in front of the body
        } else if (z <= far + tol) {
          ++check.explained_px;
          label = label_of(bodies[b].kind);
          free_depth = static_cast<float>(far);
        } else {
          ++check.see_through_px;
          if (!on_plane) label = PixelLabel::shadow;
        }
      } else if (padding && !on_plane) {
        // Next to a silhouette: within the hull of the neighbouring intervals.
        const PaddingWindow::Hull hull = window.at(u, v);
        if (hull.body != 0) {
          const double tol = tolerance(hull.near);
          if (z >= hull.near - tol && z <= hull.far + tol) {
            ++r.bodies[hull.body - 1].padded_px;
            label = label_of(bodies[hull.body - 1].kind);
          }
        }
      }
      r.labels.data[p] = static_cast<std::uint8_t>(label);
      r.free_depth.data[p] = free_depth;
      r.keep[p] = label == PixelLabel::kept ? 1 : 0;
    }
  }
  for (std::size_t p = 0; p < n; ++p) count(r.counts, static_cast<PixelLabel>(r.labels.data[p]));
  if (!bodies.empty()) {
    for (const std::uint32_t inst : span.labels.data) {
      if (inst != 0) ++r.bodies[inst - 1].rendered_px;
    }
  }
  // Free-space check (seed 002 §V-B), over the pixels where the body could have been seen
  // (explained + see-through; occluded pixels say nothing about it).
  for (BodyCheck& c : r.bodies) {
    const std::size_t seen = c.explained_px + c.see_through_px;
    c.free_inside_share =
        seen > 0 ? static_cast<double>(c.free_inside_px) / static_cast<double>(seen) : 0.0;
    c.consistent = !(c.free_inside_px >= params_.inconsistent_min_px &&
                     c.free_inside_share >= params_.inconsistent_share);
  }
  r.timing.label_ms = ms_since(t1);
  r.timing.total_ms = ms_since(t0);
  return r;
}

}  // namespace wsm::scene
