// SPDX-License-Identifier: BSD-3-Clause
// View registration (issue 7) against ground truth on real data, through the public API
// (register_views). Prints three sections:
//   (1) 7-Scenes redkitchen (100 Kinect frames, ground-truth camera poses): pairs (i, i + gap)
//       for each gap, start frames i = 0, step, 2·step, ... with i + gap < 100; A = frame i is the
//       target, ground truth T_a_b = T_world_a⁻¹ · T_world_b. Each frame is prepared once (RGB-D
//       SIFT keypoints, then prepare_view's planes; timed apart). Methods: features (planes on),
//       features with use_planes = false (the seed's "SIFT" variant), the same with the plane
//       refinement off too, features+icp, and ICP point-to-plane and point-to-point from the
//       identity on the full clouds (and point-to-plane without the rejection of pairs beyond
//       twice the mean pair distance, reject_factor = 0). Per gap and method: status ok count,
//       success (< 2 cm and < 2°, whatever the status), median and 90th-percentile translation /
//       rotation errors, median and 90th-percentile registration time (after keypoints and planes).
//   (2) Stanford bunny scans (bun.conf ground truth, no images, so ICP only): adjacent scans,
//       ICP point-to-point and point-to-plane from the identity and from the ground truth
//       perturbed by 5° and 5 mm about four axes, for each of three correspondence distances.
//   (3) Bad inputs (tests/support/registration_eval.h): status and pose against what each must
//       give.
//   eval_registration [--step N] [--gaps 1,5,10,20,30] [--bunny-max-correspondence 0.005,0.01,0.05]
//                     [--no-sevenscenes] [--no-bunny]
// The data folder is $WSM_DATA_DIR, else ../shared/data beside the checkout.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "support/registration_eval.h"
#include "wsm/core/status.h"
#include "wsm/io/dataset.h"
#include "wsm/io/ply.h"
#include "wsm/registration/icp.h"
#include "wsm/registration/register_views.h"

using namespace wsm;
using registration::Method;
using registration::RegisterParams;
using registration::RegistrationResult;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("WSM_DATA_DIR")) return env;
  return WSM_BENCH_DATA_DIR;
}

// The q-quantile (nearest rank) of v; NaN when empty.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}
double median(const std::vector<double>& v) { return quantile(v, 0.5); }

struct Outcome {
  core::StatusCode status = core::StatusCode::not_found;
  double t_err_m = 0, r_err_rad = 0, ms = 0;
  RegistrationResult r;
};

Outcome run(const registration::RegistrationView& target,
            const registration::RegistrationView& source, const RegisterParams& params,
            const core::Pose& truth, const std::optional<core::Pose>& initial = std::nullopt) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  o.r = registration::register_views(target, source, params, initial);
  o.ms = test::elapsed_ms(t0);
  o.status = o.r.status;
  o.t_err_m = core::translation_error_m(o.r.T_target_source, truth);
  o.r_err_rad = core::rotation_error_rad(o.r.T_target_source, truth);
  return o;
}

// ---- (1) 7-Scenes ----------------------------------------------------------------------------

struct MethodSpec {
  const char* name;
  RegisterParams params;
};

std::vector<MethodSpec> seven_scenes_methods() {
  std::vector<MethodSpec> m;
  RegisterParams p;
  p.method = Method::features;
  m.push_back({"features", p});
  p.features.use_planes = false;
  m.push_back({"features use_planes=0", p});
  p.features.refine_with_planes = false;
  m.push_back({"features no planes at all", p});
  p = {};
  p.method = Method::features_icp;
  m.push_back({"features+icp", p});
  p = {};
  p.method = Method::icp;
  p.icp.method = registration::IcpMethod::point_to_plane;
  m.push_back({"icp point-to-plane", p});
  p.icp.method = registration::IcpMethod::point_to_point;
  m.push_back({"icp point-to-point", p});
  p.icp.method = registration::IcpMethod::point_to_plane;
  p.icp.reject_factor = 0;
  m.push_back({"icp pt-to-plane reject=0", p});
  return m;
}

