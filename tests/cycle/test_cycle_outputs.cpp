// SPDX-License-Identifier: BSD-3-Clause
// The cycle's results and outputs: the stage table on hand-made timings (means and totals
// worked out by hand below), timings.csv read back, summary.json's keys, the glTF scene's nodes
// and layers on a hand-made model, the output folder (every file, replaced on a second write,
// nothing left behind on a failure), the evaluation on hand-made models with known errors, the
// pick without a target; and (CycleSim.*, a few seconds each) the whole cycle on a simulated
// table: the pipeline, the evaluation checked against errors computed here from the scene's
// truth, the pick on the fused model, the report folder; and the pick planned on a sim scene's
// ground truth, checked against the target's true place.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plan/plan_scenes.h"
#include "support/recognition_eval.h"
#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/cycle/cycle.h"
#include "wsm/cycle/outputs.h"
#include "wsm/io/file_error.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace wsm::cycle {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

// ---- helpers ------------------------------------------------------------------------------------

scene::ViewReport view_report(const std::string& name, int index, const scene::ViewTimings& t) {
  scene::ViewReport r;
  r.name = name;
  r.index = index;
  r.timing = t;
  r.step.registered = true;
  r.step.result.status = core::StatusCode::ok;
  return r;
}

// Two views with timings chosen to give exact means (ms):
//            keypoints planes recognition masking octree registration view_total
//   view_00     10.5    20     30           4      5       6           80
//   view_01     20.5    40     10           6      7       2          100
//   mean        15.5    30     20           5      6       4           90
std::vector<scene::ViewReport> two_views() {
  return {view_report("view_00", 0, {10.5, 20, 30, 4, 5, 6, 80}),
          view_report("view_01", 1, {20.5, 40, 10, 6, 7, 2, 100})};
}

const std::vector<std::string> kViewStages = {"keypoints", "planes",       "recognition", "masking",
                                              "octree",    "registration", "view_total"};

std::map<std::string, double> stages_of(const StageRow& r) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : r.stages) m[k] = v;
  return m;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The JSON chunk of a .glb file (12-byte header "glTF", then chunk length, "JSON", the text).
json glb_json(const fs::path& p) {
  const std::string bytes = read_text(p);
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0 || bytes.compare(16, 4, "JSON") != 0)
    return nullptr;
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  if (bytes.size() < 20 + static_cast<std::size_t>(length)) return nullptr;
  return json::parse(bytes.substr(20, length));
}

/// Entries of `dir` whose name contains `part`.
std::vector<std::string> entries_containing(const fs::path& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(part) != std::string::npos) out.push_back(n);
  }
  return out;
}

scene::ModelObject box_object(int id, const std::string& name, const Eigen::Vector3d& size,
                              const core::Pose& T, bool known = true) {
  scene::ModelObject o = test::box_object(id, name, size, T);
  o.known = known;
  return o;
}

/// A hand-made model: the table (bounded, z = 0.74, 1.2 × 0.8 m, centred on the origin), an
/// unbounded floor, the target box and another known box on the table, a clutter box (not
/// known), a tiny octree (test::tree_with_cells) with two occupied 10 mm cells, centred at
/// (0.305, -0.095, 0.765) and (0.315, -0.095, 0.765), on the clutter box, the locality sphere
/// around the target, and two views.
scene::WorkspaceModel hand_made_model() {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", test::table_plane(0.74, -0.6, 0.6, -0.4, 0.4)});
  m.planes[0].plane.bounds.T_frame_box.translation() =
      Eigen::Vector3d(0, 0, 0.74);  // the box centre
  m.planes.push_back({"floor", test::floor_plane(0.0)});
  scene::ModelObject target =
      box_object(3, "box_a", {0.06, 0.04, 0.1}, test::pose_at({0.1, 0.0, 0.79}, 0.3));
  target.target = true;
  target.provenance = {"recognized", 0, 1, 2, 0.8, 40, 0.002};
  m.objects.push_back(target);
  m.objects.push_back(box_object(5, "can_b", {0.06, 0.06, 0.12}, test::pose_at({-0.2, 0.1, 0.8})));
  m.objects.push_back(
      box_object(7, "clutter_0", {0.05, 0.05, 0.05}, test::pose_at({0.3, -0.1, 0.765}), false));
  m.obstacles = test::tree_with_cells(
      0.01, octree::CellState::empty,
      {{{0.305, -0.095, 0.765}, octree::Octree::kMaxDepth, octree::CellState::occupied},
       {{0.315, -0.095, 0.765}, octree::Octree::kMaxDepth, octree::CellState::occupied}});
  m.locality = octree::LocalitySphere{{0.1, 0.0, 0.79}, 0.35};
  m.obstacles_provenance = {"measured", 0, 1, 2, 1.0, 0, 0};
  m.views.push_back(
      {"view_00", core::look_at({0.0, -0.8, 1.4}, {0.1, 0.0, 0.79}), true, "ok", 100, 0.004});
  m.views.push_back(
      {"view_01", core::look_at({0.6, -0.6, 1.3}, {0.1, 0.0, 0.79}), true, "ok", 90, 0.005});
  return m;
}

CycleRecord hand_made_record() {
  CycleRecord r;
  r.input = "hand-made";
  r.model = hand_made_model();
  r.views = two_views();
  r.finish.octree_build_ms = 12.25;
  r.finish.locality = *r.model.locality;
  r.finish.locality_source = "target";
  r.obstacle_points = {{0.3f, -0.1f, 0.79f}, {0.31f, -0.1f, 0.79f}};
  return r;
}

// ---- the stage table
// ------------------------------------------------------------------------------

