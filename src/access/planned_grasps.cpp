// SPDX-License-Identifier: BSD-3-Clause
#include "access/planned_grasps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wsm/core/format.h"

namespace wsm::access::detail {

namespace {

// The views of grasps whose approach lines agree: one render serves them all.
struct Group {
  Eigen::Vector3d d;    // from the target toward the gripper
  Eigen::Matrix3d R_wc; // the first grasp's own axes: its x and y are the image's
  std::vector<std::size_t> members;
};

}  // namespace

void check_planned_grasps(const std::vector<recognize::Grasp>& grasps, const std::vector<int>& indices,
                          const std::string& object, const char* where) {
  for (const int i : indices) {
    const recognize::Grasp& g = grasps[static_cast<std::size_t>(i)];
    if (!core::is_rigid(g.T_object_gripper, 1e-6)) {
      throw std::invalid_argument(core::format_message(where, "planned grasp ", i, " of '", object,
                                                       "': T_object_gripper is not a finite rigid transform"));
    }
    if (!(std::isfinite(g.width_m) && g.width_m >= 0) || !(g.quality >= 0 && g.quality <= 1)) {
      throw std::invalid_argument(core::format_message(where, "planned grasp ", i, " of '", object, "': width_m=",
                                                       g.width_m, " must be finite and >= 0, quality=", g.quality,
                                                       " in [0, 1]"));
    }
  }
}

void test_planned_grasps(AccessViews& views, const std::vector<recognize::Grasp>& grasps,
                         const std::vector<int>& indices, const AccessParams& params, AccessResult& result,
                         const grasp::Primitive* open_around) {
  const GripperParams& g = params.gripper;
  const Eigen::Matrix3d R_wo = views.T_world_object().linear();
  std::vector<core::Pose> T_wg(indices.size());
  std::vector<Group> groups;
  const double cos_tol = std::cos(params.planned_direction_tolerance_rad);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    T_wg[k] = views.T_world_object() * grasps[static_cast<std::size_t>(indices[k])].T_object_gripper;
    // The approach is +z of the gripper frame, into the object; the line out is −z.
    const Eigen::Vector3d d = -T_wg[k].linear().col(2).normalized();
    Group* into = nullptr;
    for (Group& gr : groups) {
      if (gr.d.dot(d) >= cos_tol) {
        into = &gr;
        break;
      }
    }
    if (!into) into = &groups.emplace_back(Group{d, T_wg[k].linear(), {}});
    into->members.push_back(k);
  }

