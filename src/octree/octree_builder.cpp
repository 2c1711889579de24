// SPDX-License-Identifier: BSD-3-Clause
// The recursive fill-factor subdivision of seed 000 §3.3 with the task-oriented leaf size of
// seed 001 §V; formulas in build.h.
#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "depth_pyramid.h"
#include "keys.h"
#include "radix_sort.h"
#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/core/pose.h"
#include "wsm/octree/build.h"

namespace wsm::octree {

using detail::Key;

void LocalitySphere::validate(const char* where) const {
  if (!centre.allFinite())
    throw std::invalid_argument(core::format_message(where, "the locality sphere's centre must be finite"));
  if (!std::isfinite(radius_m) || radius_m <= 0)
    throw std::invalid_argument(
        core::format_message(where, "locality sphere radius_m = ", radius_m, " must be finite and > 0"));
}

void OctreeParams::validate(const char* where) const {
  auto positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(core::format_message(where, name, " = ", v, " must be finite and > 0"));
  };
  positive(finest_leaf_m, "finest_leaf_m");
  positive(coarsest_leaf_m, "coarsest_leaf_m");
  positive(coarsen_every_m, "coarsen_every_m");
  positive(max_range_m, "max_range_m");
  if (coarsest_leaf_m < finest_leaf_m)
    throw std::invalid_argument(core::format_message(where, "coarsest_leaf_m = ", coarsest_leaf_m,
                                                     " must be >= finest_leaf_m = ", finest_leaf_m));
  if (!std::isfinite(fill_threshold) || fill_threshold < 0 || !std::isfinite(max_mean_bias) || max_mean_bias < 0 ||
      !std::isfinite(min_variance_ratio) || min_variance_ratio < 0)
    throw std::invalid_argument(core::format_message(where, "fill and uniformity thresholds must be finite and >= 0"));
  if (fill_holes_px < 0)
    throw std::invalid_argument(core::format_message(where, "fill_holes_px = ", fill_holes_px, " must be >= 0"));
  if (min_points < 1 || min_points_in_sphere < 1)
    throw std::invalid_argument(core::format_message(where, "min_points and min_points_in_sphere must be >= 1"));
  if (!std::isfinite(free_margin_m) || free_margin_m < 0 || !std::isfinite(free_margin_per_m2) || free_margin_per_m2 < 0)
    throw std::invalid_argument(core::format_message(where, "free margins must be finite and >= 0"));
  if (workspace && (!workspace->min().allFinite() || !workspace->max().allFinite() || workspace->isEmpty()))
    throw std::invalid_argument(core::format_message(where, "the workspace box must be finite and not empty"));
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct ViewData {
  core::PinholeCamera camera;
  Eigen::Matrix3d R_camera_world;
  Eigen::Vector3d t_camera_world;
  Eigen::Vector3d eye;
  bool has_depth = false;
  detail::DepthPyramid pyramid;
  Eigen::AlignedBox3d frustum;  ///< world bounds of the frustum out to max_range_m
};

enum class Seen { free, not_free, mixed };

}  // namespace

struct OctreeBuilder::Impl {
  OctreeParams params;
  LocalitySphere sphere;
  double res = 0;
  std::deque<ViewData> views;  // never relocated: each holds its depth pyramid
  // The obstacle points of all views, gathered per finest cell, in Morton order of the cells'
  // keys: a cell's point count and the sum of its points' areas w² = (z / f)². The points stand
  // at their cell's centre from here on (the fill factor and uniformity are judged on cells at
  // least twice as large). `cumulative[i]` counts the points of cells before i.
  struct FinestCell {
    std::uint64_t code;
    float area;
    std::uint32_t count;
  };
  std::vector<FinestCell> cells;
  std::vector<std::uint64_t> cumulative{0};
  std::size_t point_total = 0;
  Eigen::AlignedBox3d point_bounds;

