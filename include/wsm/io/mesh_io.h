// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>

#include "wsm/core/mesh.h"
#include "wsm/io/export.h"

namespace wsm::io {

struct MeshLoadParams {
  /// Multiplies every vertex: 0.001 for models in millimetres (BOP), 1 for metres.
  double scale = 1.0;
  /// Load the diffuse texture image that the material references, when there is one.
  bool load_texture = true;
};

/// Loads a mesh through Assimp (OBJ, PLY, STL, DAE, glTF/GLB, and the other formats Assimp
/// reads). All meshes of the file are merged into one, with node transforms applied;
/// polygons are triangulated; per-vertex colours, normals and the first UV channel are kept;
/// the first material's diffuse texture is read from beside the file (RGB). A missing texture
/// file leaves the mesh untextured rather than failing.
/// Throws FileError naming the file when Assimp cannot read it or it holds no triangles, and
/// std::invalid_argument for a non-positive scale.
[[nodiscard]] WSM_IO_EXPORT core::Mesh load_mesh(const std::filesystem::path& path,
                                                 const MeshLoadParams& params = {});

}  // namespace wsm::io
