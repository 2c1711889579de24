// SPDX-License-Identifier: BSD-3-Clause
// Unknown objects from the obstacle points (seed 002 §IV-B): filter to what stands on the table
// and nothing in the model explains, cluster, and give each cluster its upright bounding volume.
#include "wsm/scene/cluster_objects.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "wsm/core/checks.h"
#include "wsm/core/cloud.h"
#include "wsm/core/format.h"
#include "wsm/grasp/primitive_mesh.h"
#include "wsm/planes/plane_bounds.h"
#include "wsm/planes/plane_frame.h"
#include "wsm/planes/polygon.h"
#include "wsm/scene/object_confidence.h"
#include "wsm/segment/table_region.h"

namespace wsm::scene {

namespace {

constexpr const char* kWhere = "wsm::scene::cluster_objects";
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void check_params(const ClusterObjectParams& p) {
  core::require_finite_nonnegative(kWhere, "voxel_m", p.voxel_m);
  core::require_finite_nonnegative(kWhere, "min_height_m", p.min_height_m);
  core::require_finite_positive(kWhere, "max_height_m", p.max_height_m);
  if (!(p.min_height_m < p.max_height_m)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "min_height_m=", p.min_height_m, " must be below max_height_m=", p.max_height_m));
  }
  core::require_finite_nonnegative(kWhere, "table_margin_m", p.table_margin_m);
  core::require_finite_nonnegative(kWhere, "plane_band_m", p.plane_band_m);
  core::require_finite_nonnegative(kWhere, "plane_margin_m", p.plane_margin_m);
  core::require_finite_nonnegative(kWhere, "known_margin_m", p.known_margin_m);
  core::require_finite_positive(kWhere, "clustering.tolerance_m", p.clustering.tolerance_m);
  core::require_finite_nonnegative(kWhere, "footprint_gap_m", p.footprint_gap_m);
  if (p.clustering.min_points < p.volume.min_points) {
    throw std::invalid_argument(
        core::format_message(kWhere, "clustering.min_points=", p.clustering.min_points,
                             " must be >= volume.min_points=", p.volume.min_points));
  }
  if (p.mesh_segments < 3) {
    throw std::invalid_argument(
        core::format_message(kWhere, "mesh_segments=", p.mesh_segments, " must be >= 3"));
  }
}

// A plane whose hull runs counter-clockwise seen from its normal's side, as segment::TableRegion's
// half-plane tests need: planes from wsm's own extraction are (core::Plane::oriented_towards
// turns the hull with the normal), but a workspace file may hold either order.
core::Plane counter_clockwise(core::Plane plane) {
  if (!plane.has_bounds || plane.bounds.hull.size() < 3) return plane;
  const planes::PlaneFrame f(plane, plane.bounds.hull.front());
  double area2 = 0;
  const auto& h = plane.bounds.hull;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const Eigen::Vector2d a = f.to_2d(h[k]), b = f.to_2d(h[(k + 1) % h.size()]);
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  if (area2 < 0) std::reverse(plane.bounds.hull.begin(), plane.bounds.hull.end());
  return plane;
}

bool bounded(const core::Plane& p) { return p.has_bounds && p.bounds.hull.size() >= 3; }

// A recognized object's box in its own frame, grown by the margin.
struct KnownBox {
  core::Pose T_object_world;
  Eigen::Vector3d lo, hi;
  [[nodiscard]] bool contains(const Eigen::Vector3d& p_world) const {
    const Eigen::Vector3d q = T_object_world * p_world;
    return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
  }
};