struct PairOutcome {
  std::size_t a = 0, b = 0;
  Outcome o;
};

bool success(const Outcome& o) { return o.t_err_m < 0.02 && o.r_err_rad * kRadToDeg < 2.0; }

void print_row(const char* gap, const char* method, const std::vector<PairOutcome>& rows) {
  std::vector<double> t, r, ms;
  std::size_t ok = 0, good = 0;
  for (const auto& p : rows) {
    t.push_back(p.o.t_err_m * 100);
    r.push_back(p.o.r_err_rad * kRadToDeg);
    ms.push_back(p.o.ms);
    ok += p.o.status == core::StatusCode::ok;
    good += success(p.o);
  }
  const double n = static_cast<double>(rows.size());
  std::printf("%-4s %-26s %5zu %5zu %4zu %5.0f%% %8.2f %8.2f %8.2f %8.2f %9.1f %9.1f\n", gap,
              method, rows.size(), ok, good, 100.0 * static_cast<double>(good) / n, median(t),
              quantile(t, 0.9), median(r), quantile(r, 0.9), median(ms), quantile(ms, 0.9));
}

void print_feature_row(const char* gap, const char* method, const std::vector<PairOutcome>& rows) {
  std::vector<double> matches, inliers, planar, plane_pairs, match, ransac, refine, icp;
  std::size_t used = 0;
  for (const auto& p : rows) {
    const RegistrationResult& r = p.o.r;
    matches.push_back(static_cast<double>(r.matches));
    inliers.push_back(static_cast<double>(r.inliers));
    planar.push_back(static_cast<double>(r.planar_keypoints));
    plane_pairs.push_back(static_cast<double>(r.plane_pairs));
    match.push_back(r.timing.match_ms);
    ransac.push_back(r.timing.ransac_ms);
    refine.push_back(r.timing.refine_ms);
    icp.push_back(r.timing.icp_ms);
    used += r.used_planes;
  }
  std::printf("%-4s %-26s %7.0f %7.0f %7.0f %6zu/%-3zu %6.0f %8.2f %8.2f %8.2f %8.2f\n", gap,
              method, median(matches), median(inliers), median(planar), used, rows.size(),
              median(plane_pairs), median(match), median(ransac), median(refine), median(icp));
}

