// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/cycle/outputs.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/scene/workspace_file.h"

namespace wsm::cycle {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json rows_json(const core::Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T.matrix()(r, 0), T.matrix()(r, 1), T.matrix()(r, 2), T.matrix()(r, 3)});
  return rows;
}

json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json provenance_json(const scene::Provenance& p) {
  return {{"source", p.source}, {"first_view", p.first_view}, {"last_view", p.last_view}, {"views", p.views},
          {"confidence", p.confidence}, {"matches", p.matches}, {"rmse_m", p.rmse_m}};
}

// The pixel box of a mesh's bounding box corners seen by `camera` from T_camera_object, clipped
// to the image; nullopt when no corner is in front of the camera.
std::optional<std::array<double, 4>> bbox_px(const core::Mesh& mesh, const core::Pose& T_camera_object,
                                             const core::PinholeCamera& camera) {
  if (mesh.vertices.empty()) return std::nullopt;
  const core::Bounds3 b = mesh.bounds();
  std::array<double, 4> box{1e18, 1e18, -1e18, -1e18};
  bool any = false;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? b.max.x() : b.min.x(), (c & 2) ? b.max.y() : b.min.y(),
                            (c & 4) ? b.max.z() : b.min.z());
    const Eigen::Vector3d q = T_camera_object * p;
    if (q.z() <= 1e-6) continue;
    const double u = camera.fx * q.x() / q.z() + camera.cx, v = camera.fy * q.y() / q.z() + camera.cy;
    box = {std::min(box[0], u), std::min(box[1], v), std::max(box[2], u), std::max(box[3], v)};
    any = true;
  }
  if (!any) return std::nullopt;
  box[0] = std::clamp(box[0], 0.0, static_cast<double>(camera.width));
  box[2] = std::clamp(box[2], 0.0, static_cast<double>(camera.width));
  box[1] = std::clamp(box[1], 0.0, static_cast<double>(camera.height));
  box[3] = std::clamp(box[3], 0.0, static_cast<double>(camera.height));
  return box;
}

std::string view_image_name(const scene::ViewReport& v) {
  std::string name;
  for (const char c : v.name) name += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_';
  char index[16];
  std::snprintf(index, sizeof index, "%03d_", v.index);
  return std::string("views/") + index + name + ".png";
}

json stages_json(const std::vector<StageRow>& rows, const std::string& scope) {
  json j = json::object();
  for (const StageRow& r : rows) {
    if (r.scope != scope) continue;
    for (const auto& [stage, ms] : r.stages) j[stage] = ms;
  }
  return j;
}

std::vector<Eigen::Vector3d> tcp_path(const CycleRecord& r) {
  std::vector<Eigen::Vector3d> path;
  if (!r.pick || !r.pick->success() || r.robot == nullptr) return path;
  for (const plan::PlanSegment& s : r.pick->result.plan.segments) {
    for (const Eigen::VectorXd& q : s.waypoints) {
      path.push_back((r.pick->T_world_base * r.robot->tcp_pose(q)).translation());
    }
  }
  return path;
}

// ---- glTF ----------------------------------------------------------------------------------

void unit_cube(io::GltfNode& n) {
  for (int c = 0; c < 8; ++c) {
    n.positions.emplace_back((c & 1) ? 0.5f : -0.5f, (c & 2) ? 0.5f : -0.5f, (c & 4) ? 0.5f : -0.5f);
  }
  // Two triangles per face, counter-clockwise seen from outside.
  n.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
}

io::GltfNode object_node(const scene::ModelObject& o) {
  io::GltfNode n;
  n.name = "object:" + std::to_string(o.id) + ":" + o.name;
  n.layer = "objects";
  n.T_parent_node = o.T_world_object.matrix();
  n.positions = o.mesh.vertices;
  n.normals = o.mesh.normals.size() == o.mesh.vertices.size() ? o.mesh.normals : std::vector<Eigen::Vector3f>{};
  for (const auto& t : o.mesh.triangles) n.indices.insert(n.indices.end(), {t[0], t[1], t[2]});
  n.material.rgba = o.target ? std::array<float, 4>{0.95f, 0.55f, 0.1f, 1} : std::array<float, 4>{0.25f, 0.5f, 0.85f, 1};
  n.material.name = o.target ? "target" : "object";
  n.extras = {{"confidence", std::to_string(o.provenance.confidence)}, {"target", o.target ? "true" : "false"}};
  return n;
}

std::optional<io::GltfNode> plane_node(const scene::ModelPlane& p) {
  if (!p.plane.has_bounds || p.plane.bounds.hull.size() < 3) return std::nullopt;
  io::GltfNode n;
  n.name = "plane:" + p.name;
  n.layer = "planes";
  for (const Eigen::Vector3d& v : p.plane.bounds.hull) n.positions.push_back(v.cast<float>());
  for (std::uint32_t i = 1; i + 1 < n.positions.size(); ++i) n.indices.insert(n.indices.end(), {0, i, i + 1});
  n.material = {{0.6f, 0.6f, 0.55f, 0.55f}, false, true, "plane"};
  return n;
}

