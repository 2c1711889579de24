// SPDX-License-Identifier: BSD-3-Clause
// Recognition timings (issue 5, "Performance"): 3D keypoints of a VGA frame (RGB-D and stereo),
// the recognizer (matching + verification + pose + substitution) with 3 and 6 models, the saving
// of the reduced search space, and wsm's descriptor kd-forest against OpenCV's FLANN on the same
// queries. Scene: `wsm sim` seed 1 (4 known + 4 clutter objects), RGB-D/stereo views of its
// target from 0.8 m (43° down), a 1.2 m view for the search space, and "fused": the 0.8 m view's
// keypoints with those of a second view (1.1 m, 40° to the side) for about 2000 keypoints. The
// database is the simulator's catalog, built once at start-up (3 models: its first three). Nine
// repetitions each: read the median rows. Counters: see each benchmark.
//   bench_recognize [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <utility>
#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>

#include "wsm/features/descriptor_forest.h"
#include "support/recognition_eval.h"

namespace {

using namespace wsm;

// The scene's target seen from `distance_m`, from the front (the wall is behind the table) turned
// by `azimuth_rad` about the vertical, looking slightly above the table top.
core::Pose view_pose(const sim::Scene& s, double distance_m, double elevation_rad, double azimuth_rad = 0) {
  const Eigen::Vector3d t = s.target().T_world_object.translation() + Eigen::Vector3d(0, 0, 0.05);
  const double az = -std::numbers::pi / 2 + azimuth_rad;
  return sim::views_around(t, 1, distance_m, elevation_rad, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

// `a`'s keypoints followed by `b`'s moved into `a`'s camera frame: one keypoint set of the scene
// from two viewpoints (with `a`'s cloud for ICP and depth verification).
test::EvalView fuse_views(const test::EvalView& a, const test::EvalView& b) {
  test::EvalView f = a;
  const core::Pose T_a_b = a.frame.T_world_camera.inverse() * b.frame.T_world_camera;
  for (std::size_t i = 0; i < b.keys.size(); ++i) {
    f.keys.push_back(b.keys, i);
    features::Keypoint3D& k = f.keys.keypoints.back();
    k.position = (T_a_b * k.position.cast<double>()).cast<float>();
    k.normal = (T_a_b.linear() * k.normal.cast<double>()).cast<float>();
  }
  return f;
}

// Brute force: the squared distances of the nearest and second-nearest database descriptor.
std::pair<std::uint32_t, std::uint32_t> exact_two_nearest2(const std::uint8_t* q, const std::vector<std::uint8_t>& db,
                                                           std::size_t count) {
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max(), second = best;
  for (std::size_t j = 0; j < count; ++j) {
    const std::uint32_t d = features::descriptor_distance2(
        {q, static_cast<std::size_t>(features::kDescriptorSize)},
        {db.data() + j * features::kDescriptorSize, static_cast<std::size_t>(features::kDescriptorSize)});
    if (d < best) {
      second = best;
      best = d;
    } else if (d < second) {
      second = d;
    }
  }
  return {best, second};
}

// One database's descriptors, indexed both ways, with the exact nearest distance of each query.
struct MatchSet {
  std::vector<std::uint8_t> descriptors;
  std::size_t count = 0;
  std::unique_ptr<features::DescriptorForest> forest{};
  cv::Mat data_f32{};
  std::unique_ptr<cv::flann::Index> flann{};
  std::vector<std::uint32_t> exact2{};  ///< per query: the nearest's squared distance
  /// Per query: the exact nearest passes the recognizer's tests (distance <= 300, ratio 0.8 to
  /// the second nearest): the queries whose nearest neighbour matters.
  std::vector<std::uint8_t> distinct{};
};

struct Fixture {
  sim::Scene scene;
  test::EvalView near_rgbd, near_stereo, far_rgbd;
  test::EvalView fused_rgbd;  ///< near_rgbd's keypoints + those of a second view (1.1 m, 40° aside)
  double tallest_m = 0;
  std::vector<std::uint32_t> far_space;
  recognize::ObjectDatabase db3;
  std::vector<recognize::Recognizer> rec3;  ///< threads 1, 2
  std::vector<recognize::Recognizer> rec6;  ///< threads 1, 2
  cv::Mat queries_f32;                      ///< fused_rgbd's descriptors
  MatchSet match3, match6;
};

void prepare_match_set(MatchSet& m, const recognize::ObjectDatabase& db, const features::KeypointSet& queries) {
  for (const auto& e : db.objects) {
    m.descriptors.insert(m.descriptors.end(), e.features.descriptors.begin(), e.features.descriptors.end());
    m.count += e.features.size();
  }
  m.forest = std::make_unique<features::DescriptorForest>(m.descriptors, m.count, 2, 1);
  cv::Mat bytes(static_cast<int>(m.count), features::kDescriptorSize, CV_8U, m.descriptors.data());
  bytes.convertTo(m.data_f32, CV_32F);
  m.flann = std::make_unique<cv::flann::Index>(m.data_f32, cv::flann::KDTreeIndexParams(4));
  const recognize::RecognizeParams rp;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto [d1, d2] = exact_two_nearest2(queries.descriptor(i).data(), m.descriptors, m.count);
    m.exact2.push_back(d1);
    const double max2 = rp.max_descriptor_distance * rp.max_descriptor_distance;
    m.distinct.push_back(d1 <= max2 && d1 < rp.ratio * rp.ratio * d2 ? 1 : 0);
  }
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.scene = sim::generate_scene({.seed = 1, .known_objects = 4, .clutter_objects = 4});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, x.scene);
    const features::SiftParams sift{};
    x.near_rgbd = test::simulate_eval_view(sr, x.scene, view_pose(x.scene, 0.8, 0.75), sim::SensorKind::rgbd, 101, sift);
    x.near_stereo = test::simulate_eval_view(sr, x.scene, view_pose(x.scene, 0.8, 0.75), sim::SensorKind::stereo, 101, sift);
    const test::EvalView side =
        test::simulate_eval_view(sr, x.scene, view_pose(x.scene, 1.1, 0.45, 0.7), sim::SensorKind::rgbd, 103, sift);
    x.fused_rgbd = fuse_views(x.near_rgbd, side);
    // Farther and lower: the table fills part of the image, floor and wall the rest.
    x.far_rgbd = test::simulate_eval_view(sr, x.scene, view_pose(x.scene, 1.2, 0.45), sim::SensorKind::rgbd, 102, sift);
    const recognize::ObjectDatabase& db6 = test::catalog_database();
    for (const auto& e : db6.objects) x.tallest_m = std::max(x.tallest_m, e.height_m + 0.02);
    x.far_space = test::eval_search_space(x.far_rgbd, x.tallest_m);
    x.db3.objects.assign(db6.objects.begin(), db6.objects.begin() + 3);
    for (const int threads : {1, 2}) {
      recognize::RecognizeParams p;
      p.threads = threads;
      x.rec3.emplace_back(x.db3, p);
      x.rec6.emplace_back(db6, p);
    }
    cv::Mat q(static_cast<int>(x.fused_rgbd.keys.size()), features::kDescriptorSize, CV_8U,
              const_cast<std::uint8_t*>(x.fused_rgbd.keys.descriptors.data()));
    q.convertTo(x.queries_f32, CV_32F);
    prepare_match_set(x.match3, x.db3, x.fused_rgbd.keys);
    prepare_match_set(x.match6, db6, x.fused_rgbd.keys);
    return x;
  }();
  return f;
}

