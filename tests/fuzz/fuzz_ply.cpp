// SPDX-License-Identifier: BSD-3-Clause
// Any byte string must decode to a mesh or throw FileError: no crash, hang or huge allocation.
#include <cstddef>
#include <cstdint>

#include "wsm/io/file_error.h"
#include "wsm/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    wsm::io::PlyData d = wsm::io::parse_ply({reinterpret_cast<const char*>(data), size}, "fuzz.ply");
    // Indices were validated; non-finite vertices may come from the file, so check indices only.
    for (const auto& t : d.mesh.triangles) {
      for (auto i : t) {
        if (i >= d.mesh.vertices.size()) __builtin_trap();
      }
    }
  } catch (const wsm::io::FileError&) {
  }
  return 0;
}
