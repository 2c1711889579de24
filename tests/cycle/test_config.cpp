// SPDX-License-Identifier: BSD-3-Clause
// The cycle's configuration file: the printed defaults are the stage structs' own and read back
// unchanged; one key changes one field; every kind of bad file (unknown or omitted key, wrong
// type, out-of-range integer, malformed JSON, a value a stage rejects, a missing file) fails
// with a message naming the file and the key path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.h"
#include "wsm/cycle/config.h"
#include "wsm/io/file_error.h"

namespace wsm::cycle {
namespace {

using nlohmann::json;

/// Leaves of a JSON tree as "a.b.c" → value, to compare whole configurations key by key.
void flatten(const json& j, const std::string& path, std::map<std::string, json>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else {
    out[path] = j;
  }
}

std::map<std::string, json> leaves(const CycleConfig& c) {
  std::map<std::string, json> out;
  flatten(json::parse(config_to_json(c)), "", out);
  return out;
}

TEST(CycleConfig, DefaultsAreTheStageStructsOwn) {
  const json j = json::parse(config_to_json(CycleConfig{}));
  // A sample of leaves from every stage, against the structs' in-class defaults.
  EXPECT_EQ(j["model"]["keypoints"]["sift"]["contrast_threshold"].get<double>(),
            features::SiftParams{}.contrast_threshold);
  EXPECT_EQ(j["model"]["keypoints"]["stereo"]["max_descriptor_distance"].get<double>(),
            features::StereoMatchParams{}.max_descriptor_distance);
  EXPECT_EQ(j["model"]["keypoints"]["min_depth_m"].get<double>(),
            scene::KeypointParams{}.min_depth_m);
  EXPECT_EQ(j["model"]["planes"]["min_inliers"].get<std::size_t>(),
            planes::PlaneExtractionParams{}.min_inliers);
  EXPECT_EQ(j["model"]["planes"]["normal_params"]["max_depth_jump_ratio"].get<double>(),
            core::OrganizedNormalParams{}.max_depth_jump_ratio);
  EXPECT_TRUE(j["model"]["table"]["up"].is_null());
  EXPECT_EQ(j["model"]["table"]["max_tilt_deg"].get<double>(), segment::TableParams{}.max_tilt_deg);
  EXPECT_EQ(j["model"]["search_space"]["margin_m"].get<double>(),
            segment::SearchSpaceParams{}.margin_m);
  EXPECT_EQ(j["model"]["recognition"]["min_matches"].get<int>(),
            recognize::RecognizeParams{}.min_matches);
  EXPECT_EQ(j["model"]["fusion"]["merge_angle_rad"].get<double>(),
            scene::ObjectFusionParams{}.merge_angle_rad);
  EXPECT_EQ(j["model"]["masking"]["inconsistent_min_px"].get<std::size_t>(),
            scene::SelfFilterParams{}.inconsistent_min_px);
  EXPECT_EQ(j["model"]["unknown_objects"].get<bool>(), scene::PipelineParams{}.unknown_objects);
  EXPECT_EQ(j["model"]["clusters"]["clustering"]["tolerance_m"].get<double>(),
            scene::ClusterObjectParams{}.clustering.tolerance_m);
  EXPECT_EQ(j["model"]["clusters"]["volume"]["box_preference"].get<double>(),
            grasp::ClusterVolumeParams{}.box_preference);
  EXPECT_EQ(j["model"]["octree"]["finest_leaf_m"].get<double>(),
            octree::OctreeParams{}.finest_leaf_m);
  EXPECT_TRUE(j["model"]["octree"]["workspace"].is_null());
  EXPECT_EQ(j["model"]["locality"]["quantile"].get<double>(), octree::LocalityParams{}.quantile);
  EXPECT_EQ(j["model"]["registration"]["registration"]["method"], "features+icp");
  EXPECT_EQ(j["model"]["registration"]["registration"]["icp"]["method"], "point_to_plane");
  EXPECT_EQ(j["model"]["registration"]["registration"]["features"]["plane_weight"].get<double>(),
            registration::FeatureRegistrationParams{}.plane_weight);
  EXPECT_EQ(j["model"]["registration"]["planes"]["attach_distance_m"].get<double>(),
            planes::PlaneUpdateParams{}.attach_distance_m);
  EXPECT_EQ(j["pick"]["access"]["gripper"]["max_opening_m"].get<double>(),
            access::GripperParams{}.max_opening_m);
  EXPECT_EQ(j["pick"]["access"]["target_unknown_margin_m"].get<double>(),
            access::AccessParams{}.target_unknown_margin_m);
  EXPECT_EQ(j["pick"]["pick"]["planner"]["planner"], plan::JointPlanParams{}.planner);
  EXPECT_EQ(j["pick"]["pick"]["planner"]["motion"]["min_clearance_m"].get<double>(),
            plan::MotionCheckParams{}.min_clearance_m);
  EXPECT_EQ(j["pick"]["pick"]["ik"]["restarts"].get<int>(), robot::IkParams{}.restarts);
  EXPECT_TRUE(j["pick"]["pick"]["goal"].is_null());
  EXPECT_EQ(j["pick"]["arm"]["clearance_cap_m"].get<double>(),
            plan::ArmCheckParams{}.clearance_cap_m);
  EXPECT_EQ(j["pick"]["plane_thickness_m"].get<double>(), plan::PickTaskParams{}.plane_thickness_m);
  // Members the stages overwrite are not in the file.
  EXPECT_FALSE(j["model"]["keypoints"]["lift"].contains("focal_px"));
  EXPECT_FALSE(j["pick"]["access"].contains("robot_base"));
}

TEST(CycleConfig, DefaultsRoundTrip) {
  const CycleConfig back = parse_config(config_to_json(CycleConfig{}), "defaults");
  EXPECT_EQ(back.model.octree.coarsest_leaf_m, octree::OctreeParams{}.coarsest_leaf_m);
  EXPECT_EQ(back.model.keypoints.sift.sigma, features::SiftParams{}.sigma);
  EXPECT_EQ(back.model.planes.seed, planes::PlaneExtractionParams{}.seed);
  EXPECT_FALSE(back.model.table.up.has_value());
  EXPECT_EQ(back.model.recognition.explain_distance_m,
            recognize::RecognizeParams{}.explain_distance_m);
  EXPECT_EQ(back.model.registration.registration.method, registration::RegisterParams{}.method);
  EXPECT_EQ(back.model.registration.registration.icp.method, registration::IcpParams{}.method);
  EXPECT_EQ(back.model.registration.points_per_view,
            registration::ModelRegistrarParams{}.points_per_view);
  EXPECT_EQ(back.model.use_camera_poses, scene::PipelineParams{}.use_camera_poses);
  EXPECT_EQ(back.pick.access.k_o, access::AccessParams{}.k_o);
  EXPECT_EQ(back.pick.pick.max_grasps, plan::PickParams{}.max_grasps);
  EXPECT_FALSE(back.pick.pick.goal.has_value());
  EXPECT_EQ(back.pick.arm.self_collision, plan::ArmCheckParams{}.self_collision);
  // And the whole text: every leaf reads back as written.
  EXPECT_EQ(leaves(back), leaves(CycleConfig{}));
}

TEST(CycleConfig, EmptyObjectGivesDefaults) {
  EXPECT_EQ(leaves(parse_config("{}")), leaves(CycleConfig{}));
  EXPECT_EQ(leaves(parse_config(R"({"model": {}, "pick": {"pick": {}}})")), leaves(CycleConfig{}));
}

TEST(CycleConfig, OneKeyChangesExactlyThatField) {
  const CycleConfig c = parse_config(R"({"model": {"octree": {"finest_leaf_m": 0.02}}})");
  EXPECT_EQ(c.model.octree.finest_leaf_m, 0.02);
  std::map<std::string, json> expected = leaves(CycleConfig{});
  expected["model.octree.finest_leaf_m"] = 0.02;
  EXPECT_EQ(leaves(c), expected);
}

TEST(CycleConfig, EveryKindOfValue) {
  const CycleConfig c = parse_config(R"({
    "model": {
      "table": {"up": [0, 0, 1], "min_inliers": 500},
      "planes": {"seed": 18446744073709551615, "use_normals": false},
      "octree": {"workspace": {"min": [-1, -1, 0], "max": [1, 1, 2]}, "fill_holes_px": 0},
      "registration": {"registration": {"method": "icp", "icp": {"method": "point_to_point"}}}
    },
    "pick": {"pick": {"goal": [0.1, 0.2, 0.3], "planner": {"planner": "prm"}}}
  })");
  ASSERT_TRUE(c.model.table.up.has_value());
  EXPECT_EQ(*c.model.table.up, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.model.table.min_inliers, 500u);
  EXPECT_EQ(c.model.planes.seed, 18446744073709551615ULL);
  EXPECT_FALSE(c.model.planes.use_normals);
  ASSERT_TRUE(c.model.octree.workspace.has_value());
  EXPECT_EQ(c.model.octree.workspace->min(), Eigen::Vector3d(-1, -1, 0));
  EXPECT_EQ(c.model.octree.workspace->max(), Eigen::Vector3d(1, 1, 2));
  EXPECT_EQ(c.model.octree.fill_holes_px, 0);
  EXPECT_EQ(c.model.registration.registration.method, registration::Method::icp);
  EXPECT_EQ(c.model.registration.registration.icp.method, registration::IcpMethod::point_to_point);
  ASSERT_TRUE(c.pick.pick.goal.has_value());
  EXPECT_EQ(c.pick.pick.goal->size(), 3);
  EXPECT_EQ((*c.pick.pick.goal)[2], 0.3);
  EXPECT_EQ(c.pick.pick.planner.planner, "prm");
  // Written out and read again, the same values.
  EXPECT_EQ(leaves(parse_config(config_to_json(c))), leaves(c));
  // null resets an optional.
  EXPECT_FALSE(parse_config(R"({"model": {"table": {"up": null}}})").model.table.up.has_value());
}

TEST(CycleConfig, UnknownKeyNamesThePathAndTheKnownKeys) {
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"octree": {"finest_leaf_mm": 0.02}}})", "cycle.json"),
      std::invalid_argument,
      "cycle.json: unknown key model.octree.finest_leaf_mm (known keys here: finest_leaf_m, "
      "coarsest_leaf_m,");
  EXPECT_THROW_WITH(parse_config(R"({"modell": {}})", "cycle.json"), std::invalid_argument,
                    "cycle.json: unknown key modell (known keys here: model, pick)");
}

