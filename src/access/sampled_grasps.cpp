// SPDX-License-Identifier: BSD-3-Clause
// Grasp samples across the target's silhouette along one accessible direction (seed 000 §4.3,
// Fig. 13-14): where the jaws close across the target, how deep the gripper gets before it
// meets the environment or the target's face, scored by that overlap.
#include <algorithm>
#include <cmath>
#include <limits>

#include "access/access_views.h"

namespace wsm::access::detail {

int sample_grasps(AccessViews& views, int di, const DirectionResult& dr, const AccessParams& params,
                  std::vector<GraspCandidate>& out) {
  const DirectionView& dv = views.view();
  const GripperParams& g = params.gripper;
  const int N = dv.size;
  const core::ImageF32 &env_near = views.env_near(), &tgt_near = views.target_near(), &tgt_far = views.target_far();
  const core::Pose T_wc = views.T_world_camera();
  const Eigen::Vector3d& d = dr.direction_world;
  // What the gripper must pass: the environment and the target itself (the palm stops at
  // the target's face; fingers too narrow for it would hit it). The baseline looks at the
  // target alone.
  std::vector<float> obstacle(static_cast<std::size_t>(N) * static_cast<std::size_t>(N));
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      obstacle[static_cast<std::size_t>(v) * static_cast<std::size_t>(N) + static_cast<std::size_t>(u)] =
          params.database_grasps ? finite_or_inf(tgt_near.at(u, v))
                                 : std::min(finite_or_inf(env_near.at(u, v)), finite_or_inf(tgt_near.at(u, v)));
    }
  }
  int found = 0;
  for (int k = 0; k < 2; ++k) {
    // Image axes: a runs across the fingers (x_g), b along the closing axis (y_g).
    // k = 0: a = u, b = v; k = 1: a = −v, b = u.
    auto pixel_of = [&](int a, int b) { return k == 0 ? std::pair{a, b} : std::pair{b, -a - 1}; };
    // The target's pixels in (a, b): a-range of the silhouette.
    int a_lo = N, a_hi = -N;
    for (int v = 0; v < N; ++v) {
      for (int u = 0; u < N; ++u) {
        if (!std::isfinite(tgt_near.at(u, v))) continue;
        const int a = k == 0 ? u : -v - 1;
        a_lo = std::min(a_lo, a);
        a_hi = std::max(a_hi, a);
      }
    }
    if (a_lo > a_hi) continue;
    const int band = std::max(0, static_cast<int>(std::floor(0.5 * g.finger_width_m / dv.pixel)));
    struct Sample {
      int a, b_corner2;  // b_corner2: twice the pixel-corner coordinate of the jaws' midline
      double width, front, back;
    };
    std::vector<Sample> samples;
    const int K = params.samples_per_axis;
    for (int i = 0; i < K; ++i) {
      const int a0 = a_lo + static_cast<int>(std::floor((i + 0.5) * (a_hi - a_lo + 1) / K));
      int b_lo = N, b_hi = -N;
      float front = kInf, back = -kInf;
      for (int a = a0 - band; a <= a0 + band; ++a) {
        for (int b = -N; b < N; ++b) {
          const auto [u, v] = pixel_of(a, b);
          if (u < 0 || v < 0 || u >= N || v >= N) continue;
          const float tn = tgt_near.at(u, v);
          if (!std::isfinite(tn)) continue;
          b_lo = std::min(b_lo, b);
          b_hi = std::max(b_hi, b);
          front = std::min(front, tn);
          back = std::max(back, tgt_far.at(u, v));
        }
      }
      if (b_lo > b_hi) continue;
      const double width = (b_hi - b_lo + 1) * dv.pixel;
      // The jaws open by the clearance each side where the stroke allows, by at least a pixel.
      if (width + 2 * dv.pixel > g.max_opening_m) continue;
      samples.push_back({a0, b_lo + b_hi + 1, width, front, back});
    }
    if (samples.empty()) continue;
    double opening = 0;
    for (const Sample& s : samples) opening = std::max(opening, s.width + 2 * params.clearance_m);
    opening = std::min(opening, g.max_opening_m);
    // k = 0: the gripper's axes are the camera's; k = 1: y_g = x_c, x_g = −y_c.
    const double roll = k == 0 ? 0.0 : -0.5 * M_PI;
    const Footprint& fp = views.footprint(roll, opening);
    const Eigen::Matrix3d R_cg = gripper_roll(roll);
    for (const Sample& s : samples) {
      // The jaws' midline on a pixel corner (footprints shift by whole pixels only).
      const int b_shift = s.b_corner2 / 2;
      // The gripper origin's pixel corner in (u, v): a at the band's centre pixel corner.
      const auto [su, sv] = k == 0 ? std::pair{s.a, b_shift} : std::pair{b_shift, -s.a};
      // The palm stops a clearance short of the face; thin objects end before the fingertips do.
      const double reach = std::min(g.finger_length_m - params.clearance_m, static_cast<double>(s.back - s.front));
      const double full = s.front + reach;  // fingertip depth at the full grasp
      double limit = std::numeric_limits<double>::infinity();
      std::uint64_t free_at_full = 0;
      for (const Footprint::Px& p : fp.px) {
        const int u = su + p.du, v = sv + p.dv;
        double room = std::numeric_limits<double>::infinity();
        if (u >= 0 && v >= 0 && u < N && v < N) {
          room = obstacle[static_cast<std::size_t>(v) * static_cast<std::size_t>(N) + static_cast<std::size_t>(u)] -
                 p.lead - params.clearance_m;
        }
        limit = std::min(limit, room);
        if (room >= full) ++free_at_full;
      }
      const double tip = std::min(limit, full);
      const double overlap = tip - s.front;
      if (!(overlap >= params.min_overlap_m) || reach <= 0) continue;
      GraspCandidate c;
      c.direction = di;
      c.overlap_m = overlap;
      c.go = std::clamp(overlap / reach, 0.0, 1.0);
      c.ad = views.direction_quality(d, dr.quality);
      c.score = params.k_o * c.go + params.k_d * c.ad;
      c.opening_m = opening;
      c.gripper_px = fp.px.size();
      c.gripper_visible_px = free_at_full;
      c.shortfall_m = std::max(0.0, full - tip);
      core::Pose T_cg = core::Pose::Identity();
      T_cg.linear() = R_cg;
      T_cg.translation() = dv.camera_point(su, sv, tip);
      c.T_world_grasp = T_wc * T_cg;
      views.set_line_ends(c, d);
      out.push_back(c);
      ++found;
    }
  }
  return found;
}

}  // namespace wsm::access::detail
