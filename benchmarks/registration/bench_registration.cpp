// SPDX-License-Identifier: BSD-3-Clause
// Registration timings (issue 7) on one VGA 7-Scenes pair (bench_pair.h), with Open3D's and
// PCL's ICP in the same binary when they are installed (bench_open3d_registration.cpp,
// bench_pcl_registration.cpp), so that every ratio comes from one run. Names are
// <case>/<library>; every case reports its pose error against the ground truth (t_err_cm,
// r_err_deg). What each time includes:
//   keypoints/wsm          RGB-D SIFT on the source frame and lifting to 3D (its organized
//                          cloud is given);
//   prepare_view/wsm       the source frame's planes (prepare_view; copying its inputs untimed);
//   features*/wsm          register_views after keypoints and planes (matching, RANSAC,
//                          refinement; +icp: the ICP refinement on the full clouds);
//   icp_*_full/wsm         register_views, method icp, on the prepared views' full clouds;
//   icp_*/<library>        ICP on the strided clouds of bench_pair.h, including what every ICP
//                          needs besides its iterations: the target's normals (point-to-plane)
//                          and kd-tree(s). wsm with its default parameters (pairs beyond twice
//                          the mean pair distance rejected), and as wsm_reject0 without that
//                          rejection, as Open3D and PCL run.
// After the runs a summary prints each case's median time, errors and its time over the
// feature registration's.
//   bench_registration [--frames=A,B] [benchmark flags]
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bench_pair.h"
#include "wsm/registration/icp.h"
#include "wsm/registration/register_views.h"

namespace wsm::bench {

namespace {

std::size_t g_frame_a = 0, g_frame_b = 5;

// Every `stride`-th pixel of an organized cloud in both directions, finite points only.
core::Cloud strided(const core::Cloud& c, int stride) {
  core::Cloud out;
  const auto s = static_cast<std::size_t>(stride);
  for (std::size_t v = 0; v < c.height; v += s) {
    for (std::size_t u = 0; u < c.width; u += s) {
      const std::size_t i = c.index(u, v);
      if (c.is_finite(i)) out.positions.push_back(c.positions[i]);
    }
  }
  out.width = out.positions.size();
  out.height = 1;
  return out;
}

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_BENCH_DATA_DIR;
}

}  // namespace

const RegistrationPair* registration_pair(std::string* why) {
  static std::once_flag once;
  static std::unique_ptr<RegistrationPair> pair;
  static std::string reason;
  std::call_once(once, [] {
    const std::filesystem::path folder = data_dir() / "sevenscenes_redkitchen";
    if (!std::filesystem::exists(folder)) {
      reason = "shared data absent: " + folder.string() + " (set WSM_DATA_DIR)";
      return;
    }
    const auto dataset = io::open_dataset(folder);
    if (std::max(g_frame_a, g_frame_b) >= dataset->size()) {
      reason = "--frames beyond the dataset's " + std::to_string(dataset->size()) + " frames";
      return;
    }
    auto p = std::make_unique<RegistrationPair>();
    p->a = g_frame_a;
    p->b = g_frame_b;
    const io::Frame fa = dataset->read(p->a);
    p->frame_b = dataset->read(p->b);
    p->cloud_b = core::cloud_from_depth(p->frame_b.depth, *p->frame_b.camera);
    p->target = test::make_frame_view(fa);
    p->source = test::make_frame_view(p->frame_b);
    p->truth = test::relative_pose(p->target.T_world_camera, p->source.T_world_camera);
    p->icp_target = strided(p->target.prepared.cloud, kTargetStride);
    p->icp_source = strided(p->source.prepared.cloud, kSourceStride);
    std::fprintf(stderr,
                 "bench_registration: frames %zu (target) and %zu: ground truth %.1f cm, %.1f deg "
                 "apart; keypoints "
                 "%zu / %zu, planes %zu / %zu; ICP clouds %zu / %zu points\n",
                 p->a, p->b, 100 * p->truth.translation().norm(),
                 core::rotation_error_rad(p->truth, core::Pose::Identity()) * 180 / M_PI,
                 p->target.prepared.keypoints.size(), p->source.prepared.keypoints.size(),
                 p->target.prepared.planes.size(), p->source.prepared.planes.size(),
                 p->icp_target.size(), p->icp_source.size());
    pair = std::move(p);
  });
  if (!pair && why) *why = reason;
  return pair.get();
}