// Octree leaves grouped by state and size: one instanced unit box per group.
void octree_nodes(const octree::Octree& tree, std::vector<io::GltfNode>& out) {
  struct Style {
    octree::CellState state;
    const char* name;
    std::array<float, 4> rgba;
  };
  const Style styles[3] = {{octree::CellState::occupied, "occupied", {0.85f, 0.2f, 0.15f, 1.0f}},
                           {octree::CellState::unknown, "unknown", {0.95f, 0.75f, 0.2f, 0.35f}},
                           {octree::CellState::empty, "empty", {0.3f, 0.8f, 0.4f, 0.08f}}};
  for (const Style& s : styles) {
    std::map<long, io::GltfNode> by_size;
    for (const octree::Cell& c : tree.leaves(octree::StateMask(s.state))) {
      const long mm = std::lround(c.size_m * 1000);
      io::GltfNode& n = by_size[mm];
      if (n.positions.empty()) {
        n.name = "octree:" + std::string(s.name) + ":" + std::to_string(mm) + "mm";
        n.layer = std::string("octree_") + s.name;
        unit_cube(n);
        n.material = {s.rgba, true, false, std::string("octree_") + s.name};
      }
      n.instance_translations.push_back(c.centre.cast<float>());
      n.instance_scales.push_back(Eigen::Vector3f::Constant(static_cast<float>(c.size_m)));
    }
    for (auto& [mm, n] : by_size) out.push_back(std::move(n));
  }
}

// A parallel-jaw gripper's outline at a grasp: the two fingers (along the approach +z, ending
// at the fingertips at the origin, ±opening/2 along +y) and the palm joining them.
io::GltfNode grasp_node(const access::GraspCandidate& g, int rank) {
  io::GltfNode n;
  n.name = "grasp:" + std::to_string(rank);
  n.layer = "grasps";
  n.primitive = io::GltfPrimitive::lines;
  n.T_parent_node = g.T_world_grasp.matrix();
  const float h = static_cast<float>(std::max(g.opening_m, 0.01) / 2), finger = 0.05f, wrist = 0.08f;
  n.positions = {{0, -h, 0}, {0, -h, -finger}, {0, h, 0}, {0, h, -finger}, {0, -h, -finger}, {0, h, -finger},
                 {0, 0, -finger}, {0, 0, -finger - wrist}};
  n.indices = {0, 1, 2, 3, 4, 5, 6, 7};
  n.material = {rank == 0 ? std::array<float, 4>{0.1f, 0.9f, 0.2f, 1} : std::array<float, 4>{0.5f, 0.7f, 0.5f, 1}, true,
                false, rank == 0 ? "grasp_best" : "grasp"};
  n.extras = {{"score", std::to_string(g.score)}};
  return n;
}

json plan_value(const CycleRecord& r, bool with_path);

}  // namespace

