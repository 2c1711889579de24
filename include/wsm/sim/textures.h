// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/sim/export.h"
#include "wsm/sim/random.h"

namespace wsm::sim {

/// A printed-packaging texture (RGB): a base colour with value noise, bands, discs, and rows of
/// blocky glyphs like printed text, all from `rng`. Dense, high-contrast, non-repeating detail
/// so that SIFT finds many stable keypoints (the textured objects of seeds 000 and 002).
[[nodiscard]] WSM_SIM_EXPORT core::ImageU8 make_print_texture(int width, int height, Random& rng);

/// A flat colour with faint noise (untextured variants: paint, plastic).
[[nodiscard]] WSM_SIM_EXPORT core::ImageU8 make_plain_texture(int width, int height, core::Rgb8 colour,
                                                              Random& rng);

}  // namespace wsm::sim
