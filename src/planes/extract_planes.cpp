// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/extract_planes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/core/scratch.h"
#include "plane_grid.h"
#include "ransac_kernels.h"
#include "wsm/planes/plane_bounds.h"
#include "wsm/planes/plane_statistics.h"

namespace wsm::planes {

namespace {

// Uniform integer in [0, n) from a 64-bit engine, independent of the standard library's
// distribution algorithms (same seed, same planes everywhere).
std::uint32_t draw(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::uint32_t>((rng() >> 11) % n);
}

// Bounds found on the grid of a whole plane, moved onto a component's refitted plane (they
// differ by less than τ): hull and centre projected, box axes re-orthogonalized about its normal.
core::PlaneBounds on_plane(core::PlaneBounds b, const core::Plane& plane) {
  for (Eigen::Vector3d& v : b.hull) v = plane.project(v);
  const Eigen::Vector3d z = plane.normal.normalized();
  const Eigen::Vector3d x = (b.T_frame_box.linear().col(0) - z * z.dot(b.T_frame_box.linear().col(0))).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x, r.col(1) = z.cross(x), r.col(2) = z;
  b.T_frame_box.linear() = r;
  b.T_frame_box.translation() = plane.project(b.T_frame_box.translation());
  return b;
}

// The area over which a candidate's support in the stage-1 sample is spread: 12·sqrt(det Σ)
// of the support's 2D covariance on the plane (exact for a uniform rectangle, 4/π·... ≈ 1.05×
// for a disc).
struct SupportSpread {
  double area_m2 = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< local frame
};
SupportSpread sample_support_spread(const std::vector<float>& sx, const std::vector<float>& sy,
                                    const std::vector<float>& sz, const std::vector<float>& snx,
                                    const std::vector<float>& sny, const std::vector<float>& snz, bool use_normals,
                                    const Eigen::Vector3f& n, float d, float tau, float sigma) {
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d u = n.cast<double>().cross(Eigen::Vector3d::Unit(axis)).normalized();
  const Eigen::Vector3d v = n.cast<double>().cross(u);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector3d sum3 = Eigen::Vector3d::Zero();
  Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
  double count = 0;
  for (std::size_t i = 0; i < sx.size(); ++i) {
    const Eigen::Vector3f x(sx[i], sy[i], sz[i]);
    if (!(std::abs(n.dot(x) + d) < tau)) continue;
    if (use_normals && !(std::abs(n.dot(Eigen::Vector3f(snx[i], sny[i], snz[i]))) > sigma)) continue;
    const Eigen::Vector2d q(u.dot(x.cast<double>()), v.dot(x.cast<double>()));
    sum += q, outer += q * q.transpose(), sum3 += x.cast<double>(), count += 1;
  }
  SupportSpread out;
  if (count < 3) return out;
  const Eigen::Vector2d mean = sum / count;
  const Eigen::Matrix2d cov = outer / count - mean * mean.transpose();
  out.area_m2 = 12 * std::sqrt(std::max(0.0, cov.determinant()));
  out.centre = sum3 / count;
  return out;
}

// The earlier plane that a plane (normal n, through `centre`) is a twin of, or null: the points
// of a noisy surface just beyond τ of its plane form a second, parallel plane a few millimetres
// away over the same area. A twin is within 3° and 2τ of an earlier plane, its centre inside
// that plane's hull.
ExtractedPlane* twin_of(std::vector<ExtractedPlane>& found, const Eigen::Vector3d& n, const Eigen::Vector3d& centre,
                        double tau) {
  for (ExtractedPlane& q : found) {
    if (!q.plane.has_bounds || q.plane.bounds.hull.size() < 3) continue;
    if (std::abs(q.plane.normal.dot(n.normalized())) < std::cos(3.0 * std::numbers::pi / 180)) continue;
    if (std::abs(q.plane.signed_distance(centre)) > 2 * tau) continue;
    const auto& hull = q.plane.bounds.hull;  // counter-clockwise seen from the normal
    bool inside = true;
    for (std::size_t k = 0; k < hull.size() && inside; ++k) {
      const Eigen::Vector3d e = hull[(k + 1) % hull.size()] - hull[k];
      inside = e.cross(centre - hull[k]).dot(q.plane.normal) >= 0;
    }
    if (inside) return &q;
  }
  return nullptr;
}

// A twin's inliers join the earlier plane (its fit is kept); with `outline`, the hull and box are
// extended to cover it.
void join_twin(ExtractedPlane& q, const std::vector<std::uint32_t>& inliers, const std::vector<Eigen::Vector3d>* outline) {
  std::vector<std::uint32_t> merged;
  merged.reserve(q.inliers.size() + inliers.size());
  std::merge(q.inliers.begin(), q.inliers.end(), inliers.begin(), inliers.end(), std::back_inserter(merged));
  q.inliers = std::move(merged);
  if (!outline) return;
  std::vector<Eigen::Vector3d> points = q.plane.bounds.hull;
  points.insert(points.end(), outline->begin(), outline->end());
  q.plane.bounds = plane_bounds(q.plane, points, q.plane.bounds.T_frame_box.linear().col(0));
}

// Work split for the parallel parts, fixed so results do not depend on the thread count.
constexpr std::size_t kVerifyChunk = 32768;
constexpr std::size_t kSampleChunk = 512;
constexpr std::size_t kRefitStride = 4;
constexpr std::size_t kRefitRun = 256;

}  // namespace

namespace {

// Least-squares plane from running sums in the local frame (small coordinates, double sums).
struct Moments {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  static Moments from_sums(const double s[10]) {
    return {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]};
  }
  void merge(const Moments& o) {
    n += o.n, x += o.x, y += o.y, z += o.z;
    xx += o.xx, xy += o.xy, xz += o.xz, yy += o.yy, yz += o.yz, zz += o.zz;
  }
  // The plane through the summed points, in the same local frame; false for fewer than 3
  // points or collinear ones.
  bool fit(Eigen::Vector3d& normal, double& offset, double& rmse) const {
    if (n < 3) return false;
    PlaneStatistics st;
    st.count = n;
    st.mean = Eigen::Vector3d(x, y, z) / n;
    Eigen::Matrix3d raw;
    raw << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    st.scatter = raw - n * st.mean * st.mean.transpose();
    core::Plane plane;
    if (!st.fit(Eigen::Vector3d::Zero(), plane, rmse)) return false;
    normal = plane.normal;
    offset = plane.offset;
    return true;
  }
};

}  // namespace

