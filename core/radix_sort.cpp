#include "core/radix_sort.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace bodyskel {

void radix_sort_bits(std::vector<uint64_t>& keys, int lowest_bit, int bits) {
  constexpr int kMaxDigitBits = 11;
  constexpr size_t kBlock = 1 << 15;
  bits = std::min(bits, 64 - lowest_bit);
  if (bits <= 0) return;
  const int passes = (bits + kMaxDigitBits - 1) / kMaxDigitBits, digit_bits = (bits + passes - 1) / passes;
  const uint32_t digits = 1u << digit_bits;
  const size_t n = keys.size(), blocks = (n + kBlock - 1) / kBlock;
  std::vector<uint64_t> tmp(n);
  std::vector<uint32_t> offset(blocks * digits);
  for (int shift = lowest_bit; shift < lowest_bit + bits; shift += digit_bits) {
    // The last pass may be narrower: only bits inside the range count.
    const int width = std::min(digit_bits, lowest_bit + bits - shift);
    const uint64_t mask = (uint64_t(1) << width) - 1;
    auto digit = [&](uint64_t k) { return static_cast<uint32_t>((k >> shift) & mask); };
    auto block_end = [&](size_t b) { return std::min(n, (b + 1) * kBlock); };
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
      uint32_t* count = &offset[b * digits];
      std::fill(count, count + digits, 0u);
      for (size_t i = b * kBlock; i < block_end(b); ++i) ++count[digit(keys[i])];
    });
    uint32_t sum = 0;
    for (uint32_t d = 0; d < digits; ++d)
      for (size_t b = 0; b < blocks; ++b) {
        const uint32_t c = offset[b * digits + d];
        offset[b * digits + d] = sum;
        sum += c;
      }
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
      uint32_t* next = &offset[b * digits];
      for (size_t i = b * kBlock; i < block_end(b); ++i) tmp[next[digit(keys[i])]++] = keys[i];
    });
    keys.swap(tmp);
  }
}

}  // namespace bodyskel
