// SPDX-License-Identifier: BSD-3-Clause
// Dense stereo through OpenCV's semi-global block matcher (Hirschmüller, PAMI 2008).
#include "wsm/sensing/stereo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/format.h"

namespace wsm::sensing {

std::string_view to_string(StereoMode mode) {
  switch (mode) {
    case StereoMode::sgbm: return "sgbm";
    case StereoMode::sgbm_3way: return "sgbm_3way";
    case StereoMode::hh: return "hh";
  }
  return "unknown";
}

namespace {

using core::format_message;

constexpr int kMaxDisparity = 2047;  // |d| × 16 fits in the matcher's int16 output

void check_positive(const char* where, const char* name, double value) {
  if (!(std::isfinite(value) && value > 0)) {
    throw std::invalid_argument(format_message(where, name, "=", value, " must be finite and > 0"));
  }
}

void check_params(const char* where, const StereoParams& p) {
  auto fail = [where](const char* name, int value, const char* rule) {
    throw std::invalid_argument(format_message(where, "params.", name, "=", value, " ", rule));
  };
  if (p.num_disparities <= 0 || p.num_disparities % 16 != 0) {
    fail("num_disparities", p.num_disparities, "must be a positive multiple of 16");
  }
  // The matcher writes disparity × 16 in 16 bits (and min_disparity − 1 for invalid pixels):
  // every disparity searched must lie in [-2047, 2047].
  if (p.min_disparity_px < -kMaxDisparity || p.min_disparity_px > kMaxDisparity) {
    fail("min_disparity_px", p.min_disparity_px, "must be in [-2047, 2047]");
  }
  if (p.min_disparity_px + p.num_disparities - 1 > kMaxDisparity) {
    fail("num_disparities", p.num_disparities, "takes the largest disparity beyond 2047 px");
  }
  // Larger blocks overflow the matcher's 16-bit costs with the recommended P2.
  if (p.block_size_px < 1 || p.block_size_px > 11 || p.block_size_px % 2 == 0) {
    fail("block_size_px", p.block_size_px, "must be odd, 1 ... 11");
  }
  if (p.p1 < 0) fail("p1", p.p1, "must be >= 0 (0: 8 * channels * block^2)");
  if (p.p2 < 0) fail("p2", p.p2, "must be >= 0 (0: 32 * channels * block^2)");
  if (p.uniqueness_ratio_percent < 0 || p.uniqueness_ratio_percent > 100) {
    fail("uniqueness_ratio_percent", p.uniqueness_ratio_percent, "must be in [0, 100]");
  }
  if (p.speckle_window_px < 0) fail("speckle_window_px", p.speckle_window_px, "must be >= 0");
  if (p.speckle_window_px > 0 && p.speckle_range_px < 1) {
    fail("speckle_range_px", p.speckle_range_px, "must be >= 1 when the speckle filter is on");
  }
  if (p.disp12_max_diff_px < 1) {
    fail("disp12_max_diff_px", p.disp12_max_diff_px, "must be >= 1 (the check is always on)");
  }
  if (p.pre_filter_cap < 1 || p.pre_filter_cap > 63) {
    fail("pre_filter_cap", p.pre_filter_cap, "must be in [1, 63]");
  }
  if (p.mode != StereoMode::sgbm && p.mode != StereoMode::sgbm_3way && p.mode != StereoMode::hh) {
    fail("mode", static_cast<int>(p.mode), "is not a StereoMode");
  }
}

void check_image(const char* where, const char* name, const core::ImageU8& image) {
  if (image.empty() || image.width <= 0 || image.height <= 0) {
    throw std::invalid_argument(format_message(where, name, " is empty (", image.width, "x",
                                               image.height, ")"));
  }
  if (image.channels != 1 && image.channels != 3) {
    throw std::invalid_argument(format_message(where, name, " has ", image.channels,
                                               " channels, expected 1 (grey) or 3 (RGB)"));
  }
  if (image.data.size() != image.pixel_count() * static_cast<std::size_t>(image.channels)) {
    throw std::invalid_argument(format_message(where, name, " holds ", image.data.size(),
                                               " values, not ", image.width, "x", image.height,
                                               "x", image.channels));
  }
}

void check_pair(const char* where, const core::ImageU8& left, const core::ImageU8& right) {
  check_image(where, "left", left);
  check_image(where, "right", right);
  if (left.width != right.width || left.height != right.height || left.channels != right.channels) {
    throw std::invalid_argument(format_message(
        where, "left is ", left.width, "x", left.height, "x", left.channels, " but right is ",
        right.width, "x", right.height, "x", right.channels, " (a rectified pair is one size)"));
  }
}

cv::Mat as_mat(const core::ImageU8& image) {
  // OpenCV only reads the buffer; the channel order (RGB, not BGR) does not matter to matching.
  return cv::Mat(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                 const_cast<std::uint8_t*>(image.data.data()));
}

int opencv_mode(StereoMode mode) {
  switch (mode) {
    case StereoMode::sgbm: return cv::StereoSGBM::MODE_SGBM;
    case StereoMode::sgbm_3way: return cv::StereoSGBM::MODE_SGBM_3WAY;
    case StereoMode::hh: return cv::StereoSGBM::MODE_HH;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

core::ImageF32 disparity(const char* where, const core::ImageU8& left, const core::ImageU8& right,
                         const StereoParams& p) {
  check_params(where, p);
  check_pair(where, left, right);
  const int cn = left.channels;
  const int area = p.block_size_px * p.block_size_px;
  const int p1 = p.p1 > 0 ? p.p1 : 8 * cn * area;
  const int p2 = p.p2 > 0 ? p.p2 : 32 * cn * area;
  if (p2 <= p1) {
    throw std::invalid_argument(format_message(where, "params.p2=", p2, " must be > p1=", p1));
  }
  const int max_disparity = p.min_disparity_px + p.num_disparities;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      p.min_disparity_px, p.num_disparities, p.block_size_px, p1, p2,
      p.disp12_max_diff_px, p.pre_filter_cap,
      p.uniqueness_ratio_percent, p.speckle_window_px, p.speckle_range_px, opencv_mode(p.mode));

  // SGBM leaves columns u < min_disparity + num_disparities invalid. Padding both images on the
  // left by that much moves every real column into the matched range; a pixel then gets only
  // disparities whose match lies in the real right image or in its padding, and the padding
  // (a replicated border column, without texture) rarely wins against a true match and fails
  // the uniqueness test when it ties.
  const int pad = p.match_left_border ? std::max(0, max_disparity) : 0;
  cv::Mat l = as_mat(left), r = as_mat(right);
  if (pad > 0) {
    cv::Mat lp, rp;
    cv::copyMakeBorder(l, lp, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(r, rp, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    l = lp;
    r = rp;
  }
  cv::Mat raw;  // CV_16S, disparity × 16 (StereoMatcher::DISP_SCALE)
  sgbm->compute(l, r, raw);

  core::ImageF32 out(left.width, left.height, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int scale = static_cast<int>(cv::StereoMatcher::DISP_SCALE);
  const int invalid_below = p.min_disparity_px * scale;
  // Winners at the ends of the range carry no sub-pixel fit, so their values are exact.
  const int lowest = p.reject_range_ends ? p.min_disparity_px * scale : invalid_below - 1;
  const int highest = p.reject_range_ends ? (max_disparity - 1) * scale : max_disparity * scale;
  const float to_px = 1.0f / static_cast<float>(scale);
  for (int v = 0; v < left.height; ++v) {
    const std::int16_t* row = raw.ptr<std::int16_t>(v) + pad;
    float* dst = out.data.data() + static_cast<std::size_t>(v) * left.width;
    for (int u = 0; u < left.width; ++u) {
      // OpenCV marks invalid pixels with (min_disparity - 1) × 16.
      const int d = row[u];
      const bool invalid = d < invalid_below || d == lowest || d == highest;
      dst[u] = invalid ? nan : static_cast<float>(d) * to_px;
    }
  }
  return out;
}

core::ImageF32 depth(const char* where, const core::ImageF32& disp, double fx_px,
                     double baseline_m) {
  check_positive(where, "fx_px", fx_px);
  check_positive(where, "baseline_m", baseline_m);
  if (disp.channels != 1) {
    throw std::invalid_argument(
        format_message(where, "disparity has ", disp.channels, " channels, expected 1"));
  }
  if (disp.data.size() != disp.pixel_count()) {
    throw std::invalid_argument(format_message(where, "disparity holds ", disp.data.size(),
                                               " values, not ", disp.width, "x", disp.height));
  }
  core::ImageF32 z(disp.width, disp.height, 1);
  const double fb = fx_px * baseline_m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < disp.data.size(); ++i) {
    const float d = disp.data[i];
    // False for NaN as well: no disparity, no depth.
    z.data[i] = d > 0 ? static_cast<float>(fb / d) : nan;
  }
  return z;
}

}  // namespace

StereoParams StereoParams::for_depth_range(double fx_px, double baseline_m, double z_min_m,
                                           double z_max_m) {
  constexpr const char* where = "wsm::sensing::StereoParams::for_depth_range";
  check_positive(where, "fx_px", fx_px);
  check_positive(where, "baseline_m", baseline_m);
  check_positive(where, "z_min_m", z_min_m);
  if (!(z_max_m > z_min_m)) {  // +inf is allowed: disparity 0
    throw std::invalid_argument(
        format_message(where, "z_max_m=", z_max_m, " must be > z_min_m=", z_min_m));
  }
  const double fb = fx_px * baseline_m;
  const double d_min = std::floor(fb / z_max_m);
  const double d_max = std::ceil(fb / z_min_m);
  if (d_max > kMaxDisparity) {
    throw std::invalid_argument(format_message(where, "z_min_m=", z_min_m,
                                               " needs disparities up to ", d_max, " px (at most ",
                                               kMaxDisparity, ")"));
  }
  StereoParams p;
  p.min_disparity_px = static_cast<int>(d_min);
  const int span = static_cast<int>(d_max - d_min) + 1;  // both ends included
  p.num_disparities = (span + 15) / 16 * 16;
  return p;
}

core::ImageF32 compute_disparity(const core::ImageU8& left, const core::ImageU8& right,
                                 const StereoParams& params) {
  return disparity("wsm::sensing::compute_disparity", left, right, params);
}

core::ImageF32 disparity_to_depth(const core::ImageF32& disparity, double fx_px,
                                  double baseline_m) {
  return depth("wsm::sensing::disparity_to_depth", disparity, fx_px, baseline_m);
}

namespace {

core::Cloud cloud(const char* where, const core::ImageF32& disp, const core::ImageU8& left,
                  const core::PinholeCamera& camera, double baseline_m) {
  camera.validate(where);
  check_image(where, "left", left);
  if (left.width != camera.width || left.height != camera.height || disp.width != camera.width ||
      disp.height != camera.height) {
    throw std::invalid_argument(format_message(where, "left is ", left.width, "x", left.height,
                                               ", disparity ", disp.width, "x", disp.height,
                                               " but the camera is ", camera.width, "x",
                                               camera.height));
  }
  const core::ImageF32 z = depth(where, disp, camera.fx, baseline_m);
  if (left.channels == 3) return core::cloud_from_rgbd(z, left, camera);
  core::ImageU8 rgb(left.width, left.height, 3);
  for (std::size_t i = 0; i < left.data.size(); ++i) {
    rgb.data[3 * i] = rgb.data[3 * i + 1] = rgb.data[3 * i + 2] = left.data[i];
  }
  return core::cloud_from_rgbd(z, rgb, camera);
}

}  // namespace

core::Cloud disparity_to_cloud(const core::ImageF32& disparity, const core::ImageU8& left,
                               const core::PinholeCamera& camera, double baseline_m) {
  return cloud("wsm::sensing::disparity_to_cloud", disparity, left, camera, baseline_m);
}

core::Cloud stereo_to_cloud(const core::ImageU8& left, const core::ImageU8& right,
                            const core::PinholeCamera& camera, double baseline_m,
                            const StereoParams& params) {
  constexpr const char* where = "wsm::sensing::stereo_to_cloud";
  // Cheap checks before the matching.
  camera.validate(where);
  check_positive(where, "baseline_m", baseline_m);
  check_pair(where, left, right);
  if (left.width != camera.width || left.height != camera.height) {
    throw std::invalid_argument(format_message(where, "images are ", left.width, "x", left.height,
                                               " but the camera is ", camera.width, "x",
                                               camera.height));
  }
  return cloud(where, disparity(where, left, right, params), left, camera, baseline_m);
}

}  // namespace wsm::sensing
