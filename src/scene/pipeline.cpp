// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/scene/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/scene/object_confidence.h"
#include "wsm/sensing/stereo.h"

namespace wsm::scene {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

[[noreturn]] void fail(const std::string& view, const std::string& what) {
  throw std::invalid_argument("wsm::scene::ModelBuilder::add_view: view " + view + ": " + what);
}

// At most this many obstacle points (world) are kept for estimating the locality sphere: an
// even subsample is enough for its quantile of distances.
constexpr std::size_t kLocalitySamples = 200000;

// What the model keeps of each fused object besides FusedObject's sums.
struct ObjectTrack {
  int first_view = -1, last_view = -1;
  double best_rmse_m = std::numeric_limits<double>::infinity();
};

registration::ModelRegistrarParams registrar_params(const PipelineParams& p) {
  registration::ModelRegistrarParams r = p.registration;
  if (!(p.kinematics_gate_m >= 0) || !std::isfinite(p.kinematics_gate_m)) {
    throw std::invalid_argument("wsm::scene::ModelBuilder: kinematics_gate_m must be finite and >= 0, got " +
                                std::to_string(p.kinematics_gate_m));
  }
  if (p.use_camera_poses && r.registration.features.guess_gate_m == 0) r.registration.features.guess_gate_m = p.kinematics_gate_m;
  return r;
}

}  // namespace

struct ModelBuilder::Impl {
  PipelineParams params;
  TargetChoice target;
  int target_model = -1;
  std::unique_ptr<recognize::Recognizer> recognizer;
  std::unique_ptr<recognize::CadRecognizer> cad;  ///< the database's textureless models, when any
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<SelfFilter> filter;
  std::vector<render::MeshId> meshes;  ///< database meshes in the renderer
  double object_height_m = 0;          ///< search-space height: the tallest database object + 2 cm
  registration::ModelRegistrar registrar;
  std::vector<FusedObject> objects;
  std::vector<ObjectTrack> tracks;
  std::unique_ptr<octree::OctreeBuilder> octree;
  std::optional<VoxelPoints> unknown_points;  ///< the obstacle points on voxels, for the clusters
  std::vector<Eigen::Vector3f> obstacle_sample;
  std::size_t obstacle_seen = 0;
  Eigen::Vector3d obstacle_sum = Eigen::Vector3d::Zero();
  std::vector<ModelView> views;
  std::vector<int> registrar_views;  ///< the view index of each view given to the registrar
  int octree_first = -1, octree_last = -1, octree_views = 0;
  std::optional<core::Plane> first_table;  ///< world frame: the first view's table
  bool world_is_input = false;  ///< the first view was placed at its input pose (world +z up)
  bool finished = false;

  Impl(recognize::ObjectDatabase db, const TargetChoice& t, const PipelineParams& p)
      : params(p), target(t), registrar(registrar_params(p)) {
    params.octree.validate("wsm::scene::ModelBuilder");
    if (!(params.locality_radius_m >= 0) || !std::isfinite(params.locality_radius_m)) {
      throw std::invalid_argument("wsm::scene::ModelBuilder: locality_radius_m must be finite and >= 0, got " +
                                  std::to_string(params.locality_radius_m));
    }
    if (target.point && !target.point->allFinite()) {
      throw std::invalid_argument("wsm::scene::ModelBuilder: the target point must be finite");
    }
    if (!target.model.empty()) {
      target_model = db.find(target.model);
      if (target_model < 0) {
        std::string names;
        for (const auto& e : db.objects) names += (names.empty() ? "" : ", ") + e.name;
        throw std::invalid_argument("wsm::scene::ModelBuilder: the target " + target.model +
                                    " is not in the object database (" + (names.empty() ? "empty" : names) + ")");
      }
    }
    for (const auto& e : db.objects) object_height_m = std::max(object_height_m, e.height_m + 0.02);
    if (params.unknown_objects) {
      if (!(params.clusters.voxel_m > 0)) {
        throw std::invalid_argument("wsm::scene::ModelBuilder: clusters.voxel_m must be > 0 with unknown_objects (the views' "
                                    "points are kept on its voxels), got " + std::to_string(params.clusters.voxel_m));
      }
      if (!(params.cluster_target_distance_m >= 0) || !std::isfinite(params.cluster_target_distance_m)) {
        throw std::invalid_argument("wsm::scene::ModelBuilder: cluster_target_distance_m must be finite and >= 0, got " +
                                    std::to_string(params.cluster_target_distance_m));
      }
      unknown_points.emplace(VoxelPointsParams{params.clusters.voxel_m, params.unknown_max_voxels});
    }
    const std::vector<int> featureless = recognize::featureless_models(db);
    if (params.cad_matching && !featureless.empty()) {
      cad = std::make_unique<recognize::CadRecognizer>(db, featureless);
    }
    if (!db.objects.empty()) recognizer = std::make_unique<recognize::Recognizer>(std::move(db), params.recognition);
  }

