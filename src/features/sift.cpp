// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/features/keypoints.h"

namespace wsm::features {

namespace {

cv::Mat grey_of(const core::ImageU8& image) {
  // cv::Mat over the image's own bytes (no copy for grey); RGB order converts to grey.
  cv::Mat src(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
              const_cast<std::uint8_t*>(image.data.data()));
  if (image.channels == 1) return src;
  cv::Mat grey;
  cv::cvtColor(src, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

}  // namespace

KeypointSet detect_sift(const core::ImageU8& image, const SiftParams& p, const core::ImageU8* mask) {
  constexpr const char* where = "wsm::features::detect_sift";
  if (image.empty() || image.width < 16 || image.height < 16 || (image.channels != 1 && image.channels != 3) ||
      image.data.size() != static_cast<std::size_t>(image.width) * image.height * image.channels) {
    throw std::invalid_argument(core::format_message(where, "needs a grey or RGB image of at least 16x16 pixels (got ",
                                                     image.width, "x", image.height, "x", image.channels, ")"));
  }
  if (p.max_features < 0 || p.octave_layers < 1 || !(p.contrast_threshold > 0) || !(p.edge_threshold > 0) ||
      !(p.sigma > 0)) {
    throw std::invalid_argument(core::format_message(where, "bad SIFT parameters: max_features=", p.max_features,
                                                     " octave_layers=", p.octave_layers, " contrast_threshold=",
                                                     p.contrast_threshold, " edge_threshold=", p.edge_threshold,
                                                     " sigma=", p.sigma));
  }
  cv::Mat cv_mask;
  if (mask != nullptr) {
    if (mask->width != image.width || mask->height != image.height || mask->channels != 1) {
      throw std::invalid_argument(core::format_message(where, "mask is ", mask->width, "x", mask->height, "x",
                                                       mask->channels, ", the image ", image.width, "x", image.height));
    }
    cv_mask = cv::Mat(mask->height, mask->width, CV_8UC1, const_cast<std::uint8_t*>(mask->data.data()));
  }
  const cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(p.max_features, p.octave_layers, p.contrast_threshold, p.edge_threshold, p.sigma);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  sift->detectAndCompute(grey_of(image), cv_mask, kps, desc);

  // OpenCV gathers extrema from parallel workers, so their order can change with the thread
  // count: sort by a total order of the keypoint itself to be reproducible.
  std::vector<int> order(kps.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) {
    const cv::KeyPoint& k = kps[static_cast<std::size_t>(i)];
    return std::make_tuple(-k.response, k.pt.y, k.pt.x, k.size, k.angle, k.octave);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });

  KeypointSet out;
  out.keypoints.reserve(kps.size());
  out.descriptors.resize(kps.size() * kDescriptorSize);
  for (std::size_t r = 0; r < order.size(); ++r) {
    const int i = order[r];
    const cv::KeyPoint& k = kps[static_cast<std::size_t>(i)];
    Keypoint3D kp;
    kp.pixel = {k.pt.x, k.pt.y};
    kp.scale = k.size;
    kp.orientation_rad = static_cast<float>(k.angle * std::numbers::pi / 180.0);
    kp.response = k.response;
    out.keypoints.push_back(kp);
    const float* row = desc.ptr<float>(i);
    for (int c = 0; c < kDescriptorSize; ++c) {
      out.descriptors[r * kDescriptorSize + static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(std::clamp(std::lround(row[c]), 0L, 255L));
    }
  }
  return out;
}

}  // namespace wsm::features