void seven_scenes(std::size_t step, const std::vector<std::size_t>& gaps) {
  const std::filesystem::path folder = data_dir() / "sevenscenes_redkitchen";
  if (!std::filesystem::exists(folder)) {
    std::printf("7-Scenes: %s absent (set WSM_DATA_DIR): skipped\n\n", folder.string().c_str());
    return;
  }
  const auto dataset = io::open_dataset(folder);
  const std::size_t frames = dataset->size();
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t g : gaps) {
    for (std::size_t i = 0; i + g < frames; i += step) pairs.emplace_back(i, i + g);
  }
  // Prepare the frames the pairs use, once each.
  std::vector<std::unique_ptr<test::FrameView>> views(frames);
  std::vector<double> kp_ms, prep_ms, planes_ms, kp_n, planes_n;
  const auto t_prep = std::chrono::steady_clock::now();
  for (const auto& [a, b] : pairs) {
    for (std::size_t i : {a, b}) {
      if (views[i]) continue;
      views[i] = std::make_unique<test::FrameView>(test::make_frame_view(dataset->read(i)));
      kp_ms.push_back(views[i]->keypoints_ms);
      prep_ms.push_back(views[i]->prepare_ms);
      planes_ms.push_back(views[i]->prepared.planes_ms);
      kp_n.push_back(static_cast<double>(views[i]->prepared.keypoints.size()));
      planes_n.push_back(static_cast<double>(views[i]->prepared.planes.size()));
    }
  }
  const double prep_s = test::elapsed_ms(t_prep) / 1000;
  std::printf(
      "== 7-Scenes redkitchen: %zu frames, %zu pairs (i, i + gap), i = 0, %zu, %zu, ... with i + "
      "gap < %zu\n",
      frames, pairs.size(), step, 2 * step, frames);
  std::printf(
      "Preparation of the %zu frames used (%.1f s in all), per frame median / 90th percentile:\n",
      kp_ms.size(), prep_s);
  std::printf("  RGB-D SIFT keypoints  %7.1f / %7.1f ms   (%.0f / %.0f keypoints)\n", median(kp_ms),
              quantile(kp_ms, 0.9), median(kp_n), quantile(kp_n, 0.9));
  std::printf(
      "  prepare_view (planes) %7.1f / %7.1f ms   (planes_ms %.1f / %.1f; %.0f / %.0f planes)\n",
      median(prep_ms), quantile(prep_ms, 0.9), median(planes_ms), quantile(planes_ms, 0.9),
      median(planes_n), quantile(planes_n, 0.9));

  const auto methods = seven_scenes_methods();
  // results[m][g]
  std::vector<std::vector<std::vector<PairOutcome>>> results(
      methods.size(), std::vector<std::vector<PairOutcome>>(gaps.size()));
  std::vector<double> method_s(methods.size(), 0);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const auto t_m = std::chrono::steady_clock::now();
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      for (const auto& [a, b] : pairs) {
        if (b - a != gaps[g]) continue;
        const core::Pose truth =
            test::relative_pose(views[a]->T_world_camera, views[b]->T_world_camera);
        results[m][g].push_back(
            {a, b,
             run(views[a]->prepared.view(), views[b]->prepared.view(), methods[m].params, truth)});
      }
    }
    method_s[m] = test::elapsed_ms(t_m) / 1000;
  }

  // Ground-truth motion per gap.
  std::printf("\nGround-truth motion between the frames of a pair (median / max):\n");
  for (std::size_t g = 0; g < gaps.size(); ++g) {
    std::vector<double> t, r;
    for (const auto& p : results[0][g]) {
      const core::Pose truth =
          test::relative_pose(views[p.a]->T_world_camera, views[p.b]->T_world_camera);
      t.push_back(truth.translation().norm() * 100);
      r.push_back(core::rotation_error_rad(truth, core::Pose::Identity()) * kRadToDeg);
    }
    std::printf("  gap %-3zu %2zu pairs: %5.1f / %5.1f cm, %5.1f / %5.1f deg\n", gaps[g], t.size(),
                median(t), quantile(t, 1.0), median(r), quantile(r, 1.0));
  }

  std::printf(
      "\nAccuracy and time. ok = status ok; succ = t err < 2 cm and r err < 2 deg (any status); "
      "p90 = 90th "
      "percentile;\ntime = register_views wall time, after keypoints and planes.\n");
  std::printf("%-4s %-26s %5s %5s %4s %6s %8s %8s %8s %8s %9s %9s\n", "gap", "method", "pairs",
              "ok", "succ", "rate", "t cm", "t p90", "r deg", "r p90", "ms", "ms p90");
  for (std::size_t g = 0; g < gaps.size(); ++g) {
    const std::string gap = std::to_string(gaps[g]);
    for (std::size_t m = 0; m < methods.size(); ++m)
      print_row(gap.c_str(), methods[m].name, results[m][g]);
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<PairOutcome> all;
    for (const auto& r : results[m]) all.insert(all.end(), r.begin(), r.end());
    print_row("all", methods[m].name, all);
  }

  std::printf(
      "\nFeature diagnostics (medians): descriptor matches, inliers, target keypoints on planes, "
      "pairs that used "
      "the\nplanar set, plane pairs in the refinement, and the result's timing (ms).\n");
  std::printf("%-4s %-26s %7s %7s %7s %10s %6s %8s %8s %8s %8s\n", "gap", "method", "matches",
              "inliers", "planar", "used_pl", "pl_prs", "match", "ransac", "refine", "icp");
  for (std::size_t g = 0; g < gaps.size(); ++g) {
    const std::string gap = std::to_string(gaps[g]);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (methods[m].params.method == Method::icp) continue;
      print_feature_row(gap.c_str(), methods[m].name, results[m][g]);
    }
  }

  std::printf(
      "\nFailed pairs of the feature methods (not a success): pair, status, t err cm, r err deg, "
      "inliers\n");
  for (std::size_t m = 0; m < methods.size(); ++m) {
    if (methods[m].params.method == Method::icp) continue;
    std::printf("  %-26s", methods[m].name);
    std::size_t shown = 0;
    for (const auto& per_gap : results[m]) {
      for (const auto& p : per_gap) {
        if (success(p.o)) continue;
        if (shown++ % 3 == 0) std::printf("\n   ");
        std::printf("  %2zu-%-2zu %-14s %7.1f %6.1f %4zu |", p.a, p.b,
                    std::string(core::to_string(p.o.status)).c_str(), p.o.t_err_m * 100,
                    p.o.r_err_rad * kRadToDeg, p.o.r.inliers);
      }
    }
    std::printf("%s\n", shown == 0 ? " none" : "");
  }
  // The criterion: features (planes on) against point-to-plane ICP, per gap.
  {
    const auto index_of = [&](const char* name) {
      std::size_t k = 0;
      while (k + 1 < methods.size() && std::strcmp(methods[k].name, name) != 0) ++k;
      return k;
    };
    const std::size_t f = index_of("features"), icp = index_of("icp point-to-plane");
    std::printf(
        "\nfeatures against icp point-to-plane (issue 7: <= 20 ms per pair after keypoints, >= 4x "
        "faster than\n"
        "point-to-plane ICP at lower error): median time, time ratio, median t / r errors, success "
        "rates\n");
    std::printf("%-4s %9s %9s %7s %15s %15s %15s\n", "gap", "feat ms", "icp ms", "x",
                "t cm feat/icp", "r deg feat/icp", "succ feat/icp");
    for (std::size_t g = 0; g <= gaps.size(); ++g) {
      std::vector<PairOutcome> a, b;
      for (std::size_t k = 0; k < gaps.size(); ++k) {
        if (g < gaps.size() && k != g) continue;
        a.insert(a.end(), results[f][k].begin(), results[f][k].end());
        b.insert(b.end(), results[icp][k].begin(), results[icp][k].end());
      }
      const auto stats = [](const std::vector<PairOutcome>& rows, double& ms, double& t, double& r,
                            double& s) {
        std::vector<double> vm, vt, vr;
        double good = 0;
        for (const auto& p : rows) {
          vm.push_back(p.o.ms);
          vt.push_back(p.o.t_err_m * 100);
          vr.push_back(p.o.r_err_rad * kRadToDeg);
          good += success(p.o) ? 1 : 0;
        }
        ms = median(vm);
        t = median(vt);
        r = median(vr);
        s = 100 * good / static_cast<double>(std::max<std::size_t>(1, rows.size()));
      };
      double fm = 0, ft = 0, fr = 0, fs = 0, im = 0, it = 0, ir = 0, is = 0;
      stats(a, fm, ft, fr, fs);
      stats(b, im, it, ir, is);
      const std::string gap = g < gaps.size() ? std::to_string(gaps[g]) : "all";
      std::printf("%-4s %9.1f %9.1f %7.1f %7.2f/%-7.2f %7.2f/%-7.2f %6.0f/%.0f %%\n", gap.c_str(),
                  fm, im, im / fm, ft, it, fr, ir, fs, is);
    }
  }
  std::printf("\nStatus counts:\n");
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::array<std::size_t, 5> counts{};
    for (const auto& per_gap : results[m]) {
      for (const auto& p : per_gap) ++counts[static_cast<std::size_t>(p.o.status)];
    }
    std::printf("  %-26s", methods[m].name);
    for (std::size_t s = 0; s < counts.size(); ++s) {
      if (counts[s])
        std::printf(" %s %zu",
                    std::string(core::to_string(static_cast<core::StatusCode>(s))).c_str(),
                    counts[s]);
    }
    std::printf("   (%.1f s for all pairs)\n", method_s[m]);
  }
  std::printf("\n");
}