  [[nodiscard]] std::size_t count(std::size_t b, std::size_t e) const { return cumulative[e] - cumulative[b]; }
  /// Centre of a finest cell from its Morton code.
  [[nodiscard]] Eigen::Vector3d centre_of(std::uint64_t code) const {
    const Key k = detail::unmorton(code);
    return detail::corner(k, res) + Eigen::Vector3d::Constant(res / 2);
  }

  /// How view `v` sees the cube [lo, lo + s]³ (free, not free, or partly: mixed).
  [[nodiscard]] Seen classify(const ViewData& v, const Eigen::Vector3d& lo, double s) const;
  /// The same for the eight children of the cube [lo, lo + 2·child_s]³, sharing their corners.
  void classify_children(const ViewData& v, const Eigen::Vector3d& lo, double child_s, std::array<Seen, 8>& out) const;
  [[nodiscard]] Seen classify_corners(const ViewData& v, const std::array<Eigen::Vector3d, 8>& camera_corners) const;
  struct Build;
};

OctreeBuilder::OctreeBuilder(const OctreeParams& params, const LocalitySphere& sphere)
    : impl_(std::make_unique<Impl>()) {
  params.validate("wsm::octree::OctreeBuilder");
  sphere.validate("wsm::octree::OctreeBuilder");
  impl_->params = params;
  impl_->sphere = sphere;
  impl_->res = params.finest_leaf_m;
  impl_->point_bounds.setEmpty();
}

OctreeBuilder::~OctreeBuilder() = default;
OctreeBuilder::OctreeBuilder(OctreeBuilder&&) noexcept = default;
OctreeBuilder& OctreeBuilder::operator=(OctreeBuilder&&) noexcept = default;

std::size_t OctreeBuilder::view_count() const { return impl_->views.size(); }

void OctreeBuilder::set_sphere(const LocalitySphere& sphere) {
  sphere.validate("wsm::octree::OctreeBuilder::set_sphere");
  impl_->sphere = sphere;
}

AddStats OctreeBuilder::add_view(const ObservedView& view) {
  const char* where = "wsm::octree::OctreeBuilder::add_view";
  const auto t0 = std::chrono::steady_clock::now();
  view.camera.validate(where);
  if (!core::is_rigid(view.T_world_camera, 1e-4))
    throw std::invalid_argument(core::format_message(where, "T_world_camera is not a rigid transform"));
  if (!view.free_depth.empty() &&
      (view.free_depth.width != view.camera.width || view.free_depth.height != view.camera.height ||
       view.free_depth.channels != 1))
    throw std::invalid_argument(core::format_message(where, "free_depth is ", view.free_depth.width, "x",
                                                     view.free_depth.height, "x", view.free_depth.channels,
                                                     " but the camera is ", view.camera.width, "x",
                                                     view.camera.height, "x1"));
  if (view.points.size() != view.footprint_m.size())
    throw std::invalid_argument(core::format_message(where, view.points.size(), " points but ",
                                                     view.footprint_m.size(), " footprints"));
  Impl& im = *impl_;
  AddStats st;

  ViewData v;
  v.camera = view.camera;
  const core::Pose T_camera_world = view.T_world_camera.inverse();
  v.R_camera_world = T_camera_world.linear();
  v.t_camera_world = T_camera_world.translation();
  v.eye = view.T_world_camera.translation();
  v.has_depth = !view.free_depth.empty();
  if (v.has_depth) v.pyramid = detail::DepthPyramid(view.free_depth, im.params.fill_holes_px);
  v.frustum.setEmpty();
  v.frustum.extend(v.eye);
  const double far = im.params.max_range_m;
  for (double u : {-0.5, view.camera.width - 0.5})
    for (double vv : {-0.5, view.camera.height - 0.5})
      v.frustum.extend(view.T_world_camera * view.camera.back_project(u, vv, far));
  im.views.push_back(std::move(v));

  // Morton codes of the new points' finest cells, sorted, gathered per cell, merged with the
  // stored cells (summing the cells both have).
  const double inv = 1.0 / im.res;
  std::vector<std::uint64_t> codes;
  std::vector<float> areas;
  codes.reserve(view.points.size());
  areas.reserve(view.points.size());
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    const Eigen::Vector3d p = view.points[i].cast<double>();
    const float w = view.footprint_m[i];
    const auto key = p.allFinite() && std::isfinite(w) && w > 0 ? detail::key_of(p, inv) : std::nullopt;
    if (!key) {
      ++st.points_dropped;
      continue;
    }
    codes.push_back(detail::morton(*key));
    areas.push_back(w * w);
    im.point_bounds.extend(p);
  }
  const std::size_t add_n = codes.size();
  const std::vector<std::uint32_t> order = detail::radix_sort_order(codes);
  std::vector<Impl::FinestCell> fresh;
  for (std::uint32_t i : order) {
    if (!fresh.empty() && fresh.back().code == codes[i]) {
      fresh.back().area += areas[i];
      ++fresh.back().count;
    } else {
      fresh.push_back({codes[i], areas[i], 1});
    }
  }
  std::vector<Impl::FinestCell> merged;
  merged.reserve(im.cells.size() + fresh.size());
  std::size_t x = 0, y = 0;
  while (x < im.cells.size() || y < fresh.size()) {
    if (y == fresh.size() || (x < im.cells.size() && im.cells[x].code < fresh[y].code)) {
      merged.push_back(im.cells[x++]);
    } else if (x == im.cells.size() || fresh[y].code < im.cells[x].code) {
      merged.push_back(fresh[y++]);
    } else {
      merged.push_back({im.cells[x].code, im.cells[x].area + fresh[y].area, im.cells[x].count + fresh[y].count});
      ++x;
      ++y;
    }
  }
  im.cells = std::move(merged);
  im.cumulative.assign(im.cells.size() + 1, 0);
  for (std::size_t i = 0; i < im.cells.size(); ++i) im.cumulative[i + 1] = im.cumulative[i] + im.cells[i].count;
  im.point_total += add_n;
  st.points_added = add_n;
  st.ms = ms_since(t0);
  return st;
}

