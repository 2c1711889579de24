// SPDX-License-Identifier: BSD-3-Clause
// Flying-pixel detection and edge-preserving smoothing of depth images (seed 002 §IV-B).
#include "wsm/sensing/depth_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "wsm/core/format.h"
#include "wsm/core/parallel.h"

namespace wsm::sensing {

std::string_view to_string(FlyingPixelAction action) {
  switch (action) {
    case FlyingPixelAction::remove:
      return "remove";
    case FlyingPixelAction::pseudo:
      return "pseudo";
  }
  return "unknown";
}

std::string_view to_string(DepthClass c) {
  switch (c) {
    case DepthClass::invalid:
      return "invalid";
    case DepthClass::kept:
      return "kept";
    case DepthClass::smoothed:
      return "smoothed";
    case DepthClass::flying_removed:
      return "flying_removed";
    case DepthClass::pseudo:
      return "pseudo";
  }
  return "unknown";
}

namespace {

using core::format_message;

constexpr const char* kWhere = "wsm::sensing::filter_depth";
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kEdgeRadius = 2;  // the 5 × 5 windows of rules (b) and (c)
constexpr int kMaxSmoothingRadius = 7;
constexpr int kTable = 2 * kMaxSmoothingRadius + 1;
constexpr int kRowsPerChunk = 16;
// The plane fit of the smoothing needs its weighted pixel offsets to spread in two directions:
// det of their centred second moments > this × (weight sum)² (a full 5 × 5 window gives ~4).
constexpr double kMinPlaneDet = 1e-2;

// exp(−t) for the bilateral range weight from a table (t in [0, 16), linear interpolation; 0
// beyond, where the weight is below 1e-7): the filter's hot loop, deterministic everywhere.
class RangeWeight {
 public:
  RangeWeight() {
    for (std::size_t i = 0; i < table_.size(); ++i)
      table_[i] = std::exp(-static_cast<double>(i) / kSteps);
  }
  [[nodiscard]] double operator()(double t) const {
    if (!(t < kMax)) return 0.0;
    const double x = t * kSteps;
    const auto i = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr double kSteps = 256, kMax = 16;
  std::array<double, static_cast<std::size_t>(kMax* kSteps) + 2> table_{};
};

void check_params(const DepthFilterParams& p) {
  auto fail = [](const char* name, double value, const char* rule) {
    throw std::invalid_argument(format_message(kWhere, "params.", name, "=", value, " ", rule));
  };
  const DepthNoiseModel& n = p.noise;
  if (!(std::isfinite(n.sigma_m) && n.sigma_m > 0)) {
    fail("noise.sigma_m", n.sigma_m, "must be finite and > 0 (the noise at zero depth)");
  }
  if (!(std::isfinite(n.sigma_per_m) && n.sigma_per_m >= 0)) {
    fail("noise.sigma_per_m", n.sigma_per_m, "must be finite and >= 0");
  }
  if (!(std::isfinite(n.sigma_per_m2) && n.sigma_per_m2 >= 0)) {
    fail("noise.sigma_per_m2", n.sigma_per_m2, "must be finite and >= 0");
  }
  if (!(std::isfinite(p.jump_sigmas) && p.jump_sigmas > 0)) {
    fail("jump_sigmas", p.jump_sigmas, "must be finite and > 0 (3 is usual)");
  }
  if (!(p.max_incidence_rad >= 0 && p.max_incidence_rad < std::numbers::pi / 2)) {
    fail("max_incidence_rad", p.max_incidence_rad, "must be in [0, pi/2)");
  }
  if (p.flying != FlyingPixelAction::remove && p.flying != FlyingPixelAction::pseudo) {
    fail("flying", static_cast<int>(p.flying), "is not a FlyingPixelAction");
  }
  if (p.smoothing_radius_px < 1 || p.smoothing_radius_px > kMaxSmoothingRadius) {
    fail("smoothing_radius_px", p.smoothing_radius_px, "must be in [1, 7]");
  }
  if (!(std::isfinite(p.smoothing_sigma_px) && p.smoothing_sigma_px > 0)) {
    fail("smoothing_sigma_px", p.smoothing_sigma_px, "must be finite and > 0");
  }
  if (!(std::isfinite(p.range_sigmas) && p.range_sigmas > 0)) {
    fail("range_sigmas", p.range_sigmas, "must be finite and > 0");
  }
  if (p.threads < 0) fail("threads", p.threads, "must be >= 0 (0: one per hardware thread)");
}

void check_input(const core::ImageF32& depth, const core::PinholeCamera& camera) {
  camera.validate(kWhere);
  if (depth.channels != 1) {
    throw std::invalid_argument(
        format_message(kWhere, "depth has ", depth.channels, " channels, expected 1 (metres)"));
  }
  if (depth.width != camera.width || depth.height != camera.height) {
    throw std::invalid_argument(format_message(kWhere, "depth is ", depth.width, "x", depth.height,
                                               " but the camera is ", camera.width, "x",
                                               camera.height));
  }
  if (depth.data.size() != depth.pixel_count()) {
    throw std::invalid_argument(format_message(kWhere, "depth holds ", depth.data.size(),
                                               " values, not ", depth.width, "x", depth.height));
  }
}

/// The jump test of DepthFilterParams, with the lateral spacing of every offset in a window
/// tabulated once. The noise part comes per pixel (Grid::noise, tabulated by filter_depth):
/// σ grows with depth (its coefficients are >= 0), so σ of the nearer depth is the smaller σ.
class JumpTest {
 public:
  JumpTest(const DepthFilterParams& p, const core::PinholeCamera& camera)
      : noise_(p.noise), noise_factor_(p.jump_sigmas * std::numbers::sqrt2) {
    const double tan_incidence = std::tan(p.max_incidence_rad);
    for (int dv = -kMaxSmoothingRadius; dv <= kMaxSmoothingRadius; ++dv) {
      for (int du = -kMaxSmoothingRadius; du <= kMaxSmoothingRadius; ++du) {
        slope_[index(du, dv)] =
            static_cast<float>(std::hypot(du / camera.fx, dv / camera.fy) * tan_incidence);
      }
    }
  }

