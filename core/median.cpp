#include "core/median.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace bodyskel {

float median(std::span<const float> values) {
  const size_t rank = values.size() / 2;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  if (*lo == *hi) return *lo;
  constexpr size_t kBins = 1024;
  const float low = *lo, scale = static_cast<float>(kBins) / (*hi - *lo);
  // A spread below or beyond float's range: the reference decides.
  if (!(std::isfinite(scale) && scale > 0)) return median_reference(values);
  const auto bin = [&](float x) { return std::min(kBins - 1, static_cast<size_t>((x - low) * scale)); };
  std::array<uint32_t, kBins> count{};
  for (float x : values) ++count[bin(x)];
  size_t b = 0, before = 0;
  while (before + count[b] <= rank) before += count[b++];
  std::vector<float> in_bin;
  in_bin.reserve(count[b]);
  for (float x : values)
    if (bin(x) == b) in_bin.push_back(x);
  const auto mid = in_bin.begin() + static_cast<std::ptrdiff_t>(rank - before);
  std::nth_element(in_bin.begin(), mid, in_bin.end());
  return *mid;
}

float median_reference(std::span<const float> values) {
  std::vector<float> copy(values.begin(), values.end());
  const auto mid = copy.begin() + static_cast<std::ptrdiff_t>(copy.size() / 2);
  std::nth_element(copy.begin(), mid, copy.end());
  return *mid;
}

}  // namespace bodyskel