Seen OctreeBuilder::Impl::classify(const ViewData& v, const Eigen::Vector3d& lo, double s) const {
  if (!v.has_depth) return Seen::not_free;
  const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d::Constant(s));
  if (!box.intersects(v.frustum)) return Seen::not_free;
  const Eigen::Vector3d base = v.R_camera_world * lo + v.t_camera_world;
  const Eigen::Vector3d dx = v.R_camera_world.col(0) * s, dy = v.R_camera_world.col(1) * s,
                        dz = v.R_camera_world.col(2) * s;
  std::array<Eigen::Vector3d, 8> corners;
  for (unsigned c = 0; c < 8; ++c) {
    corners[c] = base + ((c & 1u) ? dx : Eigen::Vector3d::Zero()) + ((c & 2u) ? dy : Eigen::Vector3d::Zero()) +
                 ((c & 4u) ? dz : Eigen::Vector3d::Zero());
  }
  return classify_corners(v, corners);
}

void OctreeBuilder::Impl::classify_children(const ViewData& v, const Eigen::Vector3d& lo, double child_s,
                                            std::array<Seen, 8>& out) const {
  out.fill(Seen::not_free);
  if (!v.has_depth) return;
  const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d::Constant(2 * child_s));
  if (!box.intersects(v.frustum)) return;
  // The 3 × 3 × 3 lattice of the children's corners, in the camera frame, computed once.
  const Eigen::Vector3d base = v.R_camera_world * lo + v.t_camera_world;
  const Eigen::Vector3d dx = v.R_camera_world.col(0) * child_s, dy = v.R_camera_world.col(1) * child_s,
                        dz = v.R_camera_world.col(2) * child_s;
  std::array<Eigen::Vector3d, 27> lattice;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) lattice[static_cast<std::size_t>(i + 3 * j + 9 * k)] = base + i * dx + j * dy + k * dz;
  for (unsigned c = 0; c < 8; ++c) {
    const int ci = static_cast<int>(c & 1u), cj = static_cast<int>((c >> 1) & 1u), ck = static_cast<int>((c >> 2) & 1u);
    std::array<Eigen::Vector3d, 8> corners;
    for (unsigned q = 0; q < 8; ++q) {
      const int i = ci + static_cast<int>(q & 1u), j = cj + static_cast<int>((q >> 1) & 1u),
                k = ck + static_cast<int>((q >> 2) & 1u);
      corners[q] = lattice[static_cast<std::size_t>(i + 3 * j + 9 * k)];
    }
    out[c] = classify_corners(v, corners);
  }
}

