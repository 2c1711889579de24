// SPDX-License-Identifier: BSD-3-Clause
// Decomposition into primitives (seed 002 §IV-C). A greedy split: the primitive that explains
// the most of a group of points, refitted on its own inliers so that the rest of the object
// (a handle) neither pulls nor inflates it; what it leaves outside becomes new groups by
// Euclidean linkage, each fitted the same way, largest first. A primitive that swallows
// other parts whole (points deep inside it) is not accepted: the group is cut in two by the
// minimum-volume cut instead, so that concave unions (a T, a bottle's cap on its body) come
// apart too.
#include "wsm/grasp/decomposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "median.h"
#include "point_groups.h"
#include "volume_split.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::grasp {

std::string_view to_string(DecompositionStatus status) {
  switch (status) {
    case DecompositionStatus::complete:
      return "complete";
    case DecompositionStatus::primitive_limit:
      return "primitive_limit";
  }
  return "unknown";
}

namespace {

constexpr const char* kWhere = "wsm::grasp::decompose";

void check_params(const DecompositionParams& p) {
  if (p.max_primitives < 1 || p.max_primitives > 64) {
    throw std::invalid_argument(
        core::format_message(kWhere, "max_primitives=", p.max_primitives, " must be in [1, 64]"));
  }
  core::require_finite_positive(kWhere, "inlier_distance_m", p.inlier_distance_m);
  core::require_finite_positive(kWhere, "cluster_tolerance_m", p.cluster_tolerance_m);
  if (!(p.min_part_fraction >= 0 && p.min_part_fraction <= 1)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "min_part_fraction=", p.min_part_fraction, " must be in [0, 1]"));
  }
  if (p.robust_iterations < 0 || p.robust_iterations > 100) {
    throw std::invalid_argument(core::format_message(
        kWhere, "robust_iterations=", p.robust_iterations, " must be in [0, 100]"));
  }
  if (!(p.max_interior_fraction >= 0 && p.max_interior_fraction <= 1)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "max_interior_fraction=", p.max_interior_fraction, " must be in [0, 1]"));
  }
  if (!(p.split_volume_ratio >= 0 && p.split_volume_ratio <= 1)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "split_volume_ratio=", p.split_volume_ratio, " must be in [0, 1]"));
  }
  if (p.max_fit_points < p.fit.min_points) {
    throw std::invalid_argument(
        core::format_message(kWhere, "max_fit_points=", p.max_fit_points,
                             " must be >= fit.min_points=", p.fit.min_points));
  }
  if (p.fit.min_points < 4) {
    throw std::invalid_argument(
        core::format_message(kWhere, "fit.min_points=", p.fit.min_points, " must be >= 4"));
  }
  core::require_finite_positive(kWhere, "fit.surface_band_m", p.fit.surface_band_m);
  if (p.fit.refine_iterations < 0) {
    throw std::invalid_argument(core::format_message(
        kWhere, "fit.refine_iterations=", p.fit.refine_iterations, " must be >= 0"));
  }
}

// points[idx], or an even stride of `limit` of them when there are more: deterministic, and a
// stride through ascending indices of surface samples or scan points keeps every region.
std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<std::uint32_t>& idx, std::size_t limit) {
  const std::size_t n = idx.size(), m = std::min(n, limit);
  std::vector<Eigen::Vector3d> out;
  out.reserve(m);
  for (std::size_t k = 0; k < m; ++k) out.push_back(points[idx[k * n / m]]);
  return out;
}

Primitive fit_type(PrimitiveType type, const std::vector<Eigen::Vector3d>& pts,
                   const PrimitiveFitParams& params) {
  switch (type) {
    case PrimitiveType::box:
      return fit_box(pts, params);
    case PrimitiveType::cylinder:
      return fit_cylinder(pts, params);
    case PrimitiveType::sphere:
      return fit_sphere(pts, params);
  }
  return fit_box(pts, params);
}

struct Candidate {
  Primitive primitive;
  std::size_t inliers = 0;   ///< points of the group within inlier_distance_m of its surface
  std::size_t interior = 0;  ///< ... deeper inside it than inlier_distance_m
};