TEST(CycleConfig, OmittedKeySaysWhy) {
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"keypoints": {"lift": {"focal_px": 500}}}})", "c.json"),
      std::invalid_argument,
      "c.json: model.keypoints.lift.focal_px: is not set by the configuration");
  EXPECT_THROW_WITH(parse_config(R"({"pick": {"access": {"plane_thickness_m": 0.1}}})", "c.json"),
                    std::invalid_argument, "pick.plane_thickness_m gives it");
}

TEST(CycleConfig, WrongTypeNamesThePathAndTheExpectedType) {
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": {"finest_leaf_m": "0.01"}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: model.octree.finest_leaf_m: expected a number, got string \"0.01\"");
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": {"min_points": 2.5}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: model.octree.min_points: expected an integer, got number 2.5");
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"planes": {"min_inliers": -3}}})", "c.json"),
      std::invalid_argument,
      "c.json: model.planes.min_inliers: expected an integer in [0, 18446744073709551615], got -3");
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": {"threads": 3000000000}}})", "c.json"),
                    std::invalid_argument,
                    "model.octree.threads: expected an integer in [-2147483648, 2147483647]");
  EXPECT_THROW_WITH(parse_config(R"({"model": {"reduce_search_space": 1}})", "c.json"),
                    std::invalid_argument,
                    "c.json: model.reduce_search_space: expected true or false, got number 1");
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": 5}})", "c.json"), std::invalid_argument,
                    "c.json: model.octree: expected an object, got number 5");
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"table": {"up": [0, 1]}}})", "c.json"), std::invalid_argument,
      "c.json: model.table.up: expected null or an array of 3 numbers, got array [0,1]");
  EXPECT_THROW_WITH(parse_config(R"({"pick": {"pick": {"goal": [0, "x"]}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: pick.pick.goal[1]: expected a number, got string \"x\"");
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"registration": {"registration": {"method": "sift"}}}})",
                   "c.json"),
      std::invalid_argument,
      "model.registration.registration.method: expected one of \"features\", \"icp\", "
      "\"features+icp\", got string \"sift\"");
  EXPECT_THROW_WITH(
      parse_config(R"({"model": {"octree": {"workspace": {"min": [0, 0, 0]}}}})", "c.json"),
      std::invalid_argument, "model.octree.workspace: expected null or an object {\"min\"");
  EXPECT_THROW_WITH(parse_config("[1, 2]", "c.json"), std::invalid_argument,
                    "c.json: the top level: expected an object, got array [1,2]");
}

