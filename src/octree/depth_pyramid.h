// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Min/max depth pyramid of one view (private to the octree module): answers, for any pixel
// rectangle, bounds of the depths measured in it and whether some pixel in it measured
// nothing, in O(1) by reading at most 2 × 2 texels of the level whose texels are at least as
// large as the rectangle (so the answer covers a superset of the rectangle: conservative).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "wsm/core/image.h"

namespace wsm::octree::detail {

struct DepthBounds {
  float min_valid = std::numeric_limits<float>::infinity();   ///< +inf when no pixel measured
  float max_valid = -std::numeric_limits<float>::infinity();  ///< -inf when no pixel measured
  bool any_invalid = false;
};

class DepthPyramid {
 public:
  DepthPyramid() = default;
  explicit DepthPyramid(const core::ImageF32& depth) {
    int w = depth.width, h = depth.height;
    Level base{w, h, std::vector<DepthBounds>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
    for (std::size_t i = 0; i < base.texels.size(); ++i) {
      const float z = depth.data[i];
      if (std::isfinite(z) && z > 0) {
        base.texels[i].min_valid = z;
        base.texels[i].max_valid = z;
      } else {
        base.texels[i].any_invalid = true;
      }
    }
    levels_.push_back(std::move(base));
    while (w > 1 || h > 1) {
      const Level& fine = levels_.back();
      const int cw = (w + 1) / 2, ch = (h + 1) / 2;
      Level coarse{cw, ch, std::vector<DepthBounds>(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch))};
      for (int v = 0; v < ch; ++v) {
        for (int u = 0; u < cw; ++u) {
          DepthBounds b;
          for (int dv = 0; dv < 2; ++dv) {
            for (int du = 0; du < 2; ++du) {
              const int fu = 2 * u + du, fv = 2 * v + dv;
              if (fu < w && fv < h) merge(b, fine.at(fu, fv));
            }
          }
          coarse.texels[static_cast<std::size_t>(v) * static_cast<std::size_t>(cw) + static_cast<std::size_t>(u)] = b;
        }
      }
      w = cw;
      h = ch;
      levels_.push_back(std::move(coarse));
    }
  }

  [[nodiscard]] int width() const { return levels_.empty() ? 0 : levels_.front().w; }
  [[nodiscard]] int height() const { return levels_.empty() ? 0 : levels_.front().h; }

  /// Bounds over pixels [u0, u1] × [v0, v1] (inclusive, inside the image).
  [[nodiscard]] DepthBounds query(int u0, int v0, int u1, int v1) const {
    std::size_t l = 0;
    while (l + 1 < levels_.size() && ((u1 >> l) - (u0 >> l) > 1 || (v1 >> l) - (v0 >> l) > 1)) ++l;
    const Level& lev = levels_[l];
    DepthBounds b;
    for (int v = v0 >> l; v <= (v1 >> l); ++v)
      for (int u = u0 >> l; u <= (u1 >> l); ++u) merge(b, lev.at(u, v));
    return b;
  }

  [[nodiscard]] std::size_t memory_bytes() const {
    std::size_t n = 0;
    for (const auto& l : levels_) n += l.texels.capacity() * sizeof(DepthBounds);
    return n;
  }

 private:
  struct Level {
    int w = 0, h = 0;
    std::vector<DepthBounds> texels;
    [[nodiscard]] const DepthBounds& at(int u, int v) const {
      return texels[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u)];
    }
  };
  static void merge(DepthBounds& a, const DepthBounds& b) {
    a.min_valid = std::min(a.min_valid, b.min_valid);
    a.max_valid = std::max(a.max_valid, b.max_valid);
    a.any_invalid = a.any_invalid || b.any_invalid;
  }
  std::vector<Level> levels_;
};

}  // namespace wsm::octree::detail
