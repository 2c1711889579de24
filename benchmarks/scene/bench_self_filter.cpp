// SPDX-License-Identifier: BSD-3-Clause
// The self filter on a simulated 640 x 480 RGB-D view of a cluttered table: the whole filter
// with the known objects as bodies (and with two robot links added), and the bodies' depth span
// alone, against rendering the whole scene as the simulator does.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "wsm/core/mesh_primitives.h"
#include "wsm/scene/self_filter.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct View {
  core::PinholeCamera camera{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
  std::unique_ptr<render::Renderer> renderer = std::make_unique<render::Renderer>();
  sim::Scene scene = sim::generate_scene({.seed = 1, .known_objects = 4, .clutter_objects = 3});
  sim::SceneRenderer scene_renderer{*renderer, scene};
  core::Pose T_world_camera = sim::views_around(scene.target().T_world_object.translation(), 1, 1.0,
                                                0.6, 1.6, {0, -2, 0})[0];
  std::vector<scene::MaskBody> bodies;
  core::ImageF32 depth;

  explicit View(bool robot) {
    for (const sim::SceneObject& o : scene.objects) {
      if (!o.known) continue;
      for (const render::Instance& inst : scene_renderer.instances()) {
        if (inst.label == o.label()) {
          bodies.push_back({scene::MaskBody::Kind::object, static_cast<std::uint32_t>(o.id),
                            o.T_world_object, inst.mesh});
        }
      }
    }
    if (robot) {  // a forearm and a gripper in front of the camera
      core::Pose T_camera_link = core::Pose::Identity();
      T_camera_link.translation() = Eigen::Vector3d(0.16, 0.12, 0.6);
      bodies.push_back({scene::MaskBody::Kind::robot, 0, T_world_camera * T_camera_link,
                        renderer->add_mesh(core::make_box({0.07, 0.07, 0.35}))});
      T_camera_link.translation().z() += 0.175;
      bodies.push_back({scene::MaskBody::Kind::robot, 1, T_world_camera * T_camera_link,
                        renderer->add_mesh(core::make_cylinder(0.04, 0.12))});
    }
    sim::Random rng(1);
    depth = sim::simulate_view(scene_renderer, camera, T_world_camera, {}, rng).depth;
  }
};

void BM_self_filter_640x480(benchmark::State& state) {
  View v(state.range(0) != 0);
  scene::SelfFilter filter(*v.renderer);
  double render_ms = 0, label_ms = 0;
  for (auto _ : state) {
    const scene::SelfFilterResult r = filter.filter(v.depth, v.camera, v.T_world_camera, v.bodies);
    render_ms += r.timing.render_ms;
    label_ms += r.timing.label_ms;
    benchmark::DoNotOptimize(r.labels.data.data());
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["bodies"] = static_cast<double>(v.bodies.size());
  state.counters["render_ms"] = render_ms / n;
  state.counters["label_ms"] = label_ms / n;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_self_filter_640x480)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMillisecond);

void BM_depth_span_of_the_bodies(benchmark::State& state) {
  View v(false);
  std::vector<render::Instance> instances;
  for (const scene::MaskBody& b : v.bodies) {
    instances.push_back({b.mesh, b.T_world_body, static_cast<std::uint32_t>(instances.size() + 1)});
  }
  for (auto _ : state) {
    const render::DepthSpan s =
        v.renderer->render_depth_span(render::View{v.camera, v.T_world_camera}, instances);
    benchmark::DoNotOptimize(s.far_depth.data.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_depth_span_of_the_bodies)->Unit(benchmark::kMillisecond);

void BM_render_whole_scene_for_comparison(benchmark::State& state) {
  View v(false);
  for (auto _ : state) {
    const render::RenderResult r =
        v.scene_renderer.render(render::View{v.camera, v.T_world_camera});
    benchmark::DoNotOptimize(r.depth.data.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_render_whole_scene_for_comparison)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
