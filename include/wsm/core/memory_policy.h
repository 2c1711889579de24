// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A process-wide memory policy for a real-time cycle. By default glibc returns large freed
// blocks to the kernel (blocks above its mmap threshold at once, the top of the heap once it
// exceeds the trim threshold), so every view page-faults its buffers in again: SIFT's scale
// space alone is about 100 MB for a 640 × 480 image. Measured on wsm demo's scene (2 cores):
// the keypoint stage took 220 ms per view with the default policy and 70-85 ms with freed
// memory kept, registration 95 → 65 ms. Real-time robot software does the same (and locks its
// pages). The library never calls this itself: it is the application's choice.

#include <cstddef>

#include "wsm/core/export.h"

namespace wsm::core {

/// Keeps freed memory in the process (glibc: mmap threshold at its 32 MiB maximum, no heap
/// trimming), and, when `prefault_bytes` > 0, grows the heap by that much now, touching every
/// page, so that the first cycles do not pay for it either. Returns false when the C library
/// does not support the settings (then nothing changed). Call once, early, from the main thread.
WSM_CORE_EXPORT bool retain_freed_memory(std::size_t prefault_bytes = 0);

}  // namespace wsm::core
