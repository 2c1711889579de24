// SPDX-License-Identifier: BSD-3-Clause
// Multi-view fusion (issue 7) against the simulator's ground truth: sequences of 5 views around
// the target (seed 000 §3.4), registered into one model by SIFT + planes (features+icp,
// features) or by ICP from the previous view's pose, known objects merged across views. Prints,
// per sensor and method: registration error per view, the fused target pose's error (the seed's
// "depth error": along the first camera's optical axis, and in full), the other objects', and
// the model table plane's. Not a Google Benchmark: prints tables.
//
//   eval_fusion [scenes=10]
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/recognition_eval.h"
#include "wsm/registration/model_registrar.h"
#include "wsm/scene/object_fusion.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

using namespace wsm;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double maximum(const std::vector<double>& v) { return v.empty() ? -1 : *std::max_element(v.begin(), v.end()); }
double deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }

struct Tally {
  std::vector<double> view_cm, view_deg;          // registration, views 2-5
  std::vector<double> target_depth_mm, target_mm, target_deg;  // fused target pose
  std::vector<double> single_depth_mm, single_mm;  // the target from the first view alone
  std::vector<double> object_mm;                  // every fused known object matched to the truth
  std::vector<double> plane_deg, plane_mm;        // the model's table plane
  int views = 0, registered = 0, targets = 0, target_found = 0, objects = 0, objects_found = 0, extra = 0;
  std::vector<double> ms;                         // registration per view
};