std::string summary_json(const CycleRecord& r) {
  const std::vector<StageRow> rows = stage_rows(r.views, r.finish, r.pick ? &*r.pick : nullptr);
  json j;
  j["input"] = r.input;
  j["stages_ms"] = {{"mean_view", stages_json(rows, "mean")}, {"model", stages_json(rows, "model")}};
  j["views"] = json::array();
  for (std::size_t i = 0; i < r.views.size(); ++i) {
    const scene::ViewReport& v = r.views[i];
    json dets = json::array();
    for (const recognize::Detection& d : v.detections) {
      json dj = {{"model", d.model}, {"score", d.score}, {"matches", d.matches}, {"rmse_m", d.rmse_m}};
      const auto& objects = r.model.objects;
      const auto it = std::find_if(objects.begin(), objects.end(), [&](const auto& o) { return o.name == d.model; });
      if (v.camera && it != objects.end()) {
        if (const auto box = bbox_px(it->mesh, d.T_scene_object, *v.camera)) dj["bbox_px"] = *box;
      }
      dets.push_back(std::move(dj));
    }
    json vj = {{"name", v.name},
               {"registered", v.step.registered},
               {"status", std::string(core::to_string(v.step.result.status))},
               {"keypoints", v.keypoints},
               {"search_space", v.search_space},
               {"planes", v.planes},
               {"obstacle_points", v.obstacle_points},
               {"rejected_detections", v.rejected_detections},
               {"detections", std::move(dets)},
               {"T_world_camera", rows_json(v.step.T_world_view)},
               {"timing_ms", stages_json(rows, v.name)}};
    if (i < r.images.size() && !r.images[i].empty()) vj["image"] = view_image_name(v);
    j["views"].push_back(std::move(vj));
  }
  j["planes"] = json::array();
  for (const scene::ModelPlane& p : r.model.planes) {
    json pj = {{"name", p.name}, {"normal", vec_json(p.plane.normal)}, {"d", p.plane.offset},
               {"provenance", provenance_json(p.provenance)}};
    if (p.plane.has_bounds) pj["area_m2"] = p.plane.bounds.area_m2;
    j["planes"].push_back(std::move(pj));
  }
  j["objects"] = json::array();
  for (const scene::ModelObject& o : r.model.objects) {
    j["objects"].push_back({{"id", o.id},
                            {"name", o.name},
                            {"target", o.target},
                            {"T_world_object", rows_json(o.T_world_object)},
                            {"confidence", o.provenance.confidence},
                            {"views", o.provenance.views},
                            {"first_view", o.provenance.first_view},
                            {"last_view", o.provenance.last_view},
                            {"provenance", provenance_json(o.provenance)}});
  }
  j["octree"] = nullptr;
  if (r.model.obstacles) {
    const octree::StateCounts c = r.model.obstacles->counts();
    j["octree"] = {{"occupied", c.occupied}, {"empty", c.empty}, {"unknown", c.unknown},
                   {"views", r.model.obstacles_provenance.views}};
    if (r.model.locality) {
      j["octree"]["locality"] = {{"centre", vec_json(r.model.locality->centre)},
                                 {"radius_m", r.model.locality->radius_m},
                                 {"source", r.finish.locality_source}};
    }
  }
  j["plan"] = plan_value(r, false);
  if (r.evaluation) {
    const Evaluation& e = *r.evaluation;
    j["evaluation"] = {
        {"table", {{"found", e.table_found}, {"normal_deg", e.table_normal_deg}, {"offset_m", e.table_offset_m}}},
        {"target", {{"recognized", e.target_recognized}, {"translation_m", e.target_translation_m},
                    {"rotation_deg", e.target_rotation_deg}}},
        {"objects", {{"known", e.known_objects}, {"found", e.known_found}, {"false", e.false_objects}}},
        {"octree", {{"samples", e.obstacle_samples}, {"missed_fraction", e.missed_obstacle_fraction},
                    {"unknown_fraction", e.unknown_obstacle_fraction}}},
        {"registration", {{"views", e.registered_views}, {"median_m", e.registration_median_m},
                          {"max_m", e.registration_max_m}, {"median_deg", e.registration_median_deg},
                          {"max_deg", e.registration_max_deg}}},
        {"plan_success", e.plan_success}};
    if (!e.scene_truth) j["evaluation"] = {{"registration", j["evaluation"]["registration"]}};
  }
  return j.dump(2) + "\n";
}

std::string timings_csv(const std::vector<StageRow>& rows) {
  std::ostringstream s;
  s << "scope,stage,ms\n";
  char buf[64];
  for (const StageRow& r : rows) {
    for (const auto& [stage, ms] : r.stages) {
      std::snprintf(buf, sizeof buf, "%.3f", ms);
      s << r.scope << ',' << stage << ',' << buf << '\n';
    }
  }
  return s.str();
}

namespace {

// plan.json's content; `with_path`: the segments' waypoints and the TCP path too (summary.json
// leaves them out).
json plan_value(const CycleRecord& r, bool with_path) {
  json j = {{"attempted", false}, {"success", false}};
  if (!r.pick) return j;
  const PickOutcome& p = *r.pick;
  j["attempted"] = p.attempted;
  j["robot"] = p.robot;
  if (!p.attempted) {
    j["status"] = "not_attempted";
    j["detail"] = p.skipped;
    return j;
  }
  const plan::PickPlan& plan = p.result.plan;
  j["success"] = p.success();
  j["status"] = std::string(plan::to_string(plan.status));
  j["detail"] = plan.detail;
  const auto& target = r.model.objects[p.target];
  j["target"] = {{"id", target.id}, {"name", target.name}};
  j["base"] = rows_json(p.T_world_base);
  j["grasps_available"] = p.result.access.grasps.size();
  j["grasp_source"] = std::string(access::to_string(p.result.access.grasp_source));
  j["grasps_tried"] = plan.grasps_tried;
  j["planning_ms"] = plan.planning_ms;
  j["access_ms"] = p.result.access_ms;
  if (plan.grasp >= 0) {
    j["grasp"] = {{"index", plan.grasp}, {"score", plan.candidate.score}, {"opening_m", plan.candidate.opening_m},
                  {"T_world_grasp", rows_json(plan.candidate.T_world_grasp)}, {"planned", plan.candidate.planned}};
    if (plan.candidate.planned) {
      j["grasp"]["epsilon"] = plan.candidate.epsilon;
      j["grasp"]["preshape"] = plan.candidate.preshape;
    }
  }
  if (!with_path) return j;
  j["segments"] = json::array();
  for (const plan::PlanSegment& s : plan.segments) {
    json w = json::array();
    for (const Eigen::VectorXd& q : s.waypoints) w.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    j["segments"].push_back({{"name", s.name}, {"kind", s.kind == plan::PlanSegment::Kind::free ? "free" : "linear"},
                             {"holding", s.holding}, {"waypoints", std::move(w)}});
  }
  j["tcp_path"] = json::array();
  for (const Eigen::Vector3d& x : tcp_path(r)) j["tcp_path"].push_back(vec_json(x));
  return j;
}

}  // namespace

