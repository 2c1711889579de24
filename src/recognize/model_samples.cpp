// SPDX-License-Identifier: BSD-3-Clause
#include "model_samples.h"

#include "wsm/core/split_mix.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace wsm::recognize {


ModelSamples sample_model(const core::Mesh& mesh, std::size_t target) {
  ModelSamples m;
  double area = 0;
  std::vector<double> areas(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                          c = mesh.vertices[tri[2]].cast<double>();
    areas[t] = 0.5 * (b - a).cross(c - a).norm();
    if (!std::isfinite(areas[t])) areas[t] = 0;  // a non-finite vertex: the triangle gets no samples
    area += areas[t];
  }
  core::SplitMix rng{0x5a3b1e5ULL};  // its own stream: the samples do not depend on any caller
  // Each triangle gets floor(expected) samples plus one more with the fractional probability.
  const double per_area = area > 0 ? static_cast<double>(target) / area : 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double expected = areas[t] * per_area;
    auto count = static_cast<std::size_t>(expected);
    if (rng.uniform() < expected - static_cast<double>(count)) ++count;
    if (count == 0) continue;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3f a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    for (std::size_t k = 0; k < count; ++k) {
      double r1 = rng.uniform(), r2 = rng.uniform();
      if (r1 + r2 > 1) {
        r1 = 1 - r1;
        r2 = 1 - r2;
      }
      m.samples->points.push_back(a + static_cast<float>(r1) * (b - a) + static_cast<float>(r2) * (c - a));
      m.normals.push_back(n);
    }
  }
  const core::Bounds3 bounds = mesh.bounds();
  m.centre = 0.5 * (bounds.min + bounds.max);
  m.radius = 0.5 * (bounds.max - bounds.min).norm();
  m.tree = std::make_unique<SampleTree>(3, *m.samples, nanoflann::KDTreeSingleIndexAdaptorParams(12));
  m.tree->buildIndex();
  return m;
}

void ModelSamples::build_near_grid(double cell_m) {
  constexpr int kDilate = 2;
  constexpr double kMaxCells = 256;  // per axis: 16 MiB at most, a 1.2 m model at 5 mm cells
  cell = std::max(cell_m, 2 * (radius + (kDilate + 1) * cell_m) / kMaxCells);
  const Eigen::Vector3d lo = centre - Eigen::Vector3d::Constant(radius + (kDilate + 1) * cell);
  grid_origin = lo;
  const int n = static_cast<int>(std::ceil(2 * (radius + (kDilate + 1) * cell) / cell)) + 1;
  grid_size = Eigen::Vector3i::Constant(std::min(n, static_cast<int>(kMaxCells) + 1));
  near_grid.assign(static_cast<std::size_t>(grid_size.x()) * grid_size.y() * grid_size.z(), 0);
  for (const Eigen::Vector3f& p : samples->points) {
    const Eigen::Vector3i c = ((p.cast<double>() - lo) / cell).cast<int>();
    for (int dz = -kDilate; dz <= kDilate; ++dz) {
      for (int dy = -kDilate; dy <= kDilate; ++dy) {
        for (int dx = -kDilate; dx <= kDilate; ++dx) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
          if ((q.array() < 0).any() || (q.array() >= grid_size.array()).any()) continue;
          near_grid[(static_cast<std::size_t>(q.z()) * grid_size.y() + q.y()) * grid_size.x() + q.x()] = 1;
        }
      }
    }
  }
}

}  // namespace wsm::recognize
