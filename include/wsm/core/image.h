// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "wsm/core/format.h"

namespace wsm::core {

/// A dense row-major image with interleaved channels: pixel (u, v), channel c is at
/// `data[(v * width + u) * channels + c]`. Colour images are RGB order (not OpenCV's BGR).
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c, T fill = T{}) : width(w), height(h), channels(c) {
    if (w < 0 || h < 0 || c <= 0) {
      throw std::invalid_argument(format_message("wsm::core::Image", "size ", w, "x", h, "x", c,
                                                 " must be non-negative with channels > 0"));
    }
    data.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) *
                    static_cast<std::size_t>(c),
                fill);
  }

  [[nodiscard]] bool empty() const { return data.empty(); }
  [[nodiscard]] std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  [[nodiscard]] T& at(int u, int v, int c = 0) {
    return data[(static_cast<std::size_t>(v) * width + u) * channels + c];
  }
  [[nodiscard]] const T& at(int u, int v, int c = 0) const {
    return data[(static_cast<std::size_t>(v) * width + u) * channels + c];
  }
};

using ImageU8 = Image<std::uint8_t>;    ///< grey (1 channel) or RGB (3 channels)
using ImageU16 = Image<std::uint16_t>;  ///< raw depth in sensor units
using ImageF32 = Image<float>;          ///< metric depth in metres, NaN = no measurement

}  // namespace wsm::core