Seen OctreeBuilder::Impl::classify_corners(const ViewData& v, const std::array<Eigen::Vector3d, 8>& corners) const {
  const auto& cam = v.camera;
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  double umin = zmin, umax = -zmin, vmin = zmin, vmax = -zmin;
  int behind = 0;
  for (const Eigen::Vector3d& p : corners) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
    if (p.z() <= 1e-6) {
      ++behind;
      continue;
    }
    const double iz = 1.0 / p.z();
    const double u = cam.fx * p.x() * iz + cam.cx, vv = cam.fy * p.y() * iz + cam.cy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, vv);
    vmax = std::max(vmax, vv);
  }
  if (behind == 8) return Seen::not_free;
  if (zmin > params.max_range_m) return Seen::not_free;
  // A cell reaching behind the camera is not wholly in view; its children may be.
  if (behind > 0) return Seen::mixed;
  const double pu0 = std::floor(umin + 0.5), pu1 = std::floor(umax + 0.5);
  const double pv0 = std::floor(vmin + 0.5), pv1 = std::floor(vmax + 0.5);
  if (pu1 < 0 || pv1 < 0 || pu0 >= cam.width || pv0 >= cam.height) return Seen::not_free;
  const bool partial = pu0 < 0 || pv0 < 0 || pu1 >= cam.width || pv1 >= cam.height;
  const int u0 = static_cast<int>(std::max(0.0, pu0)), v0 = static_cast<int>(std::max(0.0, pv0));
  const int u1 = static_cast<int>(std::min<double>(cam.width - 1, pu1));
  const int v1 = static_cast<int>(std::min<double>(cam.height - 1, pv1));
  const detail::DepthBounds d = v.pyramid.query(u0, v0, u1, v1);
  // Nothing measured in view, or every surface measured in view lies in front of the cell: no
  // part of it (no child) can be seen free from here — pixels without a measurement see no
  // free space either.
  if (d.max_valid < 0 || d.max_valid < zmin) return Seen::not_free;
  const double margin = params.free_margin_m + params.free_margin_per_m2 * zmax * zmax;
  if (!partial && !d.any_invalid && zmax <= params.max_range_m && d.min_valid > zmax + margin) return Seen::free;
  return Seen::mixed;
}

struct OctreeBuilder::Impl::Build {
  Build(const Impl& impl, const Eigen::AlignedBox3d& ws) : im(impl), workspace(ws) {}
  const Impl& im;
  Eigen::AlignedBox3d workspace;
  std::vector<Octree::Block> blocks;
  std::vector<std::uint8_t> summaries;
  std::size_t visited = 0;
  double coarse_leaf = 0;
  int threads = 1;
  /// Cells of this size (the largest power-of-two multiple of the resolution not above it)
  /// build their eight children in parallel.
  double parallel_cell_m = 0.64;

  /// Required leaf edge at a cell (task-oriented resolution, build.h).
  [[nodiscard]] double required_leaf(double distance_to_sphere) const {
    const auto& p = im.params;
    const double steps = std::floor(distance_to_sphere / p.coarsen_every_m);
    if (steps > 30) return coarse_leaf;
    return std::min(coarse_leaf, p.finest_leaf_m * std::ldexp(1.0, static_cast<int>(steps)));
  }

