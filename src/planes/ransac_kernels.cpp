// SPDX-License-Identifier: BSD-3-Clause
#include "ransac_kernels.h"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WSM_HOT __attribute__((target_clones("avx2", "default")))
#else
#define WSM_HOT
#endif

namespace wsm::planes::kernels {

WSM_HOT std::size_t count_support(const float* x, const float* y, const float* z, const float* nx, const float* ny,
                                  const float* nz, std::size_t m, PlaneF p, float tau, float sigma) {
  unsigned support = 0;
  if (nx) {
#pragma omp simd reduction(+ : support)
    for (std::size_t i = 0; i < m; ++i) {
      const float e = std::fabs(p.a * x[i] + p.b * y[i] + p.c * z[i] + p.d);
      const float g = std::fabs(p.a * nx[i] + p.b * ny[i] + p.c * nz[i]);
      support += static_cast<unsigned>((e < tau) & (g > sigma));
    }
  } else {
#pragma omp simd reduction(+ : support)
    for (std::size_t i = 0; i < m; ++i) {
      support += static_cast<unsigned>(std::fabs(p.a * x[i] + p.b * y[i] + p.c * z[i] + p.d) < tau);
    }
  }
  return support;
}

WSM_HOT std::size_t mark_inliers(const float* x, const float* y, const float* z, std::size_t lo, std::size_t hi,
                                 PlaneF p, float tau, std::uint8_t* mask) {
  unsigned count = 0;
#pragma omp simd reduction(+ : count)
  for (std::size_t i = lo; i < hi; ++i) {
    const unsigned in = std::fabs(p.a * x[i] + p.b * y[i] + p.c * z[i] + p.d) < tau;
    mask[i] = static_cast<std::uint8_t>(in);
    count += in;
  }
  return count;
}

WSM_HOT void sum_moments(const float* x, const float* y, const float* z, const std::uint8_t* mask, std::size_t lo,
                         std::size_t hi, double out[10]) {
  // Branch-free: unmarked points add zeros. Double sums of the local-frame coordinates (the
  // reduction order is fixed at compile time: the same sums at any thread count).
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
#pragma omp simd reduction(+ : n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz)
  for (std::size_t i = lo; i < hi; ++i) {
    const double w = mask[i];
    const double a = x[i] * w, b = y[i] * w, c = z[i] * w;
    n += w;
    sx += a, sy += b, sz += c;
    sxx += a * a, sxy += a * b, sxz += a * c, syy += b * b, syz += b * c, szz += c * c;
  }
  out[0] = n, out[1] = sx, out[2] = sy, out[3] = sz, out[4] = sxx;
  out[5] = sxy, out[6] = sxz, out[7] = syy, out[8] = syz, out[9] = szz;
}

}  // namespace wsm::planes::kernels
