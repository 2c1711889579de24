// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/edge_templates.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/parallel.h"

namespace wsm::recognize {
namespace {

/// Of a template's features, the fraction that must fall inside the image for a score.
constexpr double kMinInside = 0.5;

std::size_t index_of(int u, int v, int width) {
  return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
}

/// Quantized orientation (bit) and magnitude per pixel, before the neighbourhood vote.
struct RawGradients {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bin;        ///< 0..7, or 255 below the threshold
  std::vector<float> magnitude;
};

RawGradients raw_gradients(const core::ImageU8& image, const GradientParams& params) {
  if (image.empty() || image.width < 3 || image.height < 3 || (image.channels != 1 && image.channels != 3)) {
    throw std::invalid_argument(core::format_message("wsm::recognize::image_orientations", "image ", image.width,
                                                     "x", image.height, "x", image.channels,
                                                     " must be at least 3x3 with 1 or 3 channels"));
  }
  if (!(params.min_magnitude >= 0)) {
    throw std::invalid_argument(core::format_message("wsm::recognize::image_orientations", "min_magnitude=",
                                                     params.min_magnitude, " must be >= 0"));
  }
  const int w = image.width, h = image.height, c = image.channels;
  // 3 × 3 box blur per channel, clamped at the borders: a row pass, then a column pass (the
  // sums of integers are exact in float, so this is the 2D sum).
  const auto cs = static_cast<std::size_t>(c);
  std::vector<float> rows(image.data.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t l = index_of(std::max(0, u - 1), v, w) * cs, m = index_of(u, v, w) * cs,
                        r = index_of(std::min(w - 1, u + 1), v, w) * cs;
      for (std::size_t ch = 0; ch < cs; ++ch) {
        rows[m + ch] = static_cast<float>(image.data[l + ch]) + static_cast<float>(image.data[m + ch]) +
                       static_cast<float>(image.data[r + ch]);
      }
    }
  }
  std::vector<float> blurred(image.data.size());
  for (int v = 0; v < h; ++v) {
    const std::size_t up = index_of(0, std::max(0, v - 1), w) * cs, mid = index_of(0, v, w) * cs,
                      down = index_of(0, std::min(h - 1, v + 1), w) * cs;
    for (std::size_t k = 0; k < static_cast<std::size_t>(w) * cs; ++k) {
      blurred[mid + k] = (rows[up + k] + rows[mid + k] + rows[down + k]) / 9.0f;
    }
  }
  const auto at = [&](int u, int v, int ch) {
    return blurred[index_of(u, v, w) * static_cast<std::size_t>(c) + static_cast<std::size_t>(ch)];
  };
  RawGradients out{.width = w, .height = h,
                   .bin = std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 255),
                   .magnitude = std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f)};
  const float threshold2 = static_cast<float>(params.min_magnitude * params.min_magnitude);
  constexpr double kBinWidth = std::numbers::pi / kOrientationBins;
  for (int v = 1; v + 1 < h; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      float best2 = -1, best_gx = 0, best_gy = 0;
      for (int ch = 0; ch < c; ++ch) {
        // Sobel.
        const float gx = (at(u + 1, v - 1, ch) + 2 * at(u + 1, v, ch) + at(u + 1, v + 1, ch)) -
                         (at(u - 1, v - 1, ch) + 2 * at(u - 1, v, ch) + at(u - 1, v + 1, ch));
        const float gy = (at(u - 1, v + 1, ch) + 2 * at(u, v + 1, ch) + at(u + 1, v + 1, ch)) -
                         (at(u - 1, v - 1, ch) + 2 * at(u, v - 1, ch) + at(u + 1, v - 1, ch));
        const float m2 = gx * gx + gy * gy;
        if (m2 > best2) best2 = m2, best_gx = gx, best_gy = gy;
      }
      if (best2 < threshold2 || best2 <= 0) continue;
      double angle = std::atan2(static_cast<double>(best_gy), static_cast<double>(best_gx));
      if (angle < 0) angle += std::numbers::pi;  // polarity dropped: [0, π)
      const int bin = static_cast<int>(std::floor(angle / kBinWidth + 0.5)) % kOrientationBins;
      out.bin[index_of(u, v, w)] = static_cast<std::uint8_t>(bin);
      out.magnitude[index_of(u, v, w)] = std::sqrt(best2);
    }
  }
  return out;
}