TEST(CycleStages, RowsOfViewsMeanAndModelByHand) {
  const std::vector<scene::ViewReport> views = two_views();
  scene::FinishReport finish;
  finish.octree_build_ms = 12.25;
  PickOutcome pick;
  pick.attempted = true;
  pick.result.access_ms = 3;
  pick.result.world_ms = 1.5;
  pick.result.plan.planning_ms = 20;
  const std::vector<StageRow> rows = stage_rows(views, finish, &pick);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].scope, "view_00");
  EXPECT_EQ(rows[1].scope, "view_01");
  EXPECT_EQ(rows[2].scope, "mean");
  EXPECT_EQ(rows[3].scope, "model");
  for (std::size_t r = 0; r < 3; ++r) {
    ASSERT_EQ(rows[r].stages.size(), kViewStages.size()) << rows[r].scope;
    for (std::size_t k = 0; k < kViewStages.size(); ++k)
      EXPECT_EQ(rows[r].stages[k].first, kViewStages[k]);
  }
  const double expected_mean[7] = {15.5, 30, 20, 5, 6, 4, 90};
  for (std::size_t k = 0; k < 7; ++k)
    EXPECT_DOUBLE_EQ(rows[2].stages[k].second, expected_mean[k]) << kViewStages[k];
  EXPECT_DOUBLE_EQ(rows[0].stages[0].second, 10.5);
  EXPECT_DOUBLE_EQ(rows[1].stages[6].second, 100);
  // The model row: octree_build 12.25, access 3, plan = world 1.5 + planning 20 = 21.5, total =
  // the views' totals 80 + 100 plus 12.25 + 3 + 21.5 = 216.75.
  ASSERT_EQ(rows[3].stages.size(), 4u);
  EXPECT_EQ(rows[3].stages[0].first, "octree_build");
  EXPECT_EQ(rows[3].stages[1].first, "access");
  EXPECT_EQ(rows[3].stages[2].first, "plan");
  EXPECT_EQ(rows[3].stages[3].first, "total");
  EXPECT_DOUBLE_EQ(rows[3].stages[0].second, 12.25);
  EXPECT_DOUBLE_EQ(rows[3].stages[1].second, 3);
  EXPECT_DOUBLE_EQ(rows[3].stages[2].second, 21.5);
  EXPECT_DOUBLE_EQ(rows[3].stages[3].second, 216.75);

  // A pick not attempted, or none: access and plan 0, total 80 + 100 + 12.25 = 192.25.
  PickOutcome skipped;
  skipped.result.access_ms = 99;
  for (const PickOutcome* p : std::vector<const PickOutcome*>{&skipped, nullptr}) {
    const auto m = stages_of(stage_rows(views, finish, p).back());
    EXPECT_DOUBLE_EQ(m.at("access"), 0);
    EXPECT_DOUBLE_EQ(m.at("plan"), 0);
    EXPECT_DOUBLE_EQ(m.at("total"), 192.25);
  }
}

TEST(CycleStages, NoViewsGivesTheModelRowOnly) {
  scene::FinishReport finish;
  finish.octree_build_ms = 2;
  const std::vector<StageRow> rows = stage_rows({}, finish, nullptr);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].scope, "model");
  EXPECT_DOUBLE_EQ(stages_of(rows[0]).at("total"), 2);
}

TEST(CycleStages, TimingsCsvReadsBack) {
  scene::FinishReport finish;
  finish.octree_build_ms = 12.25;
  const std::vector<StageRow> rows = stage_rows(two_views(), finish, nullptr);
  const std::string csv = timings_csv(rows);
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "scope,stage,ms");
  std::vector<std::tuple<std::string, std::string, double>> read;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    ASSERT_NE(a, std::string::npos) << line;
    ASSERT_NE(b, std::string::npos) << line;
    EXPECT_EQ(line.find(',', b + 1), std::string::npos) << line;
    read.emplace_back(line.substr(0, a), line.substr(a + 1, b - a - 1),
                      std::stod(line.substr(b + 1)));
  }
  std::size_t n = 0;
  for (const StageRow& r : rows) {
    for (const auto& [stage, ms] : r.stages) {
      ASSERT_LT(n, read.size());
      EXPECT_EQ(std::get<0>(read[n]), r.scope);
      EXPECT_EQ(std::get<1>(read[n]), stage);
      EXPECT_NEAR(std::get<2>(read[n]), ms, 5e-4)
          << r.scope << " " << stage;  // printed with 3 decimals
      ++n;
    }
  }
  EXPECT_EQ(n, read.size());
  EXPECT_EQ(n, 3u * 7u + 4u);
  EXPECT_EQ(timings_csv({}), "scope,stage,ms\n");
}

// ---- summary.json, plan.json, the glTF scene
// -------------------------------------------------------

