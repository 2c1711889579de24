// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/calibration_target.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "sim/calibration_detail.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::sim {

namespace {

using detail::kBlack;
using detail::kWhite;
constexpr core::Rgb8 kBackground{110, 110, 110};

void validate_spec(const ChessboardSpec& s, const char* where) {
  if (s.inner_cols < 3 || s.inner_rows < 3 || s.inner_cols > 100 || s.inner_rows > 100) {
    throw std::invalid_argument(
        core::format_message(where, "inner corners ", s.inner_cols, " x ", s.inner_rows,
                             " must be 3 ... 100 each (cv::findChessboardCorners needs > 2)"));
  }
  core::require_finite_positive(where, "square_m", s.square_m);
  core::require_finite_positive(where, "thickness_m", s.thickness_m);
  if (s.margin_squares < 0 || s.margin_squares > 10) {
    throw std::invalid_argument(
        core::format_message(where, "margin_squares=", s.margin_squares, " must be 0 ... 10"));
  }
}

// Appends a planar quad p0 p1 p2 p3 (in order around it) with one normal and its UVs, wound
// counter-clockwise seen from the side `outward` points to.
void add_quad(core::Mesh& m, const std::array<Eigen::Vector3f, 4>& p,
              const Eigen::Vector3f& outward, const std::array<Eigen::Vector2f, 4>& uv) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int k = 0; k < 4; ++k) {
    m.vertices.push_back(p[static_cast<std::size_t>(k)]);
    m.normals.push_back(outward);
    m.uvs.push_back(uv[static_cast<std::size_t>(k)]);
  }
  const bool ccw = (p[1] - p[0]).cross(p[2] - p[0]).dot(outward) > 0;
  if (ccw) {
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  } else {
    m.triangles.push_back({base, base + 2, base + 1});
    m.triangles.push_back({base, base + 3, base + 2});
  }
}

// The squares' outer corners (the pattern's boundary), board frame.
std::array<Eigen::Vector3d, 4> outer_corners(const ChessboardSpec& s) {
  const double x0 = -s.square_m, y0 = -s.square_m, x1 = s.inner_cols * s.square_m,
               y1 = s.inner_rows * s.square_m;
  return {Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x1, y0, 0), Eigen::Vector3d(x1, y1, 0),
          Eigen::Vector3d(x0, y1, 0)};
}

// Whether the pattern is seen whole by one camera at T_board_camera (see calibration_views).
bool sees_board(const RigCamera& rc, const detail::Undistorter& inverse,
                const core::Pose& T_board_camera, const std::vector<Eigen::Vector3d>& corners,
                const std::array<Eigen::Vector3d, 4>& outer, double margin_px) {
  // The printed face z = 0 faces the camera when the camera centre lies on its −z side.
  if (!(T_board_camera.translation().z() < 0)) return false;
  const core::Pose T_camera_board = T_board_camera.inverse();
  const core::PinholeCamera& cam = rc.camera.camera;
  auto inside = [&](const Eigen::Vector3d& p_board, double margin) {
    const Eigen::Vector3d p = T_camera_board * p_board;
    if (!(p.z() > cam.near_m)) return false;
    const Eigen::Vector2d xy(p.x() / p.z(), p.y() / p.z());
    const Eigen::Vector2d xy_d = distort(rc.camera.distortion, xy);
    // The ray must be the unique one its distorted pixel inverts to: beyond the lens model's fold
    // a far-off point can land inside the image, where no real lens would show it.
    const auto back = inverse(xy_d);
    if (!back || (*back - xy).norm() > 1e-9) return false;
    const double u = cam.fx * xy_d.x() + cam.cx, v = cam.fy * xy_d.y() + cam.cy;
    return u >= -0.5 + margin && v >= -0.5 + margin && u <= cam.width - 0.5 - margin &&
           v <= cam.height - 0.5 - margin;
  };
  for (const auto& c : corners) {
    if (!inside(c, margin_px)) return false;
  }
  // The outer squares must be in the image for the detector to find their quads; one pixel in.
  for (const auto& c : outer) {
    if (!inside(c, 1.0)) return false;
  }
  return true;
}

}  // namespace

