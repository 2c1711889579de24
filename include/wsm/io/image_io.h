// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "wsm/core/image.h"
#include "wsm/io/export.h"

namespace wsm::io {

/// Decodes an 8-bit image (PNG, JPEG, PPM/PGM, TIFF, BMP: the format is taken from the
/// content, not the file name) into grey (1 channel) or RGB (3 channels; alpha is dropped).
/// Throws FileError naming `source` when the content is not a decodable 8-bit image.
[[nodiscard]] WSM_IO_EXPORT core::ImageU8 decode_image(std::string_view content,
                                                       const std::string& source);

/// Reads an image file (see decode_image).
[[nodiscard]] WSM_IO_EXPORT core::ImageU8 read_image(const std::filesystem::path& path);

/// Writes an 8-bit grey or RGB image atomically; the format follows the extension (.png,
/// .jpg, .ppm, ...). Throws FileError when the image cannot be encoded or written.
WSM_IO_EXPORT void write_image(const std::filesystem::path& path, const core::ImageU8& image);

struct DepthReadParams {
  /// Metres per raw unit of a 16-bit image: 0.001 for millimetres (7-Scenes, BOP with
  /// depth_scale 1), 1/5000 for TUM RGB-D. Float images are metres times this factor only when
  /// `scale_float_images` is set.
  double metres_per_unit = 0.001;
  bool scale_float_images = false;
};

/// Decodes a depth image: 16-bit (PNG, PGM, TIFF) scaled to metres, raw 0 → NaN; or 32-bit
/// float (TIFF, EXR, PFM) taken as metres, non-positive or non-finite → NaN. Throws FileError
/// for 8-bit or multi-channel content, and std::invalid_argument for a bad scale.
[[nodiscard]] WSM_IO_EXPORT core::ImageF32 decode_depth_image(std::string_view content,
                                                              const std::string& source,
                                                              const DepthReadParams& params = {});

/// Reads a depth image file (see decode_depth_image).
[[nodiscard]] WSM_IO_EXPORT core::ImageF32 read_depth_image(const std::filesystem::path& path,
                                                            const DepthReadParams& params = {});

/// Writes metric depth as a 16-bit PNG: raw = round(z / metres_per_unit), NaN and depths that
/// do not fit in 16 bits → 0. Returns the number of pixels that did not fit (set to 0).
WSM_IO_EXPORT std::size_t write_depth_png(const std::filesystem::path& path,
                                          const core::ImageF32& depth,
                                          double metres_per_unit = 0.001);

}  // namespace wsm::io