TEST(CycleOutputs, SummaryJsonHasEveryKey) {
  CycleRecord r = hand_made_record();
  json j = json::parse(summary_json(r));
  for (const char* key : {"input", "stages_ms", "views", "planes", "objects", "octree", "plan"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j.contains("evaluation"));
  EXPECT_EQ(j["input"], "hand-made");
  EXPECT_DOUBLE_EQ(j["stages_ms"]["mean_view"]["keypoints"].get<double>(), 15.5);
  EXPECT_DOUBLE_EQ(j["stages_ms"]["model"]["total"].get<double>(), 192.25);
  ASSERT_EQ(j["views"].size(), 2u);
  EXPECT_EQ(j["views"][0]["name"], "view_00");
  EXPECT_EQ(j["views"][1]["registered"], true);
  EXPECT_DOUBLE_EQ(j["views"][1]["timing_ms"]["view_total"].get<double>(), 100);
  EXPECT_FALSE(j["views"][0].contains("image")) << "no image given";
  ASSERT_EQ(j["planes"].size(), 2u);
  EXPECT_EQ(j["planes"][0]["name"], "table");
  EXPECT_NEAR(j["planes"][0]["area_m2"].get<double>(), 0.96, 1e-12);
  EXPECT_FALSE(j["planes"][1].contains("area_m2")) << "the floor is unbounded";
  ASSERT_EQ(j["objects"].size(), 3u);
  EXPECT_EQ(j["objects"][0]["id"], 3);
  EXPECT_EQ(j["objects"][0]["target"], true);
  EXPECT_EQ(j["objects"][0]["provenance"]["source"], "recognized");
  EXPECT_EQ(j["objects"][0]["provenance"]["views"], 2);
  EXPECT_EQ(j["octree"]["occupied"], 2);
  EXPECT_EQ(j["octree"]["locality"]["source"], "target");
  EXPECT_DOUBLE_EQ(j["octree"]["locality"]["radius_m"].get<double>(), 0.35);
  EXPECT_EQ(j["plan"]["attempted"], false);

  Evaluation e;
  e.table_found = true;
  e.target_recognized = true;
  e.target_translation_m = 0.03;
  e.known_objects = 2;
  e.known_found = 2;
  e.registered_views = 2;
  r.evaluation = e;
  j = json::parse(summary_json(r));
  ASSERT_TRUE(j.contains("evaluation"));
  for (const char* key : {"table", "target", "objects", "octree", "registration", "plan_success"}) {
    EXPECT_TRUE(j["evaluation"].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["evaluation"]["target"]["translation_m"].get<double>(), 0.03);
  EXPECT_EQ(j["evaluation"]["objects"]["found"], 2);
  // Camera poses alone (a dataset's trajectory): only the registration.
  r.evaluation->scene_truth = false;
  j = json::parse(summary_json(r));
  ASSERT_TRUE(j.contains("evaluation"));
  EXPECT_TRUE(j["evaluation"].contains("registration"));
  EXPECT_FALSE(j["evaluation"].contains("target"));

  // No octree: null.
  r.model.obstacles.reset();
  j = json::parse(summary_json(r));
  EXPECT_TRUE(j["octree"].is_null());
}

TEST(CycleOutputs, PlanJsonWithoutAPick) {
  CycleRecord r = hand_made_record();
  json j = json::parse(plan_json(r));
  EXPECT_EQ(j["attempted"], false);
  EXPECT_EQ(j["success"], false);
  PickOutcome skipped;
  skipped.skipped = "no target in the model";
  skipped.robot = "wsm_arm";
  r.pick = skipped;
  j = json::parse(plan_json(r));
  EXPECT_EQ(j["attempted"], false);
  EXPECT_EQ(j["status"], "not_attempted");
  EXPECT_EQ(j["detail"], "no target in the model");
  EXPECT_EQ(j["robot"], "wsm_arm");
}

TEST(CycleOutputs, SceneGltfNodesAndLayers) {
  const CycleRecord r = hand_made_record();
  const io::GltfScene s = scene_gltf(r);
  std::map<std::string, const io::GltfNode*> by_name;
  for (const io::GltfNode& n : s.nodes) {
    EXPECT_TRUE(by_name.emplace(n.name, &n).second) << "repeated node " << n.name;
  }
  // The bounded table as a fan of its hull (4 corners: 2 triangles); the unbounded floor has
  // no node.
  ASSERT_TRUE(by_name.count("plane:table"));
  const io::GltfNode& table = *by_name.at("plane:table");
  EXPECT_EQ(table.layer, "planes");
  EXPECT_EQ(table.positions.size(), 4u);
  EXPECT_EQ(table.indices.size(), 6u);
  for (const Eigen::Vector3f& p : table.positions) EXPECT_NEAR(p.z(), 0.74f, 1e-6f);
  EXPECT_FALSE(by_name.count("plane:floor"));
  // Each object's mesh at its pose, named object:<id>:<name>.
  for (const scene::ModelObject& o : r.model.objects) {
    const std::string name = "object:" + std::to_string(o.id) + ":" + o.name;
    ASSERT_TRUE(by_name.count(name)) << name;
    const io::GltfNode& n = *by_name.at(name);
    EXPECT_EQ(n.layer, "objects");
    EXPECT_EQ(n.positions.size(), o.mesh.vertices.size());
    EXPECT_EQ(n.indices.size(), 3 * o.mesh.triangles.size());
    EXPECT_TRUE(n.T_parent_node.isApprox(o.T_world_object.matrix(), 1e-12)) << name;
    EXPECT_EQ(n.extras.at("target"), o.target ? "true" : "false");
  }
  // The two occupied 10 mm cells as one instanced box; the empty leaves (of many sizes) in
  // layer octree_empty; the obstacle points.
  ASSERT_TRUE(by_name.count("octree:occupied:10mm"));
  const io::GltfNode& occ = *by_name.at("octree:occupied:10mm");
  EXPECT_EQ(occ.layer, "octree_occupied");
  ASSERT_EQ(occ.instance_translations.size(), 2u);
  std::set<std::pair<long, long>> centres;
  for (const Eigen::Vector3f& c : occ.instance_translations) {
    centres.insert({std::lround(c.x() * 1000), std::lround(c.y() * 1000)});
    EXPECT_NEAR(c.z(), 0.765f, 0.006f);
  }
  EXPECT_EQ(centres, (std::set<std::pair<long, long>>{{305, -95}, {315, -95}}));
  for (const Eigen::Vector3f& sc : occ.instance_scales) EXPECT_NEAR(sc.x(), 0.01f, 1e-6f);
  bool any_empty = false;
  for (const io::GltfNode& n : s.nodes) {
    if (n.name.rfind("octree:empty:", 0) == 0) {
      any_empty = true;
      EXPECT_EQ(n.layer, "octree_empty");
    }
    EXPECT_NE(n.name.rfind("octree:unknown:", 0), 0u) << "the hand-made tree has no unknown leaf";
  }
  EXPECT_TRUE(any_empty);
  ASSERT_TRUE(by_name.count("points"));
  EXPECT_EQ(by_name.at("points")->layer, "points");
  EXPECT_EQ(by_name.at("points")->positions.size(), 2u);
  // Without a pick: no grasps, no path.
  for (const io::GltfNode& n : s.nodes) {
    EXPECT_NE(n.layer, "grasps");
    EXPECT_NE(n.layer, "path");
  }
  // It encodes (every node valid).
  const std::string glb = io::encode_glb(s);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
}

// ---- the output folder
// ----------------------------------------------------------------------------

const char* const kFiles[] = {"workspace.json", "scene.glb", "plan.json", "timings.csv",
                              "summary.json"};

TEST(CycleOutputs, WriteOutputsWritesEveryFile) {
  const test::ScratchDir scratch;
  const fs::path dir = scratch / "out";
  CycleRecord r = hand_made_record();
  r.images = {core::ImageU8(8, 6, 3, 200), core::ImageU8{}};
  write_outputs(dir, r, std::nullopt);
  for (const char* f : kFiles) EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  EXPECT_TRUE(fs::exists(dir / "obstacles.bt"));
  EXPECT_FALSE(fs::exists(dir / "report.html")) << "no viewer assets given";
  // The view with an image gets views/000_view_00.png, named in summary.json.
  EXPECT_TRUE(fs::exists(dir / "views" / "000_view_00.png"));
  EXPECT_FALSE(fs::exists(dir / "views" / "001_view_01.png"));
  const json summary = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(summary["views"][0]["image"], "views/000_view_00.png");
  EXPECT_EQ(json::parse(read_text(dir / "plan.json"))["attempted"], false);
  EXPECT_EQ(read_text(dir / "timings.csv"), timings_csv(stage_rows(r.views, r.finish, nullptr)));
  // The model reads back: its objects with their ids and poses.
  const scene::WorkspaceModel back = scene::load_workspace(dir);
  ASSERT_EQ(back.objects.size(), 3u);
  EXPECT_EQ(back.objects[0].id, 3);
  EXPECT_TRUE(back.objects[0].target);
  EXPECT_TRUE(back.objects[0].T_world_object.isApprox(r.model.objects[0].T_world_object, 1e-9));
  ASSERT_TRUE(back.obstacles.has_value());
  EXPECT_EQ(back.obstacles->state_at({0.3005, -0.0995, 0.7655}), octree::CellState::occupied);
  // scene.glb's nodes are the scene's.
  const json glb = glb_json(dir / "scene.glb");
  ASSERT_TRUE(glb.is_object());
  std::set<std::string> names;
  for (const json& n : glb["nodes"]) names.insert(n.value("name", ""));
  EXPECT_TRUE(names.count("plane:table"));
  EXPECT_TRUE(names.count("object:3:box_a"));
  // Nothing left beside it.
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());
  EXPECT_TRUE(entries_containing(scratch.path(), ".old-").empty());
}

TEST(CycleOutputs, WriteOutputsReplacesTheFolder) {
  const test::ScratchDir scratch;
  const fs::path dir = scratch / "out";
  CycleRecord r = hand_made_record();
  write_outputs(dir, r, std::nullopt);
  { std::ofstream(dir / "stale.txt") << "from before"; }
  r.input = "second";
  r.model.objects.pop_back();
  write_outputs(dir, r, std::nullopt);
  EXPECT_FALSE(fs::exists(dir / "stale.txt")) << "the folder is replaced, not merged";
  for (const char* f : kFiles) EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  const json summary = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(summary["input"], "second");
  EXPECT_EQ(summary["objects"].size(), 2u);
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());
  EXPECT_TRUE(entries_containing(scratch.path(), ".old-").empty());
  // A trailing separator names the same folder.
  write_outputs(dir.string() + "/", r, std::nullopt);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(entries_containing(scratch.path(), "out").size(), 1u);
}