std::vector<Eigen::Vector3d> chessboard_corners(const ChessboardSpec& spec) {
  validate_spec(spec, "wsm::sim::chessboard_corners");
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(spec.inner_cols * spec.inner_rows));
  for (int j = 0; j < spec.inner_rows; ++j) {
    for (int i = 0; i < spec.inner_cols; ++i)
      out.emplace_back(i * spec.square_m, j * spec.square_m, 0.0);
  }
  return out;
}

core::Mesh make_chessboard_plate(const ChessboardSpec& spec, int px_per_square) {
  constexpr const char* where = "wsm::sim::make_chessboard_plate";
  validate_spec(spec, where);
  if (px_per_square < 4 || px_per_square > 256) {
    throw std::invalid_argument(
        core::format_message(where, "px_per_square=", px_per_square, " must be 4 ... 256"));
  }
  const int m = spec.margin_squares;
  const int squares_x = spec.inner_cols + 1, squares_y = spec.inner_rows + 1;
  core::ImageU8 print = detail::blank_print(squares_x, squares_y, m, px_per_square, where);
  for (int r = 0; r < print.height; ++r) {
    const int b = r / px_per_square - m;  // square row, 0 at the top
    if (b < 0 || b >= squares_y) continue;
    for (int c = 0; c < print.width; ++c) {
      const int a = c / px_per_square - m;
      if (a < 0 || a >= squares_x || (a + b) % 2 != 0) continue;
      for (int k = 0; k < 3; ++k) print.at(c, r, k) = kBlack;
    }
  }
  // Square a spans x ∈ [(a − 1)·s, a·s] (the first inner corner is the top-left square's
  // bottom-right corner), plus the margin.
  const double s = spec.square_m;
  return detail::make_plate(print, -(1 + m) * s, -(1 + m) * s, (spec.inner_cols + m) * s,
                            (spec.inner_rows + m) * s, spec.thickness_m);
}

core::Mesh detail::make_plate(const core::ImageU8& print, double x0d, double y0d, double x1d,
                              double y1d, double thickness_m) {
  // A plain white strip right of the print holds the colour of the sides and back. It is also
  // what GL_REPEAT's bilinear filter blends into the print's outermost half texel (left and
  // right edges), which is white margin or square there: no visible seam.
  const int strip = 8;
  const int print_w = print.width, tex_w = print_w + strip;
  core::Mesh mesh;
  mesh.texture = core::ImageU8(tex_w, print.height, 3, kWhite);
  for (int r = 0; r < print.height; ++r) {
    for (int c = 0; c < print_w; ++c) {
      for (int k = 0; k < 3; ++k) mesh.texture.at(c, r, k) = print.at(c, r, k);
    }
  }
  const auto x0 = static_cast<float>(x0d), y0 = static_cast<float>(y0d);
  const auto x1 = static_cast<float>(x1d), y1 = static_cast<float>(y1d);
  const auto t = static_cast<float>(thickness_m);
  // Texture u runs with x; texture rows (row 0 at uv v = 1, see core::Mesh) with y.
  const float u1 = static_cast<float>(print_w) / static_cast<float>(tex_w);
  const Eigen::Vector2f plain(static_cast<float>(print_w + strip / 2) / static_cast<float>(tex_w),
                              0.5f);
  const std::array<Eigen::Vector2f, 4> plain_uv{plain, plain, plain, plain};
  // Printed face z = 0, seen from −z.
  add_quad(mesh,
           {Eigen::Vector3f(x0, y0, 0), Eigen::Vector3f(x1, y0, 0), Eigen::Vector3f(x1, y1, 0),
            Eigen::Vector3f(x0, y1, 0)},
           -Eigen::Vector3f::UnitZ(),
           {Eigen::Vector2f(0, 1), Eigen::Vector2f(u1, 1), Eigen::Vector2f(u1, 0),
            Eigen::Vector2f(0, 0)});
  add_quad(mesh,
           {Eigen::Vector3f(x0, y0, t), Eigen::Vector3f(x1, y0, t), Eigen::Vector3f(x1, y1, t),
            Eigen::Vector3f(x0, y1, t)},
           Eigen::Vector3f::UnitZ(), plain_uv);
  add_quad(mesh,
           {Eigen::Vector3f(x0, y0, 0), Eigen::Vector3f(x1, y0, 0), Eigen::Vector3f(x1, y0, t),
            Eigen::Vector3f(x0, y0, t)},
           -Eigen::Vector3f::UnitY(), plain_uv);
  add_quad(mesh,
           {Eigen::Vector3f(x0, y1, 0), Eigen::Vector3f(x1, y1, 0), Eigen::Vector3f(x1, y1, t),
            Eigen::Vector3f(x0, y1, t)},
           Eigen::Vector3f::UnitY(), plain_uv);
  add_quad(mesh,
           {Eigen::Vector3f(x0, y0, 0), Eigen::Vector3f(x0, y1, 0), Eigen::Vector3f(x0, y1, t),
            Eigen::Vector3f(x0, y0, t)},
           -Eigen::Vector3f::UnitX(), plain_uv);
  add_quad(mesh,
           {Eigen::Vector3f(x1, y0, 0), Eigen::Vector3f(x1, y1, 0), Eigen::Vector3f(x1, y1, t),
            Eigen::Vector3f(x1, y0, t)},
           Eigen::Vector3f::UnitX(), plain_uv);
  return mesh;
}

