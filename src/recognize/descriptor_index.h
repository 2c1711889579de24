// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// All models' descriptors in one randomized kd-forest (descriptor_forest.h), and the ratio-test matching of
// scene keypoints against it (seed 002 §IV-A: kd-tree matching). Private to recognize.

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "wsm/features/keypoints.h"
#include "wsm/recognize/object_database.h"

namespace wsm::recognize {

/// A scene keypoint matched to one model feature.
struct FeatureMatch {
  std::uint32_t scene = 0;    ///< scene keypoint index
  std::uint32_t feature = 0;  ///< feature index within the model
  float distance2 = 0;        ///< squared descriptor distance
};

struct MatchParams {
  double ratio = 0.8;
  double max_distance = 300;
  int checks = 64;
  double same_point_m = 0.01;  ///< a second neighbour this close to the first, in the same model, is the same point
  int threads = 0;
};

class DescriptorIndex {
 public:
  /// `seed` fixes the forest's random split choices.
  DescriptorIndex(const ObjectDatabase& db, int trees, std::uint64_t seed);
  ~DescriptorIndex();
  DescriptorIndex(const DescriptorIndex&) = delete;
  DescriptorIndex& operator=(const DescriptorIndex&) = delete;

  /// Per model, the matches of the keypoints `search` (all when empty) that pass the ratio
  /// test; the second neighbour is the nearest one that is another model or another point.
  [[nodiscard]] std::vector<std::vector<FeatureMatch>> match(const features::KeypointSet& scene,
                                                             std::span<const std::uint32_t> search,
                                                             const MatchParams& params) const;
  [[nodiscard]] std::size_t size() const { return owner_model_.size(); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::int32_t> owner_model_;
  std::vector<std::uint32_t> owner_feature_;
  std::vector<const features::KeypointSet*> model_features_;
};

}  // namespace wsm::recognize