TEST(CycleOutputs, FailedWriteLeavesNothingBehind) {
  const test::ScratchDir scratch;
  const fs::path dir = scratch / "out";
  // An invalid model (an object's pose that is not rigid), which save_workspace rejects: no
  // folder at all.
  CycleRecord bad = hand_made_record();
  bad.model.objects[1].T_world_object.linear() *= 1.5;
  EXPECT_THROW_WITH(write_outputs(dir, bad, std::nullopt), std::invalid_argument, "can_b");
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());

  // An existing folder stays as it was.
  write_outputs(dir, hand_made_record(), std::nullopt);
  const std::string before = read_text(dir / "summary.json");
  { std::ofstream(dir / "marker.txt") << "kept"; }
  EXPECT_THROW(write_outputs(dir, bad, std::nullopt), std::invalid_argument);
  EXPECT_EQ(read_text(dir / "marker.txt"), "kept");
  EXPECT_EQ(read_text(dir / "summary.json"), before);
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());
  EXPECT_TRUE(entries_containing(scratch.path(), ".old-").empty());

  // Viewer assets that do not exist: the last step fails, after everything else was written.
  EXPECT_THROW_WITH(write_outputs(dir, hand_made_record(), scratch / "no-such-assets"),
                    io::FileError, "no-such-assets");
  EXPECT_EQ(read_text(dir / "marker.txt"), "kept");
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());

  // A parent that cannot be a folder (a regular file).
  { std::ofstream(scratch / "file") << "x"; }
  EXPECT_THROW(write_outputs(scratch / "file" / "out", hand_made_record(), std::nullopt),
               io::FileError);
  EXPECT_TRUE(fs::is_regular_file(scratch / "file"));
  EXPECT_TRUE(entries_containing(scratch.path(), ".partial-").empty());
}

