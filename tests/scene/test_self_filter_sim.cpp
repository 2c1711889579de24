// SPDX-License-Identifier: BSD-3-Clause
// The self filter against the simulator's ground truth: known objects masked at their true
// poses in cluttered scenes with RGB-D noise, robot links rendered into the view, detections
// where there is nothing (the free-space check), and poses with a recognizer's error.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/scene/self_filter.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::scene {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

bool removed(std::uint8_t label) {
  const auto l = static_cast<PixelLabel>(label);
  return l != PixelLabel::kept && l != PixelLabel::invalid;
}

// Valid-depth pixels of the masked bodies (by the ground-truth labels) and of everything else,
// and how many of each the filter removed.
struct Tally {
  std::size_t body_valid = 0, body_removed = 0, other_valid = 0, other_removed = 0;
  double time_ms = 0;
  int filters = 0;
  void add(const core::ImageF32& depth, const core::Image<std::uint32_t>& truth,
           const SelfFilterResult& r, const std::vector<std::uint32_t>& body_labels) {
    for (std::size_t p = 0; p < depth.data.size(); ++p) {
      if (!std::isfinite(depth.data[p])) continue;
      const bool body =
          std::find(body_labels.begin(), body_labels.end(), truth.data[p]) != body_labels.end();
      (body ? body_valid : other_valid) += 1;
      if (removed(r.labels.data[p])) (body ? body_removed : other_removed) += 1;
    }
    time_ms += r.timing.total_ms;
    ++filters;
  }
  [[nodiscard]] double body_share() const {
    return static_cast<double>(body_removed) / static_cast<double>(body_valid);
  }
  [[nodiscard]] double other_share() const {
    return static_cast<double>(other_removed) / static_cast<double>(other_valid);
  }
};

// The known objects of a scene as mask bodies, with the meshes the scene renderer uploaded
// (found by their labels), at `T_world_object` of each (the truth unless perturbed).
std::vector<MaskBody> known_bodies(const sim::Scene& scene, const sim::SceneRenderer& sr,
                                   std::vector<std::uint32_t>* labels = nullptr) {
  std::vector<MaskBody> bodies;
  for (const sim::SceneObject& o : scene.objects) {
    if (!o.known) continue;
    for (const render::Instance& inst : sr.instances()) {
      if (inst.label == o.label()) {
        bodies.push_back({MaskBody::Kind::object, static_cast<std::uint32_t>(o.id),
                          o.T_world_object, inst.mesh});
      }
    }
    if (labels != nullptr) labels->push_back(o.label());
  }
  return bodies;
}

// `count` views of the target from `distance_m`, `elevation_rad` above the horizontal, spread
// over 1.6 rad on the side away from the wall.
std::vector<core::Pose> views_of(const sim::Scene& scene, int count, double distance_m,
                                 double elevation_rad = 0.6) {
  return sim::views_around(scene.target().T_world_object.translation(), count, distance_m,
                           elevation_rad, 1.6, {0, -2, 0});
}

// Views from 34°, 57° and 77° above the table: the free-space check must work from above too.
std::vector<core::Pose> views_from_three_elevations(const sim::Scene& scene, int count,
                                                    double distance_m) {
  std::vector<core::Pose> views;
  for (const double elevation : {0.6, 1.0, 1.35}) {
    for (const core::Pose& T : views_of(scene, count, distance_m, elevation)) views.push_back(T);
  }
  return views;
}