  [[nodiscard]] bool dense_and_uniform(std::size_t b, std::size_t e, const Eigen::Vector3d& lo, double s) const {
    const auto& p = im.params;
    double area = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
    const Eigen::Vector3d centre = lo + Eigen::Vector3d::Constant(s / 2);
    for (std::size_t i = b; i < e; ++i) {
      const double a = im.cells[i].area;
      const Eigen::Vector3d q = im.centre_of(im.cells[i].code) - centre;
      area += a;
      sum += a * q;
      sq += a * q.cwiseProduct(q);
    }
    if (area / (s * s) < p.fill_threshold) return false;
    const Eigen::Vector3d mean = sum / area;
    const Eigen::Vector3d var = (sq / area - mean.cwiseProduct(mean)).cwiseMax(0.0);
    const double uniform_var = s * s / 12.0;
    std::array<int, 3> axes{0, 1, 2};
    std::sort(axes.begin(), axes.end(), [&](int x, int y) { return var[x] > var[y]; });
    for (int k = 0; k < 2; ++k) {
      const int ax = axes[static_cast<std::size_t>(k)];
      if (std::abs(mean[ax]) / s > p.max_mean_bias || var[ax] / uniform_var < p.min_variance_ratio) return false;
    }
    return true;
  }

  /// The eight subtrees of a cell built on several threads, each into its own blocks, then
  /// appended in child order: the same tree at any thread count.
  void parallel_children(const Key& origin, int depth, const std::array<std::size_t, 9>& run, Octree::Block& entries,
                         std::uint8_t& sub, std::uint64_t views) {
    std::vector<Build> parts;
    parts.reserve(8);
    for (int i = 0; i < 8; ++i) parts.emplace_back(im, workspace);
    std::array<std::uint8_t, 8> summary{};
    core::parallel_chunks(8, threads, [&](std::size_t i) {
      parts[i].coarse_leaf = coarse_leaf;
      entries[i] = parts[i].node(detail::child_origin(origin, depth, static_cast<unsigned>(i)), depth + 1, run[i],
                                 run[i + 1], summary[i], views);
    });
    for (std::size_t i = 0; i < 8; ++i) {
      const auto offset = static_cast<std::uint32_t>(blocks.size());
      auto shift = [&](std::uint32_t& e) {
        if (e & Octree::kInner) e += offset;
      };
      for (auto& block : parts[i].blocks) {
        for (auto& e : block) shift(e);
        blocks.push_back(block);
      }
      summaries.insert(summaries.end(), parts[i].summaries.begin(), parts[i].summaries.end());
      shift(entries[i]);
      sub = static_cast<std::uint8_t>(sub | summary[i]);
      visited += parts[i].visited;
    }
  }

  /// Children at the required leaf size: occupied with enough points, else empty when some
  /// view sees them free, else unknown.
  void leaf_children(const Eigen::Vector3d& lo, double cs, const std::array<std::size_t, 9>& run,
                     Octree::Block& entries, std::uint8_t& sub, std::uint64_t views) {
    visited += 8;
    const auto& p = im.params;
    std::array<bool, 8> open{};
    bool any_open = false;
    for (unsigned i = 0; i < 8; ++i) {
      const Eigen::Vector3d clo = lo + Eigen::Vector3d((i & 1u) ? cs : 0, (i & 2u) ? cs : 0, (i & 4u) ? cs : 0);
      const Eigen::Vector3d c = im.sphere.centre;
      const double dist = (clo - c).cwiseMax(c - (clo + Eigen::Vector3d::Constant(cs))).cwiseMax(0.0).norm();
      const std::size_t min_pts =
          static_cast<std::size_t>(dist <= im.sphere.radius_m ? p.min_points_in_sphere : p.min_points);
      if (im.count(run[i], run[i + 1]) >= min_pts) {
        entries[i] = static_cast<std::uint32_t>(CellState::occupied);
      } else {
        entries[i] = static_cast<std::uint32_t>(CellState::unknown);
        open[i] = true;
        any_open = true;
      }
    }
    std::array<Seen, 8> seen{};
    for (std::size_t k = 0; k < im.views.size() && any_open; ++k) {
      if (k < 64 && ((views >> k) & 1u) == 0) continue;
      im.classify_children(im.views[k], lo, cs, seen);
      any_open = false;
      for (unsigned i = 0; i < 8; ++i) {
        if (open[i] && seen[i] == Seen::free) {
          entries[i] = static_cast<std::uint32_t>(CellState::empty);
          open[i] = false;
        }
        any_open = any_open || open[i];
      }
    }
    for (auto e : entries) sub = static_cast<std::uint8_t>(sub | StateMask(static_cast<CellState>(e)).bits);
  }