// ---- (2) Stanford bunny ----------------------------------------------------------------------

// Nearest-neighbour distances by a uniform grid (for the residual at the ground truth).
class Grid {
 public:
  Grid(const std::vector<Eigen::Vector3f>& points, double cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(i);
  }
  // Distance to the nearest point, or +inf beyond one cell.
  [[nodiscard]] double nearest(const Eigen::Vector3f& p) const {
    const auto c = coords(p);
    double best = std::numeric_limits<double>::infinity();
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second)
            best = std::min(best, static_cast<double>((points_[i] - p).norm()));
        }
      }
    }
    return best <= cell_ ? best : std::numeric_limits<double>::infinity();
  }

 private:
  [[nodiscard]] std::array<std::int64_t, 3> coords(const Eigen::Vector3f& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)),
            static_cast<std::int64_t>(std::floor(p.y() / cell_)),
            static_cast<std::int64_t>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto u = [](std::int64_t v) {
      return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffULL;
    };
    return u(x) | (u(y) << 21) | (u(z) << 42);
  }
  [[nodiscard]] std::uint64_t key(const Eigen::Vector3f& p) const {
    const auto c = coords(p);
    return pack(c[0], c[1], c[2]);
  }
  const std::vector<Eigen::Vector3f>& points_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

void bunny(const std::vector<double>& max_correspondences_m) {
  const std::filesystem::path folder = data_dir() / "stanford_bunny" / "data";
  if (!std::filesystem::exists(folder / "bun.conf")) {
    std::printf("Stanford bunny: %s absent (set WSM_DATA_DIR): skipped\n\n",
                folder.string().c_str());
    return;
  }
  const auto conf = test::read_bunny_conf(folder / "bun.conf");
  const std::vector<std::string> names = {"bun000", "bun045", "bun090",
                                          "bun180", "bun270", "bun315"};
  std::map<std::string, core::Cloud> scans;
  for (const auto& n : names) scans[n] = io::read_ply_cloud(folder / (n + ".ply"));
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"bun000", "bun045"}, {"bun045", "bun090"}, {"bun090", "bun180"},
      {"bun180", "bun270"}, {"bun270", "bun315"}, {"bun000", "bun315"}};
  const std::vector<core::Pose> perturbations = {test::perturbation({1, 0, 0}, 5, {0, 1, 0}, 5),
                                                 test::perturbation({0, 1, 0}, 5, {0, 0, 1}, 5),
                                                 test::perturbation({0, 0, 1}, 5, {1, 0, 0}, 5),
                                                 test::perturbation({1, 1, 1}, 5, {1, -1, 1}, 5)};

  std::printf("== Stanford bunny: %zu scans (", names.size());
  for (const auto& n : names) std::printf("%s%zu", n == names.front() ? "" : ", ", scans[n].size());
  std::printf(" points); ICP %d iterations at most, up to %zu source points\n", 50,
              registration::IcpParams{}.max_source_points);
  std::printf(
      "Ground truth from bun.conf (quaternion conjugated). overlap = share of the source's points "
      "within 2 mm of "
      "the\ntarget at the ground truth; resid = their median distance. GT+5deg: the ground truth "
      "perturbed by 5 deg "
      "and 5 mm\nabout four axes (median, and worst, error over the four); succ = t < 2 mm and r < "
      "1 deg.\n");
  for (const double max_correspondence_m : max_correspondences_m) {
    std::printf("\nICP max correspondence %.0f mm\n", max_correspondence_m * 1000);
    std::printf("%-15s %7s %6s %11s %-15s | %-14s %5s %8s %8s %7s | %9s %9s %9s %4s\n",
                "target-source", "overlap", "resid", "GT motion", "method", "from identity",
                "iters", "t mm", "r deg", "ms", "GT+5 t mm", "r deg", "worst mm", "succ");
    for (const auto& [a, b] : pairs) {
      const core::Pose truth = test::relative_pose(conf.at(a + ".ply"), conf.at(b + ".ply"));
      const core::Cloud& target = scans[a];
      const core::Cloud& source = scans[b];
      // Overlap and residual at the ground truth.
      const Grid grid(target.positions, 0.002);
      std::vector<double> d;
      std::size_t finite = 0;
      for (std::size_t i = 0; i < source.size(); ++i) {
        if (!source.is_finite(i)) continue;
        ++finite;
        const double nn = grid.nearest((truth * source.positions[i].cast<double>()).cast<float>());
        if (std::isfinite(nn)) d.push_back(nn);
      }
      const double overlap =
          static_cast<double>(d.size()) / static_cast<double>(std::max<std::size_t>(1, finite));
      char motion[32];
      std::snprintf(motion, sizeof motion, "%.0fdeg %.0fmm",
                    core::rotation_error_rad(truth, core::Pose::Identity()) * kRadToDeg,
                    truth.translation().norm() * 1000);
      for (const auto icp_method :
           {registration::IcpMethod::point_to_point, registration::IcpMethod::point_to_plane}) {
        RegisterParams p;
        p.method = Method::icp;
        p.icp.method = icp_method;
        p.icp.max_iterations = 50;
        p.icp.max_correspondence_m = max_correspondence_m;
        const registration::RegistrationView ta{.cloud = &target}, sb{.cloud = &source};
        const Outcome id = run(ta, sb, p, truth, core::Pose::Identity());
        std::vector<double> t, r;
        std::size_t good = 0;
        for (const core::Pose& dp : perturbations) {
          const Outcome o = run(ta, sb, p, truth, dp * truth);
          t.push_back(o.t_err_m * 1000);
          r.push_back(o.r_err_rad * kRadToDeg);
          good += o.t_err_m < 0.002 && o.r_err_rad * kRadToDeg < 1.0;
        }
        const bool first = icp_method == registration::IcpMethod::point_to_point;
        char ov[16] = "", res[16] = "";
        if (first) {
          std::snprintf(ov, sizeof ov, "%.0f%%", 100 * overlap);
          std::snprintf(res, sizeof res, "%.2f", median(d) * 1000);
        }
        std::printf(
            "%-15s %7s %6s %11s %-15s | %-14s %5d %8.1f %8.2f %7.1f | %9.2f %9.2f %9.2f %2zu/%zu\n",
            first ? (a + "-" + b).c_str() : "", ov, res, first ? motion : "",
            first ? "point-to-point" : "point-to-plane",
            std::string(core::to_string(id.status)).c_str(), id.r.iterations, id.t_err_m * 1000,
            id.r_err_rad * kRadToDeg, id.ms, median(t), median(r), quantile(t, 1.0), good,
            perturbations.size());
      }
    }
  }
  std::printf("\n");
}