Eigen::Vector2d distort(const LensDistortion& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
          y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y};
}

std::optional<Eigen::Vector2d> undistort(const LensDistortion& d, const Eigen::Vector2d& xy_d) {
  detail::validate_distortion(d, "wsm::sim::undistort");
  return detail::Undistorter(d)(xy_d);
}

std::optional<Eigen::Vector2d> project(const DistortedCamera& c, const Eigen::Vector3d& p) {
  if (!p.allFinite() || !(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xy_d = distort(c.distortion, Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return Eigen::Vector2d(c.camera.fx * xy_d.x() + c.camera.cx,
                         c.camera.fy * xy_d.y() + c.camera.cy);
}

namespace detail {

core::ImageU8 blank_print(int squares_x, int squares_y, int margin, int px_per_square, const char* where) {
  const int print_w = (squares_x + 2 * margin) * px_per_square,
            print_h = (squares_y + 2 * margin) * px_per_square;
  if (print_w > 8000 || print_h > 8000) {
    throw std::invalid_argument(core::format_message(where, "texture ", print_w, " x ", print_h,
                                                     " texels exceeds 8000: lower px_per_square"));
  }
  return core::ImageU8(print_w, print_h, 3, kWhite);
}

void validate_distortion(const LensDistortion& d, const char* where) {
  if (!std::isfinite(d.k1) || !std::isfinite(d.k2) || !std::isfinite(d.p1) ||
      !std::isfinite(d.p2) || !std::isfinite(d.k3)) {
    throw std::invalid_argument(core::format_message(where, "distortion (", d.k1, ", ", d.k2, ", ",
                                                     d.p1, ", ", d.p2, ", ", d.k3,
                                                     ") must be finite"));
  }
}

Undistorter::Undistorter(const LensDistortion& d) : d_(d) {
  identity_ = d.k1 == 0 && d.k2 == 0 && d.p1 == 0 && d.p2 == 0 && d.k3 == 0;
  // The radial map r ↦ r·(1 + k1 r² + k2 r⁴ + k3 r⁶) folds back where its derivative
  // 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶ first reaches 0: only rays inside that radius are imaged
  // uniquely. Scanned in r² up to 100 (84° off axis) in steps of 0.5 %, then bisected.
  auto slope = [&](double s) { return 1 + s * (3 * d.k1 + s * (5 * d.k2 + s * 7 * d.k3)); };
  max_r2_ = std::numeric_limits<double>::infinity();
  for (double prev = 0, s = 1e-4; s <= 100; prev = s, s = s * 1.005 + 1e-6) {
    if (slope(s) <= 0) {
      double lo = prev, hi = s;
      for (int k = 0; k < 60; ++k) (slope(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
      max_r2_ = lo;
      break;
    }
  }
}

std::optional<Eigen::Vector2d> Undistorter::operator()(const Eigen::Vector2d& xy_d) const {
  if (!xy_d.allFinite()) return std::nullopt;
  if (identity_) return xy_d;
  Eigen::Vector2d xy = xy_d;
  for (int it = 0; it < 50; ++it) {
    const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
    if (!std::isfinite(r2) || r2 > 1e6) return std::nullopt;  // diverging
    const Eigen::Vector2d e = distort(d_, xy) - xy_d;
    // ∂(x_d, y_d)/∂(x, y) of the plumb_bob model (radial R(r²), dR = dR/d(r²)).
    const double R = 1 + r2 * (d_.k1 + r2 * (d_.k2 + r2 * d_.k3));
    const double dR = d_.k1 + r2 * (2 * d_.k2 + r2 * 3 * d_.k3);
    Eigen::Matrix2d J;
    J(0, 0) = R + 2 * x * x * dR + 2 * d_.p1 * y + 6 * d_.p2 * x;
    J(0, 1) = 2 * x * y * dR + 2 * d_.p1 * x + 2 * d_.p2 * y;
    J(1, 0) = J(0, 1);
    J(1, 1) = R + 2 * y * y * dR + 6 * d_.p1 * y + 2 * d_.p2 * x;
    const double det = J.determinant();
    if (!(det > 0)) return std::nullopt;
    if (e.norm() < 1e-13) return r2 < max_r2_ ? std::optional<Eigen::Vector2d>(xy) : std::nullopt;
    xy -= J.inverse() * e;
  }
  return std::nullopt;
}

DistortedRender render_distorted(render::Renderer& renderer,
                                 std::span<const render::Instance> instances,
                                 const DistortedCamera& dc, const core::Pose& T_world_camera,
                                 int supersample, core::Rgb8 background, bool with_depth,
                                 const char* where) {
  const core::PinholeCamera& cam = dc.camera;
  cam.validate(where);
  validate_distortion(dc.distortion, where);
  if (supersample < 1 || supersample > 8) {
    throw std::invalid_argument(
        core::format_message(where, "supersample=", supersample, " must be 1 ... 8"));
  }
  if (!core::is_rigid(T_world_camera, 1e-6)) {
    throw std::invalid_argument(
        core::format_message(where, "camera pose is not a finite rigid motion"));
  }
  const Undistorter inverse(dc.distortion);
  auto ideal = [&](double u, double v) {
    return inverse(Eigen::Vector2d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy));
  };
  // The ideal rays the image needs: its pixel boundary (every half pixel) and a grid inside.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto extend = [&](double u, double v) {
    const auto xy = ideal(u, v);
    if (!xy) {
      throw std::invalid_argument(core::format_message(
          where, "distortion (", dc.distortion.k1, ", ", dc.distortion.k2, ", ", dc.distortion.p1,
          ", ", dc.distortion.p2, ", ", dc.distortion.k3, ") does not invert at pixel (", u, ", ",
          v, "): the lens model folds over inside the image; use smaller coefficients"));
    }
    lo = lo.cwiseMin(*xy);
    hi = hi.cwiseMax(*xy);
  };
  const double umax = cam.width - 0.5, vmax = cam.height - 0.5;
  for (double u = -0.5; u <= umax; u += 0.5) {
    extend(u, -0.5);
    extend(u, vmax);
  }
  for (double v = -0.5; v <= vmax; v += 0.5) {
    extend(-0.5, v);
    extend(umax, v);
  }
  for (int v = 0; v < cam.height; v += 16) {
    for (int u = 0; u < cam.width; u += 16) extend(u, v);
  }
  // The pinhole render: focal lengths ×s, and a principal point that keeps the render's pixels
  // aligned with the output's sub-samples (output boundary −0.5 ↦ render boundary −0.5 + offset)
  // shifted by whole pixels so that every needed ray is at least 2 pixels inside.
  const int s = supersample;
  core::PinholeCamera rc = cam;
  rc.fx = s * cam.fx;
  rc.fy = s * cam.fy;
  const double cx0 = s * (cam.cx + 0.5) - 0.5, cy0 = s * (cam.cy + 0.5) - 0.5;
  const double ox = std::ceil(2.0 - (rc.fx * lo.x() + cx0)),
               oy = std::ceil(2.0 - (rc.fy * lo.y() + cy0));
  rc.cx = cx0 + ox;
  rc.cy = cy0 + oy;
  const double w_need = std::ceil(rc.fx * hi.x() + rc.cx + 3.0),
               h_need = std::ceil(rc.fy * hi.y() + rc.cy + 3.0);
  if (!(w_need <= 8192 && h_need <= 8192)) {
    throw std::invalid_argument(
        core::format_message(where, "the undistorted render would be ", w_need, " x ", h_need,
                             " px (at most 8192): lower supersample or the distortion"));
  }
  rc.width = static_cast<int>(w_need);
  rc.height = static_cast<int>(h_need);
  const render::RenderResult r = renderer.render(render::View{rc, T_world_camera}, instances,
                                                 {.background = background, .shading = true});
  core::ImageF32 grey_r(rc.width, rc.height, 1);
  for (std::size_t i = 0; i < grey_r.data.size(); ++i) {
    grey_r.data[i] = 0.299f * r.color.data[3 * i] + 0.587f * r.color.data[3 * i + 1] +
                     0.114f * r.color.data[3 * i + 2];
  }
  const float bg = 0.299f * background.r + 0.587f * background.g + 0.114f * background.b;
  auto bilinear = [&](double ur, double vr) -> float {
    const double fu = std::floor(ur), fv = std::floor(vr);
    const int i = static_cast<int>(fu), j = static_cast<int>(fv);
    if (i < 0 || j < 0 || i + 1 >= rc.width || j + 1 >= rc.height) return bg;
    const auto a = static_cast<float>(ur - fu), b = static_cast<float>(vr - fv);
    return (1 - b) * ((1 - a) * grey_r.at(i, j) + a * grey_r.at(i + 1, j)) +
           b * ((1 - a) * grey_r.at(i, j + 1) + a * grey_r.at(i + 1, j + 1));
  };
  DistortedRender out;
  out.grey = core::ImageF32(cam.width, cam.height, 1);
  if (with_depth)
    out.depth = core::ImageF32(cam.width, cam.height, 1, std::numeric_limits<float>::quiet_NaN());
  const float inv = 1.0f / static_cast<float>(s * s);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      float sum = 0;
      for (int b = 0; b < s; ++b) {
        for (int a = 0; a < s; ++a) {
          const auto xy = ideal(u - 0.5 + (a + 0.5) / s, v - 0.5 + (b + 0.5) / s);
          sum += xy ? bilinear(rc.fx * xy->x() + rc.cx, rc.fy * xy->y() + rc.cy) : bg;
        }
      }
      out.grey.at(u, v) = sum * inv;
      if (with_depth) {
        const auto xy = ideal(u, v);
        if (!xy) continue;
        const long i = std::lround(rc.fx * xy->x() + rc.cx),
                   j = std::lround(rc.fy * xy->y() + rc.cy);
        if (i >= 0 && j >= 0 && i < rc.width && j < rc.height) {
          out.depth.at(u, v) = r.depth.at(static_cast<int>(i), static_cast<int>(j));
        }
      }
    }
  }
  return out;
}

core::ImageU8 to_u8(const core::ImageF32& grey, double sigma, int channels, Random& rng) {
  core::ImageU8 out(grey.width, grey.height, channels);
  for (std::size_t i = 0; i < grey.pixel_count(); ++i) {
    const double g = sigma > 0 ? grey.data[i] + rng.normal(0, sigma) : grey.data[i];
    const auto q = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
    for (int c = 0; c < channels; ++c)
      out.data[i * static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)] = q;
  }
  return out;
}

}  // namespace detail

