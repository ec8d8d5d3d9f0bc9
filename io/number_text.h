// Numbers as text for the text writers (Collada, BVH, SVG, OBJ): locale-independent, and as
// short as possible, since a dense scan's Collada file holds millions of them.
#pragma once

#include <cstdint>
#include <string>

namespace bodyskel {

// Appends the shortest text that reads back as exactly `x` (std::to_chars), "-0" as "0".
void append_number(std::string& out, float x);

// Appends the file coordinate origin + local (MeshMetadata::file_point) as the shortest
// text that reads back as exactly that double. With a zero origin (almost every file) it
// is append_number(local): the float's own shortest text, not its 17-digit expansion.
void append_coordinate(std::string& out, double origin, float local);

// Appends the decimal digits of `x` (std::to_chars: no allocation, unlike std::to_string).
void append_index(std::string& out, uint64_t x);

// Appends `x` rounded to `decimals` places, trailing zeros dropped ("12.5", "3", "-0.25").
void append_rounded(std::string& out, double x, int decimals);

}  // namespace bodyskel
