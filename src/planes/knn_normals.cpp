// SPDX-License-Identifier: BSD-3-Clause
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/planes/normals.h"

namespace wsm::planes {

namespace {

// nanoflann's dataset interface over the finite points (their indices in `finite`).
struct FinitePoints {
  const std::vector<Eigen::Vector3f>& positions;
  const std::vector<std::uint32_t>& finite;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return finite.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return positions[finite[i]][static_cast<Eigen::Index>(dim)];
  }
  template <typename Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FinitePoints>, FinitePoints, 3,
                                                   std::uint32_t>;

constexpr std::size_t kChunk = 4096;  // fixed work split: the same normals at any thread count

}  // namespace

std::vector<Eigen::Vector3f> knn_normals(const core::Cloud& cloud, const KnnNormalParams& p) {
  constexpr const char* where = "wsm::planes::knn_normals";
  cloud.check_consistent(where);
  if (p.k < 3 || !(p.max_radius_m >= 0) || !std::isfinite(p.max_radius_m) || p.threads < 0) {
    throw std::invalid_argument(core::format_message(where, "needs k >= 3 (got ", p.k, ") and max_radius_m >= 0 (got ",
                                                     p.max_radius_m, ")"));
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> normals(cloud.size(), Eigen::Vector3f::Constant(nan));
  std::vector<std::uint32_t> finite;
  finite.reserve(cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    if (cloud.positions[i].allFinite()) finite.push_back(i);
  }
  if (finite.size() < 3) return normals;
  const FinitePoints data{cloud.positions, finite};
  KdTree tree(3, data, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const Eigen::Vector3d sensor = cloud.T_cloud_sensor.translation();
  const auto k = static_cast<std::size_t>(p.k);
  const double r2 = p.max_radius_m > 0 ? p.max_radius_m * p.max_radius_m : std::numeric_limits<double>::infinity();
  const std::size_t chunks = (finite.size() + kChunk - 1) / kChunk;
  core::parallel_chunks(chunks, p.threads, [&](std::size_t c) {
    std::vector<std::uint32_t> nn(k);
    std::vector<float> d2(k);
    for (std::size_t j = c * kChunk; j < std::min(finite.size(), (c + 1) * kChunk); ++j) {
      const Eigen::Vector3f& q = cloud.positions[finite[j]];
      const std::size_t found = tree.knnSearch(q.data(), k, nn.data(), d2.data());
      // Covariance about the query point (small offsets, double sums).
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
      std::size_t used = 0;
      for (std::size_t t = 0; t < found; ++t) {
        if (d2[t] > r2) continue;
        const Eigen::Vector3d e = (cloud.positions[finite[nn[t]]] - q).cast<double>();
        sum += e;
        outer += e * e.transpose();
        ++used;
      }
      if (used < 3) continue;
      const Eigen::Vector3d mean = sum / static_cast<double>(used);
      const Eigen::Matrix3d cov = outer / static_cast<double>(used) - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);  // closed form for 3x3: several times faster than the iterative solver
      const Eigen::Vector3d ev = eig.eigenvalues();
      if (!(ev(2) > 0) || ev(1) < 1e-9 * ev(2)) continue;  // collinear or coincident neighbours
      Eigen::Vector3d n = eig.eigenvectors().col(0);
      if (n.dot(sensor - q.cast<double>()) < 0) n = -n;  // face the sensor
      normals[finite[j]] = n.cast<float>();
    }
  });
  return normals;
}

}  // namespace wsm::planes
