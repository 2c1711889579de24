// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/box_sweep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::grasp::detail {

namespace {

constexpr int kLeafSize = 4;

// A convex polygon of at most 3 + 6 vertices (each clipping plane adds at most one).
struct Polygon {
  std::array<Eigen::Vector3d, 12> v;
  int n = 0;
};

// Sutherland–Hodgman: the part of `in` with q[axis] * side <= limit.
Polygon clip(const Polygon& in, int axis, double side, double limit) {
  Polygon out;
  for (int i = 0; i < in.n; ++i) {
    const Eigen::Vector3d& p = in.v[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& q = in.v[static_cast<std::size_t>((i + 1) % in.n)];
    const double dp = side * p[axis] - limit;
    const double dq = side * q[axis] - limit;
    if (dp <= 0) out.v[static_cast<std::size_t>(out.n++)] = p;
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) {
      out.v[static_cast<std::size_t>(out.n++)] = p + (q - p) * (dp / (dp - dq));
    }
  }
  return out;
}

// Area and area-weighted centroid of a planar convex polygon (a fan from its first vertex).
double area_centroid(const Polygon& poly, Eigen::Vector3d& centroid) {
  double area = 0;
  centroid.setZero();
  for (int i = 1; i + 1 < poly.n; ++i) {
    const auto& a = poly.v[0];
    const auto& b = poly.v[static_cast<std::size_t>(i)];
    const auto& c = poly.v[static_cast<std::size_t>(i + 1)];
    const double t = 0.5 * (b - a).cross(c - a).norm();
    area += t;
    centroid += t * (a + b + c) / 3;
  }
  if (area > 0) centroid /= area;
  return area;
}

// The box's frame with the motion along +q[2]: q = (x_i, x_j, sign · x_k) of the box's local x.
struct MotionFrame {
  Eigen::Matrix3d R_q_object;  // rows: the box axes i, j and sign · k, in object coordinates
  Eigen::Vector3d centre;
  Eigen::Vector3d half;  // (h_i, h_j, h_k)

  explicit MotionFrame(const SweptBox& box) {
    const int i = (box.axis + 1) % 3, j = (box.axis + 2) % 3;
    const Eigen::Matrix3d R = box.T_object_box.linear();
    R_q_object.row(0) = R.col(i).transpose();
    R_q_object.row(1) = R.col(j).transpose();
    R_q_object.row(2) = box.sign * R.col(box.axis).transpose();
    centre = box.T_object_box.translation();
    half = Eigen::Vector3d(box.half_m[i], box.half_m[j], box.half_m[box.axis]);
  }
  [[nodiscard]] Eigen::Vector3d to_q(const Eigen::Vector3d& p) const {
    return R_q_object * (p - centre);
  }
  [[nodiscard]] Eigen::Vector3d to_object(const Eigen::Vector3d& q) const {
    return centre + R_q_object.transpose() * q;
  }

  // The triangle clipped to the prism the box sweeps (its cross-section) and to q2 in
  // [−h_k, reach]: the part the box can still touch within `reach` of its leading face's start.
  [[nodiscard]] Polygon clip_triangle(const TriangleBvh::Triangle& t, double reach) const {
    Polygon p;
    p.n = 3;
    p.v[0] = to_q(t.a);
    p.v[1] = to_q(t.b);
    p.v[2] = to_q(t.c);
    p = clip(p, 0, 1, half.x());
    if (p.n) p = clip(p, 0, -1, half.x());
    if (p.n) p = clip(p, 1, 1, half.y());
    if (p.n) p = clip(p, 1, -1, half.y());
    if (p.n) p = clip(p, 2, -1, half.z());
    if (p.n) p = clip(p, 2, 1, reach);
    return p;
  }