namespace {

void result_counters(benchmark::State& state, const RegistrationPair& p,
                     const registration::RegistrationResult& r) {
  error_counters(state, p, r.T_target_source);
  state.counters["ok"] = r.status == core::StatusCode::ok ? 1 : 0;
  state.counters["inliers"] = static_cast<double>(r.inliers);
  state.counters["iterations"] = r.iterations;
}

void bm_keypoints(benchmark::State& state) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  features::DepthLiftParams lift;
  lift.focal_px = p->frame_b.camera->fx;
  std::size_t n = 0;
  for (auto _ : state) {
    const features::KeypointSet k =
        features::rgbd_keypoints(p->frame_b.color, p->cloud_b, {}, lift);
    n = k.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["keypoints"] = static_cast<double>(n);
}

void bm_prepare_view(benchmark::State& state) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  std::size_t planes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    features::KeypointSet k = p->source.prepared.keypoints;
    core::Cloud c = p->source.prepared.cloud;
    state.ResumeTiming();
    const registration::PreparedView v = registration::prepare_view(std::move(k), std::move(c));
    planes = v.planes.size();
    benchmark::DoNotOptimize(planes);
  }
  state.counters["planes"] = static_cast<double>(planes);
}

void bm_register(benchmark::State& state, registration::RegisterParams params) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  registration::RegistrationResult r;
  for (auto _ : state) {
    r = registration::register_views(p->target.prepared.view(), p->source.prepared.view(), params);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  result_counters(state, *p, r);
  if (params.method != registration::Method::icp) {
    state.counters["matches"] = static_cast<double>(r.matches);
    state.counters["used_planes"] = r.used_planes ? 1 : 0;
  }
}

void bm_wsm_icp(benchmark::State& state, registration::IcpMethod method, double reject_factor) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  registration::IcpParams params;
  params.method = method;
  params.reject_factor = reject_factor;
  params.max_iterations = kMaxIterations;
  params.max_correspondence_m = kMaxCorrespondenceM;
  params.normal_neighbours = kNormalNeighbours;
  registration::RegistrationResult r;
  for (auto _ : state) {
    r = registration::icp(p->icp_target, p->icp_source, core::Pose::Identity(), params);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  result_counters(state, *p, r);
}

void register_all() {
  using benchmark::kMillisecond;
  using registration::IcpMethod;
  using registration::Method;
  benchmark::RegisterBenchmark("keypoints/wsm", bm_keypoints)->Unit(kMillisecond);
  benchmark::RegisterBenchmark("prepare_view/wsm", bm_prepare_view)->Unit(kMillisecond);
  registration::RegisterParams f;
  f.method = Method::features;
  benchmark::RegisterBenchmark("features/wsm", bm_register, f)->Unit(kMillisecond);
  f.features.use_planes = false;
  benchmark::RegisterBenchmark("features_use_planes0/wsm", bm_register, f)->Unit(kMillisecond);
  registration::RegisterParams fi;
  fi.method = Method::features_icp;
  benchmark::RegisterBenchmark("features_icp/wsm", bm_register, fi)->Unit(kMillisecond);
  for (const IcpMethod m : {IcpMethod::point_to_plane, IcpMethod::point_to_point}) {
    const std::string name =
        m == IcpMethod::point_to_plane ? "icp_point_to_plane" : "icp_point_to_point";
    registration::RegisterParams ip;
    ip.method = Method::icp;
    ip.icp.method = m;
    benchmark::RegisterBenchmark((name + "_full/wsm").c_str(), bm_register, ip)->Unit(kMillisecond);
    benchmark::RegisterBenchmark((name + "/wsm").c_str(), bm_wsm_icp, m,
                                 registration::IcpParams{}.reject_factor)
        ->Unit(kMillisecond);
    benchmark::RegisterBenchmark((name + "/wsm_reject0").c_str(), bm_wsm_icp, m, 0.0)
        ->Unit(kMillisecond);
  }
#ifdef WSM_BENCH_OPEN3D
  register_open3d();
#endif
#ifdef WSM_BENCH_PCL
  register_pcl();
#endif
}

