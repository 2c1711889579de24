// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/parallel_jaw.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wsm::grasp {

namespace {

// A grasp frame from its approach (z) and closing (y) directions, at `origin`.
core::Pose grasp_frame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing, const Eigen::Vector3d& origin) {
  core::Pose T = core::Pose::Identity();
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d y = (closing - z * z.dot(closing)).normalized();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

struct Builder {
  const Primitive& primitive;
  const ParallelJawHand& hand;
  const GraspGenParams& params;
  std::vector<GraspCandidate> out;

  // Jaws closing along `closing` onto surfaces `half_width` either side of `centre`, approaching
  // along `approach`; the contact normals point back toward the centre line.
  void add(const Eigen::Vector3d& centre, const Eigen::Vector3d& approach, const Eigen::Vector3d& closing,
           double half_width, const char* preshape) {
    if (!(half_width > 0) || 2 * half_width + params.clearance_m > hand.max_opening_m) return;
    GraspCandidate g;
    g.T_primitive_grasp = grasp_frame(approach, closing, centre);
    const Eigen::Vector3d y = g.T_primitive_grasp.linear().col(1);
    g.opening_m = 2 * half_width;
    g.preshape = preshape;
    g.contacts = {{centre - half_width * y, y}, {centre + half_width * y, -y}};
    WrenchSpaceParams wp;
    wp.model = ContactModel::soft_finger;
    wp.friction = hand.friction;
    wp.torsion_per_force_m = hand.torsion_per_force_m;
    wp.cone_edges = params.cone_edges;
    wp.center = Eigen::Vector3d::Zero();  // the primitive's centre (its frame's origin)
    wp.torque_scale_m = 0.5 * primitive.size.norm();
    g.quality = grasp_quality(g.contacts, wp);
    out.push_back(std::move(g));
  }
};

std::vector<double> offsets(double half_extent, int steps, double margin) {
  // Evenly over [−half + margin, half − margin]; the middle alone when that is empty.
  const double reach = half_extent - margin;
  if (steps <= 1 || reach <= 0) return {0.0};
  std::vector<double> v;
  for (int k = 0; k < steps; ++k) v.push_back(-reach + 2 * reach * k / (steps - 1));
  return v;
}

}  // namespace

std::vector<GraspCandidate> parallel_jaw_grasps(const Primitive& primitive, const ParallelJawHand& hand,
                                                const GraspGenParams& params) {
  if (!(hand.max_opening_m > 0) || !(hand.finger_length_m > 0) || !(hand.pad_depth_m > 0) ||
      hand.pad_depth_m > hand.finger_length_m || !(hand.friction >= 0) || !(hand.torsion_per_force_m >= 0) ||
      !std::isfinite(hand.max_opening_m + hand.finger_length_m + hand.friction + hand.torsion_per_force_m)) {
    throw std::invalid_argument(
        "[wsm::grasp::parallel_jaw_grasps] the hand needs max_opening_m, finger_length_m, pad_depth_m > 0 "
        "(pad_depth_m <= finger_length_m), friction and torsion_per_force_m >= 0, all finite");
  }
  if (params.around_steps < 1 || params.offset_steps < 1 || params.cone_edges < 3 || !(params.clearance_m >= 0)) {
    throw std::invalid_argument(
        "[wsm::grasp::parallel_jaw_grasps] around_steps and offset_steps must be >= 1, cone_edges >= 3, clearance_m >= 0");
  }
  if (!primitive.size.allFinite() || (primitive.size.array() < 0).any() || !primitive.T_frame_primitive.matrix().allFinite()) {
    throw std::invalid_argument("[wsm::grasp::parallel_jaw_grasps] the primitive's size and pose must be finite, size >= 0");
  }
  Builder b{primitive, hand, params, {}};
  const Eigen::Vector3d half = primitive.size / 2;
  // The pads' middle sits this far inside the surface the palm approaches.
  const double grip_depth = hand.pad_depth_m / 2;
  switch (primitive.type) {
    case PrimitiveType::box:
      for (int close = 0; close < 3; ++close) {
        for (int appr = 0; appr < 3; ++appr) {
          if (appr == close) continue;
          const int free = 3 - close - appr;
          // The pads reach grip_depth past the face the palm comes from (at most half the box).
          const double depth = std::min(grip_depth, half[appr]);
          for (const double sign : {1.0, -1.0}) {
            const Eigen::Vector3d approach = -sign * Eigen::Vector3d::Unit(appr);
            for (const double o : offsets(half[free], params.offset_steps, hand.pad_depth_m / 2)) {
              Eigen::Vector3d centre = Eigen::Vector3d::Zero();
              centre[appr] = sign * (half[appr] - depth);
              centre[free] = o;
              b.add(centre, approach, Eigen::Vector3d::Unit(close), half[close], "pinch-box-face");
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
        // From the side: the pads across the diameter, at heights along the axis.
        for (const double h : offsets(half.z(), params.offset_steps, hand.pad_depth_m / 2)) {
          b.add(Eigen::Vector3d(0, 0, h), -radial, closing, r, "pinch-cylinder-side");
        }
        // Down the axis from either cap, the pads across the diameter just below the rim.
        if (k < (params.around_steps + 1) / 2) {  // a half turn covers every closing direction
          for (const double sign : {1.0, -1.0}) {
            const double depth = std::min(grip_depth, half.z());
            b.add(Eigen::Vector3d(0, 0, sign * (half.z() - depth)), -sign * Eigen::Vector3d::UnitZ(), radial, r,
                  "pinch-cylinder-top");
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
          const Eigen::Vector3d dir(std::cos(a) * std::cos(elevation), std::sin(a) * std::cos(elevation),
                                    std::sin(elevation));
          const Eigen::Vector3d closing = dir.unitOrthogonal();
          b.add(Eigen::Vector3d::Zero(), -dir, closing, r, "pinch-sphere");
        }
      }
      break;
    }
  }
  std::stable_sort(b.out.begin(), b.out.end(),
                   [](const GraspCandidate& a, const GraspCandidate& c) { return a.quality.epsilon > c.quality.epsilon; });
  return b.out;
}

}  // namespace wsm::grasp
