// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/memory_policy.h"

#include <cstdlib>
#include <cstring>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace wsm::core {

bool retain_freed_memory(std::size_t prefault_bytes) {
#if defined(__GLIBC__)
  // 32 MiB is glibc's largest mmap threshold on 64-bit systems; blocks below it come from the
  // heap and, with trimming off, stay there once freed.
  constexpr int kMmapThreshold = 32 * 1024 * 1024;
  if (mallopt(M_MMAP_THRESHOLD, kMmapThreshold) != 1) return false;
  if (mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1) return false;
  // Grow the heap in blocks under the threshold, touch them, free them: they coalesce into
  // free heap that later allocations reuse without page faults.
  constexpr std::size_t kBlock = 16u * 1024 * 1024;
  std::vector<void*> blocks;
  for (std::size_t done = 0; done < prefault_bytes; done += kBlock) {
    void* p = std::malloc(kBlock);
    if (p == nullptr) break;
    std::memset(p, 0, kBlock);
    blocks.push_back(p);
  }
  for (void* p : blocks) std::free(p);
  return true;
#else
  (void)prefault_bytes;
  return false;
#endif
}

}  // namespace wsm::core