void BM_keypoints_rgbd_vga(benchmark::State& state) {
  const test::EvalView& v = fixture().near_rgbd;
  features::KeypointSet k;
  for (auto _ : state) {
    k = features::rgbd_keypoints(v.frame.color, v.cloud);
    benchmark::DoNotOptimize(k.keypoints.data());
  }
  state.counters["keypoints"] = static_cast<double>(k.size());
}
BENCHMARK(BM_keypoints_rgbd_vga)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_dense_stereo_vga(benchmark::State& state) {
  const sim::SensorFrame& f = fixture().near_stereo.frame;
  const auto params = sensing::StereoParams::for_depth_range(f.camera.fx, f.baseline_m, 0.3, 3.0);
  core::Cloud c;
  for (auto _ : state) {
    c = sensing::stereo_to_cloud(f.color, f.right, f.camera, f.baseline_m, params);
    benchmark::DoNotOptimize(c.positions.data());
  }
}
BENCHMARK(BM_dense_stereo_vga)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

// Stereo-sis SIFT, given the dense cloud (computed once, outside the timing).
void BM_keypoints_stereo_vga(benchmark::State& state) {
  const test::EvalView& v = fixture().near_stereo;
  features::KeypointSet k;
  for (auto _ : state) {
    k = features::stereo_keypoints(v.frame.color, v.frame.right, v.frame.camera, v.frame.baseline_m, {}, {}, &v.cloud);
    benchmark::DoNotOptimize(k.keypoints.data());
  }
  state.counters["keypoints"] = static_cast<double>(k.size());
}
BENCHMARK(BM_keypoints_stereo_vga)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

