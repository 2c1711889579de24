// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/mesh.h"
#include "wsm/io/export.h"

namespace wsm::io {

/// Encoding of a PLY (Stanford polygon) file body.
enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

[[nodiscard]] WSM_IO_EXPORT std::string_view to_string(PlyFormat format);

/// What a PLY file holds, decoded.
struct PlyData {
  /// Vertices (x y z), and per vertex as present: normals (nx ny nz), colours (red green blue,
  /// uchar, or float in [0, 1]), texture coordinates (texture_u/v, s/t or u/v); faces as
  /// triangles (polygons fan-triangulated). Units as in the file.
  core::Mesh mesh;
  std::vector<float> intensities;  ///< per vertex, when the file has an intensity property
  PlyFormat format = PlyFormat::ascii;
};

/// Decodes PLY content; `source` names the file in errors. Elements other than vertex and
/// face (e.g. range_grid in Stanford scans) are read past and dropped. Throws FileError on a
/// malformed header, truncated or extra data, unknown property types, counts that cannot fit
/// the content, and face indices outside the vertex list.
[[nodiscard]] WSM_IO_EXPORT PlyData parse_ply(std::string_view content, const std::string& source);

/// The vertices of decoded PLY data as an unorganized cloud (normals, colours, intensities
/// kept; faces and texture coordinates dropped).
[[nodiscard]] WSM_IO_EXPORT core::Cloud ply_to_cloud(PlyData data);

/// The mesh of a PLY file (see parse_ply). Throws FileError naming the file.
[[nodiscard]] WSM_IO_EXPORT core::Mesh read_ply_mesh(const std::filesystem::path& path);

/// The vertices of a PLY file as an unorganized cloud, with normals, colours and intensities
/// as present. Throws FileError naming the file.
[[nodiscard]] WSM_IO_EXPORT core::Cloud read_ply_cloud(const std::filesystem::path& path);

struct PlyWriteParams {
  PlyFormat format = PlyFormat::binary_little_endian;
};

/// Encodes a mesh: vertex x y z (float), nx ny nz, red green blue (uchar), texture_u/v as
/// present; faces as `list uchar int vertex_indices`. Throws std::invalid_argument when the
/// mesh is inconsistent.
[[nodiscard]] WSM_IO_EXPORT std::string encode_ply(const core::Mesh& mesh,
                                                   const PlyWriteParams& params = {});

/// Encodes a cloud's points (organization is not kept; NaN points are written as they are):
/// x y z, nx ny nz, red green blue, intensity as present.
[[nodiscard]] WSM_IO_EXPORT std::string encode_ply(const core::Cloud& cloud,
                                                   const PlyWriteParams& params = {});

/// Writes a mesh as PLY atomically.
WSM_IO_EXPORT void write_ply(const std::filesystem::path& path, const core::Mesh& mesh,
                             const PlyWriteParams& params = {});
/// Writes a cloud as PLY atomically.
WSM_IO_EXPORT void write_ply(const std::filesystem::path& path, const core::Cloud& cloud,
                             const PlyWriteParams& params = {});

}  // namespace wsm::io