/// The neighbourhood vote: an edge pixel keeps the most frequent bin of its 3 × 3 edge pixels
/// when at least 5 of them share it (noise orientations rarely agree).
OrientationMap vote(const RawGradients& raw) {
  OrientationMap map{.width = raw.width, .height = raw.height,
                     .bits = std::vector<std::uint8_t>(raw.bin.size(), 0)};
  for (int v = 1; v + 1 < raw.height; ++v) {
    for (int u = 1; u + 1 < raw.width; ++u) {
      if (raw.bin[index_of(u, v, raw.width)] == 255) continue;
      std::array<int, kOrientationBins> histogram{};
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const std::uint8_t b = raw.bin[index_of(u + du, v + dv, raw.width)];
          if (b != 255) ++histogram[b];
        }
      }
      const auto best = std::max_element(histogram.begin(), histogram.end());
      if (*best >= 5) {
        map.bits[index_of(u, v, raw.width)] = static_cast<std::uint8_t>(1u << (best - histogram.begin()));
      }
    }
  }
  return map;
}

/// 4·|cos| of the angle between two bins, rounded down: 0, 22.5, 45, 67.5, 90° -> 4, 3, 2, 1, 0.
constexpr std::array<std::uint8_t, 5> kSimilarity{4, 3, 2, 1, 0};

std::array<std::array<std::uint8_t, 256>, kOrientationBins> similarity_table() {
  std::array<std::array<std::uint8_t, 256>, kOrientationBins> table{};
  for (int b = 0; b < kOrientationBins; ++b) {
    for (int bits = 1; bits < 256; ++bits) {
      std::uint8_t best = 0;
      for (int s = 0; s < kOrientationBins; ++s) {
        if ((bits & (1 << s)) == 0) continue;
        const int d = std::abs(b - s);
        best = std::max(best, kSimilarity[static_cast<std::size_t>(std::min(d, kOrientationBins - d))]);
      }
      table[static_cast<std::size_t>(b)][static_cast<std::size_t>(bits)] = best;
    }
  }
  return table;
}

}  // namespace

OrientationMap image_orientations(const core::ImageU8& image, const GradientParams& params) {
  return vote(raw_gradients(image, params));
}

core::ImageU8 half_resolution(const core::ImageU8& image) {
  core::ImageU8 out(image.width / 2, image.height / 2, image.channels);
  for (int v = 0; v < out.height; ++v) {
    for (int u = 0; u < out.width; ++u) {
      for (int c = 0; c < image.channels; ++c) {
        const int sum = image.at(2 * u, 2 * v, c) + image.at(2 * u + 1, 2 * v, c) + image.at(2 * u, 2 * v + 1, c) +
                        image.at(2 * u + 1, 2 * v + 1, c);
        out.at(u, v, c) = static_cast<std::uint8_t>((sum + 2) / 4);
      }
    }
  }
  return out;
}

OrientationMap spread_orientations(const OrientationMap& map, int radius) {
  if (radius < 0) {
    throw std::invalid_argument(core::format_message("wsm::recognize::spread_orientations", "radius=", radius,
                                                     " must be >= 0"));
  }
  const int w = map.width, h = map.height;
  OrientationMap rows{.width = w, .height = h, .bits = std::vector<std::uint8_t>(map.bits.size(), 0)};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      std::uint8_t bits = 0;
      for (int x = std::max(0, u - radius); x <= std::min(w - 1, u + radius); ++x) bits |= map.bits[index_of(x, v, w)];
      rows.bits[index_of(u, v, w)] = bits;
    }
  }
  OrientationMap out{.width = w, .height = h, .bits = std::vector<std::uint8_t>(map.bits.size(), 0)};
  for (int v = 0; v < h; ++v) {
    for (int y = std::max(0, v - radius); y <= std::min(h - 1, v + radius); ++y) {
      for (int u = 0; u < w; ++u) out.bits[index_of(u, v, w)] |= rows.bits[index_of(u, y, w)];
    }
  }
  return out;
}