TEST(SelfFilterSim, KnownObjectsAtTheirTruePosesAreRemovedInClutter) {
  render::Renderer renderer;
  SelfFilter filter(renderer);
  Tally tally;
  std::size_t shadow = 0, object = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    const sim::Scene scene =
        sim::generate_scene({.seed = seed, .known_objects = 4, .clutter_objects = 3});
    sim::SceneRenderer sr(renderer, scene);
    std::vector<std::uint32_t> labels;
    const std::vector<MaskBody> bodies = known_bodies(scene, sr, &labels);
    ASSERT_EQ(bodies.size(), 4u);
    sim::Random rng(seed);
    for (const double distance : {0.9, 1.4}) {
      for (const core::Pose& T_world_camera : views_of(scene, 3, distance)) {
        const sim::SensorFrame f =
            sim::simulate_view(sr, kCam, T_world_camera, {}, rng);  // RGB-D noise on
        const SelfFilterResult r = filter.filter(f.depth, kCam, T_world_camera, bodies);
        tally.add(f.depth, f.labels, r, labels);
        shadow += r.counts.shadow;
        object += r.counts.object;
        for (const BodyCheck& c : r.bodies) {
          EXPECT_TRUE(c.consistent)
              << "seed " << seed << " object " << c.id << ": " << c.see_through_px << " of "
              << c.explained_px + c.see_through_px << " see-through";
        }
      }
    }
  }
  std::printf(
      "known objects (18 RGB-D views): %.3f %% of %zu valid pixels removed (%zu object, %zu "
      "shadow); "
      "others: %.3f %% of %zu removed; filter %.1f ms per 640x480 view with 4 bodies\n",
      100 * tally.body_share(), tally.body_valid, object, shadow, 100 * tally.other_share(),
      tally.other_valid, tally.time_ms / tally.filters);
  EXPECT_GT(tally.body_valid, 100000u);
  EXPECT_GE(tally.body_share(), 0.99);
  EXPECT_LE(tally.other_share(), 0.01);
}

TEST(SelfFilterSim, RobotLinksRenderedIntoTheViewAreRemoved) {
  render::Renderer renderer;
  SelfFilter filter(renderer);
  const sim::Scene scene =
      sim::generate_scene({.seed = 4, .known_objects = 3, .clutter_objects = 3});
  sim::SceneRenderer sr(renderer, scene);
  std::vector<std::uint32_t> object_labels;
  std::vector<MaskBody> bodies = known_bodies(scene, sr, &object_labels);
  // A forearm (7 x 7 x 35 cm box) reaching in from the lower right and a gripper (a cylinder,
  // r 4 cm, 12 cm long) at its end, 45-60 cm in front of the camera.
  const render::MeshId forearm = renderer.add_mesh(core::make_box({0.07, 0.07, 0.35}));
  const render::MeshId gripper = renderer.add_mesh(core::make_cylinder(0.04, 0.12));
  constexpr std::uint32_t kForearmLabel = 60, kGripperLabel = 61;
  Tally robot;
  sim::Random rng(4);
  for (const core::Pose& T_world_camera : views_of(scene, 3, 1.1)) {
    core::Pose T_camera_forearm = core::Pose::Identity();
    T_camera_forearm.linear() = (Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitY()))
                                    .toRotationMatrix();
    T_camera_forearm.translation() = Eigen::Vector3d(0.16, 0.12, 0.6);
    core::Pose T_forearm_gripper = core::Pose::Identity();
    T_forearm_gripper.translation() = Eigen::Vector3d(0, 0, 0.175);
    const core::Pose T_world_forearm = T_world_camera * T_camera_forearm;
    const core::Pose T_world_gripper = T_world_forearm * T_forearm_gripper;
    std::vector<render::Instance> instances = sr.instances();
    instances.push_back({forearm, T_world_forearm, kForearmLabel});
    instances.push_back({gripper, T_world_gripper, kGripperLabel});
    const render::RenderResult truth =
        renderer.render(render::View{kCam, T_world_camera}, instances, {.shading = true});
    const core::ImageF32 depth = sim::apply_rgbd_noise(truth.depth, kCam, {}, rng);
    std::vector<MaskBody> all = bodies;
    all.push_back({MaskBody::Kind::robot, 0, T_world_forearm, forearm});
    all.push_back({MaskBody::Kind::robot, 1, T_world_gripper, gripper});
    const SelfFilterResult r = filter.filter(depth, kCam, T_world_camera, all);
    // Robot pixels against everything that is neither robot nor a known object, and the known
    // objects (partly hidden by the arm) against everything that is neither.
    std::vector<std::uint32_t> robot_and_objects = object_labels;
    robot_and_objects.push_back(kForearmLabel);
    robot_and_objects.push_back(kGripperLabel);
    Tally view_robot;
    view_robot.add(depth, truth.labels, r, {kForearmLabel, kGripperLabel});
    Tally view_all;
    view_all.add(depth, truth.labels, r, robot_and_objects);
    robot.body_valid += view_robot.body_valid;
    robot.body_removed += view_robot.body_removed;
    robot.other_valid += view_all.other_valid;
    robot.other_removed += view_all.other_removed;
    robot.time_ms += r.timing.total_ms;
    ++robot.filters;
    EXPECT_GT(r.counts.robot, 5000u);
    for (const BodyCheck& c : r.bodies)
      EXPECT_TRUE(c.consistent) << static_cast<int>(c.kind) << " " << c.id;
  }
  std::printf(
      "robot links (3 views): %.3f %% of %zu valid pixels removed; others (neither robot nor known "
      "object): "
      "%.3f %% of %zu removed; filter %.1f ms per view with %zu bodies\n",
      100 * robot.body_share(), robot.body_valid, 100 * robot.other_share(), robot.other_valid,
      robot.time_ms / robot.filters, bodies.size() + 2);
  EXPECT_GT(robot.body_valid, 15000u);
  EXPECT_GE(robot.body_share(), 0.99);
  EXPECT_LE(robot.other_share(), 0.01);
}