std::string plan_json(const CycleRecord& r) { return plan_value(r, true).dump(2) + "\n"; }

io::GltfScene scene_gltf(const CycleRecord& r) {
  io::GltfScene s;
  s.extras = {{"generator", "wsm"}, {"input", r.input}};
  for (const scene::ModelPlane& p : r.model.planes) {
    if (auto n = plane_node(p)) s.nodes.push_back(std::move(*n));
  }
  for (const scene::ModelObject& o : r.model.objects) {
    if (!o.mesh.vertices.empty()) s.nodes.push_back(object_node(o));
  }
  if (r.model.obstacles) octree_nodes(*r.model.obstacles, s.nodes);
  if (!r.obstacle_points.empty()) {
    io::GltfNode n;
    n.name = "points";
    n.layer = "points";
    n.primitive = io::GltfPrimitive::points;
    n.positions = r.obstacle_points;
    n.material = {{0.35f, 0.35f, 0.4f, 1}, true, false, "points"};
    s.nodes.push_back(std::move(n));
  }
  if (r.pick && r.pick->attempted) {
    const auto& grasps = r.pick->result.access.grasps;
    const int chosen = r.pick->result.plan.grasp;
    if (chosen >= 0) s.nodes.push_back(grasp_node(r.pick->result.plan.candidate, 0));
    for (std::size_t i = 0; i < grasps.size() && i < 5; ++i) {
      if (static_cast<int>(i) == chosen) continue;
      s.nodes.push_back(grasp_node(grasps[i], static_cast<int>(s.nodes.size())));
    }
  }
  const std::vector<Eigen::Vector3d> path = tcp_path(r);
  if (path.size() >= 2) {
    io::GltfNode n;
    n.name = "path:tcp";
    n.layer = "path";
    n.primitive = io::GltfPrimitive::line_strip;
    for (const Eigen::Vector3d& x : path) n.positions.push_back(x.cast<float>());
    n.material = {{0.1f, 0.3f, 1.0f, 1}, true, false, "path"};
    s.nodes.push_back(std::move(n));
  }
  return s;
}

void write_outputs(const fs::path& dir, const CycleRecord& r, const std::optional<fs::path>& viewer_assets) {
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw io::FileError(parent.string(), "cannot create the folder: " + ec.message());
  const std::string tag = "." + target.filename().string() + ".partial-" + std::to_string(::getpid());
  const fs::path work = parent / tag;
  fs::remove_all(work, ec);
  try {
    fs::create_directories(work / "views");
    scene::save_workspace(work, r.model);
    io::write_glb(work / "scene.glb", scene_gltf(r));
    io::write_file_atomic(work / "plan.json", plan_json(r));
    io::write_file_atomic(work / "timings.csv", timings_csv(stage_rows(r.views, r.finish, r.pick ? &*r.pick : nullptr)));
    for (std::size_t i = 0; i < r.views.size() && i < r.images.size(); ++i) {
      if (!r.images[i].empty()) io::write_image(work / view_image_name(r.views[i]), r.images[i]);
    }
    io::write_file_atomic(work / "summary.json", summary_json(r));
    if (viewer_assets) {
      fs::copy(*viewer_assets, work, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
      if (ec) throw io::FileError(viewer_assets->string(), "cannot copy the viewer's assets: " + ec.message());
    }
    // Replace DIR: the old one is moved aside first, so that DIR is never half written.
    const fs::path old = parent / ("." + target.filename().string() + ".old-" + std::to_string(::getpid()));
    if (fs::exists(target)) {
      fs::rename(target, old, ec);
      if (ec) throw io::FileError(target.string(), "cannot replace the folder: " + ec.message());
    }
    fs::rename(work, target, ec);
    if (ec) {
      std::error_code back;
      if (fs::exists(old)) fs::rename(old, target, back);
      throw io::FileError(target.string(), "cannot write the folder: " + ec.message());
    }
    fs::remove_all(old, ec);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(work, ec);
    throw io::FileError(e.path1().string(), e.code().message());
  } catch (...) {
    fs::remove_all(work, ec);
    throw;
  }
}

}  // namespace wsm::cycle