ResponseMaps response_maps(const OrientationMap& spread) {
  static const auto table = similarity_table();
  ResponseMaps out{.width = spread.width, .height = spread.height, .maps = {}};
  for (int b = 0; b < kOrientationBins; ++b) {
    auto& m = out.maps[static_cast<std::size_t>(b)];
    m.resize(spread.bits.size());
    const auto& row = table[static_cast<std::size_t>(b)];
    for (std::size_t i = 0; i < spread.bits.size(); ++i) m[i] = row[spread.bits[i]];
  }
  return out;
}

EdgeTemplate make_edge_template(const core::ImageU8& image, const core::Image<std::uint32_t>& mask, double anchor_u,
                                double anchor_v, const TemplateParams& params) {
  if (image.width != mask.width || image.height != mask.height || mask.channels != 1) {
    throw std::invalid_argument(core::format_message("wsm::recognize::make_edge_template", "image ", image.width,
                                                     "x", image.height, " and mask ", mask.width, "x", mask.height,
                                                     " must have the same size (mask 1 channel)"));
  }
  if (params.max_features < 1 || params.min_features < 0) {
    throw std::invalid_argument(core::format_message("wsm::recognize::make_edge_template", "max_features=",
                                                     params.max_features, " must be >= 1, min_features=",
                                                     params.min_features, " >= 0"));
  }
  const RawGradients raw = raw_gradients(image, params.gradient);
  const OrientationMap voted = vote(raw);
  const int w = image.width, h = image.height;
  const auto near_mask = [&](int u, int v) {
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int x = u + du, y = v + dv;
        if (x >= 0 && y >= 0 && x < w && y < h && mask.at(x, y) != 0) return true;
      }
    }
    return false;
  };
  struct Candidate {
    float magnitude;
    int u, v;
    std::uint8_t bin;
  };
  std::vector<Candidate> candidates;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint8_t bits = voted.bits[index_of(u, v, w)];
      if (bits == 0 || !near_mask(u, v)) continue;
      candidates.push_back({raw.magnitude[index_of(u, v, w)], u, v,
                            static_cast<std::uint8_t>(std::countr_zero(static_cast<unsigned>(bits)))});
    }
  }
  EdgeTemplate out;
  if (static_cast<int>(candidates.size()) < params.min_features) return out;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.magnitude > b.magnitude; });
  // Spacing: start where max_features evenly spaced candidates would cover them, shrink until
  // enough are kept (the strongest edges first, spread over the whole outline).
  double spacing = std::max(1.0, std::sqrt(static_cast<double>(candidates.size()) / params.max_features) * 2.0);
  std::vector<const Candidate*> kept;
  while (true) {
    kept.clear();
    const double spacing2 = spacing * spacing;
    for (const Candidate& cand : candidates) {
      bool far = true;
      for (const Candidate* k : kept) {
        const double du = cand.u - k->u, dv = cand.v - k->v;
        if (du * du + dv * dv < spacing2) {
          far = false;
          break;
        }
      }
      if (far) kept.push_back(&cand);
      if (static_cast<int>(kept.size()) >= params.max_features) break;
    }
    if (static_cast<int>(kept.size()) >= params.max_features || spacing <= 1.0) break;
    spacing = std::max(1.0, spacing * 0.8);
  }
  if (static_cast<int>(kept.size()) < params.min_features) return out;
  const int au = static_cast<int>(std::lround(anchor_u)), av = static_cast<int>(std::lround(anchor_v));
  for (const Candidate* k : kept) {
    out.add({.dx = static_cast<std::int16_t>(k->u - au), .dy = static_cast<std::int16_t>(k->v - av), .bin = k->bin});
  }
  return out;
}

EdgeTemplate transformed_template(const EdgeTemplate& tmpl, double angle_rad, double factor) {
  if (!(factor > 0) || !std::isfinite(factor) || !std::isfinite(angle_rad)) {
    throw std::invalid_argument(core::format_message("wsm::recognize::transformed_template", "factor=", factor,
                                                     " must be finite and > 0, angle_rad=", angle_rad, " finite"));
  }
  const double c = std::cos(angle_rad) * factor, s = std::sin(angle_rad) * factor;
  constexpr double kBinWidth = std::numbers::pi / kOrientationBins;
  const long shift = std::lround(angle_rad / kBinWidth);
  const auto bin_shift = static_cast<int>(((shift % kOrientationBins) + kOrientationBins) % kOrientationBins);
  EdgeTemplate out;
  out.features.reserve(tmpl.features.size());
  // Features merge when they land on one pixel (a template has at most a hundred or so).
  std::vector<std::uint32_t> seen;
  seen.reserve(tmpl.features.size());
  for (const TemplateFeature& f : tmpl.features) {
    const auto dx = static_cast<std::int16_t>(std::lround(c * f.dx - s * f.dy));
    const auto dy = static_cast<std::int16_t>(std::lround(s * f.dx + c * f.dy));
    const std::uint32_t key = (static_cast<std::uint32_t>(static_cast<std::uint16_t>(dx)) << 16) |
                              static_cast<std::uint16_t>(dy);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    out.add({.dx = dx, .dy = dy, .bin = static_cast<std::uint8_t>((f.bin + bin_shift) % kOrientationBins)});
  }
  return out;
}