// ---- (3) bad inputs --------------------------------------------------------------------------

const char* method_name(Method m) {
  switch (m) {
    case Method::features:
      return "features";
    case Method::icp:
      return "icp";
    case Method::features_icp:
      return "features+icp";
  }
  return "?";
}

int bad_inputs() {
  std::printf(
      "== Bad inputs (synthetic views: three faces and a sphere 1 m ahead, random SIFT-like "
      "descriptors)\n");
  std::printf("%-18s %-13s %-15s %-15s %10s %10s %7s %s\n", "case", "method", "expected", "status",
              "|t| m", "|r| rad", "ms", "");
  int failures = 0;
  for (const test::BadInputCase& c : test::bad_input_cases()) {
    RegisterParams p;
    p.method = c.method;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const RegistrationResult r =
          registration::register_views(c.target->view(), c.source->view(), p);
      const double ms = test::elapsed_ms(t0);
      const double t = r.T_target_source.translation().norm();
      const double rot = core::rotation_error_rad(r.T_target_source, core::Pose::Identity());
      const bool status_ok = r.status == c.expected;
      const bool pass = status_ok && (!c.expect_identity || (t < 1e-4 && rot < 1e-4));
      failures += !pass;
      std::printf("%-18s %-13s %-15s %-15s %10.2g %10.2g %7.2f %s\n", c.name.c_str(),
                  method_name(c.method), std::string(core::to_string(c.expected)).c_str(),
                  std::string(core::to_string(r.status)).c_str(), t, rot, ms,
                  !pass                    ? "UNEXPECTED"
                  : r.status == c.expected ? "ok"
                                           : "accepted (see below)");
    } catch (const std::exception& e) {
      ++failures;
      std::printf("%-18s %-13s %-15s threw: %s  UNEXPECTED\n", c.name.c_str(),
                  method_name(c.method), std::string(core::to_string(c.expected)).c_str(),
                  e.what());
    }
  }
  // A view without the input the method needs: invalid_argument.
  const test::SyntheticView v = test::synthetic_view(Eigen::Vector3f::Zero(), 1);
  struct Missing {
    const char* name;
    Method method;
    registration::RegistrationView source;
  };
  const Missing missing[] = {{"no keypoint set", Method::features, {.cloud = &v.cloud}},
                             {"no cloud", Method::icp, {.keypoints = &v.keypoints}}};
  for (const Missing& m : missing) {
    RegisterParams p;
    p.method = m.method;
    try {
      (void)registration::register_views(v.view(), m.source, p);
      ++failures;
      std::printf("%-18s %-13s %-15s no exception  UNEXPECTED\n", m.name, method_name(m.method),
                  "invalid_argument");
    } catch (const std::invalid_argument& e) {
      std::printf("%-18s %-13s %-15s threw invalid_argument: %s  ok\n", m.name,
                  method_name(m.method), "invalid_argument", e.what());
    }
  }
  std::printf("%d unexpected.\n\n", failures);
  return failures;
}

