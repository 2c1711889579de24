// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The one 7-Scenes pair every registration benchmark works on (frames 0 and 5 unless
// --frames=A,B), prepared once per process, and what every ICP gets so that the libraries
// solve the same problem:
// - the target: the frame's organized cloud at every 4th pixel in both directions (finite points
//   only, ~19k), no normals (each ICP estimates them: 12 neighbours within 5 cm);
// - the source: every 8th pixel in both directions (~4.8k points, under wsm's 5000-point source
//   subsample, so wsm uses them all too);
// - start at the identity, pairs farther apart than 5 cm rejected, at most 30 iterations.

#include <benchmark/benchmark.h>

#include <string>

#include "support/registration_eval.h"

namespace wsm::bench {

inline constexpr double kMaxCorrespondenceM = 0.05;
inline constexpr int kMaxIterations = 30;
inline constexpr int kNormalNeighbours = 12;
inline constexpr double kNormalRadiusM = 0.05;
inline constexpr int kTargetStride = 4;
inline constexpr int kSourceStride = 8;

struct RegistrationPair {
  std::size_t a = 0, b = 5;  ///< frame indices: a is the target
  io::Frame frame_b;         ///< the source frame (the keypoints benchmark)
  core::Cloud cloud_b;       ///< its full organized cloud
  test::FrameView target, source;
  core::Pose truth = core::Pose::Identity();  ///< T_a_b from the ground-truth camera poses
  core::Cloud icp_target, icp_source;         ///< the strided clouds (unorganized, finite)
};

/// The pair, or nullptr with the reason (no data) in `why`. Defined in bench_registration.cpp.
const RegistrationPair* registration_pair(std::string* why);

/// The peers' cases (icp_point_to_plane/<library>, icp_point_to_point/<library>), registered by
/// bench_registration's main after wsm's when the peer is built in.
void register_open3d();
void register_pcl();

/// The pair, or nullptr after skipping the benchmark with the reason.
inline const RegistrationPair* pair_or_skip(benchmark::State& state) {
  std::string why;
  const RegistrationPair* p = registration_pair(&why);
  if (!p) state.SkipWithError(why.c_str());
  return p;
}

/// Translation (cm) and rotation (deg) errors of an estimate against the pair's ground truth.
inline void error_counters(benchmark::State& state, const RegistrationPair& p,
                           const core::Pose& T_target_source) {
  state.counters["t_err_cm"] = 100 * core::translation_error_m(T_target_source, p.truth);
  state.counters["r_err_deg"] = core::rotation_error_rad(T_target_source, p.truth) * 180 / M_PI;
}

}  // namespace wsm::bench