  // Could the node's box meet the box swept by `travel`? Separating-axis test on the three
  // world axes and the box's three axes (conservative: the nine edge-pair axes are skipped).
  [[nodiscard]] bool may_touch(const TriangleBvh::Node& node, double travel) const {
    const Eigen::Vector3d c_node = 0.5 * (node.lo + node.hi);
    const Eigen::Vector3d e_node = 0.5 * (node.hi - node.lo);
    Eigen::Vector3d h = half;
    h.z() += 0.5 * travel;
    const Eigen::Vector3d c_box = centre + R_q_object.row(2).transpose() * (0.5 * travel);
    const Eigen::Vector3d d = c_node - c_box;
    const Eigen::Matrix3d A = R_q_object.cwiseAbs();  // |axis_r · world_c|
    for (int w = 0; w < 3; ++w) {                     // world axes
      if (std::abs(d[w]) > e_node[w] + A.col(w).dot(h)) return false;
    }
    for (int r = 0; r < 3; ++r) {  // box axes
      if (std::abs(R_q_object.row(r).dot(d)) > h[r] + A.row(r).dot(e_node)) return false;
    }
    return true;
  }
};

template <typename Fn>
void for_each_candidate(const TriangleBvh& bvh, const MotionFrame& f, const double& travel,
                        Fn&& fn) {
  const auto& nodes = bvh.nodes();
  std::array<int, 128> stack{};
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = 0;
  while (top > 0) {
    const TriangleBvh::Node& n =
        nodes[static_cast<std::size_t>(stack[static_cast<std::size_t>(--top)])];
    if (!f.may_touch(n, travel)) continue;
    if (n.left < 0) {
      for (int k = n.first; k < n.first + n.count; ++k) {
        if (!fn(bvh.triangles()[static_cast<std::size_t>(k)])) return;
      }
    } else {
      stack[static_cast<std::size_t>(top++)] = n.left;
      stack[static_cast<std::size_t>(top++)] = n.right;
    }
  }
}

}  // namespace

TriangleBvh::TriangleBvh(const core::Mesh& mesh, const char* where) {
  mesh.check_consistent(where);
  std::vector<Eigen::Vector3d> centroids;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 1e-16)) continue;  // no area: nothing to touch
    triangles_.push_back({a, b, c, n.normalized()});
    centroids.push_back((a + b + c) / 3);
  }
  if (triangles_.empty()) {
    throw std::invalid_argument(core::format_message(
        where, "the mesh (", mesh.vertices.size(), " vertices, ", mesh.triangles.size(),
        " triangles) has no triangle of positive area"));
  }
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  build(0, static_cast<int>(triangles_.size()), centroids);
}