double template_score(const ResponseMaps& maps, const EdgeTemplate& tmpl, int u, int v) {
  int sum = 0, inside = 0;
  for (const TemplateFeature& f : tmpl.features) {
    const int x = u + f.dx, y = v + f.dy;
    if (x < 0 || y < 0 || x >= maps.width || y >= maps.height) continue;
    sum += maps.maps[f.bin][index_of(x, y, maps.width)];
    ++inside;
  }
  if (inside == 0 || inside < kMinInside * static_cast<double>(tmpl.features.size())) return 0;
  return sum / (4.0 * inside);
}

double edge_coverage(const OrientationMap& map, const EdgeTemplate& tmpl, int u, int v, int radius) {
  std::size_t found = 0, inside = 0;
  for (const TemplateFeature& f : tmpl.features) {
    if (u + f.dx < 0 || v + f.dy < 0 || u + f.dx >= map.width || v + f.dy >= map.height) continue;
    ++inside;
    const auto bit = static_cast<std::uint8_t>(1u << f.bin);
    bool hit = false;
    for (int y = v + f.dy - radius; y <= v + f.dy + radius && !hit; ++y) {
      for (int x = u + f.dx - radius; x <= u + f.dx + radius && !hit; ++x) {
        if (x >= 0 && y >= 0 && x < map.width && y < map.height) hit = (map.at(x, y) & bit) != 0;
      }
    }
    if (hit) ++found;
  }
  if (inside == 0 || static_cast<double>(inside) < kMinInside * static_cast<double>(tmpl.features.size())) return 0;
  return static_cast<double>(found) / static_cast<double>(inside);
}