// ---- the evaluation on hand-made models
// -------------------------------------------------------------

/// The truth for the evaluation: hand_made_model with ground-truth provenance.
scene::WorkspaceModel truth_model() {
  scene::WorkspaceModel t = hand_made_model();
  t.obstacles.reset();
  t.locality.reset();
  return t;
}

std::vector<core::Pose> true_poses(const scene::WorkspaceModel& t) {
  std::vector<core::Pose> out;
  for (const scene::ModelView& v : t.views) out.push_back(v.T_world_camera);
  return out;
}

TEST(CycleEvaluate, IdenticalModelsHaveNoError) {
  const scene::WorkspaceModel truth = truth_model();
  const Evaluation e = evaluate(truth, truth, true_poses(truth), nullptr);
  EXPECT_TRUE(e.scene_truth);
  EXPECT_TRUE(e.table_found);
  EXPECT_NEAR(e.table_normal_deg, 0, 1e-6);
  EXPECT_NEAR(e.table_offset_m, 0, 1e-12);
  EXPECT_TRUE(e.target_recognized);
  EXPECT_EQ(e.target_translation_m, 0);
  EXPECT_NEAR(e.target_rotation_deg, 0, 1e-6);
  EXPECT_EQ(e.known_objects, 2);  // box_a and can_b; the clutter is not known
  EXPECT_EQ(e.known_found, 2);
  EXPECT_EQ(e.false_objects, 0);
  EXPECT_EQ(e.obstacle_samples, 0u) << "no octree";
  EXPECT_EQ(e.registered_views, 2u);
  EXPECT_NEAR(e.registration_max_m, 0, 1e-12);
  EXPECT_NEAR(e.registration_max_deg, 0, 1e-6);
  EXPECT_FALSE(e.plan_success);
}

TEST(CycleEvaluate, TargetMovedThreeCentimetresAndTurned) {
  const scene::WorkspaceModel truth = truth_model();
  scene::WorkspaceModel m = truth;
  // 3 cm along a diagonal (0.6, 0.8, 0) · 0.03 and 4° about z.
  m.objects[0].T_world_object.translation() += Eigen::Vector3d(0.018, 0.024, 0);
  m.objects[0].T_world_object.linear() =
      Eigen::AngleAxisd(4 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      m.objects[0].T_world_object.linear();
  const Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_TRUE(e.target_recognized);
  EXPECT_NEAR(e.target_translation_m, 0.03, 1e-9);
  EXPECT_NEAR(e.target_rotation_deg, 4, 1e-6);
  EXPECT_EQ(e.known_found, 2) << "3 cm is within the 5 cm match";
  EXPECT_EQ(e.false_objects, 0);
}

TEST(CycleEvaluate, ObjectTenCentimetresAwayIsNotFoundAndFalse) {
  const scene::WorkspaceModel truth = truth_model();
  scene::WorkspaceModel m = truth;
  m.objects[1].T_world_object.translation() += Eigen::Vector3d(0, 0.1, 0);  // can_b
  Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.known_objects, 2);
  EXPECT_EQ(e.known_found, 1);
  EXPECT_EQ(e.false_objects, 1);
  EXPECT_TRUE(e.target_recognized);
  // The target itself 10 cm away: not recognized.
  m = truth;
  m.objects[0].T_world_object.translation() += Eigen::Vector3d(0.1, 0, 0);
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_FALSE(e.target_recognized);
  EXPECT_EQ(e.known_found, 1);
  EXPECT_EQ(e.false_objects, 1);
  // An object of another model at the target's place is not the target.
  m = truth;
  m.objects[0].name = "mug_9";
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_FALSE(e.target_recognized);
  EXPECT_EQ(e.false_objects, 1);
  // Nothing recognized.
  m = truth;
  m.objects.clear();
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.known_found, 0);
  EXPECT_EQ(e.false_objects, 0);
  EXPECT_FALSE(e.target_recognized);
}

TEST(CycleEvaluate, UnknownClusterVolumeIsNoFalseObject) {
  // The pipeline's bounding volume of an unknown cluster (known = false, a name no true object
  // has) claims no model: it is not a false recognition. A recognized object of a model the
  // truth does not hold still is.
  const scene::WorkspaceModel truth = truth_model();
  scene::WorkspaceModel m = truth;
  m.objects.push_back(box_object(9, "cluster_0", {0.05, 0.05, 0.05}, test::pose_at({-0.3, -0.2, 0.765}), false));
  Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.false_objects, 0);
  EXPECT_EQ(e.known_found, 2);
  m.objects.back().known = true;
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.false_objects, 1);
}