void run(sim::SensorKind kind, registration::Method method, int scenes, const recognize::Recognizer& rec, Tally& t) {
  for (int seed = 1; seed <= scenes; ++seed) {
    const sim::Scene scene = sim::generate_scene({.seed = static_cast<std::uint64_t>(seed), .known_objects = 4, .clutter_objects = 3});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const Eigen::Vector3d target = scene.target().T_world_object.translation();
    const std::vector<core::Pose> poses = sim::views_around(target, 5, 0.8, 0.75, 1.05, target + Eigen::Vector3d(0, -1, 0));
    registration::ModelRegistrarParams mp;
    mp.registration.method = method;
    registration::ModelRegistrar model(mp);
    std::vector<scene::FusedObject> fused;
    std::optional<core::Pose> single;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      test::EvalView v = test::simulate_eval_view(sr, scene, poses[i], kind, static_cast<std::uint64_t>(seed) * 100 + i);
      const registration::PreparedView pv = registration::prepare_view(v.keys, std::move(v.cloud));
      const registration::ModelStep step = model.add(pv.view());
      ++t.views;
      if (i > 0) t.ms.push_back(step.result.timing.total_ms);
      if (!step.registered) continue;
      ++t.registered;
      const core::Pose truth = poses[0].inverse() * poses[i];
      const core::Pose E = truth.inverse() * step.T_world_view;
      if (i > 0) {
        t.view_cm.push_back(E.translation().norm() * 100);
        t.view_deg.push_back(deg(E.linear()));
      }
      const recognize::Recognition r = rec.recognize({.keypoints = &pv.keypoints, .cloud = &pv.cloud, .camera = v.frame.camera});
      scene::merge_detections(fused, r.detections, step.T_world_view);
      if (i == 0) {
        for (const auto& d : r.detections) {
          if (d.model == scene.target().model &&
              (poses[0] * d.T_scene_object.translation() - target).norm() < 0.05) {
            single = poses[0] * d.T_scene_object;
          }
        }
      }
    }
    // Model world = first camera frame: the truth world is poses[0] · model.
    const Eigen::Vector3d axis = poses[0].linear().col(2);
    for (const sim::SceneObject& o : scene.objects) {
      if (!o.known) continue;
      ++t.objects;
      t.targets += o.target ? 1 : 0;
      const scene::FusedObject* best = nullptr;
      double best_d = 0.05;
      for (const auto& f : fused) {
        const double d = ((poses[0] * f.T_world_object).translation() - o.T_world_object.translation()).norm();
        if (f.model == o.model && d < best_d) {
          best_d = d;
          best = &f;
        }
      }
      if (best == nullptr) continue;
      ++t.objects_found;
      const core::Pose W = poses[0] * best->T_world_object;
      const Eigen::Vector3d e = W.translation() - o.T_world_object.translation();
      t.object_mm.push_back(e.norm() * 1000);
      if (o.target) {
        ++t.target_found;
        t.target_mm.push_back(e.norm() * 1000);
        t.target_depth_mm.push_back(std::abs(e.dot(axis)) * 1000);
        t.target_deg.push_back(deg(o.T_world_object.linear().transpose() * W.linear()));
        if (single) {
          const Eigen::Vector3d es = single->translation() - o.T_world_object.translation();
          t.single_mm.push_back(es.norm() * 1000);
          t.single_depth_mm.push_back(std::abs(es.dot(axis)) * 1000);
        }
      }
    }
    // Fused objects that match nothing in the truth.
    for (const auto& f : fused) {
      const Eigen::Vector3d p = (poses[0] * f.T_world_object).translation();
      bool real = false;
      for (const sim::SceneObject& o : scene.objects) real |= o.model == f.model && (o.T_world_object.translation() - p).norm() < 0.05;
      t.extra += real ? 0 : 1;
    }
    // The table: the model plane with most views, against the truth at the target.
    const planes::TrackedPlane* table = nullptr;
    for (const auto& p : model.planes()) {
      if (table == nullptr || p.views > table->views) table = &p;
    }
    if (table != nullptr) {
      const Eigen::Vector3d n = poses[0].linear() * table->plane.normal;
      const double d = table->plane.offset - n.dot(poses[0].translation());
      const Eigen::Vector3d on_truth = scene.table_plane.project(target);
      t.plane_deg.push_back(std::acos(std::min(1.0, std::abs(n.dot(scene.table_plane.normal)))) * 180 / M_PI);
      t.plane_mm.push_back(std::abs(n.dot(on_truth) + d) * 1000);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int scenes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const recognize::Recognizer rec(test::catalog_database());
  std::printf("%d scenes x 5 views (0.8 m from the target, 15 deg apart), 4 known objects + 3 clutter each\n\n", scenes);
  std::printf("%-7s %-13s %9s %17s %17s %19s %15s %13s %15s %13s %8s\n", "sensor", "method", "registered",
              "view err cm med/max", "view err deg med/max", "target depth mm med/max", "target mm med", "target deg med",
              "1-view depth mm", "objects mm med", "found");
  for (const sim::SensorKind kind : {sim::SensorKind::rgbd, sim::SensorKind::stereo}) {
    for (const registration::Method method :
         {registration::Method::features_icp, registration::Method::features, registration::Method::icp}) {
      Tally t;
      run(kind, method, scenes, rec, t);
      std::printf("%-7s %-13s %4d/%-4d %8.2f/%-8.2f %8.2f/%-8.2f %9.1f/%-9.1f %15.1f %13.2f %15.1f %13.1f %3d/%-3d+%d\n",
                  kind == sim::SensorKind::rgbd ? "rgbd" : "stereo", std::string(registration::to_string(method)).c_str(),
                  t.registered, t.views, median(t.view_cm), maximum(t.view_cm), median(t.view_deg), maximum(t.view_deg),
                  median(t.target_depth_mm), maximum(t.target_depth_mm), median(t.target_mm), median(t.target_deg),
                  median(t.single_depth_mm), median(t.object_mm), t.objects_found, t.objects, t.extra);
      std::printf("        table plane: median %.2f deg, %.1f mm at the target; registration per view median %.1f ms; "
                  "targets fused %d/%d\n",
                  median(t.plane_deg), median(t.plane_mm), median(t.ms), t.target_found, t.targets);
    }
  }
  return 0;
}
