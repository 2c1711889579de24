// SPDX-License-Identifier: BSD-3-Clause
#include "descriptor_index.h"

#include <cstdlib>
#include <mutex>
#include <opencv2/flann.hpp>


namespace wsm::recognize {

struct DescriptorIndex::Impl {
  cv::Mat data;  ///< N × 128 float (FLANN's L2 works on floats)
  std::unique_ptr<cv::flann::Index> index;
  std::mutex search_lock;
};

DescriptorIndex::DescriptorIndex(const ObjectDatabase& db, int trees, unsigned seed) : impl_(std::make_unique<Impl>()) {
  std::size_t n = 0;
  for (const ObjectEntry& e : db.objects) n += e.features.size();
  model_features_.resize(db.objects.size());
  impl_->data.create(static_cast<int>(n), features::kDescriptorSize, CV_32F);
  int row = 0;
  for (std::size_t m = 0; m < db.objects.size(); ++m) {
    const features::KeypointSet& f = db.objects[m].features;
    model_features_[m] = &f;
    for (std::size_t i = 0; i < f.size(); ++i, ++row) {
      float* out = impl_->data.ptr<float>(row);
      const auto d = f.descriptor(i);
      for (int c = 0; c < features::kDescriptorSize; ++c) out[c] = d[static_cast<std::size_t>(c)];
      owner_model_.push_back(static_cast<std::int32_t>(m));
      owner_feature_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (n < 2) return;
  // FLANN picks split dimensions with std::rand: seed it, under a lock, so that the forest (and
  // every match) is the same on every run.
  static std::mutex rand_lock;
  const std::lock_guard<std::mutex> lock(rand_lock);
  std::srand(seed);
  impl_->index = std::make_unique<cv::flann::Index>(impl_->data, cv::flann::KDTreeIndexParams(trees),
                                                    cvflann::FLANN_DIST_L2);
}

DescriptorIndex::~DescriptorIndex() = default;

std::vector<std::vector<FeatureMatch>> DescriptorIndex::match(const features::KeypointSet& scene,
                                                              std::span<const std::uint32_t> search,
                                                              const MatchParams& p) const {
  std::vector<std::vector<FeatureMatch>> out(model_features_.size());
  if (!impl_->index || scene.empty()) return out;
  std::vector<std::uint32_t> all;
  if (search.empty()) {
    all.resize(scene.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
    search = all;
  }
  constexpr int k = 6;
  cv::Mat q(static_cast<int>(search.size()), features::kDescriptorSize, CV_32F);
  for (std::size_t r = 0; r < search.size(); ++r) {
    const auto d = scene.descriptor(search[r]);
    float* row = q.ptr<float>(static_cast<int>(r));
    for (int j = 0; j < features::kDescriptorSize; ++j) row[j] = d[static_cast<std::size_t>(j)];
  }
  cv::Mat idx, dist;
  {
    // OpenCV's FLANN search is not safe to call concurrently on one index (opencv#8357): one
    // batched query per call, serialized.
    const std::lock_guard<std::mutex> lock(impl_->search_lock);
    impl_->index->knnSearch(q, idx, dist, k, cv::flann::SearchParams(p.checks));
  }
  const float ratio2 = static_cast<float>(p.ratio * p.ratio);
  const float max2 = static_cast<float>(p.max_distance * p.max_distance);
  const float same2 = static_cast<float>(p.same_point_m * p.same_point_m);
  std::vector<std::vector<std::pair<std::int32_t, FeatureMatch>>> found(1);
  for (int r = 0; r < q.rows; ++r) {
    const int* ir = idx.ptr<int>(r);
    const float* dr = dist.ptr<float>(r);
    if (ir[0] < 0 || dr[0] > max2) continue;
    const std::int32_t m0 = owner_model_[static_cast<std::size_t>(ir[0])];
    const std::uint32_t f0 = owner_feature_[static_cast<std::size_t>(ir[0])];
    const Eigen::Vector3f& x0 = model_features_[static_cast<std::size_t>(m0)]->keypoints[f0].position;
    float second = -1;
    for (int j = 1; j < k && second < 0; ++j) {
      if (ir[j] < 0) break;
      const std::int32_t mj = owner_model_[static_cast<std::size_t>(ir[j])];
      const std::uint32_t fj = owner_feature_[static_cast<std::size_t>(ir[j])];
      if (mj != m0 || (model_features_[static_cast<std::size_t>(mj)]->keypoints[fj].position - x0).squaredNorm() > same2) {
        second = dr[j];
      }
    }
    // With all k neighbours on the same point the match is unambiguous.
    if (second >= 0 && !(dr[0] < ratio2 * second)) continue;
    found[0].push_back({m0, {search[static_cast<std::size_t>(r)], f0, dr[0]}});
  }
  for (const auto& f : found) {
    for (const auto& [m, match] : f) out[static_cast<std::size_t>(m)].push_back(match);
  }
  return out;
}

}  // namespace wsm::recognize
