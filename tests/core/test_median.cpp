// median (histogram, then selection in one bin) against median_reference (nth_element).
#include <gtest/gtest.h>

#include "core/median.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace bodyskel {
namespace {

TEST(Median, MatchesNthElementOnRandomValues) {
  std::mt19937 rng(7);
  for (size_t n : {1u, 2u, 3u, 4u, 5u, 10u, 101u, 1000u, 25000u, 25001u}) {
    std::normal_distribution<float> normal(0.3f, 2.0f);
    std::vector<float> v(n);
    for (float& x : v) x = normal(rng);
    EXPECT_EQ(median(v), median_reference(v)) << n << " values";
  }
}

TEST(Median, MatchesNthElementWithTiesAndSkew) {
  std::mt19937 rng(11);
  // Few distinct values (voxel centres repeat), a far outlier that squeezes the rest into
  // one bin, and values that differ only in the last bits.
  std::vector<float> few(5000), outlier(5000), close(5000);
  std::uniform_int_distribution<int> pick(0, 6);
  for (float& x : few) x = 0.25f * static_cast<float>(pick(rng));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (float& x : outlier) x = unit(rng);
  outlier[17] = 1e6f;
  for (size_t i = 0; i < close.size(); ++i) close[i] = std::nextafter(1.0f, 2.0f) * (1.0f + 1e-7f * static_cast<float>(i % 13));
  for (const std::vector<float>* v : {&few, &outlier, &close}) EXPECT_EQ(median(*v), median_reference(*v));
}

TEST(Median, SpreadOutsideTheHistogramsRange) {
  // 1024 / (hi - lo) overflows: the reference decides.
  const float tiny = std::numeric_limits<float>::denorm_min();
  const std::vector<float> v = {0.0f, tiny, 2 * tiny, tiny, 0.0f};
  EXPECT_EQ(median(v), median_reference(v));
  // hi - lo overflows: the scale is 0 and x - lo infinite.
  const float big = std::numeric_limits<float>::max();
  const std::vector<float> w = {-big, big, 1.0f, -big, 0.5f};
  EXPECT_EQ(median(w), median_reference(w));
}

TEST(Median, ConstantAndTwoValues) {
  EXPECT_EQ(median(std::vector<float>(9, -3.5f)), -3.5f);
  // Even count: the upper median, as nth_element at size / 2.
  EXPECT_EQ(median(std::vector<float>{1.0f, 2.0f}), 2.0f);
  EXPECT_EQ(median(std::vector<float>{2.0f, 1.0f, 1.0f, 2.0f}), 2.0f);
}

}  // namespace
}  // namespace bodyskel