  /// jump_sigmas · √2 · σ(z): the noise part of the threshold at depth z.
  [[nodiscard]] float noise_threshold(double z) const {
    return static_cast<float>(noise_factor_ * noise_.sigma_at(z));
  }
  /// The largest depth difference of two pixels (du, dv) apart on one surface, for the nearer
  /// depth z and its noise threshold tn.
  [[nodiscard]] float threshold(float z, float tn, int du, int dv) const {
    return tn + z * slope_[index(du, dv)];
  }
  /// Whether depths a, b (noise thresholds ta, tb) (du, dv) apart are across a jump.
  [[nodiscard]] bool across(float a, float ta, float b, float tb, int du, int dv) const {
    return a <= b ? b - a > threshold(a, ta, du, dv) : a - b > threshold(b, tb, du, dv);
  }

 private:
  static int index(int du, int dv) {
    return (dv + kMaxSmoothingRadius) * kTable + du + kMaxSmoothingRadius;
  }
  DepthNoiseModel noise_;
  double noise_factor_;
  std::array<float, kTable * kTable> slope_{};
};

/// Row-major access with NaN outside the image.
struct Grid {
  const std::vector<float>& z;
  const std::vector<float>& noise;  ///< JumpTest::noise_threshold of each pixel
  int w, h;
  [[nodiscard]] float at(int u, int v) const {
    return u < 0 || v < 0 || u >= w || v >= h ? kNaN : z[static_cast<std::size_t>(v) * w + u];
  }
  [[nodiscard]] float noise_at(int u, int v) const { return noise[index(u, v)]; }
  [[nodiscard]] std::size_t index(int u, int v) const {
    return static_cast<std::size_t>(v) * w + u;
  }
  [[nodiscard]] bool inside(int u, int v) const { return u >= 0 && v >= 0 && u < w && v < h; }
};

/// Runs `row(v)` for every row, in chunks of rows on `threads` threads; each row writes only
/// its own pixels, so the result does not depend on the thread count.
template <typename Row>
void for_rows(int height, int threads, const Row& row) {
  const std::size_t chunks = static_cast<std::size_t>((height + kRowsPerChunk - 1) / kRowsPerChunk);
  core::parallel_chunks(chunks, threads, [&](std::size_t c) {
    const int v0 = static_cast<int>(c) * kRowsPerChunk;
    const int v1 = std::min(height, v0 + kRowsPerChunk);
    for (int v = v0; v < v1; ++v) row(v);
  });
}

// Rules (a) and (b): a pixel with a neighbour across a jump that is mostly surrounded by jumps,
// or that lies between a nearer and a farther surface of its 5 × 5 window.
bool mixed(const Grid& g, const JumpTest& jump, int u, int v) {
  const float z = g.at(u, v), tz = g.noise_at(u, v);
  int support = 0, jumps = 0;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      if (du == 0 && dv == 0) continue;
      const float q = g.at(u + du, v + dv);
      if (std::isnan(q)) continue;
      if (jump.across(z, tz, q, g.noise_at(u + du, v + dv), du, dv))
        ++jumps;
      else
        ++support;
    }
  }
  if (jumps == 0) return false;
  if (jumps >= support) return true;     // (a)
  bool nearer = false, farther = false;  // (b)
  for (int dv = -kEdgeRadius; dv <= kEdgeRadius; ++dv) {
    for (int du = -kEdgeRadius; du <= kEdgeRadius; ++du) {
      const float q = g.at(u + du, v + dv);
      if (std::isnan(q)) continue;
      if (q < z)
        nearer = nearer || z - q > jump.threshold(q, g.noise_at(u + du, v + dv), du, dv);
      else
        farther = farther || q - z > jump.threshold(z, tz, du, dv);
    }
  }
  return nearer && farther;
}

// Rule (c): a pixel touching a mixed one with an unmixed pixel across a jump within 2 px.
bool edge_band(const Grid& g, const std::vector<std::uint8_t>& mixed_flag, const JumpTest& jump,
               int u, int v) {
  bool touches = false;
  for (int dv = -1; dv <= 1 && !touches; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      if (g.inside(u + du, v + dv) && mixed_flag[g.index(u + du, v + dv)]) {
        touches = true;
        break;
      }
    }
  }
  if (!touches) return false;
  const float z = g.at(u, v), tz = g.noise_at(u, v);
  for (int dv = -kEdgeRadius; dv <= kEdgeRadius; ++dv) {
    for (int du = -kEdgeRadius; du <= kEdgeRadius; ++du) {
      const float q = g.at(u + du, v + dv);
      if (std::isnan(q) || mixed_flag[g.index(u + du, v + dv)]) continue;
      if (jump.across(z, tz, q, g.noise_at(u + du, v + dv), du, dv)) return true;
    }
  }
  return false;
}

