// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reusable per-thread buffers for the readers' hot paths (why: wsm/core/scratch.h). A VGA PCD
// read needs a file buffer (~2 MB) and an LZF output buffer (~5 MB) that live only during the
// call; fresh, they were 25 ms of a 30 ms read.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/core/scratch.h"

namespace wsm::io {

inline constexpr std::size_t kMaxKeptBytes = core::kMaxKeptScratchBytes;

/// Reads the whole file into `content` (resized; its capacity is reused). Throws FileError.
void read_file_into(const std::filesystem::path& path, std::string& content, std::uint64_t max_bytes);

/// Calls `parse(bytes)` with the content of `path` read into this thread's reusable file
/// buffer, and returns its result. `parse` must not keep the view.
template <typename Parse>
auto with_file_bytes(const std::filesystem::path& path, Parse&& parse,
                     std::uint64_t max_bytes = 16ULL << 30) {
  thread_local std::string pool;
  read_file_into(path, pool, max_bytes);
  struct Release {  // also on exceptions
    std::string& s;
    ~Release() {
      if (s.capacity() > kMaxKeptBytes) std::string().swap(s);
    }
  } release{pool};
  return parse(std::string_view(pool));
}

/// A per-thread byte buffer, borrowed for the duration of one call.
using ScratchBytes = core::Scratch<unsigned char>;

}  // namespace wsm::io