TEST(CycleEvaluate, TableTiltedAndRaised) {
  const scene::WorkspaceModel truth = truth_model();
  scene::WorkspaceModel m = truth;
  // Unbounded, 5 mm higher: the foot point (0, 0, 0.745) is 5 mm off the true plane.
  m.planes[0].plane = core::Plane::from_point_normal({0, 0, 0.745}, {0, 0, 1});
  Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_TRUE(e.table_found);
  EXPECT_NEAR(e.table_normal_deg, 0, 1e-6);
  EXPECT_NEAR(e.table_offset_m, 0.005, 1e-9);
  // Tilted by 2° about x through (0, 0, 0.74), its normal pointing down (the sign does not
  // count): 2°, and the foot point stays on the true plane.
  const Eigen::Vector3d n =
      -(Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
  m.planes[0].plane = core::Plane::from_point_normal({0, 0, 0.74}, n);
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_NEAR(e.table_normal_deg, 2, 1e-6);
  EXPECT_NEAR(e.table_offset_m,
              std::abs(truth.planes[0].plane.signed_distance(-m.planes[0].plane.offset * n)),
              1e-12);
  // No plane named table.
  m.planes[0].name = "plane_0";
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_FALSE(e.table_found);
}

TEST(CycleEvaluate, OctreeMissedAndUnknownShares) {
  const scene::WorkspaceModel truth = truth_model();
  scene::WorkspaceModel m = truth;
  // The clutter box (core::make_box: 4 vertices per face, 24, + 12 triangle centroids = 36
  // samples) inside the sphere, in a tree that is all empty: every sample missed.
  m.locality = octree::LocalitySphere{{0.3, -0.1, 0.765}, 0.2};
  m.obstacles = octree::Octree(0.01, octree::CellState::empty);
  Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.obstacle_samples, 36u);
  EXPECT_DOUBLE_EQ(e.missed_obstacle_fraction, 1.0);
  EXPECT_DOUBLE_EQ(e.unknown_obstacle_fraction, 0.0);
  // All unknown: none missed, all unknown.
  m.obstacles = octree::Octree(0.01, octree::CellState::unknown);
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_DOUBLE_EQ(e.missed_obstacle_fraction, 0.0);
  EXPECT_DOUBLE_EQ(e.unknown_obstacle_fraction, 1.0);
  // All occupied: neither.
  m.obstacles = octree::Octree(0.01, octree::CellState::occupied);
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_DOUBLE_EQ(e.missed_obstacle_fraction, 0.0);
  EXPECT_DOUBLE_EQ(e.unknown_obstacle_fraction, 0.0);
  // The sphere elsewhere: no sample counts.
  m.locality = octree::LocalitySphere{{-0.5, 0.3, 0.8}, 0.1};
  e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.obstacle_samples, 0u);
  EXPECT_EQ(e.missed_obstacle_fraction, 0.0);
}