float median(std::vector<float>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The pseudo measurement of a flying pixel (seed 002 §IV-B): the median depth of the
// neighbouring surface (the nearest or the farthest depths of the non-flying pixels of its
// 5 × 5 window) that is nearer to its own depth; NaN when no neighbour is left.
float pseudo_depth(const Grid& g, const std::vector<std::uint8_t>& flying, const JumpTest& jump,
                   int u, int v, std::vector<float>& scratch) {
  scratch.clear();
  for (int dv = -kEdgeRadius; dv <= kEdgeRadius; ++dv) {
    for (int du = -kEdgeRadius; du <= kEdgeRadius; ++du) {
      const float q = g.at(u + du, v + dv);
      if (!std::isnan(q) && !flying[g.index(u + du, v + dv)]) scratch.push_back(q);
    }
  }
  if (scratch.empty()) return kNaN;
  const auto [lo_it, hi_it] = std::minmax_element(scratch.begin(), scratch.end());
  const float lo = *lo_it, hi = *hi_it;
  const float t_lo = jump.noise_threshold(lo), t_hi = jump.noise_threshold(hi);
  std::vector<float> near, far;
  for (const float q : scratch) {
    if (q <= lo + t_lo) near.push_back(q);
    if (q >= hi - t_hi) far.push_back(q);
  }
  const float near_z = median(near), far_z = median(far);
  const float z = g.at(u, v);
  return std::abs(z - near_z) <= std::abs(far_z - z) ? near_z : far_z;
}

}  // namespace

