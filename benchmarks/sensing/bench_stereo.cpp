// SPDX-License-Identifier: BSD-3-Clause
// Dense stereo (semi-global block matching) on two pairs: a `wsm sim` stereo view (VGA, sensor
// noise on, disparities for 0.3 ... 3 m: 21 ... 212 px) and the Middlebury 2003 cones pair at
// quarter size (450 x 375, disparities 0 ... 63 px) from ../shared/data when present. Each is
// run in the three matcher modes, five repetitions; read the median rows. Counters: the
// fraction of pixels with a disparity, and pixels per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "wsm/io/image_io.h"
#include "wsm/sensing/stereo.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct Pair {
  core::ImageU8 left, right;
  sensing::StereoParams params;
};

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_BENCH_DATA_DIR;
}

// 0: the simulated view, 1: Middlebury cones (empty when the data are absent). Made once.
const Pair& pair(int which) {
  static const Pair sim_pair = [] {
    const sim::Scene scene = sim::generate_scene({.seed = 3});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const core::PinholeCamera cam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
    const Eigen::Vector3d target = scene.target().T_world_object.translation();
    const core::Pose T = sim::views_around(target + Eigen::Vector3d(0, 0, 0.05), 1, 0.75,
                                           50 * std::numbers::pi / 180, 0,
                                           target - Eigen::Vector3d(0, 1, 0))
                             .front();
    sim::SensorParams sensor;
    sensor.kind = sim::SensorKind::stereo;
    sim::Random rng(3);
    sim::SensorFrame f = sim::simulate_view(sr, cam, T, sensor, rng);
    return Pair{std::move(f.color), std::move(f.right),
                sensing::StereoParams::for_depth_range(cam.fx, f.baseline_m, 0.3, 3.0)};
  }();
  static const Pair cones = [] {
    const auto dir = data_dir() / "middlebury_cones_stereo";
    if (!std::filesystem::exists(dir / "left.png")) return Pair{};
    return Pair{io::read_image(dir / "left.png"), io::read_image(dir / "right.png"), {}};
  }();
  return which == 0 ? sim_pair : cones;
}

void BM_stereo_disparity(benchmark::State& state) {
  const Pair& p = pair(static_cast<int>(state.range(0)));
  if (p.left.empty()) {
    state.SkipWithError("shared data absent: middlebury_cones_stereo (set WSM_DATA_DIR)");
    return;
  }
  sensing::StereoParams params = p.params;
  params.mode = static_cast<sensing::StereoMode>(state.range(1));
  state.SetLabel(std::string(state.range(0) == 0 ? "sim VGA " : "cones ") +
                 std::string(sensing::to_string(params.mode)));
  core::ImageF32 disp;
  for (auto _ : state) {
    disp = sensing::compute_disparity(p.left, p.right, params);
    benchmark::DoNotOptimize(disp.data.data());
  }
  std::size_t valid = 0;
  for (const float d : disp.data) valid += std::isnan(d) ? 0 : 1;
  state.counters["density"] = static_cast<double>(valid) / static_cast<double>(disp.data.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(disp.data.size()));
}
BENCHMARK(BM_stereo_disparity)
    ->ArgsProduct({{0, 1}, {static_cast<int>(sensing::StereoMode::sgbm_3way),
                            static_cast<int>(sensing::StereoMode::sgbm),
                            static_cast<int>(sensing::StereoMode::hh)}})
    ->ArgNames({"pair", "mode"})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
