// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The inner loops of two-stage RANSAC over structure-of-arrays points: the hot path of the
// whole system (issue: "make the inner loop fast"). Written so the compiler vectorizes them;
// on x86-64 with GCC each is also built for AVX2 and picked at load time (target_clones), so
// one binary runs everywhere and uses the wider registers where they exist.

#include <cstddef>
#include <cstdint>

namespace wsm::planes::kernels {

/// The plane a·x + b·y + c·z + d = 0 with unit normal (a, b, c).
struct PlaneF {
  float a, b, c, d;
};

/// Stage-1 support: points with |n·x + d| < tau (eq. 1) and, when `nx` is not null,
/// |n·M| > sigma for their normal M (eq. 2).
std::size_t count_support(const float* x, const float* y, const float* z, const float* nx, const float* ny,
                          const float* nz, std::size_t m, PlaneF p, float tau, float sigma);

/// Marks mask[i] = 1 for points of [lo, hi) within tau of the plane, else 0; returns the count.
std::size_t mark_inliers(const float* x, const float* y, const float* z, std::size_t lo, std::size_t hi, PlaneF p,
                         float tau, std::uint8_t* mask);

/// Sums of the marked points of [lo, hi): n, x, y, z, xx, xy, xz, yy, yz, zz (double).
void sum_moments(const float* x, const float* y, const float* z, const std::uint8_t* mask, std::size_t lo,
                 std::size_t hi, double out[10]);

}  // namespace wsm::planes::kernels
