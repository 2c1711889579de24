// SPDX-License-Identifier: BSD-3-Clause
#include "descriptor_index.h"

#include "wsm/features/descriptor_forest.h"
#include "wsm/core/parallel.h"

namespace wsm::recognize {

struct DescriptorIndex::Impl {
  std::unique_ptr<features::DescriptorForest> forest;
};

DescriptorIndex::DescriptorIndex(const ObjectDatabase& db, int trees, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  std::vector<std::uint8_t> all;
  model_features_.resize(db.objects.size());
  for (std::size_t m = 0; m < db.objects.size(); ++m) {
    const features::KeypointSet& f = db.objects[m].features;
    model_features_[m] = &f;
    all.insert(all.end(), f.descriptors.begin(), f.descriptors.end());
    for (std::size_t i = 0; i < f.size(); ++i) {
      owner_model_.push_back(static_cast<std::int32_t>(m));
      owner_feature_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  impl_->forest = std::make_unique<features::DescriptorForest>(all, owner_model_.size(), trees, seed);
}

DescriptorIndex::~DescriptorIndex() = default;

std::vector<std::vector<FeatureMatch>> DescriptorIndex::match(const features::KeypointSet& scene,
                                                              std::span<const std::uint32_t> search,
                                                              const MatchParams& p) const {
  std::vector<std::vector<FeatureMatch>> out(model_features_.size());
  if (impl_->forest->size() < 2 || scene.empty()) return out;
  std::vector<std::uint32_t> all;
  if (search.empty()) {
    all.resize(scene.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
    search = all;
  }
  constexpr int k = 6;
  constexpr std::size_t chunk = 128;  // a fixed split: the same matches at any thread count
  const std::size_t chunks = (search.size() + chunk - 1) / chunk;
  std::vector<std::vector<std::pair<std::int32_t, FeatureMatch>>> found(chunks);
  const double ratio2 = p.ratio * p.ratio;
  const double max2 = p.max_distance * p.max_distance;
  const float same2 = static_cast<float>(p.same_point_m * p.same_point_m);
  core::parallel_chunks(chunks, p.threads, [&](std::size_t c) {
    std::vector<features::DescriptorForest::Neighbour> nn;
    for (std::size_t r = c * chunk; r < std::min(search.size(), (c + 1) * chunk); ++r) {
      impl_->forest->knn(scene.descriptor(search[r]).data(), k, p.checks, nn);
      if (nn.empty() || static_cast<double>(nn[0].distance2) > max2) continue;
      const std::int32_t m0 = owner_model_[nn[0].index];
      const std::uint32_t f0 = owner_feature_[nn[0].index];
      const Eigen::Vector3f& x0 = model_features_[static_cast<std::size_t>(m0)]->keypoints[f0].position;
      double second = -1;
      for (std::size_t j = 1; j < nn.size() && second < 0; ++j) {
        const std::int32_t mj = owner_model_[nn[j].index];
        const std::uint32_t fj = owner_feature_[nn[j].index];
        // The second neighbour must be another point: the same point seen in other views of the
        // database is no ambiguity.
        if (mj != m0 || (model_features_[static_cast<std::size_t>(mj)]->keypoints[fj].position - x0).squaredNorm() > same2) {
          second = nn[j].distance2;
        }
      }
      if (second >= 0 && !(static_cast<double>(nn[0].distance2) < ratio2 * second)) continue;
      found[c].push_back({m0, {search[r], f0, static_cast<float>(nn[0].distance2)}});
    }
  });
  for (const auto& f : found) {
    for (const auto& [m, match] : f) out[static_cast<std::size_t>(m)].push_back(match);
  }
  return out;
}

}  // namespace wsm::recognize