  void ensure_filter() {
    if (filter || !recognizer) return;
    renderer = std::make_unique<render::Renderer>();
    for (const auto& e : recognizer->database().objects) meshes.push_back(renderer->add_mesh(e.mesh));
    filter = std::make_unique<SelfFilter>(*renderer, params.masking);
  }

  features::KeypointSet keypoints(PipelineView& v) const {
    const KeypointParams& k = params.keypoints;
    if (!v.right.empty()) {
      features::StereoMatchParams m = k.stereo;
      m.min_depth_m = k.min_depth_m;
      m.max_depth_m = k.max_depth_m;
      return features::stereo_keypoints(v.image, v.right, *v.camera, v.baseline_m, k.sift, m, &v.cloud);
    }
    if (v.image.empty() || !v.cloud.is_organized()) return {};
    features::DepthLiftParams lift = k.lift;
    lift.focal_px = v.camera ? v.camera->fx : 0.0;
    return features::rgbd_keypoints(v.image, v.cloud, k.sift, lift);
  }

  // Seed 000 §3.2: recognition searches the keypoints above the view's table, up to the
  // tallest known object. The table is chosen among the view's own planes.
  std::vector<std::uint32_t> search_space(const registration::PreparedView& pv, const ViewReport& r) const {
    std::vector<std::uint32_t> all;
    for (std::uint32_t i = 0; i < pv.keypoints.size(); ++i) {
      if (pv.keypoints.keypoints[i].position.allFinite()) all.push_back(i);
    }
    if (!params.reduce_search_space) return all;
    if (r.table < 0) return all;
    segment::SearchSpaceParams sp = params.search_space;
    if (object_height_m > 0) sp.max_height_m = object_height_m;
    std::vector<Eigen::Vector3f> positions;
    positions.reserve(pv.keypoints.size());
    for (const auto& k : pv.keypoints.keypoints) positions.push_back(k.position);
    const core::Plane plane = pv.planes[static_cast<std::size_t>(r.table)].plane;
    return segment::reduce_search_space(positions, std::span<const core::Plane>(&plane, 1), sp).kept;
  }

  void add_obstacle_points(const std::vector<Eigen::Vector3f>& points) {
    for (const Eigen::Vector3f& p : points) {
      obstacle_sum += p.cast<double>();
      ++obstacle_seen;
      if (obstacle_sample.size() < kLocalitySamples) {
        obstacle_sample.push_back(p);
      } else {
        // Deterministic reservoir: replace by a hash of the running count (no RNG state).
        const std::uint64_t h = (obstacle_seen * 0x9e3779b97f4a7c15ULL) >> 11;
        const std::uint64_t slot = h % obstacle_seen;
        if (slot < kLocalitySamples) obstacle_sample[slot] = p;
      }
    }
  }

  // The unknown objects' points: once a view has named a table, only those in the band where
  // objects on it can be (5 cm of slack each way for the model's own table, refined over the
  // views): the floor and the room around would otherwise fill most of the voxels.
  void add_unknown_points(const std::vector<Eigen::Vector3f>& points, int view) {
    if (!first_table) {
      unknown_points->add(points, view);
      return;
    }
    constexpr double kSlack_m = 0.05;
    std::vector<Eigen::Vector3f> band;
    band.reserve(points.size());
    for (const Eigen::Vector3f& p : points) {
      const double h = first_table->signed_distance(p.cast<double>());
      if (h >= -kSlack_m && h <= params.clusters.max_height_m + kSlack_m) band.push_back(p);
    }
    unknown_points->add(band, view);
  }

