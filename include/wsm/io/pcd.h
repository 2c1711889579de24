// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/io/export.h"

namespace wsm::io {

/// Encoding of the DATA section of a PCD file (PCL's Point Cloud Data format, v0.7).
enum class PcdEncoding { ascii, binary, binary_compressed };

[[nodiscard]] WSM_IO_EXPORT std::string_view to_string(PcdEncoding encoding);

/// One FIELDS entry of a PCD header.
struct PcdField {
  std::string name;
  char type = 'F';         ///< 'F' float, 'I' signed, 'U' unsigned
  std::size_t size = 4;    ///< bytes per element: 1, 2, 4 or 8
  std::size_t count = 1;   ///< elements per point
  std::size_t offset = 0;  ///< byte offset of the field within one point
};

/// The parsed header of a PCD file.
struct PcdHeader {
  std::string version;
  std::vector<PcdField> fields;
  std::size_t width = 0;
  std::size_t height = 1;
  std::size_t points = 0;
  std::size_t point_size = 0;  ///< bytes of one point (sum of size × count)
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};  ///< tx ty tz qw qx qy qz
  PcdEncoding encoding = PcdEncoding::ascii;
  std::size_t data_offset = 0;  ///< byte where the DATA section starts
};

/// Parses the header of PCD content; `source` names the file in errors. Throws FileError on a
/// malformed header (unknown keyword value, sizes that do not fit, missing FIELDS/WIDTH/DATA).
[[nodiscard]] WSM_IO_EXPORT PcdHeader parse_pcd_header(std::string_view content,
                                                       const std::string& source);

/// Decodes PCD content into a Cloud. Fields x y z are required; rgb / rgba (packed float or
/// uint32), normal_x normal_y normal_z and intensity are kept; other fields are skipped. Any
/// field type (F/I/U, sizes 1-8) is converted to float. Organized files keep width × height
/// and NaN points. Throws FileError naming `source` on any inconsistency (truncated data,
/// a POINTS count that does not fit the data, corrupt LZF blocks). Little-endian hosts only.
[[nodiscard]] WSM_IO_EXPORT core::Cloud parse_pcd(std::string_view content,
                                                  const std::string& source);

/// Reads a PCD file. Throws FileError naming the file.
[[nodiscard]] WSM_IO_EXPORT core::Cloud read_pcd(const std::filesystem::path& path);

struct PcdWriteParams {
  PcdEncoding encoding = PcdEncoding::binary_compressed;
};

/// Encodes a cloud as PCD v0.7: x y z (F4), rgba (U4, alpha 255), normal_x/y/z (F4) and
/// intensity (F4) as present, width × height and VIEWPOINT from the cloud. Throws
/// std::invalid_argument when the cloud is inconsistent (see Cloud::check_consistent).
[[nodiscard]] WSM_IO_EXPORT std::string encode_pcd(const core::Cloud& cloud,
                                                   const PcdWriteParams& params = {});

/// Writes a PCD file atomically (see write_file_atomic).
WSM_IO_EXPORT void write_pcd(const std::filesystem::path& path, const core::Cloud& cloud,
                             const PcdWriteParams& params = {});

}  // namespace wsm::io
