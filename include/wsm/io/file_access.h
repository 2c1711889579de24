// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "wsm/io/export.h"

namespace wsm::io {

/// The whole content of a file. Throws FileError when it cannot be opened or read, or is
/// larger than `max_bytes` (a guard against reading a device or a runaway file).
[[nodiscard]] WSM_IO_EXPORT std::string read_file(const std::filesystem::path& path,
                                                  std::uint64_t max_bytes = 4ULL << 30);

/// Writes `content` to `path` atomically: the bytes go to a temporary file in the same folder,
/// are flushed to disk, and the temporary is renamed over `path`. A crash or error therefore
/// leaves either the old file or the complete new one, never a half-written file. Throws
/// FileError naming `path` on failure (the temporary is removed).
WSM_IO_EXPORT void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace wsm::io