  ViewReport add(PipelineView v) {
    if (finished) throw std::logic_error("wsm::scene::ModelBuilder::add_view: called after finish");
    const auto t_view = Clock::now();
    ViewReport r;
    r.name = v.name;
    r.index = static_cast<int>(views.size());
    const bool stereo = !v.right.empty();
    if (stereo) {
      if (!v.camera) fail(v.name, "a stereo pair needs its camera (intrinsics)");
      if (!(v.baseline_m > 0) || !std::isfinite(v.baseline_m)) fail(v.name, "a stereo pair needs a baseline > 0");
      if (v.image.empty()) fail(v.name, "a stereo pair needs its left image");
    } else if (!v.image.empty() && !v.cloud.empty() && !v.cloud.is_organized()) {
      fail(v.name, "a cloud with an image must be organized (the image's pixel grid); it has " +
                       std::to_string(v.cloud.size()) + " points in one row");
    } else if (!v.image.empty() && v.cloud.is_organized() &&
               (static_cast<std::size_t>(v.image.width) != v.cloud.width || static_cast<std::size_t>(v.image.height) != v.cloud.height)) {
      fail(v.name, "the image (" + std::to_string(v.image.width) + "×" + std::to_string(v.image.height) +
                       ") and the cloud (" + std::to_string(v.cloud.width) + "×" + std::to_string(v.cloud.height) +
                       ") differ in size");
    }
    if (!stereo && v.camera && v.cloud.is_organized() &&
        (static_cast<std::size_t>(v.camera->width) != v.cloud.width || static_cast<std::size_t>(v.camera->height) != v.cloud.height)) {
      fail(v.name, "the camera (" + std::to_string(v.camera->width) + "×" + std::to_string(v.camera->height) +
                       ") and the cloud (" + std::to_string(v.cloud.width) + "×" + std::to_string(v.cloud.height) +
                       ") differ in size");
    }
    if (v.T_world_camera && !core::is_rigid(*v.T_world_camera)) fail(v.name, "its camera pose is not rigid");

    // Keypoints (stereo: the dense cloud first, which checks the sparse matches).
    auto t0 = Clock::now();
    if (stereo) {
      const KeypointParams& k = params.keypoints;
      v.cloud = sensing::stereo_to_cloud(v.image, v.right, *v.camera, v.baseline_m,
                                         sensing::StereoParams::for_depth_range(v.camera->fx, v.baseline_m,
                                                                                k.min_depth_m, k.max_depth_m));
    }
    features::KeypointSet keys = keypoints(v);
    r.timing.keypoints_ms = ms_since(t0);
    r.keypoints = keys.size();

    // Planes (seed 001 §III), with the view's camera for the depth reference.
    registration::PreparedView pv = registration::prepare_view(std::move(keys), std::move(v.cloud), params.planes, v.camera);
    r.timing.planes_ms = pv.planes_ms;
    r.camera = pv.camera;
    r.planes = pv.planes.size();
    for (std::size_t i = 0; i < pv.cloud.size(); ++i) r.measured_points += pv.cloud.is_finite(i) ? 1 : 0;

    // Registration into the model (seed 000 §3.4). A view without a finite point is not
    // registered and not given to the registrar: as its first view it would fix the world and
    // leave a model that no later view can register to.
    t0 = Clock::now();
    const std::optional<core::Pose> guess = params.use_camera_poses ? v.T_world_camera : std::nullopt;
    if (r.measured_points == 0) {
      r.step.result.status = core::StatusCode::too_few_points;
      r.step.T_world_view = guess.value_or(core::Pose::Identity());
      r.step.result.T_target_source = r.step.T_world_view;
    } else {
      if (registrar_views.empty()) world_is_input = guess.has_value();
      registrar_views.push_back(r.index);
      r.step = registrar.add(pv.view(), guess);
    }
    r.timing.registration_ms = ms_since(t0);
    views.push_back({v.name, r.step.T_world_view, r.step.registered, std::string(core::to_string(r.step.result.status)),
                     r.step.result.inliers, r.step.result.rmse_m});
    if (!r.step.registered) {
      r.timing.total_ms = ms_since(t_view);
      return r;
    }
    const core::Pose& T_world_view = r.step.T_world_view;

    // The view's table among its planes (seed 003 §IV-A): the recognizer's search space, and
    // the model's "table" when the world's up is not known.
    {
      segment::TableParams tp = params.table;
      if (world_is_input && !tp.up) tp.up = T_world_view.linear().transpose() * Eigen::Vector3d::UnitZ();
      r.table = segment::select_table(pv.planes, Eigen::Vector3d::Zero(), tp).index;
      if (r.table >= 0 && !first_table) {
        const core::Plane& p = pv.planes[static_cast<std::size_t>(r.table)].plane;
        const Eigen::Vector3d n = T_world_view.linear() * p.normal;
        first_table = core::Plane::from_point_normal(T_world_view * (-p.offset * p.normal), n);
      }
    }

    // Recognition in the reduced search space (seeds 000/001 §IV).
    std::vector<recognize::Detection> detections;
    if (recognizer && pv.keypoints.size() > 0) {
      t0 = Clock::now();
      const std::vector<std::uint32_t> search = search_space(pv, r);
      r.search_space = search.size();
      const recognize::Recognition rec = recognizer->recognize({&pv.keypoints, &search, &pv.cloud, pv.camera});
      detections = rec.detections;
      r.timing.recognition_ms = ms_since(t0);
    }
    // The view's depth image (camera frame), for CAD matching and masking: made once.
    std::optional<core::ImageF32> view_depth;
    // Textureless known objects by their CAD edges inside the table's object clusters (seed 003
    // §IV-B); a model SIFT found at the same place (3 cm) is not reported twice.
    if (cad && pv.camera && pv.cloud.is_organized() && r.table >= 0 && !v.image.empty()) {
      t0 = Clock::now();
      segment::TableSceneParams tp;
      tp.table = params.table;
      if (world_is_input && !tp.table.up) tp.table.up = T_world_view.linear().transpose() * Eigen::Vector3d::UnitZ();
      const segment::TableScene ts = segment::segment_table_scene(pv.cloud, pv.planes, tp, &*pv.camera);
      if (ts.table.index >= 0) {
        if (!view_depth) view_depth = core::depth_from_cloud(pv.cloud);
        const recognize::CadRecognition found =
            cad->recognize({.image = &v.image, .depth = &*view_depth, .camera = *pv.camera, .clusters = &ts.clusters,
                            .table = pv.planes[static_cast<std::size_t>(ts.table.index)].plane});
        const std::size_t sift = detections.size();
        for (const recognize::Detection& d : found.detections) {
          const bool twice = std::any_of(detections.begin(), detections.begin() + static_cast<std::ptrdiff_t>(sift),
                                         [&](const recognize::Detection& s) {
                                           return s.model_index == d.model_index &&
                                                  core::translation_error_m(s.T_scene_object, d.T_scene_object) < 0.03;
                                         });
          if (!twice) detections.push_back(d);
        }
      }
      r.timing.recognition_ms += ms_since(t0);
    }

    // Masking (seed 002 §V-B): what the recognized objects and the planes explain gives no
    // obstacle points, and a detection the sensor sees through is dropped.
    std::vector<std::uint8_t> keep(pv.cloud.size(), 1);
    for (const planes::ExtractedPlane& p : pv.planes) {
      for (const std::uint32_t i : p.inliers) keep[i] = 0;
    }
    std::optional<core::ImageF32> free_depth;
    if (!detections.empty() && pv.camera && pv.cloud.is_organized()) {
      t0 = Clock::now();
      ensure_filter();
      std::vector<MaskBody> bodies;
      for (std::size_t i = 0; i < detections.size(); ++i) {
        const auto& d = detections[i];
        bodies.push_back({MaskBody::Kind::object, static_cast<std::uint32_t>(i), T_world_view * d.T_scene_object,
                          meshes[static_cast<std::size_t>(d.model_index)]});
      }
      if (!view_depth) view_depth = core::depth_from_cloud(pv.cloud);
      const core::ImageF32& depth = *view_depth;
      std::vector<std::uint8_t> plane_inliers(keep.size());
      for (std::size_t i = 0; i < keep.size(); ++i) plane_inliers[i] = keep[i] == 0 ? 1 : 0;
      SelfFilterResult f = filter->filter(depth, *pv.camera, T_world_view, bodies, &plane_inliers);
      std::vector<recognize::Detection> consistent;
      for (const BodyCheck& b : f.bodies) {
        if (b.consistent) {
          consistent.push_back(detections[b.id]);
        } else {
          ++r.rejected_detections;
        }
      }
      detections = std::move(consistent);
      keep = std::move(f.keep);
      free_depth = std::move(f.free_depth);
      r.timing.masking_ms = ms_since(t0);
    }
    merge(detections, T_world_view, r.index);
    r.detections = std::move(detections);

    // The leftover points into the octree (seed 000 §3.3); the sphere is set at finish.
    if (pv.camera && pv.cloud.is_organized()) {
      t0 = Clock::now();
      octree::ObservedView ov = octree::make_view(pv.cloud, *pv.camera, T_world_view, keep);
      if (free_depth) ov.free_depth = std::move(*free_depth);
      r.obstacle_points = ov.points.size();
      add_obstacle_points(ov.points);
      if (unknown_points) add_unknown_points(ov.points, r.index);
      if (!octree) octree = std::make_unique<octree::OctreeBuilder>(params.octree, octree::LocalitySphere{});
      octree->add_view(ov);
      if (octree_first < 0) octree_first = r.index;
      octree_last = r.index;
      ++octree_views;
      r.timing.octree_ms = ms_since(t0);
    }
    r.timing.total_ms = ms_since(t_view);
    return r;
  }

