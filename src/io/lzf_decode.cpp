// SPDX-License-Identifier: BSD-3-Clause
#include "io/lzf_decode.h"

#include <cstring>

namespace wsm::io {

namespace {

// Copies 16 bytes with fixed-size memcpys, which compile to vector loads and stores.
inline void copy16(std::uint8_t* dst, const std::uint8_t* src) { std::memcpy(dst, src, 16); }

}  // namespace

std::size_t lzf_decode(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                       std::size_t out_capacity) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::uint8_t* op = out;
  std::uint8_t* const out_end = out + out_capacity;
  while (ip < in_end) {
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < len || static_cast<std::size_t>(out_end - op) < len) {
        return 0;
      }
      if (static_cast<std::size_t>(in_end - ip) >= 32 && static_cast<std::size_t>(out_end - op) >= 32) {
        // Both sides have slack: copy 32 bytes at once; the bytes past len are overwritten
        // later (output) or never used (input).
        copy16(op, ip);
        copy16(op + 16, ip + 16);
      } else {
        std::memcpy(op, ip, len);
      }
      op += len;
      ip += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (ip >= in_end) return 0;
    if (len == 7) {
      len += *ip++;
      if (ip >= in_end) return 0;
    }
    len += 2;
    const std::size_t offset = ((static_cast<std::size_t>(ctrl & 31) << 8) | *ip++) + 1;
    if (offset > static_cast<std::size_t>(op - out) || static_cast<std::size_t>(out_end - op) < len) {
      return 0;
    }
    const std::uint8_t* ref = op - offset;
    if (offset >= 16 && static_cast<std::size_t>(out_end - op) >= len + 16) {
      // Each 16-byte block reads bytes written at least 16 bytes earlier, so block copies
      // reproduce the byte-wise semantics even when source and destination overlap.
      for (std::size_t i = 0; i < len; i += 16) copy16(op + i, ref + i);
    } else if (offset >= 8 && static_cast<std::size_t>(out_end - op) >= len + 8) {
      for (std::size_t i = 0; i < len; i += 8) std::memcpy(op + i, ref + i, 8);  // same argument
    } else {
      for (std::size_t i = 0; i < len; ++i) op[i] = ref[i];  // short offsets repeat a pattern
    }
    op += len;
  }
  return static_cast<std::size_t>(op - out);
}

}  // namespace wsm::io