PlaneFit fit_plane(const core::Cloud& cloud, std::span<const std::uint32_t> indices) {
  PlaneFit fit;
  if (!PlaneStatistics::of(cloud, indices).fit(cloud.T_cloud_sensor.translation(), fit.plane, fit.rmse_m)) {
    fit.status = core::StatusCode::too_few_points;  // fewer than 3 finite points, or collinear
  }
  return fit;
}

PlaneExtraction extract_planes(const core::Cloud& cloud, std::span<const Eigen::Vector3f> normals,
                               const PlaneExtractionParams& p, std::span<const std::uint32_t> keypoints) {
  constexpr const char* where = "wsm::planes::extract_planes";
  cloud.check_consistent(where);
  for (std::uint32_t k : keypoints) {
    if (k >= cloud.size()) {
      throw std::invalid_argument(core::format_message(where, "keypoint index ", k, " of a cloud of ", cloud.size(), " points"));
    }
  }
  std::vector<std::uint8_t> in_plane(keypoints.empty() ? 0 : cloud.size(), 0);  // per cloud point, for keypoints
  if (!(p.inlier_threshold_m > 0) || !(p.normal_cos_threshold >= 0 && p.normal_cos_threshold < 1) ||
      p.sample_points < 3 || !(p.min_sample_support > 0 && p.min_sample_support <= 1) || p.min_inliers < 3 ||
      p.max_planes < 1 || p.max_iterations < 1 || p.threads < 0 || !(p.confidence > 0 && p.confidence < 1) ||
      !(p.component_cell_m > 0 && std::isfinite(p.component_cell_m))) {
    throw std::invalid_argument(core::format_message(where, "inlier_threshold_m=", p.inlier_threshold_m,
                                                     " normal_cos_threshold=", p.normal_cos_threshold,
                                                     " and the other parameters must be in range (see the header)"));
  }
  if (!normals.empty() && normals.size() != cloud.size()) {
    throw std::invalid_argument(core::format_message(where, "normals has ", normals.size(), " entries for ",
                                                     cloud.size(), " points"));
  }
  const bool given_normals = p.use_normals && !normals.empty();
  const bool fan_normals = p.use_normals && normals.empty() && cloud.is_organized();
  const bool use_normals = given_normals || fan_normals;
  PlaneExtraction out;

  // Remaining points as a compact structure of arrays in a frame centred on their centroid
  // (double centroid, float offsets: far-away clouds keep precision).
  // Per-thread buffers (wsm/core/scratch.h): fresh ones cost more in page faults than the work.
  thread_local std::vector<std::uint32_t> idx_pool;
  thread_local std::vector<float> x_pool, y_pool, z_pool;
  thread_local std::vector<std::uint8_t> mask_pool;
  core::Scratch<std::uint32_t> idx_scratch(idx_pool);
  core::Scratch<float> x_scratch(x_pool), y_scratch(y_pool), z_scratch(z_pool);
  core::Scratch<std::uint8_t> mask_scratch(mask_pool);
  std::vector<std::uint32_t>& idx = idx_scratch.get();
  idx.resize(cloud.size());
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  {
    std::size_t finite = 0;
    std::uint32_t* ix = idx.data();
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f& q = cloud.positions[i];
      const bool ok = q.allFinite();
      ix[finite] = i;
      finite += ok ? 1 : 0;
      if (ok) origin += q.cast<double>();
    }
    idx.resize(finite);
  }
  if (idx.size() < 3) {
    out.status = core::StatusCode::too_few_points;
    return out;
  }
  origin /= static_cast<double>(idx.size());
  std::vector<float>& X = x_scratch.get();
  std::vector<float>& Y = y_scratch.get();
  std::vector<float>& Z = z_scratch.get();
  X.resize(idx.size()), Y.resize(idx.size()), Z.resize(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d d = cloud.positions[idx[k]].cast<double>() - origin;
    X[k] = static_cast<float>(d.x());
    Y[k] = static_cast<float>(d.y());
    Z[k] = static_cast<float>(d.z());
  }

  std::mt19937_64 rng(p.seed);
  const auto tau = static_cast<float>(p.inlier_threshold_m);
  const auto sigma = static_cast<float>(p.normal_cos_threshold);
  std::vector<float> sx, sy, sz, snx, sny, snz;
  std::vector<std::uint32_t> drawn;
  std::vector<Eigen::Vector3f> drawn_normals;
  std::vector<std::uint8_t>& mask = mask_scratch.get();
  // Candidates that turn out smaller than a global plane are dropped, and their points with
  // them; so that a scene of many small faces ends, attempts are bounded too.
  const long long max_attempts = 2LL * p.max_planes;
  for (long long attempt = 0; attempt < max_attempts && static_cast<int>(out.planes.size()) < p.max_planes &&
                        idx.size() >= p.min_inliers;
       ++attempt) {
    const std::size_t n = idx.size();
    // Stage 1 sample, with a normal for each sampled point when eq. (2) is used. Indices are
    // drawn in rounds from the one generator and their normals computed in parallel chunks,
    // so the sample does not depend on the thread count. The sample of the previous plane,
    // less that plane's inliers, is still a uniform sample of the remaining points: it is kept
    // and only topped up (most of the sample's normals are computed once per frame).
    const std::size_t want = std::min(p.sample_points, n);
    if (!keypoints.empty()) {
      // Stage 1 on the 3D keypoints (seed 001 §III): those not yet in a plane, at most
      // sample_points of them drawn without repeats. Rebuilt for every plane (keypoints are few).
      sx.clear(), sy.clear(), sz.clear(), snx.clear(), sny.clear(), snz.clear();
      drawn.clear();
      for (std::uint32_t k : keypoints) {
        if (!in_plane[k] && cloud.positions[k].allFinite()) drawn.push_back(k);
      }
      for (std::size_t j = 0; j < std::min(drawn.size(), p.sample_points); ++j) {  // partial Fisher-Yates
        std::swap(drawn[j], drawn[j + draw(rng, drawn.size() - j)]);
      }
      drawn.resize(std::min(drawn.size(), p.sample_points));
      for (std::uint32_t i : drawn) {
        Eigen::Vector3f nm = Eigen::Vector3f::Zero();
        if (given_normals) nm = normals[i];
        else if (fan_normals) nm = organized_normal(cloud, static_cast<int>(i % cloud.width), static_cast<int>(i / cloud.width), p.normal_params);
        if (use_normals && !nm.allFinite()) continue;
        const Eigen::Vector3d q = cloud.positions[i].cast<double>() - origin;  // as X, Y, Z were made
        sx.push_back(static_cast<float>(q.x())), sy.push_back(static_cast<float>(q.y())), sz.push_back(static_cast<float>(q.z()));
        snx.push_back(nm.x()), sny.push_back(nm.y()), snz.push_back(nm.z());
      }
    }
    for (int round = 0; round < 4 && keypoints.empty() && sx.size() < want; ++round) {
      drawn.resize(want - sx.size());
      for (std::uint32_t& k : drawn) k = draw(rng, n);
      drawn_normals.assign(drawn.size(), Eigen::Vector3f::Zero());
      if (use_normals) {
        const std::size_t chunks = (drawn.size() + kSampleChunk - 1) / kSampleChunk;
        core::parallel_chunks(chunks, p.threads, [&](std::size_t c) {
          for (std::size_t j = c * kSampleChunk; j < std::min(drawn.size(), (c + 1) * kSampleChunk); ++j) {
            const std::uint32_t i = idx[drawn[j]];
            drawn_normals[j] = given_normals ? normals[i]
                                             : organized_normal(cloud, static_cast<int>(i % cloud.width),
                                                                static_cast<int>(i / cloud.width), p.normal_params);
          }
        });
      }
      for (std::size_t j = 0; j < drawn.size(); ++j) {
        const Eigen::Vector3f& nm = drawn_normals[j];
        if (use_normals && !nm.allFinite()) continue;
        const std::uint32_t k = drawn[j];
        sx.push_back(X[k]), sy.push_back(Y[k]), sz.push_back(Z[k]);
        snx.push_back(nm.x()), sny.push_back(nm.y()), snz.push_back(nm.z());
      }
    }
    const std::size_t m = sx.size();
    if (m < 3) break;
    const std::size_t need = std::max<std::size_t>(3, static_cast<std::size_t>(p.min_sample_support * static_cast<double>(m)));
    std::size_t best_support = 0;
    Eigen::Vector3f best_n = Eigen::Vector3f::Zero();
    float best_d = 0;
    int iterations = 0, bound = p.max_iterations;
    for (; iterations < bound; ++iterations) {
      const std::uint32_t a = draw(rng, m), b = draw(rng, m), c = draw(rng, m);
      const Eigen::Vector3f pa(sx[a], sy[a], sz[a]);
      Eigen::Vector3f nrm = (Eigen::Vector3f(sx[b], sy[b], sz[b]) - pa).cross(Eigen::Vector3f(sx[c], sy[c], sz[c]) - pa);
      const float len = nrm.norm();
      if (!(len > 1e-9f)) continue;  // repeated or collinear triple
      nrm /= len;
      const float d = -nrm.dot(pa);
      // Early rejection by eq. (2) on the triple itself: its own points must have normals along
      // N, or it cannot be a plane of them (most random triples across surfaces end here).
      if (use_normals) {
        auto aligned = [&](std::uint32_t k) {
          return std::abs(nrm.x() * snx[k] + nrm.y() * sny[k] + nrm.z() * snz[k]) > sigma;
        };
        if (!aligned(a) || !aligned(b) || !aligned(c)) continue;
      }
      const std::size_t support =
          kernels::count_support(sx.data(), sy.data(), sz.data(), use_normals ? snx.data() : nullptr, sny.data(),
                                 snz.data(), m, {nrm.x(), nrm.y(), nrm.z(), d}, tau, sigma);  // eqs. (1), (2)
      if (support > best_support) {
        best_support = support;
        best_n = nrm;
        best_d = d;
        // Adaptive bound: draws needed to see one all-inlier triple with `confidence`.
        const double w = static_cast<double>(support) / static_cast<double>(m);
        const double miss = 1.0 - w * w * w;
        // In double and clamped before the cast: a tiny support ratio gives estimates beyond
        // the range of int.
        const double estimate = miss <= 0 ? 0.0 : std::ceil(std::log(1.0 - p.confidence) / std::log(miss));
        bound = miss <= 0 ? iterations + 1
                          : static_cast<int>(std::min(static_cast<double>(p.max_iterations), estimate));
      }
    }
    if (best_support < need) break;
    // Stage 2: eq. (1) on all remaining points, least-squares refit, twice. Fixed chunks,
    // summed in chunk order: the same sums at any thread count.
    Eigen::Vector3f nrm = best_n;
    float d = best_d;
    Eigen::Vector3d fit_n = Eigen::Vector3d::Zero();
    double fit_d = 0, rmse = 0;
    bool fitted = false;
    std::size_t count = 0;
    mask.resize(n);
    const std::size_t chunks = (n + kVerifyChunk - 1) / kVerifyChunk;
    std::vector<Moments> chunk_moments(chunks);
    // Marks the points within τ of (nrm, d) in `mask`. With `sampled`, only one run of
    // kRefitRun points in every kRefitStride runs is marked (runs of 256 points are a fraction
    // of an image row: a sample interleaved across the whole image) and its inliers summed for
    // the least-squares refit: tens of thousands of points fit a plane as well as all of them,
    // at a quarter of the cost. Without it every point is marked (and summed when `sum`).
    auto verify = [&](bool sampled, bool sum) {
      core::parallel_chunks(chunks, p.threads, [&](std::size_t c) {
        const std::size_t lo = c * kVerifyChunk, hi = std::min(n, lo + kVerifyChunk);
        const std::size_t step = sampled ? kRefitRun * kRefitStride : hi - lo;
        const std::size_t run = sampled ? kRefitRun : hi - lo;
        const kernels::PlaneF plane{nrm.x(), nrm.y(), nrm.z(), d};
        Moments part;
        for (std::size_t b = lo; b < hi; b += step) {
          const std::size_t e = std::min(hi, b + run);
          const std::size_t marked = kernels::mark_inliers(X.data(), Y.data(), Z.data(), b, e, plane, tau, mask.data());
          if (sum) {
            double sums[10];
            kernels::sum_moments(X.data(), Y.data(), Z.data(), mask.data(), b, e, sums);
            part.merge(Moments::from_sums(sums));
          } else {
            part.n += static_cast<double>(marked);
          }
        }
        chunk_moments[c] = part;
      });
      Moments total;
      for (const Moments& part : chunk_moments) total.merge(part);
      count = static_cast<std::size_t>(total.n);
      return total;
    };
    // A cheap look at the candidate's size first: the spread on the plane of its support in
    // the sample (area ≈ 12·sqrt(det Σ) for a uniform rectangle or disc). A candidate spread
    // over less than half the least area of a global plane is an object's face: its points are
    // marked and removed, without refits, components or bounds.
    const SupportSpread spread =
        sample_support_spread(sx, sy, sz, snx, sny, snz, use_normals, best_n, best_d, tau, sigma);
    const bool small_face = p.compute_bounds && p.min_plane_area_m2 > 0 && spread.area_m2 < 0.5 * p.min_plane_area_m2;
    // Likewise a twin of a plane already found is seen from the sample: its points are marked
    // and join that plane, without refits, components or bounds of their own.
    ExtractedPlane* twin = small_face ? nullptr
                                      : twin_of(out.planes, best_n.cast<double>(), spread.centre + origin, p.inlier_threshold_m);
    bool sampled = true;
    for (int pass = 0; pass < 2 && !small_face && !twin; ++pass) {
      Moments mom = verify(sampled, true);
      if (sampled && count * kRefitStride < p.min_inliers) {  // a plane in few rows: refit on all points
        sampled = false;
        mom = verify(false, true);
      }
      if (count < (sampled ? p.min_inliers / kRefitStride : p.min_inliers)) break;
      fitted = mom.fit(fit_n, fit_d, rmse);
      if (!fitted) break;
      nrm = fit_n.cast<float>();
      d = static_cast<float>(fit_d);
    }
    // Mark every point against the refitted plane: the inliers are exactly those of the
    // reported plane. A candidate that could not be fitted, or has too few inliers, is not a
    // plane: its marked points are removed like an object face's, and the next candidate tried.
    static_cast<void>(verify(false, false));
    const bool reject = small_face || (!twin && (!fitted || count < p.min_inliers));
    // Split off the marked points, branch-free (the mask is too irregular to predict): every
    // point is written to both sides and only the side it belongs to advances.
    std::vector<std::uint32_t> inliers(count + 1);
    std::size_t keep = 0, taken = 0;
    {
      std::uint32_t* ix = idx.data();
      float *x = X.data(), *y = Y.data(), *z = Z.data();
      std::uint32_t* in = inliers.data();
      const std::uint8_t* mk = mask.data();
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t marked = mk[i];
        in[taken] = ix[i];
        taken += marked;
        const std::uint32_t id = ix[i];
        const float a = x[i], b = y[i], c = z[i];
        ix[keep] = id, x[keep] = a, y[keep] = b, z[keep] = c;
        keep += 1 - marked;
      }
    }
    if (!keypoints.empty()) {
      for (std::size_t t = 0; t < taken; ++t) in_plane[inliers[t]] = 1;
    }
    inliers.resize(reject ? 0 : taken);
    idx.resize(keep), X.resize(keep), Y.resize(keep), Z.resize(keep);
    // Drop the removed points from the sample, by the same test that removed them.
    {
      const kernels::PlaneF removed{nrm.x(), nrm.y(), nrm.z(), d};
      std::size_t kept = 0;
      for (std::size_t i = 0; i < sx.size(); ++i) {
        const float x[1] = {sx[i]}, y[1] = {sy[i]}, z[1] = {sz[i]};
        std::uint8_t in = 0;
        kernels::mark_inliers(x, y, z, 0, 1, removed, tau, &in);
        if (in) continue;
        sx[kept] = sx[i], sy[kept] = sy[i], sz[kept] = sz[i];
        snx[kept] = snx[i], sny[kept] = sny[i], snz[kept] = snz[i];
        ++kept;
      }
      sx.resize(kept), sy.resize(kept), sz.resize(kept), snx.resize(kept), sny.resize(kept), snz.resize(kept);
    }
    if (reject) continue;
    if (twin) {
      join_twin(*twin, inliers, nullptr);
      continue;
    }
    // Back to the cloud's frame: n·(x − origin) + d = 0  ⇔  n·x + (d − n·origin) = 0.
    ExtractedPlane whole;
    whole.plane.normal = fit_n;
    whole.plane.offset = fit_d - fit_n.dot(origin);
    whole.plane = whole.plane.oriented_towards(cloud.T_cloud_sensor.translation());
    whole.rmse_m = rmse;
    whole.iterations = iterations;
    whole.inliers = std::move(inliers);
    // Components and bounds from one grid of the inliers on the plane (projected once).
    if (!p.split_components && !p.compute_bounds) {
      if (static_cast<int>(out.planes.size()) < p.max_planes) out.planes.push_back(std::move(whole));
      continue;
    }
    const PlaneFrame frame(whole.plane, cloud.positions[whole.inliers.front()].cast<double>());
    detail::PlaneGrid grid(frame, cloud, whole.inliers, p.split_components ? p.component_cell_m : 0.0);
    detail::PlaneGrid::Labels labels;
    if (p.split_components) labels = grid.label_components();
    if (labels.size.empty()) labels.size = {grid.size()};  // one component: of_slot unused
    std::vector<std::int32_t> by_size(labels.size.size());
    std::iota(by_size.begin(), by_size.end(), 0);
    std::stable_sort(by_size.begin(), by_size.end(),
                     [&](std::int32_t a, std::int32_t b) { return labels.size[a] > labels.size[b]; });
    const bool single = labels.size.size() == 1;
    for (const std::int32_t label : by_size) {
      if (static_cast<int>(out.planes.size()) >= p.max_planes) break;
      const std::size_t members = labels.size[static_cast<std::size_t>(label)];
      if (!single && members < p.min_component_inliers) continue;
      ExtractedPlane part;
      // A component holding nine tenths of the inliers or more keeps the whole plane's fit
      // (the rest cannot move it measurably); smaller ones are refitted to their own points.
      const bool dominant = 10 * members >= 9 * grid.size();
      if (single) {
        part = std::move(whole);
      } else if (dominant) {  // the whole plane less the other components, in place
        // The grid's slots are the inliers in order (all finite): slot k is whole.inliers[k].
        part = std::move(whole);
        std::size_t kept = 0;
        for (std::size_t slot = 0; slot < part.inliers.size(); ++slot) {
          part.inliers[kept] = part.inliers[slot];
          kept += labels.of_slot[slot] == label ? 1 : 0;
        }
        part.inliers.resize(kept);
      } else {
        part.inliers.reserve(members);
        for (std::uint32_t slot = 0; slot < grid.size(); ++slot) {
          if (labels.of_slot[slot] == label) part.inliers.push_back(grid.index(slot));
        }
        const PlaneFit f = fit_plane(cloud, part.inliers);
        if (f.status != core::StatusCode::ok) continue;
        part.plane = f.plane, part.rmse_m = f.rmse_m, part.iterations = iterations;
      }
      if (p.compute_bounds) {
        part.plane.bounds = on_plane(single ? grid.bounds() : grid.bounds(&labels, label), part.plane);
        part.plane.has_bounds = true;
        if (ExtractedPlane* q = twin_of(out.planes, part.plane.normal, part.plane.bounds.T_frame_box.translation(), tau)) {
          join_twin(*q, part.inliers, &part.plane.bounds.hull);
          continue;
        }
        if (part.plane.bounds.area_m2 < p.min_plane_area_m2) continue;  // an object's face, not a global plane
      }
      out.planes.push_back(std::move(part));
    }
  }
  if (out.planes.empty()) out.status = core::StatusCode::not_found;
  return out;
}

}  // namespace wsm::planes
