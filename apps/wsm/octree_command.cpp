// SPDX-License-Identifier: BSD-3-Clause
// `wsm octree`: the multi-resolution obstacle octree of one or several registered views
// (seed 000 §3.3): planes removed (they replace their points), fine inside the target's
// locality sphere, coarse far from it; written as OctoMap .bt and as leaf boxes.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "view_keypoints.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/stage_timer.h"
#include "wsm/io/file_access.h"
#include "wsm/octree/build.h"
#include "wsm/octree/locality.h"
#include "wsm/octree/octomap_file.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/features/keypoints.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/self_filter.h"
#include "wsm/sim/objects.h"

namespace wsm::cli {

namespace {

struct OctreeOptions {
  std::string input;
  RgbdOptions rgbd;
  std::string frames;  ///< A:B:STEP over a dataset folder
  std::vector<double> target;
  double radius_m = 0;  ///< 0: from the obstacles around the target (estimate_locality_sphere)
  octree::OctreeParams params{};
  bool keep_planes = false;
  bool mask_truth = false;  ///< mask the ground-truth known objects (wsm sim scenes) by rendering
  std::string db;           ///< recognize the database's objects in each view and mask them
  std::string out_bt;
  std::string out_leaves;
  double min_depth_m = 0.3, max_depth_m = 3.0;  ///< stereo views
};

/// One view ready for the octree: its organized camera-frame cloud, camera and pose.
struct ViewInput {
  std::string name;
  core::ImageU8 image, right;  ///< for recognition (--db)
  double baseline_m = 0;
  std::vector<io::GroundTruthObject> objects;  ///< ground truth, camera frame
  std::optional<Eigen::Vector3d> target;  ///< the ground-truth target's centre, world frame
  core::Cloud cloud;
  core::PinholeCamera camera;
  core::Pose T_world_camera = core::Pose::Identity();
  bool posed = false;
};

ViewInput view_of_frame(const io::Frame& f, const OctreeOptions& o, core::StageTimer& timer) {
  ViewInput v;
  v.name = f.name;
  if (!f.camera) throw std::invalid_argument("frame " + f.name + " has no intrinsics: free space needs the camera");
  v.camera = *f.camera;
  if (f.depth.empty() && !f.right.empty()) {
    auto stage = timer.scope("stereo");
    v.cloud = stereo_view_cloud(f.color, f.right, v.camera, f.baseline_m, o.min_depth_m, o.max_depth_m);
  } else {
    v.cloud = frame_to_cloud(f);
  }
  if (f.T_world_camera) {
    v.T_world_camera = *f.T_world_camera;
    v.posed = true;
  }
  for (const auto& g : f.objects) {
    if (g.target) v.target = v.T_world_camera * g.T_camera_object.translation();
  }
  v.objects = f.objects;
  if (!o.db.empty()) {
    v.image = f.color;
    v.right = f.right;
    v.baseline_m = f.baseline_m;
  }
  return v;
}

std::vector<ViewInput> load_views(const OctreeOptions& o, core::StageTimer& timer, std::string& format) {
  std::vector<ViewInput> views;
  LoadedInput in;
  {
    auto stage = timer.scope("load");
    in = load_input(o.input, o.rgbd);
  }
  format = in.format;
  if (in.kind == InputKind::mesh) throw std::invalid_argument(o.input + " is a mesh; wsm octree needs depth views or clouds");
  if (in.kind == InputKind::dataset) {
    for (std::size_t i : parse_frames(o.frames, in.dataset->size())) {
      io::Frame f;
      {
        auto stage = timer.scope("load");
        f = in.dataset->read(i);
      }
      views.push_back(view_of_frame(f, o, timer));
    }
    if (views.size() > 1) {
      for (const auto& v : views) {
        if (!v.posed) {
          throw std::invalid_argument("frame " + v.name + " of " + o.input +
                                      " has no camera pose: several views fuse only with poses (pick one with --frames)");
        }
      }
    }
    return views;
  }
  if (!o.frames.empty()) throw std::invalid_argument("--frames is for dataset folders; " + o.input + " is one frame");
  ViewInput v;
  v.name = o.input;
  if (in.first_frame.camera) {
    v.camera = *in.first_frame.camera;
  } else {
    CameraCloud cc = camera_frame_cloud(std::move(in.cloud), o.input);
    in.cloud = std::move(cc.cloud);
    v.camera = cc.camera;
    v.T_world_camera = cc.T_world_camera;
  }
  if (!o.db.empty() && in.cloud.has_colors()) v.image = core::color_image(in.cloud);
  if (!o.db.empty() && in.kind == InputKind::rgbd) v.image = in.first_frame.color;
  v.cloud = std::move(in.cloud);
  if (in.first_frame.T_world_camera) {
    v.T_world_camera = *in.first_frame.T_world_camera;
    v.posed = true;
  }
  views.push_back(std::move(v));
  return views;
}

nlohmann::json cells_json(const octree::StateCounts& c) {
  return {{"occupied", c.occupied}, {"empty", c.empty}, {"unknown", c.unknown}};
}

void write_leaves(const octree::Octree& tree, const std::string& path) {
  nlohmann::json j;
  j["resolution_m"] = tree.resolution();
  for (auto state : {octree::CellState::occupied, octree::CellState::unknown}) {
    nlohmann::json list = nlohmann::json::array();
    tree.for_each_leaf(state, [&](const octree::Cell& c) {
      if (c.depth < 6) return;  // the unknown world around the workspace, not boxes to draw
      list.push_back({c.centre.x(), c.centre.y(), c.centre.z(), c.size_m});
    });
    j[octree::to_string(state)] = list;
  }
  io::write_file_atomic(path, j.dump());
}

void print_text(const nlohmann::json& j) {
  std::printf("input:    %s (%s, %zu view%s)\n", j["input"].get<std::string>().c_str(),
              j["format"].get<std::string>().c_str(), j["views"].get<std::size_t>(),
              j["views"].get<std::size_t>() == 1 ? "" : "s");
  const auto& s = j["sphere"];
  std::printf("sphere:   centre (%+.3f, %+.3f, %+.3f) m, radius %.3f m (%s)\n", s["centre"][0].get<double>(),
              s["centre"][1].get<double>(), s["centre"][2].get<double>(), s["radius_m"].get<double>(),
              s["source"].get<std::string>().c_str());
  const auto& p = j["points"];
  std::printf("points:   %zu obstacle points of %zu measured (%zu removed: planes, %zu of them masked objects)\n",
              p["obstacle"].get<std::size_t>(), p["measured"].get<std::size_t>(), p["removed"].get<std::size_t>(),
              p["masked_objects"].get<std::size_t>());
  const auto& c = j["cells"];
  std::printf("cells:    %zu occupied, %zu empty, %zu unknown; leaves %.3f ... %.3f m; %zu bytes\n",
              c["occupied"].get<std::size_t>(), c["empty"].get<std::size_t>(), c["unknown"].get<std::size_t>(),
              j["leaf_size_m"]["min"].get<double>(), j["leaf_size_m"]["max"].get<double>(),
              j["memory_bytes"].get<std::size_t>());
  if (j.contains("out")) std::printf("wrote:    %s\n", j["out"].get<std::string>().c_str());
  if (j.contains("leaves")) std::printf("wrote:    %s\n", j["leaves"].get<std::string>().c_str());
  std::printf("timing:   %s\n", timing_text(j["timing_ms"]).c_str());
}

void run(const OctreeOptions& o, const GlobalOptions& global) {
  core::StageTimer timer;
  std::string format;
  std::vector<ViewInput> inputs = load_views(o, timer, format);

  // Planes replace their points (seed 000 §3.3): their inliers keep their free depth but give
  // no obstacle points.
  std::vector<octree::ObservedView> views;
  std::size_t measured = 0, removed = 0, obstacle = 0, masked = 0;
  // Known objects masked by rendering them at their poses (seed 002 §V-B): their pixels give
  // no obstacle points, and their volume is free of unknown obstacles (the model stands for it).
  std::unique_ptr<render::Renderer> renderer;
  std::map<std::string, render::MeshId> meshes;
  std::unique_ptr<scene::SelfFilter> filter;
  std::unique_ptr<recognize::Recognizer> recognizer;
  std::vector<render::MeshId> db_meshes;
  std::size_t detections = 0;
  nlohmann::json seen_through = nlohmann::json::array();  ///< detections the free-space check rejects
  if (o.mask_truth && !o.db.empty()) throw std::invalid_argument("--mask-truth and --db: choose one way to mask");
  if (o.mask_truth || !o.db.empty()) {
    renderer = std::make_unique<render::Renderer>();
    filter = std::make_unique<scene::SelfFilter>(*renderer);
  }
  if (o.mask_truth) {
    for (const sim::ObjectModel& m : sim::known_catalog()) meshes[m.name] = renderer->add_mesh(m.mesh);
  }
  if (!o.db.empty()) {
    auto stage = timer.scope("load_db");
    recognize::ObjectDatabase db = recognize::load_database(o.db);
    for (const auto& e : db.objects) db_meshes.push_back(renderer->add_mesh(e.mesh));
    recognizer = std::make_unique<recognize::Recognizer>(std::move(db));
  }
  Eigen::AlignedBox3d bounds;
  bounds.setEmpty();
  for (const ViewInput& v : inputs) {
    std::vector<std::uint8_t> keep(v.cloud.size(), 1);
    if (!o.keep_planes) {
      auto stage = timer.scope("planes");
      const planes::PlaneExtraction ex = planes::extract_planes(v.cloud, v.cloud.normals);
      for (const auto& pl : ex.planes) {
        for (std::uint32_t i : pl.inliers) keep[i] = 0;
      }
    }
    std::optional<core::ImageF32> free_depth;
    if (filter) {
      std::vector<scene::MaskBody> bodies;
      if (recognizer) {
        if (v.image.empty()) throw std::invalid_argument("frame " + v.name + " has no colour image to recognize in (--db)");
        features::KeypointSet keys;
        {
          auto stage = timer.scope("keypoints");
          keys = view_keypoints(v.image, v.right, v.cloud, v.camera, v.baseline_m, o.min_depth_m, o.max_depth_m);
        }
        auto stage = timer.scope("recognize");
        const recognize::Recognition r = recognizer->recognize({&keys, nullptr, &v.cloud, v.camera});
        for (const auto& d : r.detections) {
          bodies.push_back({scene::MaskBody::Kind::object, static_cast<std::uint32_t>(d.model_index),
                            v.T_world_camera * d.T_scene_object, db_meshes[static_cast<std::size_t>(d.model_index)]});
        }
        detections += r.detections.size();
      } else {
        for (const auto& g : v.objects) {
          const auto it = meshes.find(g.model);
          if (it == meshes.end()) continue;  // unknown clutter: an obstacle
          bodies.push_back({scene::MaskBody::Kind::object, static_cast<std::uint32_t>(g.object_id),
                            v.T_world_camera * g.T_camera_object, it->second});
        }
        if (bodies.empty()) spdlog::warn("frame {}: no known object of the simulator's catalog to mask", v.name);
      }
      auto stage = timer.scope("mask");
      core::ImageF32 depth(v.camera.width, v.camera.height, 1, std::numeric_limits<float>::quiet_NaN());
      for (std::size_t i = 0; i < v.cloud.size(); ++i) {
        if (v.cloud.is_finite(i)) depth.data[i] = v.cloud.positions[i].z();
      }
      std::vector<std::uint8_t> plane_inliers(keep.size());
      for (std::size_t i = 0; i < keep.size(); ++i) plane_inliers[i] = keep[i] == 0 ? 1 : 0;
      scene::SelfFilterResult r = filter->filter(depth, v.camera, v.T_world_camera, bodies, &plane_inliers);
      masked += r.counts.object + r.counts.robot + r.counts.shadow;
      for (const auto& b : r.bodies) {
        if (b.consistent) continue;
        // Seed 002 §V-B: the sensor sees through where the model stands.
        const std::string model = recognizer ? recognizer->database().objects[b.id].name : std::to_string(b.id);
        spdlog::warn("frame {}: {} is seen through ({:.0f} % of its pixels measured inside it): an inconsistent "
                     "detection", v.name, model, 100 * b.free_inside_share);
        seen_through.push_back({{"frame", v.name}, {"model", model}, {"free_inside_share", b.free_inside_share}});
      }
      keep = std::move(r.keep);
      free_depth = std::move(r.free_depth);
    }
    auto stage = timer.scope("prepare");
    octree::ObservedView ov = octree::make_view(v.cloud, v.camera, v.T_world_camera, keep);
    if (free_depth) ov.free_depth = std::move(*free_depth);
    for (std::size_t i = 0; i < v.cloud.size(); ++i) {
      if (!v.cloud.is_finite(i)) continue;
      ++measured;
      removed += keep[i] == 0 ? 1 : 0;
      bounds.extend(v.T_world_camera * v.cloud.positions[i].cast<double>());
    }
    obstacle += ov.points.size();
    views.push_back(std::move(ov));
  }
  if (measured == 0) {
    throw std::invalid_argument(o.input + " has no valid point in the chosen frames: nothing to model");
  }

  // The locality sphere: the given target, else the ground truth's, else the centroid of the
  // obstacle points.
  octree::LocalitySphere sphere;
  sphere.radius_m = o.radius_m;
  std::string source = "given";
  if (o.target.size() == 3) {
    sphere.centre = Eigen::Vector3d(o.target[0], o.target[1], o.target[2]);
    if (!sphere.centre.allFinite()) throw std::invalid_argument("--target must be three finite numbers");
    Eigen::AlignedBox3d grown = bounds;
    grown.extend(bounds.min() - Eigen::Vector3d::Constant(0.05));
    grown.extend(bounds.max() + Eigen::Vector3d::Constant(0.05));
    if (!grown.contains(sphere.centre)) {
      std::ostringstream msg;
      msg << "--target (" << sphere.centre.transpose() << ") lies outside the measured points, which span ("
          << bounds.min().transpose() << ") to (" << bounds.max().transpose()
          << ") m in the " << (inputs.front().posed ? "world" : "camera") << " frame: give a point of the workspace";
      throw std::invalid_argument(msg.str());
    }
  } else if (inputs.front().target) {
    sphere.centre = *inputs.front().target;
    source = "the ground truth's target";
  } else {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const auto& v : views) {
      for (const auto& p : v.points) {
        sum += p.cast<double>();
        ++n;
      }
    }
    sphere.centre = n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : bounds.center();
    source = n > 0 ? "centroid of the obstacle points" : "centre of the measured points";
  }
  std::vector<Eigen::Vector3f> all;
  if (!(o.radius_m > 0)) {
    if (o.radius_m < 0 || std::isnan(o.radius_m)) {
      throw std::invalid_argument("--radius " + std::to_string(o.radius_m) +
                                  ": the locality sphere's radius must be > 0 (or 0 to estimate it)");
    }
    for (const auto& v : views) all.insert(all.end(), v.points.begin(), v.points.end());
    sphere = octree::estimate_locality_sphere(sphere.centre, all);
    source += ", radius from the obstacles around it";
  }
  sphere.validate("wsm octree");

