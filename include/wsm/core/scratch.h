// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reusable per-thread buffers for hot paths.
//
// Why: a VGA frame's temporary arrays (a few MB each) are fresh mmap allocations when made per
// call, and cost one page fault per 4 KiB page on first touch — on the VMs wsm is measured on,
// about 13 µs each, which was most of a PCD read and half of a plane extraction. A buffer kept
// per thread is touched once and reused, so a stream of frames pays the faults once. Buffers
// hold no state that affects results; ones above kMaxKeptScratchBytes are released after use so
// that one huge input does not pin its memory.

#include <cstddef>
#include <vector>

namespace wsm::core {

inline constexpr std::size_t kMaxKeptScratchBytes = 64u << 20;

/// Borrows `pool` (a thread_local vector of the caller's) for the duration of one call:
///
///     thread_local std::vector<float> pool;
///     core::Scratch<float> xs(pool);
///     xs.get().resize(n);
///
/// Contents are whatever the last user left: callers size and fill the vector themselves.
template <typename T>
class Scratch {
 public:
  explicit Scratch(std::vector<T>& pool) : pool_(pool) {}
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    if (pool_.capacity() * sizeof(T) > kMaxKeptScratchBytes) std::vector<T>().swap(pool_);
  }
  std::vector<T>& get() { return pool_; }

 private:
  std::vector<T>& pool_;
};

}  // namespace wsm::core
