// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reusable per-thread buffers for the readers' hot paths.
//
// Why: a VGA PCD read needs a file buffer (~2 MB) and an LZF output buffer (~5 MB) that live
// only during the call. Fresh allocations of that size come from mmap and cost one page fault
// per 4 KiB page on first touch — on the VMs wsm is measured on, that was 25 ms of a 30 ms read.
// Buffers kept per thread are touched once and reused, so a stream of frames pays the faults
// once. They hold no state that affects results. Buffers above kMaxKeptBytes are released
// after use so that one huge file does not pin its memory.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <filesystem>
#include <string>
#include <vector>

namespace wsm::io {

inline constexpr std::size_t kMaxKeptBytes = 64u << 20;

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
class ScratchBytes {
 public:
  explicit ScratchBytes(std::vector<unsigned char>& pool) : pool_(pool) {}
  ScratchBytes(const ScratchBytes&) = delete;
  ScratchBytes& operator=(const ScratchBytes&) = delete;
  ~ScratchBytes() {
    if (pool_.capacity() > kMaxKeptBytes) std::vector<unsigned char>().swap(pool_);
  }
  std::vector<unsigned char>& get() { return pool_; }

 private:
  std::vector<unsigned char>& pool_;
};

}  // namespace wsm::io