// Seed 002 §IV-B models an obstacle by an upright volume standing on the table: two pieces whose
// footprints come within `gap` are one volume. Single linkage in 3D splits an object where the
// sensor left a hole wider than the tolerance (dark or grazing surface, far away); its pieces'
// footprints still interleave, while distinct objects stand apart. Union-find over the pairs,
// then largest first (ties: lowest first index), indices ascending.
std::vector<std::vector<std::uint32_t>> join_by_footprint(
    const core::Cloud& cloud, std::vector<std::vector<std::uint32_t>> pieces,
    const core::Plane& table, double gap) {
  if (pieces.size() < 2) return pieces;
  const planes::PlaneFrame frame(
      table,
      table.project(Eigen::Vector3d(cloud.positions[pieces.front().front()].cast<double>())));
  std::vector<std::vector<Eigen::Vector2d>> hulls;
  for (const auto& piece : pieces) {
    std::vector<Eigen::Vector3d> xyz;
    xyz.reserve(piece.size());
    for (const std::uint32_t i : piece) xyz.push_back(cloud.positions[i].cast<double>());
    std::vector<Eigen::Vector2d> hull;
    for (const Eigen::Vector3d& v : planes::plane_bounds(table, xyz).hull)
      hull.push_back(frame.to_2d(v));
    hulls.push_back(std::move(hull));
  }
  std::vector<std::size_t> root(pieces.size());
  for (std::size_t i = 0; i < root.size(); ++i) root[i] = i;
  const auto find = [&](std::size_t i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) {
      if (find(i) != find(j) && planes::polygons_within(hulls[i], hulls[j], gap))
        root[find(j)] = find(i);
    }
  }
  std::vector<std::vector<std::uint32_t>> joined(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    auto& into = joined[find(i)];
    into.insert(into.end(), pieces[i].begin(), pieces[i].end());
  }
  std::erase_if(joined, [](const auto& c) { return c.empty(); });
  for (auto& c : joined) std::sort(c.begin(), c.end());
  std::stable_sort(joined.begin(), joined.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return joined;
}

}  // namespace

