// SPDX-License-Identifier: BSD-3-Clause
// Rendering a ~50k-triangle tabletop of primitives at 640 x 480 (colour + depth + labels with
// read-back), and visible-pixel queries against an already rendered scene.
#include <benchmark/benchmark.h>

#include <memory>

#include "wsm/core/mesh_primitives.h"
#include "wsm/render/renderer.h"

namespace {

using namespace wsm;

core::Pose at(double x, double y, double z) {
  core::Pose p = core::Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

struct Scene {
  std::unique_ptr<render::Renderer> renderer = std::make_unique<render::Renderer>();
  std::vector<render::Instance> instances;
  std::size_t triangles = 0;
  render::View view{core::PinholeCamera{525, 525, 319.5, 239.5, 640, 480, 0.05, 10.0}, core::Pose::Identity()};

  Scene() {
    auto add = [&](const core::Mesh& m, const core::Pose& pose) {
      instances.push_back({renderer->add_mesh(m), pose, static_cast<std::uint32_t>(instances.size() + 1)});
      triangles += m.triangles.size();
    };
    add(core::make_box({1.2, 0.8, 0.04}), at(0, 0.25, 1.3));            // table top, seen from above-front
    add(core::make_sphere(0.05, 128, 64), at(-0.2, 0.15, 1.2));          // 16384 triangles each
    add(core::make_sphere(0.06, 128, 64), at(0.15, 0.12, 1.25));
    add(core::make_sphere(0.04, 128, 64), at(0.0, 0.18, 1.05));
    for (int i = 0; i < 6; ++i) add(core::make_cylinder(0.035, 0.12, 96), at(-0.3 + 0.12 * i, 0.1, 1.4));
    for (int i = 0; i < 8; ++i) add(core::make_box({0.05, 0.08, 0.12}), at(-0.35 + 0.1 * i, 0.05, 1.5));
  }
};

void BM_render_640x480_color_depth_labels(benchmark::State& state) {
  Scene s;
  for (auto _ : state) {
    render::RenderResult r = s.renderer->render(s.view, s.instances);
    benchmark::DoNotOptimize(r.depth.data.data());
  }
  state.counters["triangles"] = static_cast<double>(s.triangles);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_render_640x480_color_depth_labels)->Unit(benchmark::kMillisecond);

void BM_visibility_query_against_rendered_scene(benchmark::State& state) {
  Scene s;
  const render::Instance target = s.instances[2];
  std::vector<render::Instance> occluders = s.instances;
  occluders.erase(occluders.begin() + 2);
  s.renderer->set_occluders(s.view, occluders, {.line_pass = state.range(0) != 0});
  for (auto _ : state) benchmark::DoNotOptimize(s.renderer->count_visible(target));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) ? "line pass" : "fill only");
}
BENCHMARK(BM_visibility_query_against_rendered_scene)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