// The primitive of one type fitted to `group`, then refitted on its inliers: those within
// max(inlier_distance_m, 3 × the median distance) of the last fit, a band that shrinks as the
// fit settles on the dominant shape (the median stays with it while it holds most points).
// Throws std::invalid_argument (from the fitter) when the group has no such primitive.
Candidate robust_fit(PrimitiveType type, const std::vector<Eigen::Vector3d>& points,
                     const std::vector<std::uint32_t>& group, const DecompositionParams& params) {
  Primitive primitive = fit_type(type, gather(points, group, params.max_fit_points), params.fit);
  std::vector<double> d(group.size());
  const auto distances = [&] {
    for (std::size_t k = 0; k < group.size(); ++k)
      d[k] = surface_distance(primitive, points[group[k]]);
  };
  std::vector<std::uint32_t> current = group;
  for (int it = 0; it < params.robust_iterations; ++it) {
    distances();
    const double band = std::max(params.inlier_distance_m, 3 * detail::median_of(d));
    std::vector<std::uint32_t> inliers;
    inliers.reserve(group.size());
    for (std::size_t k = 0; k < group.size(); ++k) {
      if (d[k] <= band) inliers.push_back(group[k]);
    }
    if (inliers.size() < params.fit.min_points || inliers == current) break;
    try {
      primitive = fit_type(type, gather(points, inliers, params.max_fit_points), params.fit);
    } catch (const std::invalid_argument&) {
      break;  // the inliers alone are degenerate (e.g. one face): keep the last fit
    }
    current = std::move(inliers);
  }
  Candidate c;
  c.primitive = primitive;
  for (const std::uint32_t i : group) {
    const double s = signed_distance(primitive, points[i]);
    if (std::abs(s) <= params.inlier_distance_m) {
      ++c.inliers;
    } else if (s < 0) {
      ++c.interior;
    }
  }
  return c;
}

struct Fits {
  std::optional<Candidate> best;
  std::optional<Candidate> box;  ///< its axes are the frame of a split
  std::string error;             ///< the first fitter's message, when a type does not fit
};

// The best of the three types for `group`: most points on its surface less those deep inside
// it (a volume that holds more than it wraps is no part), the box unless another scores 1 % of
// the group more (the box is the safe volume for grasping and collision when they explain
// alike).
Fits fit_group(const std::vector<Eigen::Vector3d>& points, const std::vector<std::uint32_t>& group,
               const DecompositionParams& params) {
  Fits fits;
  const double box_bonus = 0.01 * static_cast<double>(group.size());
  const auto score = [&](const Candidate& c) {
    return static_cast<double>(c.inliers) - static_cast<double>(c.interior) +
           (c.primitive.type == PrimitiveType::box ? box_bonus : 0.0);
  };
  for (const PrimitiveType type :
       {PrimitiveType::box, PrimitiveType::cylinder, PrimitiveType::sphere}) {
    try {
      Candidate c = robust_fit(type, points, group, params);
      if (!c.primitive.size.allFinite() || !c.primitive.T_frame_primitive.matrix().allFinite())
        continue;
      if (type == PrimitiveType::box) fits.box = c;
      if (!fits.best || score(c) > score(*fits.best)) fits.best = std::move(c);
    } catch (const std::invalid_argument& e) {
      if (fits.error.empty()) fits.error = e.what();
    }
  }
  return fits;
}

}  // namespace

