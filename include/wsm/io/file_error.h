// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <stdexcept>
#include <string>

#include "wsm/io/export.h"

namespace wsm::io {

/// Thrown when a file cannot be read or written, or its content is malformed. `what()` is
/// "<file>: <problem>", e.g. "scan.pcd: DATA section is truncated (needs 3686400 bytes, has 12)".
class WSM_IO_EXPORT FileError : public std::runtime_error {
 public:
  FileError(std::string file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(std::move(file)) {}
  /// The file (or source name) the error is about.
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace wsm::io
