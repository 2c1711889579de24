// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Edge templates for textureless objects (seed 003 §IV-B.2: "the similarity of a match is
// measured in the 2D appearance of the projection"). The measure is the orientation of the image
// gradient, quantized without polarity: it does not depend on the object's colour against the
// background, survives clutter (only the template's own pixels are compared) and partial
// occlusion (a hidden feature costs its share of the score, nothing more). To tolerate small
// pose differences between the template and the object, each scene pixel also carries the
// orientations found within a few pixels ("spreading"); per orientation a response map holds
// how well the best of them agrees, so scoring a template is a sum of look-ups.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/recognize/export.h"
#include "wsm/segment/table_scene.h"

namespace wsm::recognize {

/// Gradient orientations over [0, π), 22.5° per bin (a line's direction, not its polarity).
inline constexpr int kOrientationBins = 8;

struct GradientParams {
  /// Least gradient magnitude that counts as an edge: of the Sobel response (|gx|, |gy| up to
  /// 4 · 255) of the strongest colour channel, after a 3 × 3 blur (sensor noise stays below).
  double min_magnitude = 40;
};

/// Per pixel, a bit per orientation bin (bit b = bin b); 0 where there is no edge.
struct OrientationMap {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bits;
  [[nodiscard]] std::uint8_t at(int u, int v) const {
    return bits[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)];
  }
};

/// The quantized gradient orientations of an RGB or grey image: at each pixel the orientation of
/// the channel with the largest gradient, kept when its magnitude reaches min_magnitude and at
/// least 5 of the 3 × 3 neighbourhood's edge pixels share its bin (isolated noise is dropped).
/// Throws std::invalid_argument for an empty image or 2 or more than 3 channels.
[[nodiscard]] WSM_RECOGNIZE_EXPORT OrientationMap image_orientations(const core::ImageU8& image,
                                                                     const GradientParams& params = {});

/// The image at half resolution, each pixel the mean of 2 × 2 (the next level of the pyramid;
/// an odd last row or column is dropped).
[[nodiscard]] WSM_RECOGNIZE_EXPORT core::ImageU8 half_resolution(const core::ImageU8& image);

/// Each pixel's bits ORed with those of the (2·radius + 1)² pixels around it, so a template
/// feature finds its edge up to `radius` pixels away. Throws std::invalid_argument for radius < 0.
[[nodiscard]] WSM_RECOGNIZE_EXPORT OrientationMap spread_orientations(const OrientationMap& map, int radius);

/// For each orientation bin b, per pixel: 4 · |cos| of the angle between b and the nearest of the
/// pixel's (spread) orientations, rounded down to {4, 3, 2, 1, 0} for 0, 22.5, 45, 67.5, 90°.
struct ResponseMaps {
  int width = 0, height = 0;
  std::array<std::vector<std::uint8_t>, kOrientationBins> maps;
};
[[nodiscard]] WSM_RECOGNIZE_EXPORT ResponseMaps response_maps(const OrientationMap& spread);

/// A template feature: a pixel offset from the template's anchor and its orientation bin.
struct TemplateFeature {
  std::int16_t dx = 0, dy = 0;
  std::uint8_t bin = 0;
};

/// The edges of one rendered view of a model, relative to the anchor: the projection of the
/// object's origin. `min_dx`… bound the offsets (the template's box).
struct EdgeTemplate {
  std::vector<TemplateFeature> features;
  int min_dx = 0, max_dx = 0, min_dy = 0, max_dy = 0;
  /// Appends a feature and grows the box to hold it.
  void add(const TemplateFeature& f) {
    if (features.empty()) {
      min_dx = max_dx = f.dx, min_dy = max_dy = f.dy;
    } else {
      min_dx = std::min(min_dx, int{f.dx}), max_dx = std::max(max_dx, int{f.dx});
      min_dy = std::min(min_dy, int{f.dy}), max_dy = std::max(max_dy, int{f.dy});
    }
    features.push_back(f);
  }
};

struct TemplateParams {
  GradientParams gradient{};
  int max_features = 96;   ///< strongest edges, spread evenly over the outline and the inside
  int min_features = 12;   ///< fewer edges: the view is degenerate (no template)
};

/// Extracts a template from a rendered `image` of the model alone (any background) where
/// `mask` is non-zero on the model's pixels: edges on the mask or one pixel outside it (the
/// silhouette), the strongest first, thinned to at least the spacing that keeps max_features.
/// `anchor_u`, `anchor_v`: the pixel of the object's origin. Returns a template without features
/// when the view shows fewer than min_features edges. Throws std::invalid_argument when the
/// sizes differ.
[[nodiscard]] WSM_RECOGNIZE_EXPORT EdgeTemplate make_edge_template(const core::ImageU8& image,
                                                                   const core::Image<std::uint32_t>& mask,
                                                                   double anchor_u, double anchor_v,
                                                                   const TemplateParams& params = {});

/// The template turned about its anchor by `angle_rad` (image axes, x right and y down: a
/// positive angle turns +x toward +y) and scaled by `factor` (0.5: the same view at half the
/// size, or the object twice as far); features that land on the same pixel merge. Feature
/// orientations turn with it, to the nearest bin (at most 11.25° off, within a neighbouring
/// bin's response). Throws std::invalid_argument for a non-finite angle or a factor that is not finite and > 0.
[[nodiscard]] WSM_RECOGNIZE_EXPORT EdgeTemplate transformed_template(const EdgeTemplate& tmpl, double angle_rad,
                                                                     double factor);

struct TemplateMatch {
  int template_index = -1;
  int u = 0, v = 0;      ///< the anchor's pixel
  double score = 0;      ///< mean response / 4, in [0, 1]
};

struct MatchParams {
  double min_score = 0.7;
  int step_px = 1;                   ///< anchors tried every step pixels
  int max_matches_per_template = 8;  ///< the best anchors of one template, farther than min_distance apart
  double min_distance_px = 8;
  int threads = 0;  ///< 0: one per hardware thread; the same result at any count
};

/// Scores every template (all, or those in `subset`) at every anchor in `roi` (clipped to the
/// maps; the whole image when empty), and keeps those scoring at least min_score: per template its best anchors, min_distance_px apart. Sorted by
/// score, best first (ties: template, then v, then u). Throws std::invalid_argument for a step
/// < 1 or a min_score outside [0, 1].
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<TemplateMatch> match_templates(
    const ResponseMaps& maps, const std::vector<EdgeTemplate>& templates, const segment::Roi& roi,
    const MatchParams& params = {}, const std::vector<int>* subset = nullptr);

/// The score of one template at one anchor: the mean response of its features that fall inside
/// the maps, / 4, when at least half of them do (an object cut by the image border is scored on
/// what the image shows of it), else 0. match_templates scores the same way.
[[nodiscard]] WSM_RECOGNIZE_EXPORT double template_score(const ResponseMaps& maps, const EdgeTemplate& tmpl,
                                                         int u, int v);

/// The fraction of the template's features that find their exact orientation bin within
/// `radius` pixels in the unspread map, of those inside it (0 when fewer than half are): how much of the model's outline the image shows
/// (verification of a match, seed 003 Figs. 10-11).
[[nodiscard]] WSM_RECOGNIZE_EXPORT double edge_coverage(const OrientationMap& map, const EdgeTemplate& tmpl,
                                                        int u, int v, int radius = 1);

}  // namespace wsm::recognize
