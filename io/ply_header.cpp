#include "io/ply_header.h"

#include "core/error.h"

#include <charconv>
#include <optional>

namespace bodyskel {

size_t ply_type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

int PlyElement::find(std::string_view property_name) const {
  for (size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property_name) return static_cast<int>(i);
  return -1;
}

size_t PlyElement::fixed_size() const {
  size_t bytes = 0;
  for (const PlyProperty& p : properties) {
    if (p.is_list) return 0;
    bytes += ply_type_size(p.type);
  }
  return bytes;
}

int PlyHeader::find(std::string_view element_name) const {
  for (size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == element_name) return static_cast<int>(i);
  return -1;
}

namespace {

std::optional<PlyType> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return std::nullopt;
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

// Splits a header line into whitespace-separated words.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

PlyHeader parse_ply_header(std::string_view bytes, const std::string& path) {
  auto fail = [&](const std::string& problem) -> InputError {
    return InputError(path, "PLY header: " + problem);
  };
  if (bytes.substr(0, 3) != "ply" || bytes.size() < 4 || (bytes[3] != '\n' && bytes[3] != '\r'))
    throw fail("file does not start with 'ply'");

  PlyHeader header;
  bool have_format = false;
  size_t pos = 0;
  int line_no = 0;
  while (true) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) throw fail("no 'end_header' line (truncated header?)");
    const std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    const std::vector<std::string_view> w = words(line);
    const std::string where = " (header line " + std::to_string(line_no) + ")";
    if (line_no == 1 || w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      // The only PLY version is 1.0; OpenMesh's header parser loops on anything else.
      if (w.size() != 3 || w[2] != "1.0") throw fail("format line must be '<encoding> 1.0'" + where);
      if (w[1] == "ascii") header.encoding = PlyEncoding::Ascii;
      else if (w[1] == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian") header.encoding = PlyEncoding::BinaryBigEndian;
      else throw fail("unknown format '" + std::string(w[1]) + "'" + where);
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) throw fail("'element' needs a name and a count" + where);
      PlyElement e;
      e.name = std::string(w[1]);
      auto [ptr, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || ptr != w[2].data() + w[2].size())
        throw fail("element count '" + std::string(w[2]) + "' is not a non-negative integer" + where);
      header.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (header.elements.empty()) throw fail("'property' before any 'element'" + where);
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        auto ct = parse_type(w[2]), it = parse_type(w[3]);
        if (!ct || !it) throw fail("unknown list type" + where);
        if (!is_integer(*ct)) throw fail("list length type must be an integer" + where);
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        auto t = parse_type(w[1]);
        if (!t) throw fail("unknown property type '" + std::string(w[1]) + "'" + where);
        p.type = *t;
        p.name = std::string(w[2]);
      } else {
        throw fail("malformed 'property' line" + where);
      }
      header.elements.back().properties.push_back(std::move(p));
    } else {
      throw fail("unknown keyword '" + std::string(w[0]) + "'" + where);
    }
  }
  header.body_offset = pos;
  if (!have_format) throw fail("no 'format' line");

  const int v = header.find("vertex");
  if (v < 0) throw fail("no 'vertex' element");
  for (const char* axis : {"x", "y", "z"}) {
    const int p = header.elements[v].find(axis);
    if (p < 0) throw fail(std::string("vertex element has no '") + axis + "' property");
    const PlyProperty& prop = header.elements[v].properties[p];
    if (prop.is_list) throw fail(std::string("vertex property '") + axis + "' is a list");
  }
  const int f = header.find("face");
  if (f < 0) throw fail("no 'face' element (a point cloud, not a mesh)");
  int idx = header.elements[f].find("vertex_indices");
  if (idx < 0) idx = header.elements[f].find("vertex_index");
  if (idx < 0) throw fail("face element has no 'vertex_indices' list");
  const PlyProperty& list = header.elements[f].properties[idx];
  if (!list.is_list || !is_integer(list.type))
    throw fail("face 'vertex_indices' must be a list of integers");
  return header;
}

namespace {
// Sum over elements of count * per_element(e), saturating instead of wrapping: a forged
// count must still compare as "too big".
template <typename PerElement>
uint64_t saturating_body(const PlyHeader& header, PerElement per_element) {
  uint64_t bytes = 0;
  for (const PlyElement& e : header.elements) {
    const uint64_t per = per_element(e);
    if (per != 0 && e.count > (UINT64_MAX - bytes) / per) return UINT64_MAX;
    bytes += e.count * per;
  }
  return bytes;
}
}  // namespace

uint64_t ply_min_binary_body(const PlyHeader& header) {
  return saturating_body(header, [](const PlyElement& e) {
    uint64_t per = 0;
    for (const PlyProperty& p : e.properties) per += ply_type_size(p.is_list ? p.count_type : p.type);
    return per;
  });
}

uint64_t ply_min_ascii_body(const PlyHeader& header) {
  const uint64_t b = saturating_body(header, [](const PlyElement& e) { return 2 * uint64_t(e.properties.size()); });
  return b == 0 || b == UINT64_MAX ? b : b - 1;
}

}  // namespace bodyskel
