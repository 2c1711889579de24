// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/sim/export.h"
#include "wsm/sim/random.h"

namespace wsm::sim {

/// A model that can be placed in a scene. Its canonical frame has the object standing on the
/// xy-plane (lowest point at z = 0), centred on the z axis, so a pose on a table is a yaw and a
/// position. Metres.
struct ObjectModel {
  std::string name;          ///< e.g. "cereal_box_0"
  core::Mesh mesh;           ///< with UVs and a texture when textured
  bool known = true;         ///< in the object database (false: unknown clutter)
  double footprint_radius_m = 0;  ///< radius of the xy bounding circle about the z axis
  double height_m = 0;
};

/// The factories below throw std::invalid_argument (from the core mesh primitives) for sizes
/// that are not finite and > 0.
///
/// A cereal-box-like box (size in metres, e.g. 0.19 × 0.07 × 0.28), each face printed with its
/// own region of one texture atlas; untextured when `textured` is false.
[[nodiscard]] WSM_SIM_EXPORT ObjectModel make_box_object(const std::string& name, const Eigen::Vector3d& size_m,
                                                         bool textured, Random& rng);
/// A can with a wrapped printed label (e.g. r 0.033, h 0.12).
[[nodiscard]] WSM_SIM_EXPORT ObjectModel make_can_object(const std::string& name, double radius_m, double height_m,
                                                         bool textured, Random& rng);
/// A mug: a cylinder body with a wrapped print and a handle (a tube on a half circle).
[[nodiscard]] WSM_SIM_EXPORT ObjectModel make_mug_object(const std::string& name, double radius_m, double height_m,
                                                         bool textured, Random& rng);
/// Unknown clutter: a lumpy closed shape (a sphere with low-frequency radial noise, squashed),
/// of about `size_m` across; not in any database.
[[nodiscard]] WSM_SIM_EXPORT ObjectModel make_blob_object(const std::string& name, double size_m, Random& rng);

/// A model from a mesh file (YCB OBJ, LM-O PLY, ...), scaled (0.001 for millimetres) and moved
/// so that it stands on z = 0 centred on the z axis. Throws io::FileError for a bad file.
[[nodiscard]] WSM_SIM_EXPORT ObjectModel load_object_model(const std::filesystem::path& path, double scale,
                                                           const std::string& name, bool known = true);

/// Recentres a model's mesh onto the canonical frame and fills footprint and height.
WSM_SIM_EXPORT void canonicalize(ObjectModel& model);

/// The built-in library: `known` textured household objects (boxes, cans, mugs with real
/// sizes, randomised within ±15 %) and `clutter` unknown shapes (plain boxes, cylinders, blobs).
[[nodiscard]] WSM_SIM_EXPORT std::vector<ObjectModel> make_object_library(int known, int clutter, Random& rng);

/// The fixed catalog of known objects that `generate_scene` places and whose object database
/// `wsm db build --sim-catalog` makes: kCatalogSize textured objects (cereal boxes, cans, mugs,
/// in that rotation) built from one constant seed, so they are the same in every scene and
/// every run.
inline constexpr int kCatalogSize = 6;
[[nodiscard]] WSM_SIM_EXPORT const std::vector<ObjectModel>& known_catalog();

/// The known catalog without its print, for CAD matching of textureless objects: the same
/// shapes, in the same order and under the same names as known_catalog() (an object is the same
/// object whatever its appearance, so ground truth, masks and databases match by name), each
/// mesh with its texture and UVs removed and one plain light vertex colour (matte under the
/// renderer's Lambertian shading). The colour is fixed by the catalog index: cream, light grey,
/// white, pale blue, pale green, light beige (index 2, the first mug, is white). Such models
/// give few SIFT features: recognising them is the CAD matcher's job. Built once; thread-safe.
[[nodiscard]] WSM_SIM_EXPORT const std::vector<ObjectModel>& textureless_catalog();

}  // namespace wsm::sim