TEST(CycleEvaluate, RegistrationMedianAndWorst) {
  scene::WorkspaceModel truth = truth_model();
  truth.views.push_back(
      {"view_02", core::look_at({-0.6, -0.6, 1.3}, {0.1, 0.0, 0.79}), true, "ok", 80, 0.005});
  truth.views.push_back(
      {"view_03", core::look_at({0.0, -0.9, 1.1}, {0.1, 0.0, 0.79}), true, "ok", 80, 0.005});
  scene::WorkspaceModel m = truth;
  // Errors: view 0 none, view 1 1 cm and 1°, view 2 3 cm and 3°, view 3 not registered (10 cm
  // off, not counted): median 1 cm / 1°, worst 3 cm / 3°.
  m.views[1].T_world_camera.translation() += Eigen::Vector3d(0.01, 0, 0);
  m.views[1].T_world_camera.linear() =
      Eigen::AngleAxisd(1 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      m.views[1].T_world_camera.linear();
  m.views[2].T_world_camera.translation() += Eigen::Vector3d(0, 0, -0.03);
  m.views[2].T_world_camera.linear() =
      Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      m.views[2].T_world_camera.linear();
  m.views[3].T_world_camera.translation() += Eigen::Vector3d(0.1, 0, 0);
  m.views[3].registered = false;
  Evaluation e = evaluate(m, truth, true_poses(truth), nullptr);
  EXPECT_EQ(e.registered_views, 3u);
  EXPECT_NEAR(e.registration_median_m, 0.01, 1e-9);
  EXPECT_NEAR(e.registration_max_m, 0.03, 1e-9);
  EXPECT_NEAR(e.registration_median_deg, 1, 1e-6);
  EXPECT_NEAR(e.registration_max_deg, 3, 1e-6);
  // No true poses: nothing compared.
  e = evaluate(m, truth, {}, nullptr);
  EXPECT_EQ(e.registered_views, 0u);
  EXPECT_EQ(e.registration_max_m, 0);
}

// ---- the pick
// --------------------------------------------------------------------------------------

TEST(CyclePick, NoTargetIsNotAttempted) {
  render::Renderer renderer;
  const robot::RobotModel arm = robot::RobotModel::builtin();
  scene::WorkspaceModel m = hand_made_model();
  for (scene::ModelObject& o : m.objects) o.target = false;
  const PickOutcome p = plan_target_pick(renderer, m, arm, {});
  EXPECT_FALSE(p.attempted);
  EXPECT_FALSE(p.success());
  EXPECT_NE(p.skipped.find("no target"), std::string::npos) << p.skipped;
  EXPECT_EQ(p.robot, arm.name());
}

// ---- the whole cycle on a simulated table
// ------------------------------------------------------------

/// `wsm demo --views 3` without the pose noise: seed 2's table (its target mug fits the jaws),
/// three RGB-D views, written as a sim folder for its ground truth.
struct DemoCycle {
  sim::Scene scene;
  std::vector<sim::SensorFrame> frames;
  scene::WorkspaceModel truth;
  CycleRecord record;
};

const DemoCycle& demo_cycle() {
  static const DemoCycle d = [] {
    DemoCycle c;
    sim::SceneParams sp;
    sp.seed = 2;
    c.scene = sim::generate_scene(sp);
    render::Renderer renderer;
    {
      sim::SceneRenderer sr(renderer, c.scene);
      c.frames = sim::target_views(sr, c.scene, 3, sim::SensorParams{}, 0.75, sp.seed);
    }
    const test::ScratchDir dir;
    sim::write_sim_output(dir.path(), c.scene, c.frames, sim::SensorParams{});
    c.truth = scene::load_sim_ground_truth(dir.path());

    CycleRecord& r = c.record;
    r.input = "sim seed 2 (rgbd, 3 views)";
    scene::ModelBuilder builder(test::catalog_database(),
                                scene::TargetChoice{c.scene.target().model, std::nullopt});
    std::vector<core::Pose> poses;
    for (std::size_t i = 0; i < c.frames.size(); ++i) {
      const sim::SensorFrame& f = c.frames[i];
      scene::PipelineView v;
      v.name = "view_0" + std::to_string(i);
      v.cloud = core::cloud_from_rgbd(f.depth, f.color, f.camera);
      v.image = f.color;
      v.camera = f.camera;
      v.T_world_camera = f.T_world_camera;
      r.images.push_back(f.color);
      r.views.push_back(builder.add_view(std::move(v)));
      poses.push_back(f.T_world_camera);
    }
    r.obstacle_points = builder.obstacle_sample();
    r.model = builder.finish(&r.finish);
    r.robot = std::make_shared<const robot::RobotModel>(robot::RobotModel::builtin());
    r.pick = plan_target_pick(renderer, r.model, *r.robot, {});
    r.evaluation = evaluate(r.model, c.truth, poses, &*r.pick);
    return c;
  }();
  return d;
}

TEST(CycleSim, EvaluationAgreesWithTheScenesTruth) {
  const DemoCycle& c = demo_cycle();
  ASSERT_TRUE(c.record.finish.status.ok()) << c.record.finish.status.detail;
  ASSERT_TRUE(c.record.evaluation.has_value());
  const Evaluation& e = *c.record.evaluation;
  const scene::WorkspaceModel& m = c.record.model;

  // The table against sim::Scene::table_plane, computed here.
  EXPECT_TRUE(e.table_found);
  const auto table = std::find_if(m.planes.begin(), m.planes.end(),
                                  [](const auto& p) { return p.name == "table"; });
  ASSERT_NE(table, m.planes.end());
  const double angle =
      std::acos(std::min(1.0, std::abs(table->plane.normal.dot(c.scene.table_plane.normal)))) /
      kDeg;
  EXPECT_NEAR(e.table_normal_deg, angle, 1e-6);
  EXPECT_LT(e.table_normal_deg, 1.0);
  EXPECT_LT(e.table_offset_m, 0.005);

  // The target against the scene's target pose.
  const sim::SceneObject& target = c.scene.target();
  const auto found =
      std::find_if(m.objects.begin(), m.objects.end(), [](const auto& o) { return o.target; });
  ASSERT_NE(found, m.objects.end());
  EXPECT_TRUE(e.target_recognized);
  EXPECT_NEAR(e.target_translation_m,
              core::translation_error_m(found->T_world_object, target.T_world_object), 1e-12);
  EXPECT_NEAR(e.target_rotation_deg,
              core::rotation_error_rad(found->T_world_object, target.T_world_object) / kDeg, 1e-9);
  EXPECT_LT(e.target_translation_m, 0.02);
  EXPECT_LT(e.target_rotation_deg, 5.0);

  // The known objects of the scene (3) and the unknown ones' samples in the sphere.
  int known = 0;
  for (const sim::SceneObject& o : c.scene.objects) known += o.known ? 1 : 0;
  EXPECT_EQ(e.known_objects, known);
  EXPECT_GE(e.known_found, 1);
  EXPECT_LE(e.known_found, known);
  EXPECT_EQ(e.false_objects, 0);
  EXPECT_GT(e.obstacle_samples, 0u);
  EXPECT_LT(e.missed_obstacle_fraction, 0.05);

  // Registration against the frames' poses, computed here.
  double worst = 0;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    worst = std::max(
        worst, core::translation_error_m(m.views[i].T_world_camera, c.frames[i].T_world_camera));
  }
  EXPECT_EQ(e.registered_views, 3u);
  EXPECT_NEAR(e.registration_max_m, worst, 1e-12);
  EXPECT_LT(e.registration_max_m, 0.02);
  EXPECT_EQ(e.plan_success, c.record.pick->success());
}

TEST(CycleSim, PickOnTheFusedModel) {
  // The pick is attempted on the object the pipeline flagged; whether the analysis finds a
  // grasp on this model is the access module's (tested there): here its outcome must be what
  // plan.json and the evaluation say.
  const DemoCycle& c = demo_cycle();
  ASSERT_TRUE(c.record.pick.has_value());
  const PickOutcome& p = *c.record.pick;
  ASSERT_TRUE(p.attempted) << p.skipped;
  ASSERT_LT(p.target, c.record.model.objects.size());
  EXPECT_TRUE(c.record.model.objects[p.target].target);
  EXPECT_EQ(c.record.model.objects[p.target].name, c.scene.target().model);
  EXPECT_EQ(p.robot, "wsm_arm");
  const json j = json::parse(plan_json(c.record));
  EXPECT_EQ(j["attempted"], true);
  EXPECT_EQ(j["success"], p.success());
  EXPECT_EQ(j["status"], std::string(plan::to_string(p.result.plan.status)));
  EXPECT_EQ(j["target"]["name"], c.scene.target().model);
}