  octree::OctreeBuilder builder(o.params, sphere);
  {
    auto stage = timer.scope("octree_views");
    for (const auto& v : views) builder.add_view(v);
  }
  octree::Octree tree(o.params.finest_leaf_m);
  octree::BuildStats build_stats;
  {
    auto stage = timer.scope("octree_build");
    tree = builder.build(&build_stats);
  }
  const auto counts = tree.counts();
  const auto [lo, hi] = tree.leaf_size_range(octree::CellState::occupied | octree::CellState::empty);

  nlohmann::json j;
  j["input"] = o.rgbd.given() ? o.rgbd.depth : o.input;
  j["format"] = format;
  j["views"] = views.size();
  j["frame"] = inputs.front().posed ? "world" : "camera";
  j["sphere"] = {{"centre", vec3(sphere.centre)}, {"radius_m", sphere.radius_m}, {"source", source}};
  j["points"] = {{"measured", measured}, {"removed", removed}, {"masked_objects", masked}, {"obstacle", obstacle}};
  if (filter) j["inconsistent_detections"] = seen_through;
  if (recognizer) j["detections"] = detections;
  j["cells"] = cells_json(counts);
  j["leaf_size_m"] = {{"min", lo}, {"max", hi}};
  j["memory_bytes"] = tree.memory_bytes();
  j["cells_visited"] = build_stats.cells_visited;
  if (!o.out_bt.empty()) {
    auto stage = timer.scope("write");
    octree::write_octomap_bt(tree, o.out_bt);
    j["out"] = o.out_bt;
  }
  if (!o.out_leaves.empty()) {
    auto stage = timer.scope("write");
    write_leaves(tree, o.out_leaves);
    j["leaves"] = o.out_leaves;
  }
  j["timing_ms"] = timings_json(timer);
  if (global.json) std::cout << j.dump(2) << '\n';
  else if (!global.quiet) print_text(j);
}

}  // namespace

