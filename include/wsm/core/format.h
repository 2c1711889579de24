// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace wsm::core {

/// Builds an error message "[where] part1part2..." from streamable parts. Used by every module
/// so that exceptions name the function, the argument and the value, e.g.
/// `format_message("wsm::fit_plane", "inlier_threshold_m=", t, " must be > 0")`. An empty `where`
/// gives the parts alone (for texts that a FileError or a status prefixes itself).
template <typename... Parts>
[[nodiscard]] std::string format_message(std::string_view where, const Parts&... parts) {
  std::ostringstream out;
  if (!where.empty()) out << '[' << where << "] ";
  (out << ... << parts);
  return out.str();
}

}  // namespace wsm::core
