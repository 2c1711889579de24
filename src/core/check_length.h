// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

/// Throws std::invalid_argument unless an optional per-element attribute is absent (empty) or
/// has one entry per element, e.g. "[where] colors has 2 entries but the cloud has 3 points".
inline void check_attribute_length(const char* where, const char* attribute, std::size_t length,
                                   std::size_t elements, const char* owner_and_unit) {
  if (length != 0 && length != elements) {
    throw std::invalid_argument(format_message(where, attribute, " has ", length,
                                               " entries but the ", owner_and_unit, " count is ", elements));
  }
}

}  // namespace wsm::core