void add_octree_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("octree", "Model the obstacles as a multi-resolution octree (occupied/empty/unknown)");
  auto opt = std::make_shared<OctreeOptions>();
  cmd->add_option("input", opt->input, "A cloud file, RGB-D pair (--depth), dataset folder or wsm sim scene");
  opt->rgbd.add_to(*cmd);
  cmd->add_option("--frames", opt->frames, "Frames of a dataset folder to fuse, A:B:STEP (B exclusive; default all)");
  cmd->add_option("--target", opt->target, "Centre of the target's locality sphere x y z, in the world frame (the "
                                           "camera frame for inputs without a pose); default: the obstacles' centroid")
      ->expected(3);
  cmd->add_option("--radius", opt->radius_m,
                  "Radius of the locality sphere, metres (finest leaves inside); 0: estimated from the obstacles "
                  "around the target (the median distance of those within 0.6 m, plus 0.15 m, in 0.25 ... 0.6 m)")
      ->capture_default_str();
  auto& p = opt->params;
  cmd->add_option("--resolution", p.finest_leaf_m, "Leaf size inside the sphere, metres")->capture_default_str();
  cmd->add_option("--coarsest", p.coarsest_leaf_m, "Largest leaf far from the sphere, metres")->capture_default_str();
  cmd->add_option("--coarsen-every", p.coarsen_every_m, "Leaf size doubles every this distance beyond the sphere, m")
      ->capture_default_str();
  cmd->add_option("--fill", p.fill_threshold, "Fill factor that makes a coarse cell occupied (outside the sphere)")
      ->capture_default_str();
  cmd->add_option("--max-range", p.max_range_m, "Free space is traced up to this range, metres")->capture_default_str();
  cmd->add_flag("--keep-planes", opt->keep_planes, "Keep plane inliers as obstacle points (default: planes replace them)");
  cmd->add_option("--db", opt->db,
                  "Recognize the objects of this database (wsm db build) in each view and mask them out by rendering");
  cmd->add_flag("--mask-truth", opt->mask_truth,
                "wsm sim scenes: mask the known objects at their ground-truth poses by rendering them (their "
                "pixels are not obstacles; their volume is not unknown)");
  cmd->add_option("--out", opt->out_bt, "Write the tree as OctoMap .bt (octovis, RViz, MoveIt)");
  cmd->add_option("--leaves", opt->out_leaves,
                  "Write the occupied and unknown leaves as JSON boxes [x, y, z, size] for the viewer");
  cmd->add_option("--min-depth", opt->min_depth_m, "Stereo views: nearest depth to match, metres")->capture_default_str();
  cmd->add_option("--max-depth", opt->max_depth_m, "Stereo views: farthest depth to match, metres")->capture_default_str();
  cmd->footer(
      "Occupied cells hold obstacle points; empty cells were seen free (in front of measured\n"
      "surfaces); unknown cells are out of view or hidden. Several frames of a dataset with\n"
      "camera poses (wsm sim scenes, 7-Scenes, TUM with groundtruth) are fused.\n"
      "Examples:\n"
      "  wsm octree table_scene_mug_stereo_textured.pcd --out mug.bt\n"
      "  wsm octree sim_out --target 0 0 0.8 --radius 0.4 --json\n"
      "  wsm octree sevenscenes_redkitchen --frames 0:100:10 --resolution 0.02 --out kitchen.bt");
  cmd->callback([opt, &global] {
    if (opt->input.empty() && !opt->rgbd.given()) throw std::invalid_argument("name an input (or --depth)");
    run(*opt, global);
  });
}

}  // namespace wsm::cli
