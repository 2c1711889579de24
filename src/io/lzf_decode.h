// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>

namespace wsm::io {

/// Decodes an LZF block (the compression of PCD binary_compressed data) of `in_size` bytes into
/// at most `out_capacity` bytes at `out`. Returns the number of bytes written, or 0 when the
/// block is corrupt: a back-reference before the start of the output, a run past the end of
/// the input, or output longer than `out_capacity`. Every access is bounds-checked.
///
/// Why not liblzf's lzf_decompress: LZF decoding is most of a VGA PCD read (about 4 ms of
/// 4.4 ms here), and copying 8- or 16-byte blocks where the format allows it measured 3.5 ms
/// against liblzf's 4.0 ms on the PCL mug scene. Writing stays with liblzf's compressor.
/// The format (Marc Lehmann's LZF): a control byte c; c < 32 starts a literal run of c + 1
/// bytes; otherwise a back-reference of length (c >> 5) + 2 (when c >> 5 == 7 the next byte
/// adds to the length) to offset ((c & 31) << 8 | next byte) + 1 bytes back.
[[nodiscard]] std::size_t lzf_decode(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                                     std::size_t out_capacity);

}  // namespace wsm::io
