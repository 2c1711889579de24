// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/surface_samples.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/split_mix.h"

namespace wsm::grasp {

std::vector<Eigen::Vector3d> surface_samples(const core::Mesh& mesh, std::size_t count, std::uint64_t seed) {
  mesh.check_consistent("wsm::grasp::surface_samples");
  if (count == 0) throw std::invalid_argument("[wsm::grasp::surface_samples] count must be > 0");
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0)) {
    throw std::invalid_argument("[wsm::grasp::surface_samples] the mesh has no triangle of positive area");
  }
  core::SplitMix rng{seed};
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double pick = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const auto& t = mesh.triangles[static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size()) - 1))];
    // Uniform in the triangle: reflect (u, v) back when it falls past the diagonal.
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    points.push_back(a + u * (b - a) + v * (c - a));
  }
  return points;
}

}  // namespace wsm::grasp
