// The median of many floats, exactly: the element of rank size / 2, the one
// std::nth_element(begin, begin + size / 2, end) puts in the middle (the upper median of
// an even count). The orientation's mirror search takes the median of its ~25k voxel
// points at some 60 angles per body.
//
// median() counts the values into a histogram over [min, max] first. The bins are ordered
// (x -> (x - min) * scale is monotone in floating point), so the rank falls in one bin, and
// only that bin's few values are selected among, without a copy of them all to reorder
// (the orientation at 100k triangles: 13.35 -> 12.4 ms, the median's share of its profile
// 24 -> 16 %). median_reference() is nth_element on a copy, for the tests.
#pragma once

#include <span>

namespace bodyskel {

// values must be non-empty and finite.
float median(std::span<const float> values);

float median_reference(std::span<const float> values);

}  // namespace bodyskel
