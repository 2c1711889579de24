// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Min/max depth pyramid of one view (private to the octree module): answers, for any pixel
// rectangle, bounds of the depths measured in it and whether some pixel in it measured
// nothing, in O(1) by reading at most 4 × 4 texels of the finest level where that covers the
// rectangle (the answer covers a superset of the rectangle, at most 1.5 times as wide plus one
// texel: conservative).
//
// Holes: a pixel without a measurement would make every cell whose projection touches it
// "not seen free", all along its ray from the camera; the structured-light shadow beside every
// depth edge would then cut cones of unknown space through the free space in front of the
// objects. So a hole no wider than `fill_holes_px` takes the nearest (smallest) depth measured
// around it, when measurements enclose it on all four sides — its ray is taken as free up to the
// nearest surface around it — and only wider or open holes (windows, out of range, black surfaces over large
// areas) stay unknown.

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
  DepthPyramid(const core::ImageF32& depth, int fill_holes_px) {
    w0_ = depth.width;
    h0_ = depth.height;
    base_.resize(depth.data.size());
    bool holes = false;
    for (std::size_t i = 0; i < base_.size(); ++i) {
      const float z = depth.data[i];
      const bool ok = std::isfinite(z) && z > 0;
      base_[i] = ok ? z : kHole;
      holes = holes || !ok;
    }
    build_levels();
    if (holes && fill_holes_px > 0) {
      fill_holes(fill_holes_px);
      build_levels();
    }
  }

  /// Bounds over pixels [u0, u1] × [v0, v1] (inclusive, inside the image), or over a few
  /// pixels more around them.
  [[nodiscard]] DepthBounds query(int u0, int v0, int u1, int v1) const {
    int l = 0;
    while (l < static_cast<int>(levels_.size()) && ((u1 >> l) - (u0 >> l) > 3 || (v1 >> l) - (v0 >> l) > 3)) ++l;
    DepthBounds b;
    if (l == 0) {
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          const float z = base_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w0_) + static_cast<std::size_t>(u)];
          if (z == kHole) {
            b.any_invalid = true;
          } else {
            b.min_valid = std::min(b.min_valid, z);
            b.max_valid = std::max(b.max_valid, z);
          }
        }
      }
      return b;
    }
    const Level& lev = levels_[static_cast<std::size_t>(l - 1)];
    for (int v = v0 >> l; v <= (v1 >> l); ++v) {
      for (int u = u0 >> l; u <= (u1 >> l); ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(lev.w) + static_cast<std::size_t>(u);
        merge(b, lev.t[i]);
      }
    }
    return b;
  }

 private:
  static constexpr float kHole = -1.0f;
  static void merge(DepthBounds& a, const DepthBounds& b) {
    a.min_valid = std::min(a.min_valid, b.min_valid);
    a.max_valid = std::max(a.max_valid, b.max_valid);
    a.any_invalid = a.any_invalid || b.any_invalid;
  }
  struct Level {
    int w = 0, h = 0;
    std::vector<DepthBounds> t;  ///< interleaved: one cache line holds a few texels whole
  };

  /// Levels 1, 2, ... (texels of 2^l × 2^l pixels) from the base depth.
  void build_levels() {
    levels_.clear();
    int w = w0_, h = h0_;
    while (w > 1 || h > 1) {
      const int cw = (w + 1) / 2, ch = (h + 1) / 2;
      Level c{cw, ch, {}};
      c.t.assign(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch), DepthBounds{});
      const Level* fine = levels_.empty() ? nullptr : &levels_.back();
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          const std::size_t ci = static_cast<std::size_t>(v / 2) * static_cast<std::size_t>(cw) + static_cast<std::size_t>(u / 2);
          const std::size_t fi = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
          if (fine == nullptr) {
            const float z = base_[fi];
            if (z == kHole) {
              c.t[ci].any_invalid = true;
            } else {
              c.t[ci].min_valid = std::min(c.t[ci].min_valid, z);
              c.t[ci].max_valid = std::max(c.t[ci].max_valid, z);
            }
          } else {
            merge(c.t[ci], fine->t[fi]);
          }
        }
      }
      levels_.push_back(std::move(c));
      w = cw;
      h = ch;
    }
  }

  /// Each hole takes the smallest depth of the 3 × 3 texels around it at the finest level
  /// where they enclose it — the texels left, right, above and below it all measured — up to
  /// texels of `max_px` / 2 (a window of about ±max_px). Enclosure on all four sides keeps a
  /// hole at the edge of a surface (a box face seen at a grazing angle, with the far background
  /// on its left and above it) from taking the background's depth and carving through the
  /// surface: the surface's own measured part, or whatever lies in front, is then among the
  /// enclosing depths. What it cannot see is a surface unmeasured everywhere and nearer than
  /// all around it (a black object over a textured background).
  void fill_holes(int max_px) {
    int top = 0;
    while ((2 << top) <= max_px && top < static_cast<int>(levels_.size())) ++top;
    std::vector<float> filled = base_;
    for (int v = 0; v < h0_; ++v) {
      for (int u = 0; u < w0_; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(w0_) + static_cast<std::size_t>(u);
        if (base_[i] != kHole) continue;
        for (int l = 1; l <= top; ++l) {
          const Level& lev = levels_[static_cast<std::size_t>(l - 1)];
          const int cu = u >> l, cv = v >> l;
          float m = std::numeric_limits<float>::infinity();
          bool left = false, right = false, above = false, below = false;
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du) {
              const int x = cu + du, y = cv + dv;
              if (x < 0 || y < 0 || x >= lev.w || y >= lev.h) continue;
              const float z = lev.t[static_cast<std::size_t>(y) * static_cast<std::size_t>(lev.w) + static_cast<std::size_t>(x)].min_valid;
              if (!std::isfinite(z)) continue;
              m = std::min(m, z);
              left = left || (du < 0 && dv == 0);
              right = right || (du > 0 && dv == 0);
              above = above || (dv < 0 && du == 0);
              below = below || (dv > 0 && du == 0);
            }
          }
          if (left && right && above && below) {
            filled[i] = m;
            break;
          }
        }
      }
    }
    base_ = std::move(filled);
  }

  int w0_ = 0, h0_ = 0;
  std::vector<float> base_;  ///< level 0: the depth, kHole where nothing was measured
  std::vector<Level> levels_;
};

}  // namespace wsm::octree::detail
