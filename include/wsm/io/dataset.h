// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/io/export.h"

namespace wsm::io {

/// The ground-truth pose of one object in a frame (BOP scene_gt.json).
struct GroundTruthObject {
  int object_id = 0;
  std::string model;  ///< model name: the `wsm sim` model, or BOP's model file stem "obj_000005"
  core::Pose T_camera_object = core::Pose::Identity();  ///< metres
  bool target = false;  ///< the scene's target object (`wsm sim` scenes mark one)
};

/// One frame of a dataset. Images and cloud are empty when the layout has none.
struct Frame {
  std::string name;                            ///< e.g. "frame-000007", BOP image id "000003"
  core::ImageU8 color;                         ///< RGB (or grey when the source is grey); stereo: the left image
  core::ImageU8 right;                         ///< stereo only: the rectified right image
  double baseline_m = 0;                       ///< stereo only: the right camera's offset along the left's +x
  core::ImageF32 depth;                        ///< metres, NaN = no measurement
  core::Cloud cloud;                           ///< for PCD sequences
  std::optional<core::PinholeCamera> camera;   ///< intrinsics of color/depth
  std::optional<core::Pose> T_world_camera;    ///< ground-truth camera pose, when known
  std::vector<GroundTruthObject> objects;      ///< ground-truth object poses, when known
};

enum class DatasetKind { seven_scenes, tum_sequence, tum_pairs, bop_scene, pcd_sequence, wsm_sim };

[[nodiscard]] WSM_IO_EXPORT std::string_view to_string(DatasetKind kind);

struct DatasetParams {
  /// Overrides the intrinsics of layouts that have none in the folder. Defaults: TUM pairs,
  /// the freiburg2 camera (fx 520.9, fy 521.0, cx 325.1, cy 249.7); TUM sequences, the
  /// benchmark's recommended default for registered depth (fx = fy = 525, cx 319.5, cy 239.5).
  std::optional<core::PinholeCamera> camera;
};

/// A folder of frames in one of the known layouts. `read(i)` loads frame i from disk each time
/// (nothing is cached), so a reader is cheap to open; it is safe to call `read` from several
/// threads at once.
class WSM_IO_EXPORT DatasetReader {
 public:
  virtual ~DatasetReader() = default;
  [[nodiscard]] virtual DatasetKind kind() const = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  /// Name of frame i without loading it.
  [[nodiscard]] virtual std::string frame_name(std::size_t i) const = 0;
  /// Loads frame i. Throws std::out_of_range for i >= size() and FileError for a bad file.
  [[nodiscard]] virtual Frame read(std::size_t i) const = 0;
  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

 protected:
  explicit DatasetReader(std::filesystem::path folder) : folder_(std::move(folder)) {}

 private:
  std::filesystem::path folder_;
};

/// Recognises the layout of `folder` and opens it:
/// - 7-Scenes: frame-XXXXXX.color.png|jpg, .depth.png (mm), .pose.txt (4×4 camera→world),
///   camera-intrinsics.txt (3×3) or the 7-Scenes default (fx = fy = 585, cx 320, cy 240);
/// - TUM RGB-D benchmark sequence: rgb.txt + depth.txt (+ groundtruth.txt), each depth image
///   paired with the colour image and pose nearest in time within 20 ms; depth/5000 m;
/// - TUM pairs: N.png + N_depth.png (depth/5000 m);
/// - BOP scene: scene_camera.json, scene_gt.json, rgb/ (and depth/ when present);
/// - PCD sequence: *.pcd files in name order, intrinsics from a .xml of the same stem;
/// - `wsm sim` output: scene.json + view_XX/ folders (colour or left image, depth.png in mm,
///   intrinsics.json, pose.txt; object poses from scene.json), or one such view folder; stereo
///   views (left.png, right.png, stereo.json) give `right` and `baseline_m`, and no depth.
/// Throws FileError naming the folder when no layout fits or its index files are malformed.
[[nodiscard]] WSM_IO_EXPORT std::unique_ptr<DatasetReader> open_dataset(
    const std::filesystem::path& folder, const DatasetParams& params = {});

/// A 4×4 row-major pose matrix in text (7-Scenes .pose.txt). Throws FileError when it does not
/// hold 16 numbers forming a rigid transform with last row 0 0 0 1.
[[nodiscard]] WSM_IO_EXPORT core::Pose parse_pose_matrix(std::string_view content,
                                                         const std::string& source);

/// Size and extent of one BOP object model (models_info.json), converted to metres.
struct BopModelInfo {
  int object_id = 0;
  double diameter_m = 0;
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

/// Reads BOP models_info.json (millimetres in the file). Throws FileError when malformed.
[[nodiscard]] WSM_IO_EXPORT std::vector<BopModelInfo> read_bop_models_info(
    const std::filesystem::path& path);

}  // namespace wsm::io