DepthFilterResult filter_depth(const core::ImageF32& depth, const core::PinholeCamera& camera,
                               const DepthFilterParams& params) {
  check_params(params);
  check_input(depth, camera);
  const int w = depth.width, h = depth.height;
  const std::size_t n = depth.pixel_count();

  DepthFilterResult result;
  std::vector<float> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float d = depth.data[i];
    const bool valid = std::isfinite(d) && d > 0;
    z[i] = valid ? d : kNaN;
    result.input_valid += valid ? 1 : 0;
  }
  const JumpTest jump(params, camera);
  std::vector<float> noise(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    noise[i] = std::isnan(z[i]) ? 0.0f : jump.noise_threshold(z[i]);
  const Grid g{z, noise, w, h};

  // Rules (a), (b), then (c) on their result: each pass reads only the one before.
  std::vector<std::uint8_t> mixed_flag(n, 0), flying(n, 0);
  for_rows(h, params.threads, [&](int v) {
    for (int u = 0; u < w; ++u) {
      if (!std::isnan(g.at(u, v))) mixed_flag[g.index(u, v)] = mixed(g, jump, u, v) ? 1 : 0;
    }
  });
  for_rows(h, params.threads, [&](int v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = g.index(u, v);
      if (std::isnan(z[i])) continue;
      flying[i] = mixed_flag[i] || edge_band(g, mixed_flag, jump, u, v) ? 1 : 0;
    }
  });

  // Output: flying pixels removed or snapped, the others smoothed by the bilateral filter.
  result.depth = core::ImageF32(w, h, 1, kNaN);
  result.classes = core::ImageU8(w, h, 1, static_cast<std::uint8_t>(DepthClass::invalid));
  const int r = params.smoothing_radius_px;
  std::array<double, kTable * kTable> spatial{};
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      spatial[(dv + r) * kTable + du + r] = std::exp(
          -(du * du + dv * dv) / (2 * params.smoothing_sigma_px * params.smoothing_sigma_px));
    }
  }
  const RangeWeight range_weight;
  std::vector<double> abs_change(static_cast<std::size_t>(h), 0.0);
  for_rows(h, params.threads, [&](int v) {
    std::vector<float> scratch;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = g.index(u, v);
      const float zp = z[i];
      if (std::isnan(zp)) continue;
      auto set = [&](float value, DepthClass c) {
        result.depth.data[i] = value;
        result.classes.data[i] = static_cast<std::uint8_t>(c);
      };
      if (flying[i]) {
        const float snapped = params.flying == FlyingPixelAction::pseudo
                                  ? pseudo_depth(g, flying, jump, u, v, scratch)
                                  : kNaN;
        if (std::isnan(snapped))
          set(kNaN, DepthClass::flying_removed);
        else
          set(snapped, DepthClass::pseudo);
        continue;
      }
      if (!params.smooth) {
        set(zp, DepthClass::kept);
        continue;
      }
      // Weighted plane fit z − z_p = a + b·du + c·dv over the window (centred sums).
      const double sigma_r = params.range_sigmas * params.noise.sigma_at(zp);
      const double inv_2sr2 = 1.0 / (2 * sigma_r * sigma_r);
      const float tp = noise[i];
      double sw = 1.0, su = 0, sv = 0, sz = 0, suu = 0, suv = 0, svv = 0, suz = 0, svz = 0;
      int neighbours = 0;
      for (int dv = -r; dv <= r; ++dv) {
        const int y = v + dv;
        if (y < 0 || y >= h) continue;
        const float* zrow = z.data() + g.index(0, y);
        const float* nrow = noise.data() + g.index(0, y);
        const std::uint8_t* frow = flying.data() + g.index(0, y);
        for (int du = -r; du <= r; ++du) {
          const int x = u + du;
          if ((du == 0 && dv == 0) || x < 0 || x >= w) continue;
          const float q = zrow[x];
          if (std::isnan(q) || frow[x] || jump.across(zp, tp, q, nrow[x], du, dv)) continue;
          const double dz = static_cast<double>(q) - zp;
          const double wq = spatial[(dv + r) * kTable + du + r] * range_weight(dz * dz * inv_2sr2);
          if (wq <= 0) continue;
          sw += wq;
          su += wq * du;
          sv += wq * dv;
          sz += wq * dz;
          suu += wq * du * du;
          suv += wq * du * dv;
          svv += wq * dv * dv;
          suz += wq * du * dz;
          svz += wq * dv * dz;
          ++neighbours;
        }
      }
      if (neighbours == 0) {
        set(zp, DepthClass::kept);
        continue;
      }
      const double mu = su / sw, mv = sv / sw, mz = sz / sw;
      const double cuu = suu - sw * mu * mu, cuv = suv - sw * mu * mv, cvv = svv - sw * mv * mv;
      const double cuz = suz - sw * mu * mz, cvz = svz - sw * mv * mz;
      const double det = cuu * cvv - cuv * cuv;
      double offset = mz;  // the weighted mean, when no plane is fixed
      if (neighbours >= 3 && det > kMinPlaneDet * sw * sw) {
        const double b = (cvv * cuz - cuv * cvz) / det;
        const double c = (cuu * cvz - cuv * cuz) / det;
        offset = mz - b * mu - c * mv;
      }
      const float smoothed = static_cast<float>(zp + offset);
      if (smoothed == zp) {
        set(zp, DepthClass::kept);
      } else {
        set(smoothed, DepthClass::smoothed);
        abs_change[static_cast<std::size_t>(v)] += std::abs(static_cast<double>(smoothed) - zp);
      }
    }
  });

  double total_change = 0;
  for (const double a : abs_change) total_change += a;  // row order: thread-count independent
  for (std::size_t i = 0; i < n; ++i) {
    const float out = result.depth.data[i];
    if (!std::isnan(z[i]) && !(out == z[i])) ++result.changed;  // removed, snapped or smoothed
    switch (static_cast<DepthClass>(result.classes.data[i])) {
      case DepthClass::flying_removed:
        ++result.flying;
        break;
      case DepthClass::pseudo:
        ++result.flying, ++result.pseudo;
        break;
      case DepthClass::smoothed:
        ++result.smoothed;
        break;
      case DepthClass::invalid:
      case DepthClass::kept:
        break;
    }
  }
  result.mean_abs_smoothing_m =
      result.smoothed > 0 ? total_change / static_cast<double>(result.smoothed) : 0.0;
  return result;
}

}  // namespace wsm::sensing