ClusterObjects cluster_objects(const ViewPoints& input, const core::Plane& table_in,
                               std::span<const core::Plane> planes,
                               std::span<const ModelObject> known, int first_id,
                               const ClusterObjectParams& params) {
  const auto t_start = Clock::now();
  check_params(params);
  if (!table_in.normal.allFinite() || !(table_in.normal.norm() > 1e-9) ||
      !std::isfinite(table_in.offset)) {
    throw std::invalid_argument(core::format_message(
        kWhere, "the table plane (normal ", table_in.normal.transpose(), ", offset ",
        table_in.offset, ") must be finite with a non-zero normal"));
  }
  if (!input.views.empty() && input.views.size() != input.positions.size()) {
    throw std::invalid_argument(core::format_message(kWhere, input.views.size(), " view masks for ",
                                                     input.positions.size(), " points"));
  }
  ClusterObjects out;
  ClusterObjectStats& st = out.stats;
  core::Plane table = counter_clockwise(table_in);
  table.offset /= table.normal.norm();
  table.normal.normalize();

  // What stands on the table and nothing in the model explains.
  std::optional<segment::TableRegion> region;
  if (bounded(table))
    region.emplace(table, params.min_height_m, params.max_height_m, params.table_margin_m);
  std::vector<segment::TableRegion> others;
  std::vector<core::Plane> unbounded;
  for (const core::Plane& p : planes) {
    if (!p.normal.allFinite() || !(p.normal.norm() > 1e-9) || !std::isfinite(p.offset)) continue;
    core::Plane q = counter_clockwise(p);
    q.offset /= q.normal.norm();
    q.normal.normalize();
    if (bounded(q)) {
      others.emplace_back(q, -params.plane_band_m, params.plane_band_m, params.plane_margin_m);
    } else {
      unbounded.push_back(q);
    }
  }
  std::vector<KnownBox> boxes;
  for (const ModelObject& o : known) {
    if (o.mesh.vertices.empty()) continue;
    const core::Bounds3 b = o.mesh.bounds();
    const Eigen::Vector3d grow = Eigen::Vector3d::Constant(params.known_margin_m);
    boxes.push_back({o.T_world_object.inverse(), b.min - grow, b.max + grow});
  }
  ViewPoints kept;
  for (std::size_t i = 0; i < input.positions.size(); ++i) {
    const Eigen::Vector3f& pf = input.positions[i];
    if (!pf.allFinite()) {
      ++st.non_finite;
      continue;
    }
    ++st.points;
    const Eigen::Vector3d p = pf.cast<double>();
    const double h = table.signed_distance(p);
    const bool over =
        region ? region->contains(p) : (h >= params.min_height_m && h <= params.max_height_m);
    if (!over) {
      ++st.off_table;
      continue;
    }
    const bool on_plane =
        std::any_of(others.begin(), others.end(), [&](const auto& r) { return r.contains(p); }) ||
        std::any_of(unbounded.begin(), unbounded.end(), [&](const core::Plane& q) {
          return std::abs(q.signed_distance(p)) <= params.plane_band_m;
        });
    if (on_plane) {
      ++st.on_planes;
      continue;
    }
    if (std::any_of(boxes.begin(), boxes.end(), [&](const KnownBox& b) { return b.contains(p); })) {
      ++st.on_known;
      continue;
    }
    kept.positions.push_back(pf);
    if (!input.views.empty()) kept.views.push_back(input.views[i]);
  }
  // The voxel merge, of what is left (the table and the room are most of a view).
  if (params.voxel_m > 0 && !kept.positions.empty()) {
    VoxelPoints grid({.voxel_m = params.voxel_m, .max_voxels = kept.positions.size()});
    grid.add(kept);
    kept = grid.points();
  }
  core::Cloud cloud;
  cloud.positions = std::move(kept.positions);
  cloud.width = cloud.positions.size();
  cloud.height = 1;
  if (cloud.positions.empty()) {
    st.status = {core::StatusCode::too_few_points,
                 "no point above the table that the planes and the recognized objects leave (of " +
                     std::to_string(st.points) + ")"};
    st.clustering_ms = st.total_ms = ms_since(t_start);
    return out;
  }
  std::vector<std::uint32_t> all(cloud.positions.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  // Pieces of at least volume.min_points, joined where their footprints meet, then the clusters
  // of clustering.min_points.
  segment::EuclideanClusterParams pieces_params = params.clustering;
  pieces_params.min_points = params.volume.min_points;
  std::vector<std::vector<std::uint32_t>> clusters = join_by_footprint(
      cloud, segment::euclidean_clusters(cloud, all, pieces_params), table, params.footprint_gap_m);
  std::erase_if(clusters, [&](const auto& c) { return c.size() < params.clustering.min_points; });
  st.clustering_ms = ms_since(t_start);

  // One bounding volume per cluster, in its own frame.
  const double min_size = std::max(params.voxel_m, 0.001);
  for (const std::vector<std::uint32_t>& c : clusters) {
    const auto t0 = Clock::now();
    std::vector<Eigen::Vector3d> xyz;
    xyz.reserve(c.size());
    std::uint64_t views = 0;
    for (const std::uint32_t i : c) {
      xyz.push_back(cloud.positions[i].cast<double>());
      views |= kept.views.empty() ? 1u : kept.views[i];
    }
    const grasp::ClusterVolume fitted = grasp::fit_cluster_volume(xyz, table, params.volume);
    const grasp::Primitive& best = fitted.best();
    const int k = static_cast<int>(out.objects.size());
    ModelObject o;
    o.id = first_id + k;
    o.name = "cluster_" + std::to_string(k);
    o.known = false;
    o.T_world_object = best.T_frame_primitive;
    grasp::Primitive local = best;
    local.T_frame_primitive = core::Pose::Identity();
    // A cluster seen as one flat face (a board edge-on, a sheet on the table) fits a volume
    // without thickness; its unseen depth is at least what the voxels resolve.
    local.size = local.size.cwiseMax(min_size);
    o.mesh = grasp::primitive_mesh(local, params.mesh_segments);
    o.volume = local;
    grasp::Primitive surface = fitted.best_surface();
    surface.T_frame_primitive = best.T_frame_primitive.inverse() * surface.T_frame_primitive;
    surface.size = surface.size.cwiseMax(min_size);
    o.surface = surface;
    Provenance& pv = o.provenance;
    pv.source = "measured";
    pv.first_view = std::countr_zero(views);
    pv.last_view = 63 - std::countl_zero(views);
    pv.views = std::popcount(views);
    pv.points = c.size();
    pv.rmse_m = best.rms_m;
    pv.confidence = cluster_confidence(c.size(), pv.views);
    out.objects.push_back(std::move(o));
    st.clustered += c.size();
    st.volume_ms.push_back(ms_since(t0));
  }
  st.clusters = out.objects.size();
  st.status = st.clusters > 0
                  ? core::Status{core::StatusCode::ok, ""}
                  : core::Status{core::StatusCode::not_found,
                                 "the " + std::to_string(cloud.positions.size()) +
                                     " points above the table form no cluster of " +
                                     std::to_string(params.clustering.min_points) + " voxels"};
  st.total_ms = ms_since(t_start);
  return out;
}

}  // namespace wsm::scene