// A known object's copy moved `offset_m` sideways on the table, where no object stands: its
// footprint circle stays on the table top and at least 3 cm from every other footprint.
bool free_spot(const sim::Scene& scene, int index, const Eigen::Vector3d& offset_m) {
  const sim::SceneObject& o = scene.objects[index];
  const double r = scene.models[index].footprint_radius_m;
  const Eigen::Vector3d c = o.T_world_object.translation() + offset_m;
  if (std::abs(c.x()) > scene.table_size_m.x() / 2 - r - 0.02 ||
      std::abs(c.y()) > scene.table_size_m.y() / 2 - r - 0.02) {
    return false;
  }
  for (std::size_t j = 0; j < scene.objects.size(); ++j) {
    const Eigen::Vector3d d = scene.objects[j].T_world_object.translation() - c;
    if (std::hypot(d.x(), d.y()) < r + scene.models[j].footprint_radius_m + 0.03) return false;
  }
  return true;
}

TEST(SelfFilterSim, ADetectionWhereThereIsNothingIsInconsistent) {
  render::Renderer renderer;
  SelfFilter filter(renderer);
  int fakes_checked = 0;
  double least_fake_share = 1, least_fake_see_through = 1, worst_true_share = 0;
  for (const std::uint64_t seed : {1, 2, 3, 5}) {
    const sim::Scene scene =
        sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 2});
    sim::SceneRenderer sr(renderer, scene);
    const std::vector<MaskBody> bodies = known_bodies(scene, sr);
    sim::Random rng(seed);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const int index = static_cast<int>(bodies[b].id);
      for (const Eigen::Vector3d& offset :
           {Eigen::Vector3d(0.15, 0, 0), Eigen::Vector3d(-0.15, 0, 0), Eigen::Vector3d(0, 0.15, 0),
            Eigen::Vector3d(0, -0.15, 0)}) {
        if (!free_spot(scene, index, offset)) continue;
        std::vector<MaskBody> with_fake = bodies;
        MaskBody fake = bodies[b];
        fake.id = 1000;
        fake.T_world_body.translation() += offset;
        with_fake.push_back(fake);
        for (const core::Pose& T_world_camera : views_from_three_elevations(scene, 1, 1.0)) {
          const sim::SensorFrame f = sim::simulate_view(sr, kCam, T_world_camera, {}, rng);
          const SelfFilterResult r = filter.filter(f.depth, kCam, T_world_camera, with_fake);
          const BodyCheck& c = r.bodies.back();
          if (c.rendered_px < 500) continue;  // out of view or hidden
          ++fakes_checked;
          least_fake_share = std::min(least_fake_share, c.free_inside_share);
          least_fake_see_through = std::min(
              least_fake_see_through, static_cast<double>(c.see_through_px) /
                                          static_cast<double>(c.explained_px + c.see_through_px));
          EXPECT_FALSE(c.consistent) << "seed " << seed << " object " << index;
          for (std::size_t k = 0; k + 1 < r.bodies.size(); ++k) {
            EXPECT_TRUE(r.bodies[k].consistent)
                << "seed " << seed << " true object " << r.bodies[k].id << ": "
                << r.bodies[k].free_inside_share;
            worst_true_share = std::max(worst_true_share, r.bodies[k].free_inside_share);
          }
        }
        break;  // one fake per object
      }
    }
  }
  std::printf(
      "free-space check: %d fake detections (15 cm onto free table space, 34-77 deg elevation) all "
      "inconsistent, least free-inside share %.2f (see-through beyond the far surface alone: "
      "%.2f); true "
      "detections at most %.3f\n",
      fakes_checked, least_fake_share, least_fake_see_through, worst_true_share);
  EXPECT_GE(fakes_checked, 8);
}