TEST(CycleConfig, MalformedJsonNamesTheOriginAndTheByte) {
  EXPECT_THROW_WITH(parse_config("{\"model\": {\"octree\": }}", "c.json"), std::invalid_argument,
                    "c.json: malformed JSON at byte 22: parse error at line 1, column 22");
  EXPECT_THROW_WITH(parse_config("", "c.json"), std::invalid_argument,
                    "c.json: malformed JSON at byte 1");
}

TEST(CycleConfig, StageValidationNamesTheKey) {
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": {"finest_leaf_m": -0.01}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: model.octree.finest_leaf_m = -0.01 must be finite and > 0");
  EXPECT_THROW_WITH(
      parse_config(R"({"pick": {"access": {"gripper": {"palm_depth_m": 0}}}})", "c.json"),
      std::invalid_argument, "c.json: pick.access.gripper.palm_depth_m=0 must be finite and > 0");
  // clearance_m is also a leaf of pick.access.locality: the shallower one is meant.
  EXPECT_THROW_WITH(parse_config(R"({"pick": {"access": {"clearance_m": 0.2}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: pick.access.clearance_m=0.2 must be below finger_length_m=0.05");
  // The analysis runs with pick.plane_thickness_m.
  EXPECT_THROW_WITH(parse_config(R"({"pick": {"plane_thickness_m": -1}})", "c.json"),
                    std::invalid_argument,
                    "c.json: pick.plane_thickness_m=-1 must be finite and > 0");
  EXPECT_THROW_WITH(
      parse_config(R"({"pick": {"pick": {"planner": {"planner": "astar"}}}})", "c.json"),
      std::invalid_argument, "c.json: pick.pick.planner.planner 'astar' is not one of ");
  EXPECT_THROW_WITH(
      parse_config(R"({"pick": {"pick": {"planner": {"motion": {"step_m": 0}}}}})", "c.json"),
      std::invalid_argument, "c.json: pick.pick.planner.motion.step_m=0 must be finite and > 0");
  // A message that names no single member keeps the stage's path.
  EXPECT_THROW_WITH(parse_config(R"({"model": {"octree": {"free_margin_m": -1}}})", "c.json"),
                    std::invalid_argument,
                    "c.json: model.octree: free margins must be finite and >= 0");
}

TEST(CycleConfig, LoadConfigReadsAFile) {
  const test::ScratchDir dir;
  const std::filesystem::path path = dir / "cycle.json";
  {
    std::ofstream out(path);
    out << R"({"pick": {"pick": {"max_grasps": 3}}})";
  }
  EXPECT_EQ(load_config(path).pick.pick.max_grasps, 3);
  {
    std::ofstream out(path);
    out << R"({"pick": {"pick": {"max_grasps": 0}}})";
  }
  EXPECT_THROW_WITH(load_config(path), std::invalid_argument,
                    path.string() + ": pick.pick.max_grasps=0 must be >= 1");
  EXPECT_THROW_WITH(load_config(dir / "absent.json"), io::FileError, "absent.json");
}

}  // namespace
}  // namespace wsm::cycle