  const double L = g.finger_length_m;
  for (const Group& gr : groups) {
    const auto t_dir = std::chrono::steady_clock::now();
    DirectionResult dr;
    dr.direction_world = gr.d;
    dr.direction_object = R_wo.transpose() * gr.d;
    dr.quality = 1;
    dr.planned = true;
    views.render(gr.R_wc, dr);
    const int di = static_cast<int>(result.directions.size());
    const DirectionView& dv = views.view();
    const int N = dv.size;
    const core::Pose T_cw = views.T_world_camera().inverse();
    const core::ImageF32 &env_near = views.env_near(), &tgt_near = views.target_near();
    for (const std::size_t k : gr.members) {
      const int index = indices[k];
      const recognize::Grasp& pg = grasps[static_cast<std::size_t>(index)];
      PlannedGraspResult rec;
      rec.index = index;
      rec.direction = di;
      if (pg.width_m > g.max_opening_m) {
        rec.status = PlannedGraspStatus::too_wide;
        result.planned.push_back(rec);
        continue;
      }
      // A grasp of another object, or of another pose of this one: its fingertips, which the
      // view's edges are sized to hold with the hand around them, do not reach the target.
      const Eigen::Vector3d tip_object = grasps[static_cast<std::size_t>(index)].T_object_gripper.translation();
      const core::Bounds3& b = views.target_bounds();
      const Eigen::Vector3d grow = Eigen::Vector3d::Constant(params.clearance_m);
      if ((tip_object.array() < (b.min - grow).array()).any() || (tip_object.array() > (b.max + grow).array()).any()) {
        rec.status = PlannedGraspStatus::off_target;
        result.planned.push_back(rec);
        continue;
      }
      if (!dr.accessible && !params.database_grasps) {
        // Seed 000 §4.1: the target cannot be pulled out along this line.
        rec.status = PlannedGraspStatus::not_accessible;
        result.planned.push_back(rec);
        continue;
      }
      const double clear_width =
          open_around ? std::max(pg.width_m, grasp::extent_along(*open_around, pg.T_object_gripper.linear().col(1)))
                      : pg.width_m;
      const double opening = std::min(clear_width + 2 * params.clearance_m, g.max_opening_m);
      // The grasp's roll about the view, and its origin on the nearest pixel corner.
      const Eigen::Matrix3d R_cg = gr.R_wc.transpose() * T_wg[k].linear();
      const double roll = std::atan2(R_cg(1, 0), R_cg(0, 0));
      const Footprint& fp = views.footprint(roll, opening);
      const Eigen::Vector3d pc = T_cw * T_wg[k].translation();
      const int su = static_cast<int>(std::lround(pc.x() / dv.pixel + 0.5 * N));
      const int sv = static_cast<int>(std::lround(pc.y() / dv.pixel + 0.5 * N));
      const double tip = pc.z();
      std::uint64_t env_blocked = 0, palm_blocked = 0;
      double front = std::numeric_limits<double>::infinity();
      for (const Footprint::Px& p : fp.px) {
        const int u = su + p.du, v = sv + p.dv;
        if (u < 0 || v < 0 || u >= N || v >= N) continue;  // outside the view: nothing there
        const float tn = finite_or_inf(tgt_near.at(u, v));
        front = std::min(front, static_cast<double>(tn));
        if (params.database_grasps) continue;
        // The gripper's deepest surface in this pixel stays a clearance short of the
        // environment all the way in (it only moves along the view).
        if (finite_or_inf(env_near.at(u, v)) - p.lead - params.clearance_m < tip) ++env_blocked;
        // The target is not in the fingers' way (their contacts were planned on its model),
        // but the palm and what trails it must not pass its face: pixels whose deepest surface
        // is more than half a finger behind the tips are not fingers. No clearance here, unlike
        // the sampled grasps, which choose their own depth: the planned depth is given, and a
        // grasp at a can's widest line leaves the palm 3.4 mm off its side (37.6 mm radius, pad
        // middles on the axis line, 50 mm fingers).
        if (p.lead < -0.5 * L && tip + p.lead > tn) ++palm_blocked;
      }
      if (env_blocked > 0 || palm_blocked > 0) {
        rec.status = env_blocked > 0 ? PlannedGraspStatus::collides : PlannedGraspStatus::palm_meets_target;
        rec.blocked_px = env_blocked > 0 ? env_blocked : palm_blocked;
        result.planned.push_back(rec);
        continue;
      }
      GraspCandidate c;
      c.direction = di;
      c.planned = true;
      c.planned_index = index;
      c.go = pg.quality;
      c.ad = views.direction_quality(gr.d, dr.quality);
      c.score = params.k_o * c.go + params.k_d * c.ad;
      c.overlap_m = std::isfinite(front) ? std::max(0.0, tip - front) : 0.0;
      c.opening_m = opening;
      c.gripper_px = c.gripper_visible_px = fp.px.size();
      c.T_world_grasp = T_wg[k];
      views.set_line_ends(c, gr.d);
      c.epsilon = pg.epsilon;
      c.force_closure = pg.force_closure;
      c.preshape = pg.preshape;
      result.grasps.push_back(std::move(c));
      result.planned.push_back(rec);
      ++dr.grasps;
    }
    dr.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_dir).count();
    result.directions.push_back(dr);
  }
}

}  // namespace wsm::access::detail