/// seed 4's table as its ground truth (the model a perfect pipeline would give; its can is
/// reachable, as cli_plan_sim shows), planned with the built-in arm.
struct TruthPick {
  sim::Scene scene;
  CycleRecord record;
};

TruthPick truth_pick() {
  TruthPick t;
  t.scene = sim::generate_scene({.seed = 4});
  const test::ScratchDir dir;
  sim::write_sim_output(dir.path(), t.scene, {}, sim::SensorParams{});
  t.record.input = "sim seed 4 (ground truth)";
  t.record.model = scene::load_sim_ground_truth(dir.path());
  t.record.robot = std::make_shared<const robot::RobotModel>(robot::RobotModel::builtin());
  render::Renderer renderer;
  t.record.pick = plan_target_pick(renderer, t.record.model, *t.record.robot, {});
  return t;
}

TEST(CycleSim, PickOnTheGroundTruth) {
  const TruthPick t = truth_pick();
  const PickOutcome& p = *t.record.pick;
  ASSERT_TRUE(p.attempted) << p.skipped;
  const sim::SceneObject& target = t.scene.target();
  ASSERT_LT(p.target, t.record.model.objects.size());
  EXPECT_EQ(t.record.model.objects[p.target].name, target.model);
  EXPECT_TRUE(t.record.model.objects[p.target].target);
  ASSERT_TRUE(p.success()) << plan::to_string(p.result.plan.status) << ": " << p.result.plan.detail;
  // The base beside the table (outside its top, the table size of the scene) and the grasp at
  // the true target: within its footprint radius plus 2 cm of its axis.
  const Eigen::Vector3d base = p.T_world_base.translation();
  EXPECT_TRUE(std::abs(base.x()) > 0.5 * t.scene.table_size_m.x() ||
              std::abs(base.y()) > 0.5 * t.scene.table_size_m.y())
      << base.transpose();
  const sim::ObjectModel& model = t.scene.models[static_cast<std::size_t>(target.id)];
  const Eigen::Vector3d grasp = p.result.plan.candidate.T_world_grasp.translation();
  const Eigen::Vector3d axis = target.T_world_object.translation();
  EXPECT_LT(Eigen::Vector2d(grasp.x() - axis.x(), grasp.y() - axis.y()).norm(),
            model.footprint_radius_m + 0.02)
      << "grasp at " << grasp.transpose() << ", target at " << axis.transpose();
  // The stage table's model row has the pick's own times.
  const auto model_row = stages_of(stage_rows({}, {}, &p).back());
  EXPECT_DOUBLE_EQ(model_row.at("access"), p.result.access_ms);
  EXPECT_DOUBLE_EQ(model_row.at("plan"), p.result.world_ms + p.result.plan.planning_ms);
  // plan.json: the segments in order, the TCP path (from the robot's forward kinematics at the
  // base: it starts at the start configuration's TCP), the target.
  const json j = json::parse(plan_json(t.record));
  EXPECT_EQ(j["success"], true);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["target"]["name"], target.model);
  ASSERT_FALSE(j["segments"].empty());
  EXPECT_EQ(j["segments"].front()["name"], "start-access");
  EXPECT_EQ(j["segments"].front()["kind"], "free");
  EXPECT_EQ(j["segments"].back()["name"], "removal-goal");
  ASSERT_GE(j["tcp_path"].size(), 2u);
  const Eigen::Vector3d tcp0 =
      (p.T_world_base * t.record.robot->tcp_pose(t.record.robot->reference_configuration()))
          .translation();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(j["tcp_path"][0][a].get<double>(), tcp0[a], 1e-9);
  // The glTF scene draws the chosen grasp and the TCP path.
  const io::GltfScene s = scene_gltf(t.record);
  bool grasp0 = false, path = false;
  for (const io::GltfNode& n : s.nodes) {
    grasp0 = grasp0 || (n.name == "grasp:0" && n.layer == "grasps");
    path = path || (n.name == "path:tcp" && n.layer == "path");
  }
  EXPECT_TRUE(grasp0);
  EXPECT_TRUE(path);
  // Written out, plan.json keeps the segments and summary.json does not.
  const test::ScratchDir scratch;
  write_outputs(scratch / "out", t.record, std::nullopt);
  const json on_disk = json::parse(read_text(scratch / "out" / "plan.json"));
  EXPECT_EQ(on_disk["segments"].size(), j["segments"].size());
  const json summary = json::parse(read_text(scratch / "out" / "summary.json"));
  EXPECT_EQ(summary["plan"]["success"], true);
  EXPECT_FALSE(summary["plan"].contains("segments"));
}

TEST(CycleSim, ReportFolder) {
  const DemoCycle& c = demo_cycle();
  const test::ScratchDir scratch;
  const fs::path dir = scratch / "demo";
  write_outputs(dir, c.record, std::nullopt);
  for (const char* f : kFiles) EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(fs::exists(dir / "views" /
                           ("00" + std::to_string(i) + "_view_0" + std::to_string(i) + ".png")))
        << i;
  }
  const json summary = json::parse(read_text(dir / "summary.json"));
  ASSERT_TRUE(summary.contains("evaluation"));
  EXPECT_EQ(summary["evaluation"]["target"]["recognized"], true);
  EXPECT_EQ(summary["views"].size(), 3u);
  EXPECT_EQ(summary["plan"]["success"], c.record.pick->success());
  const scene::WorkspaceModel back = scene::load_workspace(dir);
  EXPECT_EQ(back.objects.size(), c.record.model.objects.size());
  EXPECT_EQ(back.planes.size(), c.record.model.planes.size());
  EXPECT_TRUE(back.obstacles.has_value());
}

}  // namespace
}  // namespace wsm::cycle
