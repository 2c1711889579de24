// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/access/gripper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::access {

namespace {

// Appends an axis-aligned box of `size` centred at `centre` (gripper frame).
void add_box(core::Mesh& mesh, const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  core::Mesh box = core::make_box(size);
  for (Eigen::Vector3f& v : box.vertices) v += centre.cast<float>();
  box.uvs.clear();  // the gripper is untextured; keep attributes consistent across parts
  core::append_mesh(mesh, box);
}

}  // namespace

void GripperParams::validate(const char* where) const {
  core::require_finite_positive(where, "max_opening_m", max_opening_m);
  core::require_finite_positive(where, "finger_length_m", finger_length_m);
  core::require_finite_positive(where, "finger_width_m", finger_width_m);
  core::require_finite_positive(where, "finger_thickness_m", finger_thickness_m);
  core::require_finite_positive(where, "palm_width_m", palm_width_m);
  core::require_finite_positive(where, "palm_depth_m", palm_depth_m);
  core::require_finite_positive(where, "wrist_size_m", wrist_size_m);
  core::require_finite_nonnegative(where, "wrist_length_m", wrist_length_m);
}

core::Mesh parallel_jaw_mesh(const GripperParams& p, double opening_m) {
  constexpr const char* kWhere = "wsm::access::parallel_jaw_mesh";
  p.validate(kWhere);
  if (!(std::isfinite(opening_m) && opening_m > 0 && opening_m <= p.max_opening_m)) {
    throw std::invalid_argument(core::format_message(kWhere, "opening_m=", opening_m, " must be in (0, ",
                                                     p.max_opening_m, "]"));
  }
  core::Mesh m;
  const double L = p.finger_length_m, t = p.finger_thickness_m;
  const double finger_y = 0.5 * opening_m + 0.5 * t;
  for (const double side : {-1.0, 1.0}) {
    add_box(m, {p.finger_width_m, t, L}, {0, side * finger_y, -0.5 * L});
  }
  // The palm spans the fully open fingers: the jaws slide on it.
  const double palm_y = p.max_opening_m + 2 * t;
  add_box(m, {p.palm_width_m, palm_y, p.palm_depth_m}, {0, 0, -L - 0.5 * p.palm_depth_m});
  if (p.wrist_length_m > 0) {
    add_box(m, {p.wrist_size_m, p.wrist_size_m, p.wrist_length_m},
            {0, 0, -L - p.palm_depth_m - 0.5 * p.wrist_length_m});
  }
  return m;
}

grasp::ParallelJawHand planning_hand(const GripperParams& p) {
  p.validate("wsm::access::planning_hand");
  grasp::ParallelJawHand h;
  h.max_opening_m = p.max_opening_m;
  h.finger_length_m = p.finger_length_m;
  h.pad_depth_m = std::min(h.pad_depth_m, p.finger_length_m);
  return h;
}

}  // namespace wsm::access
