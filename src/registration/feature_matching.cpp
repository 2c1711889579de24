// SPDX-License-Identifier: BSD-3-Clause
#include "feature_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wsm/features/descriptor_forest.h"

namespace wsm::registration {

std::vector<KeypointMatch> match_keypoints(const features::KeypointSet& target,
                                           std::span<const std::uint32_t> target_subset,
                                           const features::KeypointSet& source,
                                           const FeatureRegistrationParams& params,
                                           const std::optional<core::Pose>& guess) {
  std::vector<KeypointMatch> out;
  if (source.size() < 2 || target_subset.empty()) return out;
  const features::DescriptorForest forest(source.descriptors, source.size(), params.kd_trees, params.seed);
  const double ratio2 = params.ratio * params.ratio;
  const double max2 = params.max_descriptor_distance * params.max_descriptor_distance;
  const double gate2 = params.guess_gate_m * params.guess_gate_m;
  std::vector<features::DescriptorForest::Neighbour> nn;
  for (const std::uint32_t t : target_subset) {
    forest.knn(target.descriptor(t).data(), 2, params.kd_checks, nn);
    if (nn.size() < 2) continue;
    const double d1 = nn[0].distance2, d2 = nn[1].distance2;
    if (d1 > max2 || d1 > ratio2 * d2) continue;
    const std::uint32_t s = nn[0].index;
    if (guess && gate2 > 0) {
      const Eigen::Vector3d predicted = *guess * source.keypoints[s].position.cast<double>();
      if ((predicted - target.keypoints[t].position.cast<double>()).squaredNorm() > gate2) continue;
    }
    out.push_back({t, s, nn[0].distance2});
  }
  if (params.one_to_one) {
    // Keep, per source keypoint, the target match nearest in descriptor space.
    std::vector<std::uint32_t> best(source.size(), std::numeric_limits<std::uint32_t>::max());
    for (const KeypointMatch& m : out) best[m.source] = std::min(best[m.source], m.distance2);
    std::erase_if(out, [&](const KeypointMatch& m) { return m.distance2 != best[m.source]; });
    // Ties (the same distance from two targets) are ambiguous: drop both.
    std::vector<std::uint8_t> seen(source.size(), 0);
    for (const KeypointMatch& m : out) seen[m.source] = static_cast<std::uint8_t>(std::min(2, seen[m.source] + 1));
    std::erase_if(out, [&](const KeypointMatch& m) { return seen[m.source] > 1; });
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const KeypointMatch& a, const KeypointMatch& b) { return a.distance2 < b.distance2; });
  return out;
}

}  // namespace wsm::registration
