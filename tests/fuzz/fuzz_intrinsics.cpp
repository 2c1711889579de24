// SPDX-License-Identifier: BSD-3-Clause
// Any byte string must parse to valid intrinsics or throw FileError.
#include <cstddef>
#include <cstdint>

#include "wsm/io/file_error.h"
#include "wsm/io/intrinsics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wsm::io::CameraInfo info = wsm::io::parse_intrinsics(
        {reinterpret_cast<const char*>(data), size}, "fuzz.intrinsics", {640, 480});
    info.camera.validate("fuzz_intrinsics");  // whatever parses is a valid camera
  } catch (const wsm::io::FileError&) {
  }
  return 0;
}