std::vector<core::Pose> calibration_views(const ChessboardSpec& spec,
                                          const core::PinholeCamera& camera,
                                          const LensDistortion& distortion,
                                          const CalibrationViewParams& params) {
  const RigCamera rig[1] = {{{camera, distortion}, core::Pose::Identity()}};
  return calibration_views(spec, rig, params);
}

std::vector<core::Pose> calibration_views(const ChessboardSpec& spec,
                                          std::span<const RigCamera> rig,
                                          const CalibrationViewParams& p) {
  constexpr const char* where = "wsm::sim::calibration_views";
  validate_spec(spec, where);
  if (rig.empty())
    throw std::invalid_argument(core::format_message(where, "the rig has no camera"));
  if (p.count < 1 || p.count > 10000) {
    throw std::invalid_argument(
        core::format_message(where, "count=", p.count, " must be 1 ... 10000"));
  }
  core::require_finite_positive(where, "min_distance_m", p.min_distance_m);
  core::require_finite_positive(where, "max_distance_m", p.max_distance_m);
  if (p.max_distance_m < p.min_distance_m) {
    throw std::invalid_argument(
        core::format_message(where, "max_distance_m=", p.max_distance_m,
                             " must be >= min_distance_m=", p.min_distance_m));
  }
  core::require_finite_nonnegative(where, "min_margin_px", p.min_margin_px);
  if (!(p.max_tilt_rad >= 0 && p.max_tilt_rad <= 1.2) ||
      !(p.max_roll_rad >= 0 && p.max_roll_rad <= std::numbers::pi)) {
    throw std::invalid_argument(core::format_message(
        where, "max_tilt_rad=", p.max_tilt_rad,
        " must be in [0, 1.2] and max_roll_rad=", p.max_roll_rad, " in [0, pi]"));
  }
  std::vector<detail::Undistorter> undistorters;
  for (const RigCamera& rc : rig) {
    rc.camera.camera.validate(where);
    detail::validate_distortion(rc.camera.distortion, where);
    if (!core::is_rigid(rc.T_first_this, 1e-6)) {
      throw std::invalid_argument(
          core::format_message(where, "a rig camera's pose is not a finite rigid motion"));
    }
    undistorters.emplace_back(rc.camera.distortion);
    // A necessary condition: facing the camera at max_distance_m, the inner corners must fit
    // with the margin and the squares' outer corners inside the image (tilted, rolled or nearer
    // the board only grows or leaves the image). The distance each needs, from f·size / room.
    const core::PinholeCamera& c = rc.camera.camera;
    const double outer_w = (spec.inner_cols + 1) * spec.square_m,
                 outer_h = (spec.inner_rows + 1) * spec.square_m;
    const double inner_w = (spec.inner_cols - 1) * spec.square_m,
                 inner_h = (spec.inner_rows - 1) * spec.square_m;
    const double room_w = c.width - 2 * p.min_margin_px, room_h = c.height - 2 * p.min_margin_px;
    const double need =
        std::max({c.fx * inner_w / std::max(room_w, 1e-9), c.fy * inner_h / std::max(room_h, 1e-9),
                  c.fx * outer_w / (c.width - 3.0), c.fy * outer_h / (c.height - 3.0)});
    if (!(room_w > 0 && room_h > 0 && need < p.max_distance_m)) {
      throw std::invalid_argument(core::format_message(
          where, "the board (squares ", outer_w, " x ", outer_h, " m) does not fit into the ",
          c.width, " x ", c.height, " image with min_margin_px=", p.min_margin_px,
          " even facing the camera at max_distance_m=", p.max_distance_m,
          ": raise max_distance_m above ", need, " or use a smaller board"));
    }
  }
  const std::vector<Eigen::Vector3d> corners = chessboard_corners(spec);
  const std::array<Eigen::Vector3d, 4> outer = outer_corners(spec);
  const Eigen::Vector3d centre((spec.inner_cols - 1) * spec.square_m / 2,
                               (spec.inner_rows - 1) * spec.square_m / 2, 0);
  const core::PinholeCamera& first = rig.front().camera.camera;
  Random rng(p.seed);
  std::vector<core::Pose> out;
  out.reserve(static_cast<std::size_t>(p.count));
  constexpr int kMaxDraws = 5000;
  for (int k = 0; k < p.count; ++k) {
    Random view_rng = rng.split();
    bool found = false;
    for (int draw = 0; draw < kMaxDraws && !found; ++draw) {
      const double azimuth = 2 * std::numbers::pi * (k + view_rng.uniform()) / p.count;
      const double tilt = p.max_tilt_rad * view_rng.uniform(0.3, 1.0);
      const double roll = view_rng.uniform(-p.max_roll_rad, p.max_roll_rad);
      const double distance = view_rng.uniform(p.min_distance_m, p.max_distance_m);
      const double u0 = first.cx + view_rng.uniform(-0.4, 0.4) * first.width;
      const double v0 = first.cy + view_rng.uniform(-0.4, 0.4) * first.height;
      // Upright (camera axes = board axes, looking along board +z), rolled about the optical axis,
      // then tilted about the in-plane axis.
      const Eigen::Matrix3d R =
          (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0)) *
           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
              .toRotationMatrix();
      const Eigen::Vector3d ray =
          Eigen::Vector3d((u0 - first.cx) / first.fx, (v0 - first.cy) / first.fy, 1).normalized();
      core::Pose T = core::Pose::Identity();
      T.linear() = R;
      T.translation() = centre - distance * (R * ray);
      bool ok = true;
      for (std::size_t c = 0; c < rig.size() && ok; ++c) {
        const core::Pose T_board_c = T * rig[c].T_first_this;
        if (c > 0) {
          const double dc = (T_board_c.translation() - centre).norm();
          ok = dc >= p.min_distance_m && dc <= p.max_distance_m;
        }
        ok = ok && sees_board(rig[c], undistorters[c], T_board_c, corners, outer, p.min_margin_px);
      }
      if (ok) {
        out.push_back(T);
        found = true;
      }
    }
    if (!found) {
      throw std::invalid_argument(core::format_message(
          where, "no pose for view ", k, " in ", kMaxDraws, " draws sees every corner (distances ",
          p.min_distance_m, " ... ", p.max_distance_m, " m, tilt <= ", p.max_tilt_rad,
          " rad, margin ", p.min_margin_px, " px",
          rig.size() > 1 ? ", by every camera of the rig" : "",
          "): widen the distance range, or lower max_tilt_rad or min_margin_px",
          rig.size() > 1 ? " (and check that the rig's cameras see a common region)" : ""));
    }
  }
  return out;
}