Decomposition decompose(const std::vector<Eigen::Vector3d>& input,
                        const DecompositionParams& params) {
  check_params(params);
  if (input.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument(
        core::format_message(kWhere, input.size(), " points, more than 2^32 - 1"));
  }
  Decomposition out;
  std::vector<std::uint32_t> finite;
  finite.reserve(input.size());
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (input[i].allFinite()) finite.push_back(static_cast<std::uint32_t>(i));
  }
  out.points = finite.size();
  out.non_finite = input.size() - finite.size();
  if (finite.size() < params.fit.min_points) {
    throw std::invalid_argument(
        core::format_message(kWhere, finite.size(),
                             " finite points, fewer than fit.min_points=", params.fit.min_points));
  }
  const auto n = static_cast<double>(finite.size());
  const std::size_t min_part =
      std::max({params.min_part_points, params.fit.min_points,
                static_cast<std::size_t>(std::ceil(params.min_part_fraction * n))});
  const double tol = params.inlier_distance_m;

  std::vector<Primitive> primitives;
  std::vector<std::vector<std::uint32_t>> pending{finite};
  while (!pending.empty()) {
    // The largest group next (ties: the one with the smaller first index), so that the budget
    // of primitives goes to the biggest unexplained parts.
    const auto it =
        std::min_element(pending.begin(), pending.end(), [](const auto& a, const auto& b) {
          return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
        });
    std::vector<std::uint32_t> group = std::move(*it);
    pending.erase(it);
    if (group.size() < min_part) break;  // and so is every other
    if (primitives.size() == params.max_primitives) {
      out.status = DecompositionStatus::primitive_limit;
      break;
    }
    const Fits fits = fit_group(input, group, params);
    if (!fits.best) {
      if (primitives.empty())
        throw std::invalid_argument(
            core::format_message(kWhere, "no primitive fits the points: ", fits.error));
      continue;  // a degenerate fragment stays unexplained
    }
    const Candidate& best = *fits.best;
    // Several parts in one volume: cut the group in two, if both halves fit the budget of
    // primitives next to the big groups already waiting (which bounds the number of cuts).
    const bool swallows = static_cast<double>(best.interior) >
                          params.max_interior_fraction * static_cast<double>(group.size());
    const auto waiting = static_cast<std::size_t>(std::count_if(
        pending.begin(), pending.end(), [&](const auto& g) { return g.size() >= min_part; }));
    if (swallows && fits.box && primitives.size() + waiting + 2 <= params.max_primitives) {
      detail::VolumeSplit split = detail::min_volume_split(
          input, group, fits.box->primitive.T_frame_primitive.linear(), min_part, tol);
      if (split.valid && split.volume_ratio <= params.split_volume_ratio) {
        pending.push_back(std::move(split.low));
        pending.push_back(std::move(split.high));
        continue;
      }
    }
    if (best.inliers < min_part) continue;
    primitives.push_back(best.primitive);
    // What no part explains or holds: farther than the inlier distance outside every part.
    std::vector<std::uint32_t> residual;
    for (const std::uint32_t i : group) {
      bool explained = false;
      for (const Primitive& p : primitives) {
        if (signed_distance(p, input[i]) <= tol) {
          explained = true;
          break;
        }
      }
      if (!explained) residual.push_back(i);
    }
    for (auto& g : detail::euclidean_groups(input, residual, params.cluster_tolerance_m))
      pending.push_back(std::move(g));
  }

  // Each point to the part whose surface is nearest, if within the inlier distance; points
  // farther from every surface but inside a part are enclosed (a handle's root in a body).
  out.parts.resize(primitives.size());
  std::vector<double> part_sum(primitives.size(), 0.0);
  double sum = 0;
  for (const std::uint32_t i : finite) {
    double nearest = std::numeric_limits<double>::infinity();
    std::size_t owner = 0;
    bool inside = false;
    for (std::size_t k = 0; k < primitives.size(); ++k) {
      const double s = signed_distance(primitives[k], input[i]);
      inside = inside || s < 0;
      if (std::abs(s) < nearest) {
        nearest = std::abs(s);
        owner = k;
      }
    }
    sum += nearest * nearest;
    if (nearest <= tol) {
      out.parts[owner].point_indices.push_back(i);
      part_sum[owner] += nearest * nearest;
    } else if (inside) {
      ++out.enclosed;
    }
  }
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    DecompositionPart& part = out.parts[k];
    part.primitive = primitives[k];
    part.primitive.points = part.point_indices.size();
    part.primitive.rms_m =
        part.point_indices.empty()
            ? 0.0
            : std::sqrt(part_sum[k] / static_cast<double>(part.point_indices.size()));
    out.explained += part.point_indices.size();
  }
  out.coverage = static_cast<double>(out.explained) / n;
  out.rms_m = std::sqrt(sum / n);
  return out;
}

}  // namespace wsm::grasp