// The console output, plus each case's median (or only) time and errors, for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool is_median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Aggregate && !is_median) continue;
      const std::string name = r.run_name.str();
      Entry& e = entries_[name];
      if (e.median && !is_median) continue;
      e.median = is_median;
      e.time = r.GetAdjustedRealTime();
      e.unit = benchmark::GetTimeUnitString(r.time_unit);
      const auto counter = [&](const char* c) {
        const auto it = r.counters.find(c);
        return it == r.counters.end() ? std::nan("") : static_cast<double>(it->second);
      };
      e.t_err_cm = counter("t_err_cm");
      e.r_err_deg = counter("r_err_deg");
      if (std::find(order_.begin(), order_.end(), name) == order_.end()) order_.push_back(name);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const Entry* features = find("features/wsm");
    std::printf(
        "\nSummary (median of the repetitions when there are several). x features = time / the "
        "time of\n"
        "features/wsm (register_views after keypoints and planes); errors against the ground "
        "truth.\n");
    std::printf("%-28s %-12s %12s %11s %9s %9s\n", "case", "library", "time", "x features",
                "t err cm", "r err deg");
    for (const std::string& name : order_) {
      const std::size_t slash = name.rfind('/');
      const Entry& e = entries_[name];
      char ratio[32] = "";
      if (features && name != "features/wsm")
        std::snprintf(ratio, sizeof ratio, "%.1f", e.time / features->time);
      char t[32] = "", r[32] = "";
      if (std::isfinite(e.t_err_cm)) std::snprintf(t, sizeof t, "%.2f", e.t_err_cm);
      if (std::isfinite(e.r_err_deg)) std::snprintf(r, sizeof r, "%.2f", e.r_err_deg);
      std::printf("%-28s %-12s %9.2f %-2s %11s %9s %9s\n", name.substr(0, slash).c_str(),
                  name.substr(slash + 1).c_str(), e.time, e.unit.c_str(), ratio, t, r);
    }
    // Each library's ICP against wsm's on the same clouds.
    bool header = false;
    for (const std::string& name : order_) {
      const std::size_t slash = name.rfind('/');
      const std::string group = name.substr(0, slash), lib = name.substr(slash + 1);
      if (lib == "wsm" || group.rfind("icp_", 0) != 0) continue;
      const Entry* w = find(group + "/wsm");
      if (!w) continue;
      if (!header) {
        std::printf("\nICP on the same strided clouds: x wsm = time / wsm's time\n");
        header = true;
      }
      std::printf("%-28s %-12s %8.2f x wsm\n", group.c_str(), lib.c_str(),
                  entries_[name].time / w->time);
    }
  }

 private:
  struct Entry {
    double time = 0, t_err_cm = 0, r_err_deg = 0;
    std::string unit;
    bool median = false;
  };
  [[nodiscard]] const Entry* find(const std::string& name) const {
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

}  // namespace
}  // namespace wsm::bench

int main(int argc, char** argv) {
  bool console = true;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--frames=", 9) == 0) {
      if (std::sscanf(argv[i] + 9, "%zu,%zu", &wsm::bench::g_frame_a, &wsm::bench::g_frame_b) !=
          2) {
        std::fprintf(stderr, "bench_registration: --frames=A,B (frame indices, A the target)\n");
        return 2;
      }
      continue;
    }
    if (std::strncmp(argv[i], "--benchmark_format=", 19) == 0 &&
        std::strcmp(argv[i] + 19, "console") != 0)
      console = false;
    argv[kept++] = argv[i];
  }
  argc = kept;
  wsm::bench::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#if !defined(WSM_BENCH_OPEN3D) || !defined(WSM_BENCH_PCL)
  std::fprintf(
      stderr,
      "bench_registration: built without%s%s (scripts/install-peers): no ratios against them\n",
#ifndef WSM_BENCH_OPEN3D
      " Open3D",
#else
      "",
#endif
#ifndef WSM_BENCH_PCL
      " PCL"
#else
      ""
#endif
  );
#endif
  if (console) {
    wsm::bench::SummaryReporter reporter(isatty(STDOUT_FILENO)
                                             ? benchmark::ConsoleReporter::OO_ColorTabular
                                             : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
