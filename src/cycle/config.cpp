// SPDX-License-Identifier: BSD-3-Clause
// The cycle's configuration file. Each parameter struct is described once, by a table of
// {JSON key, member pointer} (Fields<T> below); one generic encoder and one generic decoder walk
// those tables, so writing, reading, the list of known keys and the key named in a stage's
// validation error can never disagree about a struct's mapping.
//
// Left out of the file, each listed in its struct's table as Omitted with the reason (a file
// giving one gets that reason, not a bare "unknown key"): members the composing stage always
// overwrites (a value there would silently do nothing) and a mesh, which is no file setting.
//   model.keypoints.lift.focal_px                 the view's camera gives it
//   model.keypoints.stereo.min_depth_m, max_depth_m  model.keypoints.min_depth_m, max_depth_m give
//   them model.registration.planes.view                the registrar numbers the views itself
//   pick.access.gripper_mesh                      a mesh: the robot's hand is used
//   pick.access.plane_thickness_m                 pick.plane_thickness_m gives it
//   pick.access.robot_base                        the pick task's base pose gives it
//   pick.access.database_grasps                   pick.pick.use_access gives it
#include "wsm/cycle/config.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <concepts>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "wsm/core/format.h"
#include "wsm/io/file_access.h"

namespace wsm::cycle {
namespace {

/// Keys keep the structs' order (nlohmann::json would sort them), so that the printed defaults
/// read like the headers they come from.
using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// The mapping tables.

template <class S, class T>
struct Field {
  std::string_view key;
  T S::*member;
};

template <class S, class T>
constexpr Field<S, T> field(std::string_view key, T S::*member) {
  return {key, member};
}

/// A member the file cannot set, and why (see the top of this file).
struct Omitted {
  std::string_view key;
  std::string_view reason;
};

/// Fields<T>::list: a tuple of Field<T, ·> and Omitted, in the struct's order.
template <class T>
struct Fields;

template <class T>
concept Described = requires {
  Fields<T>::list;
};

template <>
struct Fields<features::SiftParams> {
  using S = features::SiftParams;
  static constexpr auto list =
      std::tuple{field("max_features", &S::max_features), field("octave_layers", &S::octave_layers),
                 field("contrast_threshold", &S::contrast_threshold),
                 field("edge_threshold", &S::edge_threshold), field("sigma", &S::sigma)};
};

template <>
struct Fields<features::DepthLiftParams> {
  using S = features::DepthLiftParams;
  static constexpr auto list =
      std::tuple{field("search_radius_px", &S::search_radius_px),
                 field("max_range_spread_m", &S::max_range_spread_m),
                 field("normal_step_px", &S::normal_step_px),
                 Omitted{"focal_px", "the pipeline takes it from each view's camera"}};
};

template <>
struct Fields<features::StereoMatchParams> {
  using S = features::StereoMatchParams;
  static constexpr auto list =
      std::tuple{Omitted{"min_depth_m", "the pipeline takes it from model.keypoints.min_depth_m"},
                 Omitted{"max_depth_m", "the pipeline takes it from model.keypoints.max_depth_m"},
                 field("max_row_error_px", &S::max_row_error_px),
                 field("max_scale_ratio", &S::max_scale_ratio),
                 field("max_orientation_diff_rad", &S::max_orientation_diff_rad),
                 field("ratio", &S::ratio),
                 field("max_descriptor_distance", &S::max_descriptor_distance),
                 field("mutual", &S::mutual),
                 field("max_dense_disparity_diff_px", &S::max_dense_disparity_diff_px),
                 field("normal_step_px", &S::normal_step_px)};
};

template <>
struct Fields<scene::KeypointParams> {
  using S = scene::KeypointParams;
  static constexpr auto list =
      std::tuple{field("sift", &S::sift), field("lift", &S::lift), field("stereo", &S::stereo),
                 field("min_depth_m", &S::min_depth_m), field("max_depth_m", &S::max_depth_m)};
};

template <>
struct Fields<core::OrganizedNormalParams> {
  using S = core::OrganizedNormalParams;
  static constexpr auto list = std::tuple{field("step_px", &S::step_px),
                                          field("max_depth_jump_ratio", &S::max_depth_jump_ratio),
                                          field("threads", &S::threads)};
};

template <>
struct Fields<planes::PlaneExtractionParams> {
  using S = planes::PlaneExtractionParams;
  static constexpr auto list = std::tuple{field("inlier_threshold_m", &S::inlier_threshold_m),
                                          field("normal_cos_threshold", &S::normal_cos_threshold),
                                          field("sample_points", &S::sample_points),
                                          field("min_sample_support", &S::min_sample_support),
                                          field("min_inliers", &S::min_inliers),
                                          field("max_planes", &S::max_planes),
                                          field("max_iterations", &S::max_iterations),
                                          field("confidence", &S::confidence),
                                          field("seed", &S::seed),
                                          field("threads", &S::threads),
                                          field("use_normals", &S::use_normals),
                                          field("normal_params", &S::normal_params),
                                          field("split_components", &S::split_components),
                                          field("component_cell_m", &S::component_cell_m),
                                          field("min_component_inliers", &S::min_component_inliers),
                                          field("compute_bounds", &S::compute_bounds),
                                          field("min_plane_area_m2", &S::min_plane_area_m2)};
};

template <>
struct Fields<segment::TableParams> {
  using S = segment::TableParams;
  static constexpr auto list =
      std::tuple{field("up", &S::up),
                 field("max_tilt_deg", &S::max_tilt_deg),
                 field("max_tilt_deg_assumed_up", &S::max_tilt_deg_assumed_up),
                 field("min_inliers", &S::min_inliers),
                 field("min_area_m2", &S::min_area_m2),
                 field("score_fraction", &S::score_fraction)};
};

template <>
struct Fields<segment::SearchSpaceParams> {
  using S = segment::SearchSpaceParams;
  static constexpr auto list =
      std::tuple{field("max_height_m", &S::max_height_m), field("below_table_m", &S::below_table_m),
                 field("min_height_m", &S::min_height_m), field("margin_m", &S::margin_m)};
};

template <>
struct Fields<segment::EuclideanClusterParams> {
  using S = segment::EuclideanClusterParams;
  static constexpr auto list = std::tuple{field("tolerance_m", &S::tolerance_m), field("min_points", &S::min_points),
                                          field("max_points", &S::max_points)};
};

template <>
struct Fields<grasp::ClusterVolumeParams> {
  using S = grasp::ClusterVolumeParams;
  static constexpr auto list =
      std::tuple{field("min_points", &S::min_points), field("top_band_m", &S::top_band_m),
                 field("circle_iterations", &S::circle_iterations), field("box_preference", &S::box_preference)};
};

template <>
struct Fields<scene::ClusterObjectParams> {
  using S = scene::ClusterObjectParams;
  static constexpr auto list = std::tuple{field("voxel_m", &S::voxel_m),
                                          field("min_height_m", &S::min_height_m),
                                          field("max_height_m", &S::max_height_m),
                                          field("table_margin_m", &S::table_margin_m),
                                          field("plane_band_m", &S::plane_band_m),
                                          field("plane_margin_m", &S::plane_margin_m),
                                          field("known_margin_m", &S::known_margin_m),
                                          field("clustering", &S::clustering),
                                          field("footprint_gap_m", &S::footprint_gap_m),
                                          field("volume", &S::volume),
                                          field("mesh_segments", &S::mesh_segments)};
};

template <>
struct Fields<recognize::RecognizeParams> {
  using S = recognize::RecognizeParams;
  static constexpr auto list =
      std::tuple{field("ratio", &S::ratio),
                 field("max_descriptor_distance", &S::max_descriptor_distance),
                 field("kd_trees", &S::kd_trees),
                 field("kd_checks", &S::kd_checks),
                 field("max_scale_ratio", &S::max_scale_ratio),
                 field("triangle_constraint", &S::triangle_constraint),
                 field("length_tolerance_m", &S::length_tolerance_m),
                 field("length_tolerance_rel", &S::length_tolerance_rel),
                 field("min_triangle_height_m", &S::min_triangle_height_m),
                 field("inlier_distance_m", &S::inlier_distance_m),
                 field("noise_per_m2", &S::noise_per_m2),
                 field("min_matches", &S::min_matches),
                 field("max_matches_per_model", &S::max_matches_per_model),
                 field("icp", &S::icp),
                 field("icp_iterations", &S::icp_iterations),
                 field("icp_max_distance_m", &S::icp_max_distance_m),
                 field("icp_max_points", &S::icp_max_points),
                 field("depth_tolerance_m", &S::depth_tolerance_m),
                 field("min_visible_fraction", &S::min_visible_fraction),
                 field("explain_distance_m", &S::explain_distance_m),
                 field("threads", &S::threads),
                 field("seed", &S::seed)};
};

template <>
struct Fields<scene::ObjectFusionParams> {
  using S = scene::ObjectFusionParams;
  static constexpr auto list = std::tuple{field("merge_distance_m", &S::merge_distance_m),
                                          field("merge_angle_rad", &S::merge_angle_rad)};
};

template <>
struct Fields<scene::SelfFilterParams> {
  using S = scene::SelfFilterParams;
  static constexpr auto list = std::tuple{
      field("tolerance_m", &S::tolerance_m), field("tolerance_per_m2", &S::tolerance_per_m2),
      field("padding_px", &S::padding_px), field("inconsistent_share", &S::inconsistent_share),
      field("inconsistent_min_px", &S::inconsistent_min_px)};
};

template <>
struct Fields<octree::OctreeParams> {
  using S = octree::OctreeParams;
  static constexpr auto list = std::tuple{field("finest_leaf_m", &S::finest_leaf_m),
                                          field("coarsest_leaf_m", &S::coarsest_leaf_m),
                                          field("coarsen_every_m", &S::coarsen_every_m),
                                          field("fill_threshold", &S::fill_threshold),
                                          field("max_mean_bias", &S::max_mean_bias),
                                          field("min_variance_ratio", &S::min_variance_ratio),
                                          field("early_stop_in_sphere", &S::early_stop_in_sphere),
                                          field("min_points", &S::min_points),
                                          field("min_points_in_sphere", &S::min_points_in_sphere),
                                          field("free_margin_m", &S::free_margin_m),
                                          field("free_margin_per_m2", &S::free_margin_per_m2),
                                          field("max_range_m", &S::max_range_m),
                                          field("fill_holes_px", &S::fill_holes_px),
                                          field("threads", &S::threads),
                                          field("workspace", &S::workspace)};
};

template <>
struct Fields<octree::LocalityParams> {
  using S = octree::LocalityParams;
  static constexpr auto list =
      std::tuple{field("target_radius_m", &S::target_radius_m),
                 field("min_radius_m", &S::min_radius_m), field("max_radius_m", &S::max_radius_m),
                 field("quantile", &S::quantile), field("clearance_m", &S::clearance_m)};
};

template <>
struct Fields<registration::FeatureRegistrationParams> {
  using S = registration::FeatureRegistrationParams;
  static constexpr auto list =
      std::tuple{field("use_planes", &S::use_planes),
                 field("plane_distance_m", &S::plane_distance_m),
                 field("min_planar_keypoints", &S::min_planar_keypoints),
                 field("ratio", &S::ratio),
                 field("max_descriptor_distance", &S::max_descriptor_distance),
                 field("kd_trees", &S::kd_trees),
                 field("kd_checks", &S::kd_checks),
                 field("one_to_one", &S::one_to_one),
                 field("guess_gate_m", &S::guess_gate_m),
                 field("length_tolerance_m", &S::length_tolerance_m),
                 field("length_tolerance_rel", &S::length_tolerance_rel),
                 field("noise_per_m2", &S::noise_per_m2),
                 field("min_triangle_height_m", &S::min_triangle_height_m),
                 field("inlier_distance_m", &S::inlier_distance_m),
                 field("min_inliers", &S::min_inliers),
                 field("max_iterations", &S::max_iterations),
                 field("confidence", &S::confidence),
                 field("seed", &S::seed),
                 field("overlap_ratio", &S::overlap_ratio),
                 field("overlap_margin", &S::overlap_margin),
                 field("free_space_margin", &S::free_space_margin),
                 field("min_alternative_inliers", &S::min_alternative_inliers),
                 field("refine_with_planes", &S::refine_with_planes),
                 field("plane_angle_rad", &S::plane_angle_rad),
                 field("plane_offset_m", &S::plane_offset_m),
                 field("plane_samples", &S::plane_samples),
                 field("plane_weight", &S::plane_weight),
                 field("refine_iterations", &S::refine_iterations)};
};

template <>
struct Fields<registration::IcpParams> {
  using S = registration::IcpParams;
  static constexpr auto list =
      std::tuple{field("method", &S::method),
                 field("max_iterations", &S::max_iterations),
                 field("max_correspondence_m", &S::max_correspondence_m),
                 field("reject_factor", &S::reject_factor),
                 field("translation_tolerance_m", &S::translation_tolerance_m),
                 field("rotation_tolerance_rad", &S::rotation_tolerance_rad),
                 field("max_source_points", &S::max_source_points),
                 field("max_target_points", &S::max_target_points),
                 field("normal_neighbours", &S::normal_neighbours)};
};

template <>
struct Fields<registration::RegisterParams> {
  using S = registration::RegisterParams;
  static constexpr auto list = std::tuple{
      field("method", &S::method), field("features", &S::features), field("icp", &S::icp),
      field("refine_icp_max_correspondence_m", &S::refine_icp_max_correspondence_m)};
};

template <>
struct Fields<planes::PlaneUpdateParams> {
  using S = planes::PlaneUpdateParams;
  static constexpr auto list = std::tuple{
      field("extraction", &S::extraction), field("attach_distance_m", &S::attach_distance_m),
      Omitted{"view", "the registrar numbers the views itself"}};
};

template <>
struct Fields<registration::ModelRegistrarParams> {
  using S = registration::ModelRegistrarParams;
  static constexpr auto list =
      std::tuple{field("registration", &S::registration), field("model_views", &S::model_views),
                 field("points_per_view", &S::points_per_view), field("planes", &S::planes)};
};

template <>
struct Fields<scene::PipelineParams> {
  using S = scene::PipelineParams;
  static constexpr auto list = std::tuple{field("keypoints", &S::keypoints),
                                          field("planes", &S::planes),
                                          field("reduce_search_space", &S::reduce_search_space),
                                          field("table", &S::table),
                                          field("search_space", &S::search_space),
                                          field("recognition", &S::recognition),
                                          field("fusion", &S::fusion),
                                          field("masking", &S::masking),
                                          field("octree", &S::octree),
                                          field("locality_radius_m", &S::locality_radius_m),
                                          field("locality", &S::locality),
                                          field("registration", &S::registration),
                                          field("use_camera_poses", &S::use_camera_poses),
                                          field("kinematics_gate_m", &S::kinematics_gate_m),
                                          field("cad_matching", &S::cad_matching),
                                          field("unknown_objects", &S::unknown_objects),
                                          field("clusters", &S::clusters),
                                          field("unknown_max_voxels", &S::unknown_max_voxels),
                                          field("cluster_target_distance_m", &S::cluster_target_distance_m)};
};

template <>
struct Fields<access::GripperParams> {
  using S = access::GripperParams;
  static constexpr auto list = std::tuple{field("max_opening_m", &S::max_opening_m),
                                          field("finger_length_m", &S::finger_length_m),
                                          field("finger_width_m", &S::finger_width_m),
                                          field("finger_thickness_m", &S::finger_thickness_m),
                                          field("palm_width_m", &S::palm_width_m),
                                          field("palm_depth_m", &S::palm_depth_m),
                                          field("wrist_size_m", &S::wrist_size_m),
                                          field("wrist_length_m", &S::wrist_length_m)};
};

template <>
struct Fields<access::AccessParams> {
  using S = access::AccessParams;
  static constexpr auto list = std::tuple{
      field("gripper", &S::gripper),
      Omitted{"gripper_mesh", "a mesh: the pick task uses the robot's hand"},
      field("pixel_m", &S::pixel_m),
      field("max_image_px", &S::max_image_px),
      field("line_pass", &S::line_pass),
      field("unknown_is_obstacle", &S::unknown_is_obstacle),
      field("samples_per_axis", &S::samples_per_axis),
      field("clearance_m", &S::clearance_m),
      field("contact_tolerance_m", &S::contact_tolerance_m),
      field("min_overlap_m", &S::min_overlap_m),
      Omitted{"plane_thickness_m",
              "pick.plane_thickness_m gives it to the analysis and the collision world alike"},
      field("target_margin_m", &S::target_margin_m),
      field("target_unknown_margin_m", &S::target_unknown_margin_m),
      field("k_o", &S::k_o),
      field("k_d", &S::k_d),
      field("planned_grasps", &S::planned_grasps),
      field("sampled_fallback", &S::sampled_fallback),
      field("planned_direction_tolerance_rad", &S::planned_direction_tolerance_rad),
      field("volume_max_grasps", &S::volume_max_grasps),
      Omitted{"robot_base", "the pick task takes it from the robot's base pose"},
      Omitted{"database_grasps", "the pick task sets it from pick.pick.use_access"},
      field("locality", &S::locality)};
};

template <>
struct Fields<plan::MotionCheckParams> {
  using S = plan::MotionCheckParams;
  static constexpr auto list =
      std::tuple{field("step_m", &S::step_m), field("min_clearance_m", &S::min_clearance_m),
                 field("self_step_m", &S::self_step_m)};
};

template <>
struct Fields<plan::JointPlanParams> {
  using S = plan::JointPlanParams;
  static constexpr auto list = std::tuple{
      field("planner", &S::planner),     field("max_time_s", &S::max_time_s),
      field("max_calls", &S::max_calls), field("shortcut_attempts", &S::shortcut_attempts),
      field("motion", &S::motion),       field("seed", &S::seed)};
};

template <>
struct Fields<robot::IkParams> {
  using S = robot::IkParams;
  static constexpr auto list =
      std::tuple{field("restarts", &S::restarts),
                 field("position_tolerance_m", &S::position_tolerance_m),
                 field("rotation_tolerance_rad", &S::rotation_tolerance_rad),
                 field("max_iterations", &S::max_iterations),
                 field("max_solutions", &S::max_solutions),
                 field("seed", &S::seed)};
};

template <>
struct Fields<plan::PickParams> {
  using S = plan::PickParams;
  static constexpr auto list = std::tuple{field("planner", &S::planner),
                                          field("ik", &S::ik),
                                          field("linear_step_m", &S::linear_step_m),
                                          field("max_joint_step_rad", &S::max_joint_step_rad),
                                          field("lift_m", &S::lift_m),
                                          field("max_approach_m", &S::max_approach_m),
                                          field("ik_retries", &S::ik_retries),
                                          field("max_grasps", &S::max_grasps),
                                          field("use_access", &S::use_access),
                                          field("goal", &S::goal)};
};

template <>
struct Fields<plan::ArmCheckParams> {
  using S = plan::ArmCheckParams;
  static constexpr auto list = std::tuple{field("self_collision", &S::self_collision),
                                          field("clearance_cap_m", &S::clearance_cap_m)};
};

template <>
struct Fields<plan::PickTaskParams> {
  using S = plan::PickTaskParams;
  static constexpr auto list =
      std::tuple{field("access", &S::access), field("pick", &S::pick), field("arm", &S::arm),
                 field("plane_thickness_m", &S::plane_thickness_m)};
};

template <>
struct Fields<CycleConfig> {
  using S = CycleConfig;
  static constexpr auto list = std::tuple{field("model", &S::model), field("pick", &S::pick)};
};

/// Enumerations as strings: EnumNames<E>::values lists them, name() and parse() map them (the
/// module's own to_string / parse functions where it has them).
template <class E>
struct EnumNames;

template <>
struct EnumNames<registration::Method> {
  using E = registration::Method;
  static constexpr std::array values{E::features, E::icp, E::features_icp};
  static std::string_view name(E e) { return registration::to_string(e); }
  static std::optional<E> parse(std::string_view s) { return registration::parse_method(s); }
};

template <>
struct EnumNames<registration::IcpMethod> {
  using E = registration::IcpMethod;
  static constexpr std::array values{E::point_to_point, E::point_to_plane};
  static std::string_view name(E e) {
    return e == E::point_to_point ? "point_to_point" : "point_to_plane";
  }
  static std::optional<E> parse(std::string_view s) {
    for (const E e : values) {
      if (name(e) == s) return e;
    }
    return std::nullopt;
  }
};

// ---------------------------------------------------------------------------------------------
// The generic walk.

template <class T>
concept Enum = std::is_enum_v<T> && requires {
  EnumNames<T>::values;
};

template <class T>
concept EigenVector = std::is_base_of_v<Eigen::MatrixBase<T>, T> && T::ColsAtCompileTime == 1 &&
                      std::same_as<typename T::Scalar, double>;

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
inline constexpr bool kAlwaysFalse = false;

std::string join(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}

/// What a JSON value of type T must look like, for error messages.
template <class T>
std::string describe_type() {
  if constexpr (Described<T>) {
    return "an object";
  } else if constexpr (IsOptional<T>::value) {
    return "null or " + describe_type<typename T::value_type>();
  } else if constexpr (std::same_as<T, bool>) {
    return "true or false";
  } else if constexpr (std::unsigned_integral<T>) {
    return "a non-negative integer";
  } else if constexpr (std::integral<T>) {
    return "an integer";
  } else if constexpr (std::floating_point<T>) {
    return "a number";
  } else if constexpr (std::same_as<T, std::string>) {
    return "a string";
  } else if constexpr (Enum<T>) {
    std::string names;
    for (const T e : EnumNames<T>::values)
      names += (names.empty() ? "" : ", ") + Json(std::string(EnumNames<T>::name(e))).dump();
    return "one of " + names;
  } else if constexpr (EigenVector<T>) {
    if constexpr (T::RowsAtCompileTime == Eigen::Dynamic)
      return "an array of numbers";
    else
      return core::format_message("", "an array of ", T::RowsAtCompileTime, " numbers");
  } else if constexpr (std::same_as<T, Eigen::AlignedBox3d>) {
    return "an object {\"min\": [x, y, z], \"max\": [x, y, z]}";
  } else {
    static_assert(kAlwaysFalse<T>, "no JSON mapping for this member type");
  }
}

/// Where a value is: the text's origin and the dotted key path ("model.octree.finest_leaf_m").
struct Where {
  std::string_view origin;
  std::string path;
  bool nullable = false;  ///< inside a std::optional: null is allowed too