namespace {

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The response maps rearranged for anchors every `step` pixels (the "linearized memory" idea of
/// Hinterstoisser et al.'s LINE-MOD, in our own form): per bin and phase (py, px), the pixels
/// (px + step·i, py + step·j) stored contiguously, so that summing a feature over a row of anchors
/// reads consecutive bytes (vectorized) instead of every step-th one.
struct SteppedMaps {
  int step = 1;
  std::vector<std::vector<std::uint8_t>> store;  ///< owned when step > 1
  std::vector<const std::uint8_t*> data;          ///< [bin · step² + phase]
  std::vector<int> width, height;                 ///< [phase]
};

SteppedMaps stepped_maps(const ResponseMaps& maps, int step) {
  SteppedMaps out;
  out.step = step;
  const int phases = step * step;
  out.width.resize(static_cast<std::size_t>(phases));
  out.height.resize(static_cast<std::size_t>(phases));
  for (int py = 0; py < step; ++py) {
    for (int px = 0; px < step; ++px) {
      out.width[static_cast<std::size_t>(py * step + px)] = std::max(0, (maps.width - px + step - 1) / step);
      out.height[static_cast<std::size_t>(py * step + px)] = std::max(0, (maps.height - py + step - 1) / step);
    }
  }
  if (step == 1) {
    for (const auto& m : maps.maps) out.data.push_back(m.data());
    return out;
  }
  out.store.resize(static_cast<std::size_t>(kOrientationBins * phases));
  for (int b = 0; b < kOrientationBins; ++b) {
    const auto& m = maps.maps[static_cast<std::size_t>(b)];
    for (int py = 0; py < step; ++py) {
      for (int px = 0; px < step; ++px) {
        const auto phase = static_cast<std::size_t>(py * step + px);
        auto& d = out.store[static_cast<std::size_t>(b * phases) + phase];
        const int w = out.width[phase], h = out.height[phase];
        d.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
        for (int j = 0; j < h; ++j) {
          for (int i = 0; i < w; ++i) d[index_of(i, j, w)] = m[index_of(px + step * i, py + step * j, maps.width)];
        }
      }
    }
  }
  for (const auto& d : out.store) out.data.push_back(d.data());
  return out;
}

/// The matches of one template: its score at every anchor on the step grid of `roi`, summed one
/// feature at a time over the anchors (a row add over contiguous bytes, which the compiler
/// vectorizes), then the best anchors above the threshold, min_distance apart.
std::vector<TemplateMatch> match_one(const ResponseMaps& maps, const SteppedMaps& stepped, const EdgeTemplate& tmpl,
                                     int index, const segment::Roi& roi, const MatchParams& params,
                                     std::vector<std::uint16_t>& acc) {
  std::vector<TemplateMatch> out;
  if (tmpl.features.empty()) return out;
  const int step = params.step_px;
  const int cols = (roi.width + step - 1) / step, rows = (roi.height + step - 1) / step;
  acc.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), 0);
  for (const TemplateFeature& f : tmpl.features) {
    // The feature's pixel for anchor (c, r) is (x0 + c·step, y0 + r·step): in its phase's map,
    // column bx + c of row by + r.
    const int x0 = roi.x + f.dx, y0 = roi.y + f.dy;
    const int bx = floor_div(x0, step), by = floor_div(y0, step);
    const auto phase = static_cast<std::size_t>((y0 - by * step) * step + (x0 - bx * step));
    const int w = stepped.width[phase], h = stepped.height[phase];
    const std::uint8_t* map = stepped.data[static_cast<std::size_t>(f.bin) * static_cast<std::size_t>(step * step) + phase];
    const int c0 = std::max(0, -bx), c1 = std::min(cols, w - bx);
    const int r0 = std::max(0, -by), r1 = std::min(rows, h - by);
    if (c0 >= c1) continue;
    for (int r = r0; r < r1; ++r) {
      std::uint16_t* a = acc.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols);
      const std::uint8_t* m = map + index_of(0, by + r, w) + bx;
      for (int c = c0; c < c1; ++c) a[c] = static_cast<std::uint16_t>(a[c] + m[c]);
    }
  }
  // Features that fall outside the maps (the object cut by the image border) are not evidence
  // either way: an anchor's score is the mean over its features inside, when at least
  // kMinInside of them are.
  const auto n = static_cast<int>(tmpl.features.size());
  const bool interior_only = roi.x + tmpl.min_dx >= 0 && roi.y + tmpl.min_dy >= 0 &&
                             roi.x + (cols - 1) * step + tmpl.max_dx < maps.width &&
                             roi.y + (rows - 1) * step + tmpl.max_dy < maps.height;
  const auto inside_count = [&](int u, int v) {
    if (interior_only || (u + tmpl.min_dx >= 0 && v + tmpl.min_dy >= 0 && u + tmpl.max_dx < maps.width &&
                          v + tmpl.max_dy < maps.height)) {
      return n;
    }
    int k = 0;
    for (const TemplateFeature& f : tmpl.features) {
      const int x = u + f.dx, y = v + f.dy;
      k += (x >= 0 && y >= 0 && x < maps.width && y < maps.height) ? 1 : 0;
    }
    return k;
  };
  struct Hit {
    double score;
    int u, v;
  };
  std::vector<Hit> hits;
  // Cheap pre-filter: no anchor scores min_score unless its sum reaches it over the smallest
  // admissible feature count.
  const auto floor_sum = static_cast<std::uint16_t>(std::ceil(params.min_score * 4.0 * kMinInside * n - 1e-9));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::uint16_t sum = acc[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
      if (sum == 0 || sum < floor_sum) continue;
      const int u = roi.x + c * step, v = roi.y + r * step;
      const int k = inside_count(u, v);
      if (k < kMinInside * n || k == 0) continue;
      const double score = sum / (4.0 * k);
      if (score >= params.min_score) hits.push_back({score, u, v});
    }
  }
  // Only the best few hundred hits can be kept (max_matches_per_template of them, apart).
  const auto better = [](const Hit& a, const Hit& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.v != b.v ? a.v < b.v : a.u < b.u;
  };
  const std::size_t keep = std::min(hits.size(), static_cast<std::size_t>(64 * params.max_matches_per_template));
  std::partial_sort(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(keep), hits.end(), better);
  hits.resize(keep);
  const double min_d2 = params.min_distance_px * params.min_distance_px;
  for (std::size_t h = 0; h < hits.size(); ++h) {
    const Hit& hit = hits[h];
    const bool near = std::any_of(out.begin(), out.end(), [&](const TemplateMatch& m) {
      const double du = m.u - hit.u, dv = m.v - hit.v;
      return du * du + dv * dv < min_d2;
    });
    if (near) continue;
    // Spreading makes the score flat over a few pixels: the anchor is the middle of the plateau
    // of equal best scores around the hit, not its first pixel.
    double su = 0, sv = 0;
    int count = 0;
    for (std::size_t k = h; k < hits.size() && hits[k].score == hit.score; ++k) {
      const double du = hits[k].u - hit.u, dv = hits[k].v - hit.v;
      if (du * du + dv * dv <= min_d2) su += hits[k].u, sv += hits[k].v, ++count;
    }
    out.push_back({.template_index = index, .u = static_cast<int>(std::lround(su / count)),
                   .v = static_cast<int>(std::lround(sv / count)), .score = hit.score});
    if (static_cast<int>(out.size()) >= params.max_matches_per_template) break;
  }
  return out;
}

}  // namespace