std::vector<double> parse_list(const char* s) {
  std::vector<double> out;
  const std::string str(s);
  std::size_t at = 0;
  while (at < str.size()) {
    const std::size_t comma = std::min(str.find(',', at), str.size());
    out.push_back(std::stod(str.substr(at, comma - at)));
    at = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t step = 3;
  std::vector<std::size_t> gaps = {1, 5, 10, 20, 30};
  bool do_seven = true, do_bunny = true;
  std::vector<double> bunny_corr = {0.005, 0.01, 0.05};
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--step") == 0 && has_value) {
      step = std::max<std::size_t>(1, static_cast<std::size_t>(std::stoul(argv[++i])));
    } else if (std::strcmp(argv[i], "--gaps") == 0 && has_value) {
      gaps.clear();
      for (double g : parse_list(argv[++i]))
        gaps.push_back(static_cast<std::size_t>(std::max(1.0, g)));
    } else if (std::strcmp(argv[i], "--bunny-max-correspondence") == 0 && has_value) {
      bunny_corr = parse_list(argv[++i]);
    } else if (std::strcmp(argv[i], "--no-sevenscenes") == 0) {
      do_seven = false;
    } else if (std::strcmp(argv[i], "--no-bunny") == 0) {
      do_bunny = false;
    } else {
      std::fprintf(stderr,
                   "usage: eval_registration [--step N] [--gaps 1,5,10,20,30] "
                   "[--bunny-max-correspondence 0.005,0.01,0.05]\n"
                   "                         [--no-sevenscenes] [--no-bunny]\n");
      return 2;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (do_seven) seven_scenes(step, gaps);
  if (do_bunny) bunny(bunny_corr);
  const int failures = bad_inputs();
  std::printf("total %.1f s\n", test::elapsed_ms(t0) / 1000);
  return failures == 0 ? 0 : 1;
}
