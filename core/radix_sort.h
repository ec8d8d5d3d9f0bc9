// Parallel stable radix sort of 64-bit keys by a range of their bits, shared by the BVH's
// Morton order (algo/mesh_bvh) and the weld's cell buckets (io/mesh_cleanup).
#pragma once

#include <cstdint>
#include <vector>

namespace bodyskel {

// Sorts `keys` stably by their bits [lowest_bit, lowest_bit + bits) (bits 1..64 -
// lowest_bit), at most 11 bits a pass (LSD). The keys are cut into fixed blocks, not one
// per thread: each block counts its digits, then writes its keys in order at its own
// offsets, so the result is the one stable order on any number of threads. TBB-parallel.
void radix_sort_bits(std::vector<uint64_t>& keys, int lowest_bit, int bits);

}  // namespace bodyskel
