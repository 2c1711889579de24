// SPDX-License-Identifier: BSD-3-Clause
// The LZF decoder against liblzf's compressor: every buffer must decode to itself.
#include <lzf.h>

#include <random>
#include <vector>

#include "io/lzf_decode.h"
#include "support/test_support.h"

namespace wsm::io {
namespace {

std::vector<std::uint8_t> compress(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> packed(raw.size() + raw.size() / 16 + 64);
  const unsigned n = lzf_compress(raw.data(), static_cast<unsigned>(raw.size()), packed.data(),
                                  static_cast<unsigned>(packed.size()));
  packed.resize(n);
  return packed;
}

void expect_round_trip(const std::vector<std::uint8_t>& raw, const char* what) {
  const std::vector<std::uint8_t> packed = compress(raw);
  ASSERT_FALSE(packed.empty()) << what;
  std::vector<std::uint8_t> out(raw.size());
  ASSERT_EQ(lzf_decode(packed.data(), packed.size(), out.data(), out.size()), raw.size()) << what;
  EXPECT_EQ(out, raw) << what;
}

TEST(LzfDecode, RoundTripsOfManyShapes) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> random(100000);
  for (auto& b : random) b = static_cast<std::uint8_t>(rng());
  expect_round_trip(random, "random bytes (literals only)");
  expect_round_trip(std::vector<std::uint8_t>(100000, 0), "zeros (long overlapping runs)");
  std::vector<std::uint8_t> pattern(100000);
  for (std::size_t i = 0; i < pattern.size(); ++i) pattern[i] = static_cast<std::uint8_t>(i % 3);
  expect_round_trip(pattern, "period 3 (offsets below 16)");
  for (std::size_t i = 0; i < pattern.size(); ++i) pattern[i] = static_cast<std::uint8_t>((i % 37) * (rng() % 4 == 0));
  expect_round_trip(pattern, "mixed");
  for (std::size_t n : {1, 2, 15, 16, 17, 31, 32, 33, 300}) {
    std::vector<std::uint8_t> small(n);
    for (auto& b : small) b = static_cast<std::uint8_t>(rng() % 3);
    expect_round_trip(small, "small buffer near the end of input and output");
  }
}

TEST(LzfDecode, CorruptBlocksReturnZero) {
  std::vector<std::uint8_t> out(64);
  // A back-reference before the start of the output.
  const std::uint8_t early_ref[] = {0xE0, 0x00, 0x05};
  EXPECT_EQ(lzf_decode(early_ref, sizeof early_ref, out.data(), out.size()), 0u);
  // A literal run longer than the input.
  const std::uint8_t short_literal[] = {10, 'a', 'b'};
  EXPECT_EQ(lzf_decode(short_literal, sizeof short_literal, out.data(), out.size()), 0u);
  // Output longer than the capacity.
  const std::uint8_t literal[] = {3, 'a', 'b', 'c', 'd'};
  EXPECT_EQ(lzf_decode(literal, sizeof literal, out.data(), 3), 0u);
  EXPECT_EQ(lzf_decode(literal, sizeof literal, out.data(), 4), 4u);
  // A back-reference cut off after its control byte.
  const std::uint8_t cut[] = {0, 'a', 0x20};
  EXPECT_EQ(lzf_decode(cut, sizeof cut, out.data(), out.size()), 0u);
  EXPECT_EQ(lzf_decode(nullptr, 0, out.data(), out.size()), 0u);
}

}  // namespace
}  // namespace wsm::io
