// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Parameter checks that throw std::invalid_argument naming the function, the argument and the
// value (the error convention of core/status.h).

#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

inline void require_finite_positive(const char* where, const char* name, double value) {
  if (!(std::isfinite(value) && value > 0)) {
    throw std::invalid_argument(format_message(where, name, "=", value, " must be finite and > 0"));
  }
}

inline void require_finite_nonnegative(const char* where, const char* name, double value) {
  if (!(std::isfinite(value) && value >= 0)) {
    throw std::invalid_argument(format_message(where, name, "=", value, " must be finite and >= 0"));
  }
}

}  // namespace wsm::core
