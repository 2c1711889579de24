// SPDX-License-Identifier: BSD-3-Clause
#include "json_out.h"

#include <cstdio>

namespace wsm::cli {

nlohmann::json plane_json(const core::Plane& plane) {
  nlohmann::json j;
  j["normal"] = vec3(plane.normal);
  j["d"] = plane.offset;
  if (!plane.has_bounds) return j;
  const core::PlaneBounds& b = plane.bounds;
  j["area_m2"] = b.area_m2;
  j["obb"] = {{"center", vec3(b.T_frame_box.translation())},
              {"axes", {vec3(b.T_frame_box.linear().col(0)), vec3(b.T_frame_box.linear().col(1))}},
              {"half_extents", {b.half_extents_m.x(), b.half_extents_m.y()}}};
  nlohmann::json hull = nlohmann::json::array();
  for (const Eigen::Vector3d& v : b.hull) hull.push_back(vec3(v));
  j["hull"] = hull;
  return j;
}

std::string timing_text(const nlohmann::json& timing_ms) {
  std::string out;
  char buf[64];
  for (const auto& [name, ms] : timing_ms.items()) {
    std::snprintf(buf, sizeof buf, "%.1f ms", ms.get<double>());
    out += (out.empty() ? "" : ", ") + name + " " + buf;
  }
  return out;
}

nlohmann::json timings_json(const core::StageTimer& timer) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& r : timer.records()) j[r.name] = r.seconds * 1e3;
  return j;
}

nlohmann::json pose_row_major(const Eigen::Isometry3d& T) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(T.matrix()(r, c));
  }
  return a;
}

}  // namespace wsm::cli