  /// `views` has bit i set while view i may still see part of the cell free: a view that sees
  /// a cell only hidden or not at all sees its children so too, and is not asked again below.
  /// Views past the 64th are always asked.
  std::uint32_t node(const Key& origin, int depth, std::size_t b, std::size_t e, std::uint8_t& summary,
                     std::uint64_t views) {
    ++visited;
    const double s = im.res * detail::span(depth);
    const Eigen::Vector3d lo = detail::corner(origin, im.res);
    auto leaf = [&](CellState st) {
      summary = static_cast<std::uint8_t>(summary | StateMask(st).bits);
      return static_cast<std::uint32_t>(st);
    };
    const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d::Constant(s));
    if (b == e && !box.intersects(workspace)) return leaf(CellState::unknown);
    const Eigen::Vector3d c = im.sphere.centre;
    const double dist = (lo - c).cwiseMax(c - (lo + Eigen::Vector3d::Constant(s))).cwiseMax(0.0).norm();
    const bool in_sphere = dist <= im.sphere.radius_m;
    const double needed = required_leaf(std::max(0.0, dist - im.sphere.radius_m));
    const bool at_limit = depth == detail::kDepth || s <= needed * (1 + 1e-9);
    const std::size_t n = im.count(b, e);
    const auto& p = im.params;
    bool split = false;
    if (n > 0) {
      const std::size_t min_pts = static_cast<std::size_t>(in_sphere ? p.min_points_in_sphere : p.min_points);
      if (at_limit) {
        if (n >= min_pts) return leaf(CellState::occupied);
      } else if ((!in_sphere || p.early_stop_in_sphere) && dense_and_uniform(b, e, lo, s)) {
        return leaf(CellState::occupied);
      } else {
        split = true;
      }
    }
    if (!split) {
      bool mixed = false;
      std::uint64_t still = 0;
      for (std::size_t i = 0; i < im.views.size(); ++i) {
        if (i < 64 && ((views >> i) & 1u) == 0) continue;
        const Seen seen = im.classify(im.views[i], lo, s);
        if (seen == Seen::free) return leaf(CellState::empty);
        if (seen == Seen::mixed) {
          mixed = true;
          if (i < 64) still |= std::uint64_t{1} << i;
        }
      }
      if (!mixed || at_limit) return leaf(CellState::unknown);
      views = still;
      b = e;  // below the point threshold: the children see no points either
    }
    // Split: the children's points are consecutive runs in Morton order.
    Octree::Block entries{};
    std::uint8_t sub = 0;
    const int shift = 3 * (detail::kDepth - 1 - depth);
    const std::uint64_t prefix = detail::morton(origin);
    std::array<std::size_t, 9> run{};
    run[0] = b;
    for (unsigned i = 0; i < 8; ++i) {
      std::size_t end = e;
      if (i < 7 && run[i] < e) {
        const std::uint64_t next = prefix + (static_cast<std::uint64_t>(i + 1) << shift);
        end = static_cast<std::size_t>(
            std::lower_bound(im.cells.begin() + static_cast<std::ptrdiff_t>(run[i]),
                             im.cells.begin() + static_cast<std::ptrdiff_t>(e), next,
                             [](const Impl::FinestCell& q, std::uint64_t code) { return q.code < code; }) -
            im.cells.begin());
      }
      run[i + 1] = std::max(end, run[i]);
    }
    // The required leaf only grows away from the sphere, so children of a cell twice the
    // required size are all at the limit: classify them together, sharing their corners.
    if (depth + 1 == detail::kDepth || s / 2 <= needed * (1 + 1e-9)) {
      leaf_children(lo, s / 2, run, entries, sub, views);
    } else if (threads > 1 && s <= parallel_cell_m && s * 2 > parallel_cell_m) {
      parallel_children(origin, depth, run, entries, sub, views);
    } else {
      for (unsigned i = 0; i < 8; ++i)
        entries[i] = node(detail::child_origin(origin, depth, i), depth + 1, run[i], run[i + 1], sub, views);
    }
    summary = static_cast<std::uint8_t>(summary | sub);
    const bool uniform_leaves = std::all_of(entries.begin(), entries.end(), [&](std::uint32_t x) {
      return x == entries[0] && (x & Octree::kInner) == 0;
    });
    if (uniform_leaves) return entries[0];
    blocks.push_back(entries);
    summaries.push_back(sub);
    return Octree::kInner | static_cast<std::uint32_t>(blocks.size() - 1);
  }
};

