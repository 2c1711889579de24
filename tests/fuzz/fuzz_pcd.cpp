// SPDX-License-Identifier: BSD-3-Clause
// Any byte string must decode to a cloud or throw FileError: no crash, hang or huge allocation.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wsm/io/file_error.h"
#include "wsm/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wsm::core::Cloud c =
        wsm::io::parse_pcd({reinterpret_cast<const char*>(data), size}, "fuzz.pcd");
    c.check_consistent("fuzz_pcd");  // a decoded cloud is always consistent
  } catch (const wsm::io::FileError&) {
  }
  return 0;
}