int TriangleBvh::build(int first, int count, std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d clo = lo, chi = hi;
  for (int k = first; k < first + count; ++k) {
    const auto& t = triangles_[static_cast<std::size_t>(k)];
    lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    clo = clo.cwiseMin(centroids[static_cast<std::size_t>(k)]);
    chi = chi.cwiseMax(centroids[static_cast<std::size_t>(k)]);
  }
  nodes_[static_cast<std::size_t>(index)].lo = lo;
  nodes_[static_cast<std::size_t>(index)].hi = hi;
  if (count <= kLeafSize) {
    nodes_[static_cast<std::size_t>(index)].first = first;
    nodes_[static_cast<std::size_t>(index)].count = count;
    return index;
  }
  // Median split along the centroids' longest extent (depth ≈ log2(n / 4): the 128-entry
  // traversal stack is far from full for any mesh that fits in memory).
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  std::vector<int> idx(static_cast<std::size_t>(count));
  std::iota(idx.begin(), idx.end(), first);
  const auto mid = idx.begin() + count / 2;
  std::nth_element(idx.begin(), mid, idx.end(), [&](int a, int b) {
    return centroids[static_cast<std::size_t>(a)][axis] <
           centroids[static_cast<std::size_t>(b)][axis];
  });
  std::vector<Triangle> tris;
  std::vector<Eigen::Vector3d> cents;
  tris.reserve(idx.size());
  cents.reserve(idx.size());
  for (const int k : idx) {
    tris.push_back(triangles_[static_cast<std::size_t>(k)]);
    cents.push_back(centroids[static_cast<std::size_t>(k)]);
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + first);
  std::copy(cents.begin(), cents.end(), centroids.begin() + first);
  const int left = build(first, count / 2, centroids);
  const int right = build(first + count / 2, count - count / 2, centroids);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

SweepHit sweep_box(const TriangleBvh& bvh, const SweptBox& box, double patch_tolerance_m) {
  const MotionFrame f(box);
  const double hk = f.half.z();
  const Eigen::Vector3d motion = f.R_q_object.row(2).transpose();
  SweepHit hit;

  // 1. The first touch: the least travel q2 − h_k over the clipped triangles' vertices.
  double best = std::numeric_limits<double>::infinity();
  double travel = box.max_distance_m;
  Eigen::Vector3d first_q = Eigen::Vector3d::Zero();
  for_each_candidate(bvh, f, travel, [&](const TriangleBvh::Triangle& t) {
    const Polygon p = f.clip_triangle(t, hk + travel);
    for (int i = 0; i < p.n; ++i) {
      const double d = std::max(0.0, p.v[static_cast<std::size_t>(i)].z() - hk);
      if (d < best) {
        best = d;
        first_q = p.v[static_cast<std::size_t>(i)];
        travel = best;  // later nodes must beat it: the sweep shrinks
      }
    }
    return best > 0;  // touching before moving: nothing can come first
  });
  if (!std::isfinite(best)) return hit;
  hit.hit = true;
  hit.distance_m = best;
  if (first_q.z() <= hk) {
    hit.overlap_at_start = true;
    hit.point = f.to_object(first_q);
    hit.normal = motion;
    return hit;
  }

  // 2. The patch: everything within the tolerance of the leading face at the touch.
  const double face = hk + best;
  double area = 0;
  Eigen::Vector3d centroid_sum = Eigen::Vector3d::Zero(), normal_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d exact_sum = Eigen::Vector3d::Zero();
  int exact = 0;
  const double reach = best + patch_tolerance_m;
  for_each_candidate(bvh, f, reach, [&](const TriangleBvh::Triangle& t) {
    const Polygon p = f.clip_triangle(t, face + patch_tolerance_m);
    if (p.n == 0) return true;
    for (int i = 0; i < p.n; ++i) {
      if (p.v[static_cast<std::size_t>(i)].z() <= face + 1e-9) {
        exact_sum += p.v[static_cast<std::size_t>(i)];
        ++exact;
      }
    }
    // Weighted by the area the pad sees (projected on its face): a mesh face along the motion
    // beside the patch is not part of it.
    const Eigen::Vector3d inward = -(f.R_q_object * t.outward);
    if (!(inward.z() > 0)) return true;
    Eigen::Vector3d c;
    const double a = area_centroid(p, c) * inward.z();
    area += a;
    centroid_sum += a * c;
    normal_sum += a * inward;
    return true;
  });
  const Eigen::Vector3d exact_mean = exact > 0 ? Eigen::Vector3d(exact_sum / exact) : first_q;
  Eigen::Vector3d q = area > 1e-18 ? Eigen::Vector3d(centroid_sum / area) : exact_mean;
  // A touch inside the leading face pushes along the face's normal (vertex–face, edge–face
  // and face–face contacts share the face's tangent plane), at the patch's centroid on the
  // face; on its rim the mesh's face decides, and the contact stays on it.
  constexpr double kRim = 1e-6;
  const bool inside =
      std::abs(exact_mean.x()) < f.half.x() - kRim && std::abs(exact_mean.y()) < f.half.y() - kRim;
  hit.normal = motion;
  if (inside) {
    q.z() = face;
  } else if (normal_sum.norm() > 0) {
    const Eigen::Vector3d n = normal_sum.normalized();
    if (n.z() > 0.05) hit.normal = f.R_q_object.transpose() * n;  // a mesh face the rim pushes into
  }
  hit.point = f.to_object(q);
  return hit;
}

}  // namespace wsm::grasp::detail