Octree OctreeBuilder::build(BuildStats* stats) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Impl& im = *impl_;
  Impl::Build b{im, {}};
  b.threads = core::resolve_threads(im.params.threads);
  b.coarse_leaf = im.params.finest_leaf_m *
                  std::exp2(std::floor(std::log2(im.params.coarsest_leaf_m / im.params.finest_leaf_m) + 1e-9));
  if (im.params.workspace) {
    b.workspace = *im.params.workspace;
  } else {
    b.workspace = im.point_bounds;
    for (const auto& v : im.views) b.workspace.extend(v.frustum);
  }
  Octree tree(im.res);
  if (!b.workspace.isEmpty() || !im.cells.empty()) {
    std::uint8_t summary = 0;
    const std::uint32_t root = b.node(Key{0, 0, 0}, 0, 0, im.cells.size(), summary, ~std::uint64_t{0});
    b.blocks.shrink_to_fit();
    b.summaries.shrink_to_fit();
    tree.assign(root, std::move(b.blocks), std::move(b.summaries));
  }
  if (stats) {
    stats->ms = ms_since(t0);
    stats->points = im.point_total;
    stats->cells_visited = b.visited;
  }
  return tree;
}

ObservedView make_view(const core::Cloud& cloud, const core::PinholeCamera& camera, const core::Pose& T_world_camera,
                       const std::vector<std::uint8_t>& keep) {
  const char* where = "wsm::octree::make_view";
  camera.validate(where);
  cloud.check_consistent(where);
  if (cloud.width != static_cast<std::size_t>(camera.width) || cloud.height != static_cast<std::size_t>(camera.height))
    throw std::invalid_argument(core::format_message(where, "the cloud is ", cloud.width, "x", cloud.height,
                                                     " but the camera is ", camera.width, "x", camera.height,
                                                     ": pass the organized cloud of that camera"));
  if (!keep.empty() && keep.size() != cloud.size())
    throw std::invalid_argument(
        core::format_message(where, "keep has ", keep.size(), " entries for ", cloud.size(), " points"));
  ObservedView v;
  v.camera = camera;
  v.T_world_camera = T_world_camera;
  v.free_depth = core::ImageF32(camera.width, camera.height, 1, std::numeric_limits<float>::quiet_NaN());
  const double inv_f = 2.0 / (camera.fx + camera.fy);
  const Eigen::Matrix3f R = T_world_camera.linear().cast<float>();
  const Eigen::Vector3f t = T_world_camera.translation().cast<float>();
  v.points.reserve(cloud.count_finite());
  v.footprint_m.reserve(v.points.capacity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.positions[i];
    if (!p.allFinite() || p.z() <= 0) continue;
    v.free_depth.data[i] = p.z();
    if (!keep.empty() && keep[i] == 0) continue;
    v.points.push_back(R * p + t);
    v.footprint_m.push_back(static_cast<float>(p.z() * inv_f));
  }
  return v;
}

}  // namespace wsm::octree
