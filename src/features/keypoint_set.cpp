// SPDX-License-Identifier: BSD-3-Clause
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/features/keypoints.h"

namespace wsm::features {

void KeypointSet::push_back(const KeypointSet& other, std::size_t i) {
  keypoints.push_back(other.keypoints[i]);
  const auto d = other.descriptor(i);
  descriptors.insert(descriptors.end(), d.begin(), d.end());
}

void KeypointSet::check_consistent(const char* where) const {
  if (descriptors.size() != keypoints.size() * kDescriptorSize) {
    throw std::invalid_argument(core::format_message(where, "keypoint set has ", keypoints.size(), " keypoints but ",
                                                     descriptors.size(), " descriptor bytes (need ",
                                                     keypoints.size() * kDescriptorSize, ")"));
  }
}

std::uint32_t descriptor_distance2(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  std::uint32_t sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const int d = static_cast<int>(a[k]) - static_cast<int>(b[k]);
    sum += static_cast<std::uint32_t>(d * d);
  }
  return sum;
}

}  // namespace wsm::features