// Recognizer::recognize with the organized cloud and camera; `space` null = all keypoints.
// Counters: keypoints given and searched, ratio-test matches, verified matches, hypotheses,
// detections, database objects in view (half visible, 1000 px) and correctly detected ones
// (eval_recognition's scoring), false positives, and the recognizer's stage times averaged.
void run_recognize(benchmark::State& state, const recognize::Recognizer& rec, const test::EvalView& v,
                   const std::vector<std::uint32_t>* space) {
  const recognize::SceneInput in{&v.keys, space, &v.cloud, v.frame.camera};
  recognize::Recognition r;
  double match_ms = 0, verify_ms = 0, pose_ms = 0;
  for (auto _ : state) {
    r = rec.recognize(in);
    benchmark::DoNotOptimize(r.detections.data());
    match_ms += r.stats.match_ms;
    verify_ms += r.stats.verify_ms;
    pose_ms += r.stats.pose_ms;
  }
  const test::ViewOutcome o = test::score_view(fixture().scene, v, r);
  int correct = 0, in_view = 0;
  for (const auto& oc : o.objects) {
    correct += oc.detected ? 1 : 0;
    // A database object in view (eval_recognition's criterion: half of it visible, 1000 px).
    in_view += rec.database().find(oc.model) >= 0 && oc.visible >= 0.5 && oc.pixels >= 1000 ? 1 : 0;
  }
  state.counters["in_view"] = in_view;
  state.counters["scene_keypoints"] = static_cast<double>(v.keys.size());
  state.counters["searched"] = static_cast<double>(r.stats.keypoints);
  state.counters["matches"] = static_cast<double>(r.stats.matches);
  state.counters["verified"] = static_cast<double>(r.stats.verified);
  state.counters["hypotheses"] = static_cast<double>(r.stats.hypotheses);
  state.counters["detections"] = static_cast<double>(r.detections.size());
  state.counters["correct"] = correct;
  state.counters["false_pos"] = o.false_positives;
  state.counters["match_ms"] = benchmark::Counter(match_ms, benchmark::Counter::kAvgIterations);
  state.counters["verify_ms"] = benchmark::Counter(verify_ms, benchmark::Counter::kAvgIterations);
  state.counters["pose_ms"] = benchmark::Counter(pose_ms, benchmark::Counter::kAvgIterations);
}