  // Merges the view's detections and records which fused objects they touched.
  void merge(const std::vector<recognize::Detection>& detections, const core::Pose& T_world_view, int view) {
    std::vector<int> before;
    for (const FusedObject& o : objects) before.push_back(o.views);
    merge_detections(objects, detections, T_world_view, params.fusion);
    tracks.resize(objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const bool seen = i >= before.size() || objects[i].views > before[i];
      if (!seen) continue;
      if (tracks[i].first_view < 0) tracks[i].first_view = view;
      tracks[i].last_view = view;
    }
    // The best residual of each fused object: the detection nearest it of its model.
    for (const auto& d : detections) {
      const core::Pose T = T_world_view * d.T_scene_object;
      double best = params.fusion.merge_distance_m;
      int hit = -1;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const double dist = (objects[i].T_world_object.translation() - T.translation()).norm();
        if (objects[i].model_index == d.model_index && dist <= best) {
          best = dist;
          hit = static_cast<int>(i);
        }
      }
      if (hit >= 0) {
        ObjectTrack& t = tracks[static_cast<std::size_t>(hit)];
        t.best_rmse_m = std::min(t.best_rmse_m, d.rmse_m);
      }
    }
  }

  // The unknown objects (seed 002 §IV-B): the obstacle points' clusters on the model's table as
  // bounding volumes, after the recognized objects; and the target, when a point names one.
  void add_clusters(WorkspaceModel& m, int table, int& target_index, FinishReport& fr) const {
    ClusterObjectStats& st = fr.clusters;
    if (!unknown_points) {
      st.status.detail = "unknown objects are off (PipelineParams::unknown_objects)";
      return;
    }
    fr.unknown_voxels = unknown_points->voxels();
    fr.unknown_dropped = unknown_points->dropped();
    if (table < 0) {
      st.status.detail = "the model has no table to find objects on";
      return;
    }
    std::vector<core::Plane> others;
    for (std::size_t i = 0; i < m.planes.size(); ++i) {
      if (static_cast<int>(i) != table) others.push_back(m.planes[i].plane);
    }
    ClusterObjects found = cluster_objects(unknown_points->points(), m.planes[static_cast<std::size_t>(table)].plane,
                                           others, m.objects, static_cast<int>(m.objects.size()), params.clusters);
    st = std::move(found.stats);
    const std::size_t first = m.objects.size();
    for (ModelObject& o : found.objects) m.objects.push_back(std::move(o));
    if (!target.point || target_index >= 0) return;
    double nearest = params.cluster_target_distance_m;
    for (std::size_t i = first; i < m.objects.size(); ++i) {
      const ModelObject& o = m.objects[i];
      const double d = std::max(0.0, grasp::signed_distance(*o.volume, o.T_world_object.inverse() * *target.point));
      if (d <= nearest) {
        nearest = d;
        target_index = static_cast<int>(i);
      }
    }
  }

  // The view index of the registrar's view `i` (the registrar does not see views without points).
  int view_of(int i) const {
    return i >= 0 && static_cast<std::size_t>(i) < registrar_views.size() ? registrar_views[static_cast<std::size_t>(i)] : i;
  }

  WorkspaceModel finish(FinishReport* report) {
    if (finished) throw std::logic_error("wsm::scene::ModelBuilder::finish: called twice");
    finished = true;
    FinishReport fr;
    WorkspaceModel m;
    m.views = views;
    const auto& db = recognizer ? recognizer->database().objects : std::vector<recognize::ObjectEntry>{};

    // Objects, and the target among them.
    int target_index = -1;
    double best = 0;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const FusedObject& o = objects[i];
      ModelObject mo;
      mo.id = static_cast<int>(i);
      mo.name = o.model;
      mo.T_world_object = o.T_world_object;
      if (o.model_index >= 0 && static_cast<std::size_t>(o.model_index) < db.size()) {
        const recognize::ObjectEntry& e = db[static_cast<std::size_t>(o.model_index)];
        mo.mesh = e.mesh;
        mo.mesh.texture = {};  // the model keeps geometry only
        mo.mesh.uvs.clear();
        mo.access = e.access;
        mo.grasps = e.grasps;
      }
      const ObjectTrack& t = tracks[i];
      mo.provenance.source = "recognized";
      mo.provenance.first_view = t.first_view;
      mo.provenance.last_view = t.last_view;
      mo.provenance.views = o.views;
      mo.provenance.matches = static_cast<int>(std::lround(o.weight));
      mo.provenance.rmse_m = std::isfinite(t.best_rmse_m) ? t.best_rmse_m : 0.0;
      mo.provenance.confidence = object_confidence(mo.provenance.matches, mo.provenance.rmse_m, o.views);
      if (o.model_index == target_model && target_model >= 0 && o.weight > best) {
        best = o.weight;
        target_index = static_cast<int>(i);
      }
      m.objects.push_back(std::move(mo));
    }
    if (target.point && target_index < 0) {
      double nearest = 0.1;  // the object whose centre is within 10 cm of the point
      for (std::size_t i = 0; i < m.objects.size(); ++i) {
        const core::Bounds3 b = m.objects[i].mesh.bounds();
        const double d = (m.objects[i].T_world_object * (0.5 * (b.min + b.max)) - *target.point).norm();
        if (d < nearest) {
          nearest = d;
          target_index = static_cast<int>(i);
        }
      }
    }

    // Planes: the registrar's tracked planes with their bounds. With the input's world (+z up),
    // the horizontal plane nearest below the target (or the largest) is the table.
    const auto& tracked = registrar.planes();
    int table = -1;
    if (world_is_input) {
      std::optional<Eigen::Vector3d> centre = target.point;
      if (target_index >= 0) centre = m.objects[static_cast<std::size_t>(target_index)].T_world_object.translation();
      double score = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < tracked.size(); ++i) {
        const core::Plane& p = tracked[i].plane;
        if (std::abs(p.normal.z()) < std::cos(15.0 * M_PI / 180.0)) continue;
        double s = static_cast<double>(static_cast<std::size_t>(tracked[i].statistics.count));
        if (centre) {
          const double height = p.signed_distance(*centre) * (p.normal.z() > 0 ? 1.0 : -1.0);
          if (height < -0.02) continue;  // above the target
          s = -height;
        }
        if (s > score) {
          score = s;
          table = static_cast<int>(i);
        }
      }
    }
    std::optional<Eigen::Vector3d> first_camera;
    for (const ModelView& v : views) {
      if (v.registered && !first_camera) first_camera = v.T_world_camera.translation();
    }
    if (table < 0 && first_table) {
      // Without the world's up: the tracked plane that is the first view's table.
      double best_offset = 0.05;
      for (std::size_t i = 0; i < tracked.size(); ++i) {
        const core::Plane& p = tracked[i].plane;
        const double c = p.normal.dot(first_table->normal);
        if (std::abs(c) < std::cos(10.0 * M_PI / 180.0)) continue;
        const double d = std::abs(p.offset - (c > 0 ? first_table->offset : -first_table->offset));
        if (d < best_offset) {
          best_offset = d;
          table = static_cast<int>(i);
        }
      }
    }
    for (std::size_t i = 0; i < tracked.size(); ++i) {
      ModelPlane p;
      p.name = static_cast<int>(i) == table ? "table" : "plane_" + std::to_string(i);
      p.plane = tracked[i].plane;
      if (first_camera) p.plane = p.plane.oriented_towards(*first_camera);  // the free side faces the cameras
      p.provenance.source = "measured";
      p.provenance.last_view = view_of(tracked[i].last_view);
      p.provenance.views = tracked[i].views;
      p.provenance.first_view = view_of(tracked[i].first_view);
      p.provenance.rmse_m = tracked[i].rmse_m;
      p.provenance.confidence = plane_confidence(static_cast<std::size_t>(tracked[i].statistics.count), tracked[i].rmse_m, tracked[i].views);
      m.planes.push_back(std::move(p));
    }

    add_clusters(m, table, target_index, fr);
    if (target_index >= 0) m.objects[static_cast<std::size_t>(target_index)].target = true;

    // The locality sphere, then the octree.
    if (octree) {
      octree::LocalitySphere sphere;
      if (target_index >= 0) {
        const ModelObject& t = m.objects[static_cast<std::size_t>(target_index)];
        const core::Bounds3 b = t.mesh.bounds();
        sphere.centre = t.T_world_object * (0.5 * (b.min + b.max));
        fr.locality_source = "target";
      } else if (target.point) {
        sphere.centre = *target.point;
        fr.locality_source = "given";
      } else if (obstacle_seen > 0) {
        sphere.centre = obstacle_sum / static_cast<double>(obstacle_seen);
        fr.locality_source = "obstacles";
      } else {
        fr.locality_source = "origin";
      }
      if (params.locality_radius_m > 0) {
        sphere.radius_m = params.locality_radius_m;
      } else {
        sphere.radius_m = octree::estimate_locality_sphere(sphere.centre, obstacle_sample, params.locality).radius_m;
      }
      octree->set_sphere(sphere);
      const auto t0 = Clock::now();
      m.obstacles = octree->build();
      fr.octree_build_ms = ms_since(t0);
      m.locality = sphere;
      fr.locality = sphere;
      m.obstacles_provenance = {"measured", octree_first, octree_last, octree_views, 1.0, 0, 0};
    }
    if (views.empty() || std::none_of(views.begin(), views.end(), [](const ModelView& v) { return v.registered; })) {
      fr.status = {core::StatusCode::not_found, "no view registered"};
    }
    if (report) *report = fr;
    return m;
  }

};

ModelBuilder::ModelBuilder(recognize::ObjectDatabase database, const TargetChoice& target, const PipelineParams& params)
    : impl_(std::make_unique<Impl>(std::move(database), target, params)) {}
ModelBuilder::~ModelBuilder() = default;
ModelBuilder::ModelBuilder(ModelBuilder&&) noexcept = default;
ModelBuilder& ModelBuilder::operator=(ModelBuilder&&) noexcept = default;

ViewReport ModelBuilder::add_view(PipelineView view) { return impl_->add(std::move(view)); }
WorkspaceModel ModelBuilder::finish(FinishReport* report) { return impl_->finish(report); }
const PipelineParams& ModelBuilder::params() const { return impl_->params; }
std::size_t ModelBuilder::view_count() const { return impl_->views.size(); }
const std::vector<Eigen::Vector3f>& ModelBuilder::obstacle_sample() const { return impl_->obstacle_sample; }

}  // namespace wsm::scene
