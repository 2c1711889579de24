// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// JSON forms of the library's values, shared by the commands' --json output.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "wsm/core/plane.h"
#include "wsm/core/stage_timer.h"

namespace wsm::cli {

[[nodiscard]] inline nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A pose as 16 numbers, row-major (the 4 × 4 matrix row after row).
[[nodiscard]] nlohmann::json pose_row_major(const Eigen::Isometry3d& T);

/// {"normal", "d", "area_m2", "obb": {"center", "axes": [x, y], "half_extents": [a, b]}, "hull"}.
[[nodiscard]] nlohmann::json plane_json(const core::Plane& plane);

/// "load 35.1 ms, planes 6.2 ms": a "timing_ms" object as one line of text.
[[nodiscard]] std::string timing_text(const nlohmann::json& timing_ms);

/// {"stage": milliseconds, ...} of a timer's records.
[[nodiscard]] nlohmann::json timings_json(const core::StageTimer& timer);

}  // namespace wsm::cli