// Everything after keypoint extraction, 3 models, all keypoints of the 0.8 m RGB-D view.
void BM_recognize_3_models(benchmark::State& state) {
  const Fixture& f = fixture();
  run_recognize(state, f.rec3[static_cast<std::size_t>(state.range(0) - 1)], f.near_rgbd, nullptr);
}
BENCHMARK(BM_recognize_3_models)
    ->DenseRange(1, 2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

// The same with about 2000 keypoints: two RGB-D views' keypoint sets fused (labelled "fused": no
// single VGA view of the simulated scenes gives 2000 SIFT keypoints).
void BM_recognize_3_models_2views_fused(benchmark::State& state) {
  const Fixture& f = fixture();
  run_recognize(state, f.rec3[static_cast<std::size_t>(state.range(0) - 1)], f.fused_rgbd, nullptr);
}
BENCHMARK(BM_recognize_3_models_2views_fused)
    ->DenseRange(1, 2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

// The full catalog on the 1.2 m view (floor and wall in the image): the table search space
// (computed once; its own cost is BM_search_space_vga) against all keypoints.
void BM_recognize_6_models_search_space(benchmark::State& state) {
  const Fixture& f = fixture();
  run_recognize(state, f.rec6[static_cast<std::size_t>(state.range(0) - 1)], f.far_rgbd, &f.far_space);
  state.counters["kept_fraction"] =
      static_cast<double>(f.far_space.size()) / static_cast<double>(std::max<std::size_t>(1, f.far_rgbd.keys.size()));
}
BENCHMARK(BM_recognize_6_models_search_space)
    ->DenseRange(1, 2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

void BM_recognize_6_models_all_keypoints(benchmark::State& state) {
  const Fixture& f = fixture();
  run_recognize(state, f.rec6[static_cast<std::size_t>(state.range(0) - 1)], f.far_rgbd, nullptr);
}
BENCHMARK(BM_recognize_6_models_all_keypoints)
    ->DenseRange(1, 2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

// The search space itself: planes, table and the keypoints above it (the price of the saving).
void BM_search_space_vga(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<std::uint32_t> s;
  for (auto _ : state) {
    s = test::eval_search_space(f.far_rgbd, f.tallest_m);
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["kept"] = static_cast<double>(s.size());
  state.counters["keypoints"] = static_cast<double>(f.far_rgbd.keys.size());
}
BENCHMARK(BM_search_space_vga)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

const MatchSet& match_set(const benchmark::State& state) {
  return state.range(0) == 3 ? fixture().match3 : fixture().match6;
}

// `found[i]`: query i's first neighbour is at the exact nearest distance.
void match_counters(benchmark::State& state, const MatchSet& m, const std::vector<std::uint8_t>& found) {
  const std::size_t queries = m.exact2.size();
  std::size_t correct = 0, distinct = 0, distinct_correct = 0;
  for (std::size_t i = 0; i < queries; ++i) {
    correct += found[i];
    distinct += m.distinct[i];
    distinct_correct += found[i] & m.distinct[i];
  }
  state.counters["queries"] = static_cast<double>(queries);
  state.counters["db_features"] = static_cast<double>(m.count);
  state.counters["recall_nn"] = static_cast<double>(correct) / static_cast<double>(std::max<std::size_t>(1, queries));
  state.counters["distinct"] = static_cast<double>(distinct);
  state.counters["recall_distinct"] =
      static_cast<double>(distinct_correct) / static_cast<double>(std::max<std::size_t>(1, distinct));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(queries));
}

// The scene descriptors (the two fused RGB-D views) against the 3- or 6-model database: wsm's kd-forest
// at the recognizer's defaults (k 6, 2 trees, 128 checks), one thread. recall_nn: the first
// neighbour is the exact nearest (same distance as brute force); recall_distinct: the same among
// the queries whose exact nearest passes the recognizer's ratio and distance tests.
void BM_match_forest(benchmark::State& state) {
  const MatchSet& m = match_set(state);
  const int checks = static_cast<int>(state.range(1));
  const test::EvalView& v = fixture().fused_rgbd;
  std::vector<features::DescriptorForest::Neighbour> nn;
  std::vector<std::uint8_t> found(v.keys.size(), 0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < v.keys.size(); ++i) {
      m.forest->knn(v.keys.descriptor(i).data(), 6, checks, nn);
      found[i] = !nn.empty() && nn[0].distance2 == m.exact2[i] ? 1 : 0;
    }
    benchmark::DoNotOptimize(found.data());
  }
  match_counters(state, m, found);
}
BENCHMARK(BM_match_forest)
    ->ArgsProduct({{3, 6}, {64, 128, 256, 512}})
    ->ArgNames({"models", "checks"})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

// The same queries with OpenCV's FLANN: KDTreeIndexParams(4), SearchParams(checks), k 6, float
// descriptors (FLANN's L2 index needs them), all queries in one knnSearch call.
void BM_match_flann(benchmark::State& state) {
  const MatchSet& m = match_set(state);
  const Fixture& f = fixture();
  const int checks = static_cast<int>(state.range(1));
  cv::Mat indices, dists;
  for (auto _ : state) {
    m.flann->knnSearch(f.queries_f32, indices, dists, 6, cv::flann::SearchParams(checks));
    benchmark::DoNotOptimize(indices.data);
  }
  std::vector<std::uint8_t> found(m.exact2.size(), 0);
  for (std::size_t i = 0; i < m.exact2.size(); ++i) {
    found[i] = dists.at<float>(static_cast<int>(i), 0) == static_cast<float>(m.exact2[i]) ? 1 : 0;
  }
  match_counters(state, m, found);
}
BENCHMARK(BM_match_flann)
    ->ArgsProduct({{3, 6}, {64, 128}})
    ->ArgNames({"models", "checks"})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