std::vector<TemplateMatch> match_templates(const ResponseMaps& maps, const std::vector<EdgeTemplate>& templates,
                                           const segment::Roi& roi_in, const MatchParams& params,
                                           const std::vector<int>* subset) {
  if (params.step_px < 1 || !(params.min_score >= 0 && params.min_score <= 1) || params.max_matches_per_template < 1 ||
      !(params.min_distance_px >= 0)) {
    throw std::invalid_argument(core::format_message(
        "wsm::recognize::match_templates", "step_px=", params.step_px, " must be >= 1, min_score=", params.min_score,
        " in [0, 1], max_matches_per_template=", params.max_matches_per_template, " >= 1, min_distance_px=",
        params.min_distance_px, " >= 0"));
  }
  segment::Roi roi = roi_in.empty() ? segment::Roi{0, 0, maps.width, maps.height} : roi_in;
  const int x0 = std::max(0, roi.x), y0 = std::max(0, roi.y);
  const int x1 = std::min(maps.width, roi.x + roi.width), y1 = std::min(maps.height, roi.y + roi.height);
  if (x1 <= x0 || y1 <= y0) return {};
  roi = {x0, y0, x1 - x0, y1 - y0};
  std::vector<int> order;
  if (subset != nullptr) {
    for (const int i : *subset) {
      if (i < 0 || i >= static_cast<int>(templates.size())) {
        throw std::invalid_argument(core::format_message("wsm::recognize::match_templates", "subset index ", i,
                                                         " outside the ", templates.size(), " templates"));
      }
      order.push_back(i);
    }
  } else {
    for (int i = 0; i < static_cast<int>(templates.size()); ++i) order.push_back(i);
  }
  // Chunks of templates, each with its own accumulator; merged in chunk order, so the result is
  // the same at any thread count.
  constexpr std::size_t kChunk = 16;
  const std::size_t chunks = (order.size() + kChunk - 1) / kChunk;
  std::vector<std::vector<TemplateMatch>> found(chunks);
  const SteppedMaps stepped = stepped_maps(maps, params.step_px);
  core::parallel_chunks(chunks, params.threads, [&](std::size_t chunk) {
    std::vector<std::uint16_t> acc;
    for (std::size_t k = chunk * kChunk; k < std::min(order.size(), (chunk + 1) * kChunk); ++k) {
      auto matches = match_one(maps, stepped, templates[static_cast<std::size_t>(order[k])], order[k], roi, params, acc);
      found[chunk].insert(found[chunk].end(), matches.begin(), matches.end());
    }
  });
  std::vector<TemplateMatch> out;
  for (auto& f : found) out.insert(out.end(), f.begin(), f.end());
  std::stable_sort(out.begin(), out.end(), [](const TemplateMatch& a, const TemplateMatch& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.template_index != b.template_index) return a.template_index < b.template_index;
    if (a.v != b.v) return a.v < b.v;
    return a.u < b.u;
  });
  return out;
}

}  // namespace wsm::recognize
