// SPDX-License-Identifier: BSD-3-Clause
#include "grasp_subjects.h"

#include <charconv>
#include <stdexcept>

#include "load_input.h"
#include "plane_options.h"
#include "wsm/grasp/surface_samples.h"
#include "wsm/segment/table_scene.h"

namespace wsm::cli {
namespace {

std::vector<Eigen::Vector3d> finite_points(const core::Cloud& cloud, const std::vector<std::uint32_t>* indices = nullptr) {
  std::vector<Eigen::Vector3d> out;
  auto take = [&](std::size_t i) {
    if (cloud.positions[i].allFinite()) out.push_back(cloud.positions[i].cast<double>());
  };
  if (indices) {
    for (const std::uint32_t i : *indices) take(i);
  } else {
    for (std::size_t i = 0; i < cloud.positions.size(); ++i) take(i);
  }
  return out;
}

GraspSubject database_subject(const SubjectOptions& o, std::size_t samples) {
  const recognize::ObjectDatabase db = recognize::load_database(o.db);
  const int k = db.find(o.model);
  if (k < 0) {
    std::string names;
    for (const auto& e : db.objects) names += (names.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("--model " + o.model + ": not in the database " + o.db + " (it has: " + names + ")");
  }
  const recognize::ObjectEntry& e = db.objects[static_cast<std::size_t>(k)];
  GraspSubject s;
  s.label = "model " + e.name;
  s.mesh = e.mesh;
  s.points = grasp::surface_samples(e.mesh, samples);
  s.stored = e.grasps;
  return s;
}

// The table and its clusters (seed 003 §IV-A, as `wsm segment`), each cluster a subject on it.
std::vector<GraspSubject> cluster_subjects(const SubjectOptions& o, core::StageTimer& timer) {
  PlaneOptions po;
  po.input = o.input;
  po.world = o.world;
  const PlaneRun run = run_planes(po, timer);
  segment::TableSceneParams params;
  if (run.in_world) params.table.up = Eigen::Vector3d::UnitZ();
  segment::TableScene scene;
  {
    auto stage = timer.scope("segment");
    scene = segment::segment_table_scene(run.cloud, run.extraction.planes, params);
  }
  if (scene.table.index < 0) {
    throw std::invalid_argument(o.input + ": no table found, so no clusters stand on one (`wsm segment " + o.input +
                                "` shows the planes; give one object's points without --cluster)");
  }
  const core::Plane& table = run.extraction.planes[static_cast<std::size_t>(scene.table.index)].plane;
  std::size_t first = 0, last = scene.clusters.size();
  if (o.cluster != "all") {
    std::size_t k = 0;
    const auto [end, ec] = std::from_chars(o.cluster.data(), o.cluster.data() + o.cluster.size(), k);
    if (ec != std::errc() || end != o.cluster.data() + o.cluster.size()) {
      throw std::invalid_argument("--cluster " + o.cluster + ": give a cluster index (0 is the largest) or all");
    }
    if (k >= scene.clusters.size()) {
      throw std::invalid_argument("--cluster " + o.cluster + ": the table has " + std::to_string(scene.clusters.size()) +
                                  " clusters (`wsm segment " + o.input + "` lists them; 0 is the largest)");
    }
    first = k;
    last = k + 1;
  }
  std::vector<GraspSubject> out;
  for (std::size_t k = first; k < last; ++k) {
    GraspSubject s;
    s.label = "cluster " + std::to_string(k);
    s.points = finite_points(run.cloud, &scene.clusters[k].indices);
    s.table = table;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::vector<GraspSubject> load_grasp_subjects(const SubjectOptions& o, core::StageTimer& timer) {
  if (!o.db.empty() || !o.model.empty()) {
    if (o.db.empty() || o.model.empty()) throw std::invalid_argument("--db and --model go together: the database and the object in it");
    if (!o.input.empty() || !o.cluster.empty()) throw std::invalid_argument("give INPUT (with --cluster) or --db with --model, not both");
    auto stage = timer.scope("load");
    return {database_subject(o, o.samples)};
  }
  if (o.input.empty()) throw std::invalid_argument("give INPUT (a mesh, a cluster's points, or a scene with --cluster) or --db DIR --model NAME");
  if (!o.cluster.empty()) return cluster_subjects(o, timer);
  auto stage = timer.scope("load");
  const LoadedInput in = load_input(o.input, {});
  GraspSubject s;
  if (in.kind == InputKind::mesh) {
    s.label = "mesh";
    s.mesh = in.mesh;
    s.points = grasp::surface_samples(in.mesh, o.samples);
  } else if (in.kind == InputKind::cloud) {
    s.label = "points";
    s.points = finite_points(in.cloud);
  } else {
    throw std::invalid_argument(o.input + " is not a mesh or a point cloud (give one object's mesh or cluster, or a scene "
                                "cloud with --cluster)");
  }
  return {std::move(s)};
}

}  // namespace wsm::cli
