// SPDX-License-Identifier: BSD-3-Clause
// Depth preprocessing speed on a VGA time-of-flight view of the default simulated table scene
// (wsm sim --sensor tof: 640 × 480, 0.75 m from the target, flying pixels at the jump edges):
// the flying-pixel filter with and without its smoothing, and the plane-based depth correction
// (fit on the view's table, wall and floor; apply to a frame).
#include <benchmark/benchmark.h>

#include "wsm/render/renderer.h"
#include "wsm/sensing/depth_filter.h"
#include "wsm/sensing/plane_depth_correction.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct View {
  core::PinholeCamera camera;
  core::ImageF32 depth;                          // time-of-flight noise and flying pixels
  std::vector<sensing::PlaneDepthFrame> frames;  // the depth with a bias, and the known planes
};

core::Plane in_camera(const core::Plane& world, const core::Pose& T_world_camera) {
  core::Plane p;
  p.normal = T_world_camera.linear().transpose() * world.normal;
  p.offset = world.offset + world.normal.dot(T_world_camera.translation());
  return p;
}

const View& view() {
  static const View v = [] {
    View out;
    const sim::Scene scene = sim::generate_scene({});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    sim::SensorParams exact;
    exact.kind = sim::SensorKind::tof;
    exact.noise = false;
    const sim::SensorFrame f = sim::target_views(sr, scene, 1, exact, 0.75, 1).front();
    sim::Random rng(7);
    out.camera = f.camera;
    out.depth = sim::apply_tof_noise(f.true_depth, sim::TofNoise{}, rng);
    core::ImageF32 biased = out.depth;
    for (int y = 0; y < biased.height; ++y) {
      for (int x = 0; x < biased.width; ++x) {
        float& z = biased.at(x, y);
        const double xn = 2.0 * x / (biased.width - 1) - 1, yn = 2.0 * y / (biased.height - 1) - 1;
        if (std::isfinite(z)) z = static_cast<float>(z + 0.01 + 0.008 * xn - 0.005 * yn + 0.02 * z);
      }
    }
    out.frames.push_back({biased,
                          {in_camera(scene.table_plane, f.T_world_camera),
                           in_camera(scene.wall_plane, f.T_world_camera),
                           in_camera(scene.floor_plane, f.T_world_camera)}});
    return out;
  }();
  return v;
}

void BM_FilterDepth(benchmark::State& state) {
  const View& v = view();
  sensing::DepthFilterParams p;
  p.smooth = state.range(0) != 0;
  p.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    sensing::DepthFilterResult r = sensing::filter_depth(v.depth, v.camera, p);
    benchmark::DoNotOptimize(r.depth.data.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.depth.pixel_count()));
}
BENCHMARK(BM_FilterDepth)
    ->ArgNames({"smooth", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FitDepthCorrection(benchmark::State& state) {
  const View& v = view();
  for (auto _ : state) {
    sensing::DepthCorrectionFit fit = sensing::fit_depth_correction(v.frames, v.camera);
    benchmark::DoNotOptimize(fit.model.scale);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.depth.pixel_count()));
}
BENCHMARK(BM_FitDepthCorrection)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ApplyDepthCorrection(benchmark::State& state) {
  const View& v = view();
  const sensing::DepthCorrectionModel model =
      sensing::fit_depth_correction(v.frames, v.camera).model;
  for (auto _ : state) {
    sensing::CorrectedDepth c = sensing::apply_depth_correction(v.frames[0].depth, model);
    benchmark::DoNotOptimize(c.depth.data.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.depth.pixel_count()));
}
BENCHMARK(BM_ApplyDepthCorrection)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
