// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/status.h"

namespace wsm::core {

std::string_view to_string(StatusCode code) {
  switch (code) {
    case StatusCode::ok: return "ok";
    case StatusCode::not_found: return "not_found";
    case StatusCode::not_converged: return "not_converged";
    case StatusCode::too_few_points: return "too_few_points";
    case StatusCode::stopped: return "stopped";
  }
  return "unknown";
}

}  // namespace wsm::core
