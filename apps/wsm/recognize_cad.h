// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `wsm recognize --method cad|auto`: the CAD-matching path (seed 003) of the recognize command.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/core/stage_timer.h"
#include "wsm/recognize/cad_recognizer.h"

namespace wsm::cli {

struct CadOptions {
  bool whole_image = false;            ///< ignore the clusters (the seed's "without segmentation")
  double min_distance_m = 0.4, max_distance_m = 1.5;  ///< of whole-image searches
  int threads = 0;
};

struct CadRun {
  recognize::CadRecognition result;
  nlohmann::json summary;  ///< models, searches, clusters, timing
};

/// CAD matching of the database's `models` in one view: with an organized cloud registered with
/// the image (camera frame), inside the RoIs of the table's object clusters; without, or with
/// whole_image, over the whole image. `T_world_camera` (when known) gives the up direction.
[[nodiscard]] CadRun run_cad(const recognize::ObjectDatabase& db, const std::vector<int>& models,
                             const core::ImageU8& image, const core::Cloud& cloud, const core::PinholeCamera& camera,
                             const std::optional<core::Pose>& T_world_camera, const CadOptions& options,
                             core::StageTimer& timer);

}  // namespace wsm::cli
