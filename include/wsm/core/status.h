// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>

#include "wsm/core/export.h"

namespace wsm::core {

/// The result convention shared by every wsm module:
/// - invalid input (a negative threshold, a NaN pose, an inconsistent cloud) throws
///   std::invalid_argument whose message names the function, the argument and its value;
/// - unreadable or malformed files throw wsm::io::FileError naming the file and the problem;
/// - expected outcomes of an algorithm (no plane found, not recognized, no path, stopped by
///   the caller) are a `StatusCode` inside the algorithm's named result struct, next to its
///   diagnostics. The library never prints.
enum class StatusCode {
  ok,              ///< the algorithm produced its result
  not_found,       ///< nothing matched (no plane, no object, no path)
  not_converged,   ///< an iterative method stopped at its iteration limit
  too_few_points,  ///< the input holds too little valid data for the method
  stopped,         ///< the caller's stop condition ended the run
};

/// Lower-case name of a status code, e.g. "not_converged".
[[nodiscard]] WSM_CORE_EXPORT std::string_view to_string(StatusCode code);

/// A status code with a human-readable detail, for results that want to say why.
struct Status {
  StatusCode code = StatusCode::ok;
  std::string detail;
  [[nodiscard]] bool ok() const { return code == StatusCode::ok; }
};

}  // namespace wsm::core