  [[nodiscard]] Where child(std::string_view key) const { return {origin, join(path, key), false}; }
  [[nodiscard]] Where element(std::size_t i) const {
    return {origin, path + "[" + std::to_string(i) + "]", false};
  }
};

[[noreturn]] void fail(const Where& w, const std::string& problem) {
  throw std::invalid_argument(std::string(w.origin) + ": " +
                              (w.path.empty() ? "the top level" : w.path) + ": " + problem);
}

std::string describe_value(const Json& j) {
  if (j.is_null()) return "null";
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + text;
}

template <class T>
[[noreturn]] void type_error(const Json& j, const Where& w) {
  fail(w, "expected " + std::string(w.nullable ? "null or " : "") + describe_type<T>() + ", got " +
              describe_value(j));
}

template <class S, class T>
void encode_field(Json& out, const S& s, const Field<S, T>& f);
template <class S>
void encode_field(Json& /*out*/, const S& /*s*/, const Omitted& /*f*/) {}

template <class T>
Json encode(const T& v) {
  if constexpr (Described<T>) {
    Json out = Json::object();
    std::apply([&](const auto&... f) { (encode_field(out, v, f), ...); }, Fields<T>::list);
    return out;
  } else if constexpr (IsOptional<T>::value) {
    return v ? encode(*v) : Json(nullptr);
  } else if constexpr (Enum<T>) {
    return Json(std::string(EnumNames<T>::name(v)));
  } else if constexpr (EigenVector<T>) {
    Json out = Json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
    return out;
  } else if constexpr (std::same_as<T, Eigen::AlignedBox3d>) {
    return Json{{"min", encode(Eigen::Vector3d(v.min()))},
                {"max", encode(Eigen::Vector3d(v.max()))}};
  } else {
    static_assert(std::same_as<T, bool> || std::is_arithmetic_v<T> || std::same_as<T, std::string>,
                  "no JSON mapping for this member type");
    return Json(v);
  }
}

template <class S, class T>
void encode_field(Json& out, const S& s, const Field<S, T>& f) {
  out[std::string(f.key)] = encode(s.*f.member);
}

template <class T>
void decode(const Json& j, T& v, const Where& w);

/// Decodes `value` into the member named `key`, when `f` is that member; true when it was.
template <class S, class T>
bool decode_field(const std::string& key, const Json& value, S& s, const Field<S, T>& f,
                  const Where& w) {
  if (key != f.key) return false;
  decode(value, s.*f.member, w.child(key));
  return true;
}
template <class S>
bool decode_field(const std::string& key, const Json& /*value*/, S& /*s*/, const Omitted& f,
                  const Where& w) {
  if (key != f.key) return false;
  fail(w.child(key), "is not set by the configuration: " + std::string(f.reason));
}

template <class T>
std::string known_keys() {
  std::string keys;
  auto add = [&keys](const auto& f) {
    if constexpr (!std::same_as<std::decay_t<decltype(f)>, Omitted>)
      keys += (keys.empty() ? "" : ", ") + std::string(f.key);
  };
  std::apply([&](const auto&... f) { (add(f), ...); }, Fields<T>::list);
  return keys;
}

template <class T>
void decode(const Json& j, T& v, const Where& w) {
  if constexpr (Described<T>) {
    if (!j.is_object()) type_error<T>(j, w);
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& key = it.key();
      bool found = false;
      std::apply(
          [&](const auto&... f) {
            ((found = found || decode_field(key, it.value(), v, f, w)), ...);
          },
          Fields<T>::list);
      if (!found) {
        throw std::invalid_argument(std::string(w.origin) + ": unknown key " + join(w.path, key) +
                                    " (known keys here: " + known_keys<T>() + ")");
      }
    }
  } else if constexpr (IsOptional<T>::value) {
    if (j.is_null()) {
      v.reset();
      return;
    }
    if (!v) v.emplace();
    Where inner_where = w;
    inner_where.nullable = true;
    decode(j, *v, inner_where);
  } else if constexpr (std::same_as<T, bool>) {
    if (!j.is_boolean()) type_error<T>(j, w);
    v = j.get<bool>();
  } else if constexpr (std::integral<T>) {
    // nlohmann keeps integers without a fraction or exponent as integers; 3.0 is a number.
    if (!j.is_number_integer()) type_error<T>(j, w);
    const bool fits = j.is_number_unsigned() ? std::in_range<T>(j.get<std::uint64_t>())
                                             : std::in_range<T>(j.get<std::int64_t>());
    if (!fits) {
      fail(w, core::format_message("", "expected an integer in [", +std::numeric_limits<T>::min(),
                                   ", ", +std::numeric_limits<T>::max(), "], got ", j.dump()));
    }
    v = j.is_number_unsigned() ? static_cast<T>(j.get<std::uint64_t>())
                               : static_cast<T>(j.get<std::int64_t>());
  } else if constexpr (std::floating_point<T>) {
    if (!j.is_number()) type_error<T>(j, w);
    v = j.get<T>();
  } else if constexpr (std::same_as<T, std::string>) {
    if (!j.is_string()) type_error<T>(j, w);
    v = j.get<std::string>();
  } else if constexpr (Enum<T>) {
    if (!j.is_string()) type_error<T>(j, w);
    const std::optional<T> e = EnumNames<T>::parse(j.get_ref<const std::string&>());
    if (!e) type_error<T>(j, w);
    v = *e;
  } else if constexpr (EigenVector<T>) {
    if (!j.is_array()) type_error<T>(j, w);
    if constexpr (T::RowsAtCompileTime != Eigen::Dynamic) {
      if (j.size() != static_cast<std::size_t>(T::RowsAtCompileTime)) type_error<T>(j, w);
    }
    T out = T::Zero(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i)
      decode(j[i], out[static_cast<Eigen::Index>(i)], w.element(i));
    v = out;
  } else if constexpr (std::same_as<T, Eigen::AlignedBox3d>) {
    if (!j.is_object() || j.size() != 2 || !j.contains("min") || !j.contains("max"))
      type_error<T>(j, w);
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    decode(j["min"], lo, w.child("min"));
    decode(j["max"], hi, w.child("max"));
    v = Eigen::AlignedBox3d(lo, hi);
  } else {
    static_assert(kAlwaysFalse<T>, "no JSON mapping for this member type");
  }
}

/// The dotted paths of every leaf (non-struct member) of T, below `prefix`.
template <class T>
void collect_leaves(const std::string& prefix, std::vector<std::string>& out) {
  auto add = [&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    if constexpr (!std::same_as<F, Omitted>) {
      using Member = std::remove_cvref_t<decltype(std::declval<T&>().*f.member)>;
      if constexpr (Described<Member>)
        collect_leaves<Member>(join(prefix, f.key), out);
      else
        out.push_back(join(prefix, f.key));
    }
  };
  std::apply([&](const auto&... f) { (add(f), ...); }, Fields<T>::list);
}

/// A stage's validation message ("finest_leaf_m = -1 must be finite and > 0", validate called
/// with an empty `where`) with its leading member name replaced by that member's key path: the
/// shallowest leaf of that name below `scope`, when there is exactly one. Otherwise the message
/// is prefixed with the scope.
std::string name_key(const std::string& scope, std::string message) {
  static const std::vector<std::string> leaves = [] {
    std::vector<std::string> all;
    collect_leaves<CycleConfig>("", all);
    return all;
  }();
  if (message.starts_with('[')) {  // a `where` after all: "[...] rest"
    if (const std::size_t close = message.find("] "); close != std::string::npos)
      message.erase(0, close + 2);
  }
  std::size_t n = 0;
  while (n < message.size() &&
         (std::islower(static_cast<unsigned char>(message[n])) ||
          std::isdigit(static_cast<unsigned char>(message[n])) || message[n] == '_')) {
    ++n;
  }
  const std::string name = message.substr(0, n);
  const std::string* best = nullptr;
  bool unique = false;
  std::size_t best_depth = std::numeric_limits<std::size_t>::max();
  for (const std::string& leaf : leaves) {
    if (n == 0 || !leaf.starts_with(scope + ".") || !leaf.ends_with("." + name)) continue;
    const auto depth = static_cast<std::size_t>(std::count(leaf.begin(), leaf.end(), '.'));
    if (depth < best_depth) {
      best = &leaf;
      best_depth = depth;
      unique = true;
    } else if (depth == best_depth) {
      unique = false;
    }
  }
  if (best != nullptr && unique) return *best + message.substr(n);
  return scope + ": " + message;
}

/// Runs a stage's own validation (validate("") throws std::invalid_argument) and rethrows its
/// error naming the origin and the key.
template <class F>
void validate_stage(std::string_view origin, const std::string& scope, F&& validate) {
  try {
    std::forward<F>(validate)();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(origin) + ": " + name_key(scope, e.what()));
  }
}

