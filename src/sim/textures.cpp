// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/textures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wsm::sim {

namespace {

std::uint8_t clamp_byte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

core::Rgb8 random_colour(Random& rng) {
  return {static_cast<std::uint8_t>(rng.index(256)), static_cast<std::uint8_t>(rng.index(256)),
          static_cast<std::uint8_t>(rng.index(256))};
}

void fill_rect(core::ImageU8& img, int x0, int y0, int w, int h, core::Rgb8 c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x) {
      img.at(x, y, 0) = c.r;
      img.at(x, y, 1) = c.g;
      img.at(x, y, 2) = c.b;
    }
  }
}

void check_size(int w, int h) {
  if (w < 8 || h < 8 || w > 8192 || h > 8192) {
    throw std::invalid_argument("[wsm::sim] texture size must be between 8 and 8192 pixels");
  }
}

}  // namespace

core::ImageU8 make_print_texture(int width, int height, Random& rng) {
  check_size(width, height);
  core::ImageU8 img(width, height, 3);
  const core::Rgb8 base = random_colour(rng);
  // Value noise on a coarse lattice, bilinearly interpolated, modulates the base colour.
  const int cell = 16;
  const int gw = width / cell + 2, gh = height / cell + 2;
  std::vector<double> lattice(static_cast<std::size_t>(gw) * gh);
  for (double& v : lattice) v = rng.uniform(-40, 40);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double fx = static_cast<double>(x) / cell, fy = static_cast<double>(y) / cell;
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
      const double tx = fx - ix, ty = fy - iy;
      auto L = [&](int i, int j) { return lattice[static_cast<std::size_t>(j) * gw + i]; };
      const double n = (1 - tx) * (1 - ty) * L(ix, iy) + tx * (1 - ty) * L(ix + 1, iy) +
                       (1 - tx) * ty * L(ix, iy + 1) + tx * ty * L(ix + 1, iy + 1);
      img.at(x, y, 0) = clamp_byte(base.r + n);
      img.at(x, y, 1) = clamp_byte(base.g + n);
      img.at(x, y, 2) = clamp_byte(base.b + n);
    }
  }
  // Bands across the print.
  for (int b = 0, nb = 2 + static_cast<int>(rng.index(3)); b < nb; ++b) {
    const int y0 = static_cast<int>(rng.index(static_cast<std::uint64_t>(height)));
    fill_rect(img, 0, y0, width, 4 + static_cast<int>(rng.index(static_cast<std::uint64_t>(height / 10 + 1))), random_colour(rng));
  }
  // Discs (logos).
  for (int d = 0, nd = 3 + static_cast<int>(rng.index(4)); d < nd; ++d) {
    const double cx = rng.uniform(0, width), cy = rng.uniform(0, height);
    const double r = rng.uniform(0.03, 0.12) * std::min(width, height);
    const core::Rgb8 c = random_colour(rng);
    for (int y = std::max(0, static_cast<int>(cy - r)); y < std::min(height, static_cast<int>(cy + r) + 1); ++y) {
      for (int x = std::max(0, static_cast<int>(cx - r)); x < std::min(width, static_cast<int>(cx + r) + 1); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) fill_rect(img, x, y, 1, 1, c);
      }
    }
  }
  // Rows of blocky glyphs: each glyph a random 3 x 5 bit pattern, like printed text.
  const core::Rgb8 ink = base.r + base.g + base.b > 384 ? core::Rgb8{20, 20, 30} : core::Rgb8{240, 240, 235};
  const int rows = 4 + static_cast<int>(rng.index(5));
  for (int r = 0; r < rows; ++r) {
    const int px = 2 + static_cast<int>(rng.index(3));  // pixels per glyph cell
    const int y0 = static_cast<int>(rng.index(static_cast<std::uint64_t>(std::max(1, height - 6 * px))));
    int x = static_cast<int>(rng.index(static_cast<std::uint64_t>(width / 4 + 1)));
    const int x_end = x + static_cast<int>(rng.uniform(0.3, 0.7) * width);
    while (x + 4 * px < std::min(width, x_end)) {
      const std::uint64_t bits = rng.index(1u << 15);
      for (int gy = 0; gy < 5; ++gy) {
        for (int gx = 0; gx < 3; ++gx) {
          if (bits >> (gy * 3 + gx) & 1u) fill_rect(img, x + gx * px, y0 + gy * px, px, px, ink);
        }
      }
      x += 4 * px + (rng.index(6) == 0 ? 3 * px : 0);  // occasional word gaps
    }
  }
  return img;
}

core::ImageU8 make_plain_texture(int width, int height, core::Rgb8 colour, Random& rng) {
  check_size(width, height);
  core::ImageU8 img(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double n = rng.uniform(-4, 4);
      img.at(x, y, 0) = clamp_byte(colour.r + n);
      img.at(x, y, 1) = clamp_byte(colour.g + n);
      img.at(x, y, 2) = clamp_byte(colour.b + n);
    }
  }
  return img;
}

}  // namespace wsm::sim
