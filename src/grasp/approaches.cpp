// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/approaches.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::grasp {

std::string_view to_string(ApproachKind kind) {
  switch (kind) {
    case ApproachKind::box_face:
      return "box-face";
    case ApproachKind::cylinder_side:
      return "cylinder-side";
    case ApproachKind::cylinder_top:
      return "cylinder-top";
    case ApproachKind::sphere:
      return "sphere";
  }
  return "unknown";
}

namespace {

constexpr const char* kWhere = "wsm::grasp::primitive_approaches";

// A grasp frame from its approach (z) and closing (y) directions, at `origin`.
core::Pose grasp_frame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing,
                       const Eigen::Vector3d& origin) {
  core::Pose T = core::Pose::Identity();
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d y = (closing - z * z.dot(closing)).normalized();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

// Evenly over [−half + margin, half − margin]; the middle alone when that is empty.
std::vector<double> offsets(double half_extent, int steps, double margin) {
  const double reach = half_extent - margin;
  if (steps <= 1 || reach <= 0) return {0.0};
  std::vector<double> v;
  for (int k = 0; k < steps; ++k) v.push_back(-reach + 2 * reach * k / (steps - 1));
  return v;
}

}  // namespace

std::vector<Approach> primitive_approaches(const Primitive& primitive,
                                           const ApproachParams& params) {
  if (params.around_steps < 1 || params.offset_steps < 1) {
    throw std::invalid_argument(core::format_message(kWhere, "around_steps=", params.around_steps,
                                                     " and offset_steps=", params.offset_steps,
                                                     " must be >= 1"));
  }
  core::require_finite_nonnegative(kWhere, "offset_margin_m", params.offset_margin_m);
  core::require_finite_nonnegative(kWhere, "grip_depth_m", params.grip_depth_m);
  if (!primitive.size.allFinite() || (primitive.size.array() < 0).any() ||
      !primitive.T_frame_primitive.matrix().allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "the primitive's size (",
                                                     primitive.size.transpose(),
                                                     ") and pose must be finite, size >= 0"));
  }
  std::vector<Approach> out;
  auto add = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& approach,
                 const Eigen::Vector3d& closing, double half_width, ApproachKind kind) {
    out.push_back({grasp_frame(approach, closing, centre), half_width, kind});
  };
  const Eigen::Vector3d half = primitive.size / 2;
  switch (primitive.type) {
    case PrimitiveType::box:
      for (int close = 0; close < 3; ++close) {
        for (int appr = 0; appr < 3; ++appr) {
          if (appr == close) continue;
          const int free = 3 - close - appr;
          const double depth = std::min(params.grip_depth_m, half[appr]);
          for (const double sign : {1.0, -1.0}) {
            // From the face at sign · half[appr], toward the box.
            const Eigen::Vector3d approach = -sign * Eigen::Vector3d::Unit(appr);
            for (const double o :
                 offsets(half[free], params.offset_steps, params.offset_margin_m)) {
              Eigen::Vector3d centre = Eigen::Vector3d::Zero();
              centre[appr] = sign * (half[appr] - depth);
              centre[free] = o;
              add(centre, approach, Eigen::Vector3d::Unit(close), half[close],
                  ApproachKind::box_face);
            }
          }
        }
      }
      break;
    case PrimitiveType::cylinder: {
      const double r = half.x();
      for (int k = 0; k < params.around_steps; ++k) {
        const double a = 2 * M_PI * k / params.around_steps;
        const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0);
        const Eigen::Vector3d closing = Eigen::Vector3d::UnitZ().cross(radial);
        // From the side: closing across the diameter, at heights along the axis.
        for (const double h : offsets(half.z(), params.offset_steps, params.offset_margin_m)) {
          add(Eigen::Vector3d(0, 0, h), -radial, closing, r, ApproachKind::cylinder_side);
        }
        // Down the axis from either cap, the centre just below the rim.
        if (k < (params.around_steps + 1) / 2) {
          for (const double sign : {1.0, -1.0}) {
            const double depth = std::min(params.grip_depth_m, half.z());
            add(Eigen::Vector3d(0, 0, sign * (half.z() - depth)), -sign * Eigen::Vector3d::UnitZ(),
                radial, r, ApproachKind::cylinder_top);
          }
        }
      }
      break;
    }
    case PrimitiveType::sphere: {
      const double r = half.x();
      for (int k = 0; k < params.around_steps; ++k) {
        const double a = 2 * M_PI * k / params.around_steps;
        for (const double elevation : {-0.6, 0.0, 0.6}) {
          const Eigen::Vector3d dir(std::cos(a) * std::cos(elevation),
                                    std::sin(a) * std::cos(elevation), std::sin(elevation));
          add(Eigen::Vector3d::Zero(), -dir, dir.unitOrthogonal(), r, ApproachKind::sphere);
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace wsm::grasp
