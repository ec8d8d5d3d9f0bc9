// radix_sort_bits against std::stable_sort on the same bit field.
#include <gtest/gtest.h>

#include "core/radix_sort.h"

#include <algorithm>
#include <random>

namespace bodyskel {
namespace {

TEST(RadixSort, StableByTheBitRangeOnly) {
  std::mt19937_64 rng(7);
  for (auto [lowest, bits] : {std::pair{32, 30}, {44, 20}, {5, 13}, {0, 64}, {60, 4}, {0, 1}}) {
    // Few distinct field values among many keys (equal fields test stability), and more
    // keys than one block (1 << 15) so several blocks take part.
    std::vector<uint64_t> keys(100000);
    for (size_t i = 0; i < keys.size(); ++i) keys[i] = rng();
    const uint64_t mask = bits == 64 ? ~uint64_t(0) : ((uint64_t(1) << bits) - 1) << lowest;
    for (size_t i = 0; i < keys.size(); i += 3) keys[i] &= ~mask | (mask & (mask >> 1));  // repeats
    std::vector<uint64_t> expected = keys;
    std::stable_sort(expected.begin(), expected.end(), [&](uint64_t a, uint64_t b) { return (a & mask) < (b & mask); });
    radix_sort_bits(keys, lowest, bits);
    EXPECT_EQ(keys, expected) << "bits [" << lowest << ", " << lowest + bits << ")";
  }
  std::vector<uint64_t> empty;
  radix_sort_bits(empty, 0, 64);
  EXPECT_TRUE(empty.empty());
}

}  // namespace
}  // namespace bodyskel