core::ImageU8 render_board_view(render::Renderer& renderer, const core::Mesh& plate,
                                const core::PinholeCamera& camera, const LensDistortion& distortion,
                                const core::Pose& T_board_camera, const ImageNoise& noise,
                                Random& rng) {
  constexpr const char* where = "wsm::sim::render_board_view";
  core::require_finite_nonnegative(where, "sigma_grey", noise.sigma_grey);
  if (plate.empty() || plate.triangles.empty()) {
    throw std::invalid_argument(
        core::format_message(where, "the plate mesh is empty: make it with make_chessboard_plate"));
  }
  camera.validate(where);
  detail::validate_distortion(distortion, where);
  if (noise.supersample < 1 || noise.supersample > 8) {
    throw std::invalid_argument(
        core::format_message(where, "supersample=", noise.supersample, " must be 1 ... 8"));
  }
  if (!core::is_rigid(T_board_camera, 1e-6)) {
    throw std::invalid_argument(
        core::format_message(where, "T_board_camera is not a finite rigid motion"));
  }
  // Uploaded for this render only, and removed however it ends.
  struct Upload {
    render::Renderer& r;
    render::MeshId id;
    ~Upload() {
      try {
        r.remove_mesh(id);
      } catch (...) {  // cannot fail for an id add_mesh returned; never throw from a destructor
      }
    }
  } upload{renderer, renderer.add_mesh(plate)};
  const render::Instance plate_instance{upload.id, core::Pose::Identity(), 1};
  const detail::DistortedRender img =
      detail::render_distorted(renderer, {&plate_instance, 1}, {camera, distortion}, T_board_camera,
                               noise.supersample, kBackground, false, where);
  return detail::to_u8(img.grey, noise.sigma_grey, 3, rng);
}

}  // namespace wsm::sim
