// SPDX-License-Identifier: BSD-3-Clause
// Recognition against the simulator's ground truth (issue 5's evaluation): cluttered scenes
// with RGB-D and stereo, a distance sweep as in seed 001 Table II, and the ablations (triangle
// constraint, search-space reduction), all in one run. Prints the tables of the closing note.
//   eval_recognition [--scenes N]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>

#include "support/recognition_eval.h"

using namespace wsm;

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// A view of the scene's target from `distance`, azimuth and elevation varied by the seed.
core::Pose eval_pose(const sim::Scene& s, std::uint64_t seed, double distance) {
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  const double az = -std::numbers::pi / 2 + 0.5 * std::sin(1.7 * static_cast<double>(seed));
  const double el = 0.65 + 0.25 * std::fabs(std::cos(2.3 * static_cast<double>(seed)));
  return sim::views_around(t, 1, distance, el, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

struct Totals {
  int objects = 0, detected = 0, partial = 0, partial_detected = 0, fp = 0, views = 0;
  std::vector<double> t_err, r_err, total_ms, keypoints_ms;
};

// False matches among a detection's verified matches: the model feature, placed at the true
// pose, lands more than 2 cm from the scene keypoint.
std::vector<double> scale_ratios;  // metric scale scene / model of the true verified matches

int false_matches(const recognize::Detection& d, const recognize::ObjectDatabase& db, const features::KeypointSet& keys,
                  const core::Pose& gt) {
  int bad = 0;
  const auto& f = db.objects[static_cast<std::size_t>(d.model_index)].features;
  for (std::size_t i = 0; i < d.keypoints.size(); ++i) {
    const Eigen::Vector3d q = gt * f.keypoints[d.features[i]].position.cast<double>();
    if ((q - keys.keypoints[d.keypoints[i]].position.cast<double>()).norm() > 0.02) {
      ++bad;
    } else if (f.keypoints[d.features[i]].metric_scale > 0) {
      scale_ratios.push_back(keys.keypoints[d.keypoints[i]].metric_scale / f.keypoints[d.features[i]].metric_scale);
    }
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 20;
  bool sweep = true;
  recognize::BuildParams build;
  recognize::RecognizeParams rp;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--scenes") == 0 && has_value) scenes = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--contrast") == 0 && has_value) build.sift.contrast_threshold = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--views") == 0 && has_value) build.views = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--far-views") == 0) build.distances_m = {0.6, 1.2};
    else if (std::strcmp(argv[i], "--no-sweep") == 0) sweep = false;
    else if (std::strcmp(argv[i], "--min-matches") == 0 && has_value) rp.min_matches = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--scale-ratio") == 0 && has_value) rp.max_scale_ratio = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: eval_recognition [--scenes N] [--contrast C] [--views V] [--min-matches M] [--no-sweep]\n");
      return 2;
    }
  }
  const features::SiftParams sift = build.sift;
  auto t0 = std::chrono::steady_clock::now();
  const recognize::ObjectDatabase& db = test::catalog_database(build);
  std::size_t features = 0;
  double tallest = 0;
  for (const auto& e : db.objects) {
    features += e.features.size();
    tallest = std::max(tallest, e.height_m + 0.02);
  }
  std::printf("database: %zu objects, %zu features, built in %.1f s\n", db.objects.size(), features, ms_since(t0) / 1e3);
  const recognize::Recognizer rec(db, rp);
  recognize::RecognizeParams no_tri = rp;
  no_tri.triangle_constraint = false;
  const recognize::Recognizer rec_no_tri(db, no_tri);

  for (const sim::SensorKind kind : {sim::SensorKind::rgbd, sim::SensorKind::stereo}) {
    Totals all, ablate;
    std::vector<double> with_space_ms, without_space_ms, kept_fraction, match_ms, verify_ms, pose_ms, searched;
    int false_with = 0, false_without = 0, verified_with = 0, verified_without = 0;
    std::vector<double> t_err_without;
    for (int s = 1; s <= scenes; ++s) {
      const sim::Scene scene = sim::generate_scene({.seed = static_cast<std::uint64_t>(s), .known_objects = 4, .clutter_objects = 4});
      render::Renderer renderer;
      sim::SceneRenderer sr(renderer, scene);
      const core::Pose pose = eval_pose(scene, static_cast<std::uint64_t>(s), 0.7 + 0.3 * ((s * 7) % 5) / 4.0);
      const test::EvalView v = test::simulate_eval_view(sr, scene, pose, kind, static_cast<std::uint64_t>(100 + s), sift);
      const std::vector<std::uint32_t> space = test::eval_search_space(v, tallest);
      kept_fraction.push_back(v.keys.empty() ? 0 : static_cast<double>(space.size()) / static_cast<double>(v.keys.size()));
      recognize::SceneInput in{&v.keys, &space, &v.cloud, v.frame.camera};
      auto t1 = std::chrono::steady_clock::now();
      const recognize::Recognition r = rec.recognize(in);
      with_space_ms.push_back(ms_since(t1));
      match_ms.push_back(r.stats.match_ms);
      verify_ms.push_back(r.stats.verify_ms);
      pose_ms.push_back(r.stats.pose_ms);
      searched.push_back(static_cast<double>(r.stats.keypoints));
      recognize::SceneInput in_all{&v.keys, nullptr, &v.cloud, v.frame.camera};
      t1 = std::chrono::steady_clock::now();
      const recognize::Recognition r_all = rec.recognize(in_all);
      without_space_ms.push_back(ms_since(t1));
      const recognize::Recognition r_no = rec_no_tri.recognize(in);
      all.keypoints_ms.push_back(v.keypoints_ms);
      const test::ViewOutcome o = test::score_view(scene, v, r);
      const test::ViewOutcome o_no = test::score_view(scene, v, r_no);
      all.fp += o.false_positives;
      ablate.fp += o_no.false_positives;
      for (std::size_t i = 0; i < o.objects.size(); ++i) {
        const test::ObjectOutcome& oc = o.objects[i];
        if (oc.visible >= 0.5 && oc.pixels >= 1000) {
          ++all.objects;
          all.detected += oc.detected;
          if (oc.visible < 0.9) {
            ++all.partial;
            all.partial_detected += oc.detected;
          }
          if (oc.detected && oc.distance_m <= 1.0) {
            all.t_err.push_back(oc.translation_error_m);
            all.r_err.push_back(oc.rotation_error_deg);
          }
          if (!oc.detected) {
            std::printf("  missed: scene %d %s visible %.2f (%zu px) at %.2f m\n", s, oc.model.c_str(), oc.visible, oc.pixels,
                        oc.distance_m);
          }
          const test::ObjectOutcome& on = o_no.objects[i];
          ablate.objects += 1;
          ablate.detected += on.detected;
          if (on.detected && on.distance_m <= 1.0) ablate.t_err.push_back(on.translation_error_m);
        }
      }
      // False matches surviving verification, with and without the triangle constraint.
      const core::Pose T_cw = v.frame.T_world_camera.inverse();
      for (const auto& [res, bad, total] : {std::tuple{&r, &false_with, &verified_with},
                                            std::tuple{&r_no, &false_without, &verified_without}}) {
        for (const recognize::Detection& d : res->detections) {
          for (const sim::SceneObject& ob : scene.objects) {
            const core::Pose gt = T_cw * ob.T_world_object;
            if (ob.model == d.model && core::translation_error_m(d.T_scene_object, gt) < 0.1) {
              *bad += false_matches(d, db, v.keys, gt);
              *total += static_cast<int>(d.keypoints.size());
              break;
            }
          }
        }
      }
      (void)r_all;
    }
    const char* name = kind == sim::SensorKind::rgbd ? "RGB-D" : "stereo";
    std::printf("\n%s, %d cluttered scenes (4 known + 4 unknown objects, camera 0.7-1.0 m):\n", name, scenes);
    std::printf("  detection rate (>= 50%% visible, >= 1000 px): %d / %d = %.3f; partially occluded (50-90%%): %d / %d\n", all.detected,
                all.objects, all.objects ? static_cast<double>(all.detected) / all.objects : 0.0, all.partial_detected,
                all.partial);
    std::printf("  median pose error <= 1 m: %.1f mm, %.2f deg (n = %zu); false positives: %d\n",
                1e3 * test::median_of(all.t_err), test::median_of(all.r_err), all.t_err.size(), all.fp);
    std::printf("  keypoints median %.1f ms; recognition median %.1f ms with search space (%.0f%% of keypoints kept), "
                "%.1f ms without\n",
                test::median_of(all.keypoints_ms), test::median_of(with_space_ms), 100 * test::median_of(kept_fraction),
                test::median_of(without_space_ms));
    std::printf("  stages (medians): match %.1f ms, verify %.1f ms, pose %.1f ms for %.0f keypoints searched\n",
                test::median_of(match_ms), test::median_of(verify_ms), test::median_of(pose_ms), test::median_of(searched));
    std::printf("  ablation, no triangle constraint: detection %d / %d, false positives %d, median error %.1f mm; false "
                "matches among verified: %d / %d with the constraint, %d / %d without\n",
                ablate.detected, ablate.objects, ablate.fp, 1e3 * test::median_of(ablate.t_err), false_with, verified_with,
                false_without, verified_without);
    if (!scale_ratios.empty()) {
      std::sort(scale_ratios.begin(), scale_ratios.end());
      auto q = [&](double f) { return scale_ratios[static_cast<std::size_t>(f * static_cast<double>(scale_ratios.size() - 1))]; };
      std::printf("  metric scale ratio (scene / model) of true verified matches: 1%% %.2f, 5%% %.2f, 50%% %.2f, 95%% %.2f, "
                  "99%% %.2f\n", q(0.01), q(0.05), q(0.5), q(0.95), q(0.99));
      scale_ratios.clear();
    }
  }

  // Distance sweep (seed 001 Table II): the target seen from 0.5 to 2.6 m.
  if (!sweep) return 0;
  std::printf("\ndistance sweep (target of scenes 1-5, RGB-D | stereo): distance, detected, median verified matches\n");
  for (double dist = 0.5; dist <= 2.61; dist += 0.3) {
    std::printf("  %.1f m:", dist);
    for (const sim::SensorKind kind : {sim::SensorKind::rgbd, sim::SensorKind::stereo}) {
      int det = 0, n = 0;
      std::vector<int> m;
      for (int s = 1; s <= 5; ++s) {
        const sim::Scene scene = sim::generate_scene({.seed = static_cast<std::uint64_t>(s), .known_objects = 4, .clutter_objects = 4});
        render::Renderer renderer;
        sim::SceneRenderer sr(renderer, scene);
        const test::EvalView v = test::simulate_eval_view(sr, scene, eval_pose(scene, static_cast<std::uint64_t>(s), dist), kind,
                                                          static_cast<std::uint64_t>(200 + s), sift);
        const recognize::Recognition r = rec.recognize({&v.keys, nullptr, &v.cloud, v.frame.camera});
        const test::ViewOutcome o = test::score_view(scene, v, r);
        for (const test::ObjectOutcome& oc : o.objects) {
          if (oc.model != scene.target().model) continue;
          ++n;
          det += oc.detected;
          m.push_back(oc.matches);
          break;
        }
      }
      std::printf("  %s %d/%d, %d matches", kind == sim::SensorKind::rgbd ? "rgbd" : "| stereo", det, n, test::median_of(m));
    }
    std::printf("\n");
  }
  return 0;
}
