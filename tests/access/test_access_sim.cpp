// SPDX-License-Identifier: BSD-3-Clause
// Accessibility on a modelled workspace against the simulator's ground truth: the clutter seen
// by simulated RGB-D views as an obstacle octree (unknown space an obstacle), the known objects
// and the planes as in the truth. What is not seen may hold obstacles, so the modelled answer
// must be conservative: every direction accessible in the model is accessible in the truth,
// and every grasp the model offers exists in the truth and goes at least as deep; with planned
// grasps, every one the model lets through passes in the truth.
#include <gtest/gtest.h>

#include "support/octree_eval.h"
#include "support/test_support.h"
#include "wsm/access/accessibility.h"
#include "wsm/core/format.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene_writer.h"

namespace wsm::access {
namespace {

struct Models {
  scene::WorkspaceModel truth, modelled;
  std::size_t target = 0;
};

Models models_of(std::uint64_t seed, const test::ScratchDir& dir) {
  const sim::Scene s = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 4});
  sim::write_sim_output(dir.path() / std::to_string(seed), s, {}, {});
  Models m;
  m.truth = scene::load_sim_ground_truth(dir.path() / std::to_string(seed));
  // The modelled workspace: the same planes and known objects, the clutter only as it was seen.
  m.modelled.planes = m.truth.planes;
  for (const scene::ModelObject& o : m.truth.objects) {
    if (o.known) m.modelled.objects.push_back(o);
  }
  for (std::size_t i = 0; i < m.modelled.objects.size(); ++i) {
    if (m.modelled.objects[i].target) m.target = i;
  }
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s);
  const octree::LocalitySphere sphere{s.target().T_world_object.translation(), 0.4};
  octree::OctreeBuilder builder({}, sphere);
  // Eight views all around the target from 1.2 m, 34° down: far enough that the column above
  // the target is inside their field of view up to the sphere (from 0.9 m it is not, and the
  // space never seen is unknown, an obstacle).
  for (const auto& v : test::simulate_octree_views(sr, s, 8, 1.2, 5.5, seed)) builder.add_view(v.view);
  m.modelled.obstacles = builder.build();
  m.modelled.locality = sphere;
  m.truth.locality = sphere;
  return m;
}

TEST(AccessSim, ModelledAnswerIsConservative) {
  const test::ScratchDir dir;
  render::Renderer renderer;
  int accessible_modelled = 0, grasps_modelled = 0, accessible_truth = 0;
  for (const std::uint64_t seed : {2u, 4u, 5u}) {
    const Models m = models_of(seed, dir);
    std::size_t truth_target = 0;
    for (std::size_t i = 0; i < m.truth.objects.size(); ++i) {
      if (m.truth.objects[i].target) truth_target = i;
    }
    AccessParams p;
    const AccessResult truth = analyze_access(renderer, m.truth, truth_target, p);
    const AccessResult modelled = analyze_access(renderer, m.modelled, m.target, p);
    ASSERT_EQ(truth.directions.size(), modelled.directions.size());
    EXPECT_GT(modelled.obstacle_cells, 100u) << "seed " << seed;
    for (std::size_t i = 0; i < truth.directions.size(); ++i) {
      accessible_truth += truth.directions[i].accessible;
      if (!modelled.directions[i].accessible) continue;
      ++accessible_modelled;
      EXPECT_TRUE(truth.directions[i].accessible) << "seed " << seed << " direction " << i;
    }
    const double pixel = p.pixel_m;
    for (const GraspCandidate& g : modelled.grasps) {
      ++grasps_modelled;
      const Eigen::Vector3d d = modelled.directions[static_cast<std::size_t>(g.direction)].direction_world;
      const GraspCandidate* same = nullptr;
      for (const GraspCandidate& t : truth.grasps) {
        if (t.direction != g.direction) continue;
        const Eigen::Vector3d off = t.T_world_grasp.translation() - g.T_world_grasp.translation();
        if ((off - off.dot(d) * d).norm() < 1e-6 && t.T_world_grasp.linear().isApprox(g.T_world_grasp.linear())) {
          same = &t;
        }
      }
      ASSERT_NE(same, nullptr) << "seed " << seed << ": a modelled grasp the truth does not allow";
      EXPECT_GE(same->overlap_m, g.overlap_m - pixel) << "seed " << seed;
    }
  }
  // Not vacuous: the modelled workspace still finds ways in.
  EXPECT_GT(accessible_modelled, 0);
  EXPECT_GT(grasps_modelled, 0);
  EXPECT_GE(accessible_truth, accessible_modelled);
  std::printf("directions accessible: %d modelled, %d true; %d modelled grasps\n", accessible_modelled,
              accessible_truth, grasps_modelled);
}