/// The checks of the stages that have validate functions. The other stages' structs (keypoints,
/// planes, table, recognition, fusion, masking, registration, locality, arm) are checked by
/// their stage when it runs.
void validate(const CycleConfig& c, std::string_view origin) {
  validate_stage(origin, "model.octree", [&] { c.model.octree.validate(""); });
  // The analysis runs with pick.plane_thickness_m (run_pick_task), so that is what is checked,
  // and the names are looked up below "pick" to find it.
  validate_stage(origin, "pick", [&] {
    access::AccessParams a = c.pick.access;
    a.plane_thickness_m = c.pick.plane_thickness_m;
    a.validate("");
  });
  validate_stage(origin, "pick.pick", [&] { c.pick.pick.validate(""); });
}

}  // namespace

std::string config_to_json(const CycleConfig& config) { return encode(config).dump(2); }

CycleConfig parse_config(std::string_view text, std::string_view origin) {
  Json j;
  try {
    j = Json::parse(text.data(), text.data() + text.size());
  } catch (const Json::parse_error& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 1, ..."
    if (const std::size_t close = what.find("] ");
        what.starts_with('[') && close != std::string::npos) {
      what.erase(0, close + 2);
    }
    throw std::invalid_argument(
        core::format_message("", origin, ": malformed JSON at byte ", e.byte, ": ", what));
  }
  CycleConfig config;
  decode(j, config, Where{origin, "", false});
  validate(config, origin);
  return config;
}

CycleConfig load_config(const std::filesystem::path& path) {
  const std::string text = io::read_file(path);
  return parse_config(text, path.string());
}

}  // namespace wsm::cycle
