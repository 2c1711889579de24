// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <functional>

#include "wsm/core/export.h"

namespace wsm::core {

/// The number of threads `threads` asks for: itself when ≥ 1, the hardware's when 0.
[[nodiscard]] WSM_CORE_EXPORT int resolve_threads(int threads);

/// Calls `fn(chunk)` once for every chunk in [0, chunks), on up to `threads` threads (0 = one
/// per hardware thread; the calling thread is one of them). Callers split their work into
/// chunks that do not depend on the thread count and combine per-chunk results in chunk order,
/// so results are the same at any thread count (wsm's reproducibility rule). The first
/// exception thrown by `fn` is rethrown here after all threads have stopped.
WSM_CORE_EXPORT void parallel_chunks(std::size_t chunks, int threads, const std::function<void(std::size_t)>& fn);

}  // namespace wsm::core