// The same workspaces with the target's planned grasps, planned on its model as `wsm db build`
// plans them (seed 002 §IV-C): the grasps a modelled workspace lets through, the truth lets
// through too (what is not seen only blocks more), and the analysis tests the planned grasps
// instead of sampling. The counts are printed beside the sampled grasps of the same models.
TEST(AccessSim, PlannedGraspsModelledAnswerIsConservative) {
  const test::ScratchDir dir;
  render::Renderer renderer;
  int accepted_modelled = 0, accepted_truth = 0;
  for (const std::uint64_t seed : {2u, 4u, 5u}) {
    Models m = models_of(seed, dir);
    std::size_t truth_target = 0;
    for (std::size_t i = 0; i < m.truth.objects.size(); ++i) {
      if (m.truth.objects[i].target) truth_target = i;
    }
    recognize::GraspPlanParams gp;
    gp.hand.max_opening_m = recognize::BuildParams{}.gripper_max_opening_m;
    const std::vector<recognize::Grasp> grasps = recognize::plan_object_grasps(m.truth.objects[truth_target].mesh, gp);
    m.truth.objects[truth_target].grasps = grasps;
    m.modelled.objects[m.target].grasps = grasps;
    AccessParams p;
    p.sampled_fallback = false;  // the planned grasps themselves, also when none survives
    const AccessResult truth = analyze_access(renderer, m.truth, truth_target, p);
    const AccessResult modelled = analyze_access(renderer, m.modelled, m.target, p);
    AccessParams sampled;
    sampled.planned_grasps = false;
    const AccessResult sampled_modelled = analyze_access(renderer, m.modelled, m.target, sampled);
    const AccessResult sampled_truth = analyze_access(renderer, m.truth, truth_target, sampled);
    if (grasps.empty()) {
      // Wider than the jaws across every side: nothing planned, so sampled as before.
      EXPECT_EQ(modelled.grasp_source, GraspSource::sampled) << "seed " << seed;
      std::printf("seed %d %s: no planned grasps\n", static_cast<int>(seed), m.truth.objects[truth_target].name.c_str());
      continue;
    }
    EXPECT_EQ(truth.grasp_source, GraspSource::planned);
    EXPECT_EQ(modelled.grasp_source, GraspSource::planned);
    ASSERT_EQ(truth.planned.size(), grasps.size());
    ASSERT_EQ(modelled.planned.size(), grasps.size());
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      if (modelled.planned[i].status != PlannedGraspStatus::accepted) continue;
      EXPECT_EQ(truth.planned[i].status, PlannedGraspStatus::accepted)
          << "seed " << seed << ": planned grasp " << i << " passes in the model, " << to_string(truth.planned[i].status)
          << " in the truth";
    }
    for (const GraspCandidate& c : modelled.grasps) {
      EXPECT_TRUE(c.planned);
    }
    accepted_modelled += modelled.planned_count(PlannedGraspStatus::accepted);
    accepted_truth += truth.planned_count(PlannedGraspStatus::accepted);
    auto line = [](const AccessResult& r) {
      return core::format_message("", r.planned_count(PlannedGraspStatus::accepted), " accepted, ",
                                  r.planned_count(PlannedGraspStatus::not_accessible), " not accessible, ",
                                  r.planned_count(PlannedGraspStatus::collides), " colliding, ",
                                  r.planned_count(PlannedGraspStatus::palm_meets_target), " palm, ",
                                  r.planned_count(PlannedGraspStatus::too_wide) + r.planned_count(PlannedGraspStatus::off_target),
                                  " other; ", r.directions.size(), " views, ", r.timing.total_ms, " ms");
    };
    std::printf("seed %d %s: %zu planned; truth %s; modelled %s\n", static_cast<int>(seed),
                m.truth.objects[truth_target].name.c_str(), grasps.size(), line(truth).c_str(), line(modelled).c_str());
    std::printf("  sampled instead: truth %zu grasps (%zu directions, %.1f ms), modelled %zu grasps (%.1f ms)\n",
                sampled_truth.grasps.size(), sampled_truth.directions.size(), sampled_truth.timing.total_ms,
                sampled_modelled.grasps.size(), sampled_modelled.timing.total_ms);
  }
  // Not vacuous: the truth lets planned grasps through.
  EXPECT_GT(accepted_truth, 0);
  EXPECT_GE(accepted_truth, accepted_modelled);
}

}  // namespace
}  // namespace wsm::access