TEST(SelfFilterSim, PosesWithARecognizersErrorStayConsistent) {
  // Recognized poses are off by a few millimetres and degrees (seed 002 Table I: 2-5 mm); with
  // 5 mm and 2° the silhouettes' borders and grazing faces are seen "inside" the model, far
  // below the check's share.
  render::Renderer renderer;
  SelfFilter filter(renderer);
  Tally tally;
  double worst_share = 0;
  sim::Random rng(11);
  for (const std::uint64_t seed : {1, 2, 3}) {
    const sim::Scene scene =
        sim::generate_scene({.seed = seed, .known_objects = 4, .clutter_objects = 3});
    sim::SceneRenderer sr(renderer, scene);
    std::vector<std::uint32_t> labels;
    std::vector<MaskBody> bodies = known_bodies(scene, sr, &labels);
    for (MaskBody& b : bodies) {
      const Eigen::Vector3d t =
          Eigen::Vector3d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1)).normalized();
      const Eigen::Vector3d axis =
          Eigen::Vector3d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1)).normalized();
      core::Pose error = core::Pose::Identity();
      error.linear() = Eigen::AngleAxisd(2.0 * std::numbers::pi / 180, axis).toRotationMatrix();
      error.translation() = 0.005 * t;
      b.T_world_body = b.T_world_body * error;
    }
    for (const core::Pose& T_world_camera : views_from_three_elevations(scene, 2, 1.0)) {
      const sim::SensorFrame f = sim::simulate_view(sr, kCam, T_world_camera, {}, rng);
      const SelfFilterResult r = filter.filter(f.depth, kCam, T_world_camera, bodies);
      tally.add(f.depth, f.labels, r, labels);
      for (const BodyCheck& c : r.bodies) {
        worst_share = std::max(worst_share, c.free_inside_share);
        EXPECT_TRUE(c.consistent) << "seed " << seed << " object " << c.id << ": "
                                  << c.free_inside_share;
      }
    }
  }
  std::printf(
      "poses off by 5 mm and 2 deg (18 views, 34-77 deg elevation): %.3f %% of the objects' pixels "
      "removed, others %.3f %%; worst free-inside share %.3f\n",
      100 * tally.body_share(), 100 * tally.other_share(), worst_share);
  EXPECT_GE(tally.body_share(), 0.95);
}

}  // namespace
}  // namespace wsm::scene
