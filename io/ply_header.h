// PLY header parsing, shared by the OpenMesh path (to check a file before OpenMesh sees it)
// and the fast binary reader (to locate the properties it reads).
//
// OpenMesh's PLY reader does not say why a file fails and reads past the end of a
// truncated binary body without noticing, so bodyskel parses the header itself and
// checks the body size against it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace bodyskel {

enum class PlyEncoding : uint8_t { Ascii, BinaryLittleEndian, BinaryBigEndian };

// Scalar types of the PLY spec; both spellings ("uchar", "uint8") map to the same value.
enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

size_t ply_type_size(PlyType t);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  // for a list: the type of its items
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;  // for a list: the type of its length
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  // Index of the property called `name`, or -1.
  int find(std::string_view property_name) const;
  // Bytes of one element in a binary body when it has no list property, else 0.
  size_t fixed_size() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after "end_header\n"
  // Index of the element called `name`, or -1.
  int find(std::string_view element_name) const;
};

// Parses the header at the start of `bytes` (the file's first bytes; the header must end
// within them). Checks what bodyskel needs: a "vertex" element with float-typed x, y, z
// and a "face" element with a list property vertex_indices (or vertex_index) of integer
// items. Throws InputError naming `path` and the problem.
PlyHeader parse_ply_header(std::string_view bytes, const std::string& path);

// Smallest possible body size in bytes for a binary header: exact when no element has a
// list property, otherwise every list counted as empty. A file shorter than
// body_offset + this is truncated.
uint64_t ply_min_binary_body(const PlyHeader& header);

// Smallest possible ASCII body: every value one character and one separator (the last
// separator may be missing), lists counted as empty. Saturates at UINT64_MAX.
uint64_t ply_min_ascii_body(const PlyHeader& header);

}  // namespace bodyskel
