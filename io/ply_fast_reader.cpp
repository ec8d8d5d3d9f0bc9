#include "io/ply_fast_reader.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/local_origin.h"
#include "io/ply_header.h"


#include <bit>
#include <charconv>
#include <cstring>

namespace bodyskel {

namespace {

template <typename T>
T load(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap) {
    if constexpr (sizeof(T) == 2) {
      uint16_t u;
      std::memcpy(&u, &v, 2);
      u = __builtin_bswap16(u);
      std::memcpy(&v, &u, 2);
    } else if constexpr (sizeof(T) == 4) {
      uint32_t u;
      std::memcpy(&u, &v, 4);
      u = __builtin_bswap32(u);
      std::memcpy(&v, &u, 4);
    } else if constexpr (sizeof(T) == 8) {
      uint64_t u;
      std::memcpy(&u, &v, 8);
      u = __builtin_bswap64(u);
      std::memcpy(&v, &u, 8);
    }
  }
  return v;
}

// One binary scalar of type `t` at `p` as a double (every PLY integer fits exactly).
double binary_value(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return load<int8_t>(p, swap);
    case PlyType::UInt8: return load<uint8_t>(p, swap);
    case PlyType::Int16: return load<int16_t>(p, swap);
    case PlyType::UInt16: return load<uint16_t>(p, swap);
    case PlyType::Int32: return load<int32_t>(p, swap);
    case PlyType::UInt32: return load<uint32_t>(p, swap);
    case PlyType::Float32: return load<float>(p, swap);
    case PlyType::Float64: return load<double>(p, swap);
  }
  return 0.0;
}

int64_t binary_integer(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return load<int8_t>(p, swap);
    case PlyType::UInt8: return load<uint8_t>(p, swap);
    case PlyType::Int16: return load<int16_t>(p, swap);
    case PlyType::UInt16: return load<uint16_t>(p, swap);
    case PlyType::Int32: return load<int32_t>(p, swap);
    case PlyType::UInt32: return load<uint32_t>(p, swap);
    default: return -1;  // the header parser only lets integer types reach here
  }
}

// Collects faces, fan-triangulating and checking indices against the vertex count.
class FaceSink {
 public:
  FaceSink(Mesh& m, uint64_t vertices, const std::string& path) : m_(m), nv_(vertices), path_(path) {}

  std::vector<uint32_t> poly;

  void emit(uint64_t face) {
    if (poly.size() < 3)
      throw InputError(path_, "face " + std::to_string(face) + " has " + std::to_string(poly.size()) +
                                  " corners, fewer than three");
    for (size_t k = 1; k + 1 < poly.size(); ++k) m_.triangles.push_back({poly[0], poly[k], poly[k + 1]});
  }
  void add(int64_t idx, uint64_t face) {
    if (idx < 0 || static_cast<uint64_t>(idx) >= nv_)
      throw InputError(path_, "face " + std::to_string(face) + " references vertex " + std::to_string(idx) +
                                  ", but the file has " + std::to_string(nv_) + " vertices");
    poly.push_back(static_cast<uint32_t>(idx));
  }

 private:
  Mesh& m_;
  uint64_t nv_;
  const std::string& path_;
};

struct Layout {
  int element_vertex = -1, element_face = -1;
  int px = -1, py = -1, pz = -1;  // vertex properties
  int pindex = -1;                // face property
};

Layout layout_of(const PlyHeader& h) {
  Layout l;
  l.element_vertex = h.find("vertex");
  l.element_face = h.find("face");
  const PlyElement& v = h.elements[l.element_vertex];
  l.px = v.find("x");
  l.py = v.find("y");
  l.pz = v.find("z");
  const PlyElement& f = h.elements[l.element_face];
  l.pindex = f.find("vertex_indices");
  if (l.pindex < 0) l.pindex = f.find("vertex_index");
  return l;
}

// ---- binary ----------------------------------------------------------------

class BinaryBody {
 public:
  BinaryBody(std::string_view bytes, size_t offset, bool swap, const std::string& path)
      : p_(bytes.data() + offset), end_(bytes.data() + bytes.size()), swap_(swap), path_(path) {}

  [[noreturn]] void truncated(const PlyElement& e, uint64_t i) const {
    throw InputError(path_, "truncated binary PLY: " + e.name + " " + std::to_string(i) + " of " +
                                std::to_string(e.count) + " runs past the end of the file");
  }
  size_t left() const { return static_cast<size_t>(end_ - p_); }

  // Element of fixed layout: the whole block is bounds-checked once.
  const char* block(const PlyElement& e, size_t stride) {
    if (e.count > left() / stride) truncated(e, left() / stride);
    const char* b = p_;
    p_ += e.count * stride;
    return b;
  }

  // Walks one variable-layout record; `on_scalar(prop, ptr)` / `on_list(prop, n, ptr)`.
  template <typename Scalar, typename List>
  void record(const PlyElement& e, uint64_t i, Scalar on_scalar, List on_list) {
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& prop = e.properties[k];
      if (!prop.is_list) {
        const size_t s = ply_type_size(prop.type);
        if (left() < s) truncated(e, i);
        on_scalar(k, p_);
        p_ += s;
        continue;
      }
      const size_t cs = ply_type_size(prop.count_type), is = ply_type_size(prop.type);
      if (left() < cs) truncated(e, i);
      const int64_t n = binary_integer(p_, prop.count_type, swap_);
      p_ += cs;
      if (n < 0) throw InputError(path_, e.name + " " + std::to_string(i) + " has a negative list length");
      if (static_cast<uint64_t>(n) > left() / is) truncated(e, i);
      on_list(k, static_cast<size_t>(n), p_);
      p_ += static_cast<size_t>(n) * is;
    }
  }

  bool swap() const { return swap_; }

 private:
  const char* p_;
  const char* end_;
  bool swap_;
  const std::string& path_;
};

// Both bodies read positions in double, set through set_positions (io/local_origin.h).
void read_binary(std::string_view bytes, const PlyHeader& h, const Layout& l, Mesh& mesh, const std::string& path) {
  const bool file_big = h.encoding == PlyEncoding::BinaryBigEndian;
  const bool host_big = std::endian::native == std::endian::big;
  BinaryBody body(bytes, h.body_offset, file_big != host_big, path);
  const bool swap = body.swap();

  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    if (e.properties.empty()) continue;
    const size_t stride = e.fixed_size();
    if (static_cast<int>(ei) == l.element_vertex) {
      const PlyProperty &X = e.properties[l.px], &Y = e.properties[l.py], &Z = e.properties[l.pz];
      if (stride > 0) {
        size_t ox = 0, oy = 0, oz = 0, off = 0;
        for (size_t k = 0; k < e.properties.size(); ++k) {
          if (static_cast<int>(k) == l.px) ox = off;
          if (static_cast<int>(k) == l.py) oy = off;
          if (static_cast<int>(k) == l.pz) oz = off;
          off += ply_type_size(e.properties[k].type);
        }
        const char* base = body.block(e, stride);
        set_positions(mesh, e.count, [&](size_t i) {
          const char* rec = base + i * stride;
          return Vec3d(binary_value(rec + ox, X.type, swap), binary_value(rec + oy, Y.type, swap),
                       binary_value(rec + oz, Z.type, swap));
        });
      } else {
        std::vector<Vec3d> points(e.count);
        for (uint64_t i = 0; i < e.count; ++i) {
          Vec3d& p = points[i];
          body.record(
              e, i,
              [&](size_t k, const char* ptr) {
                if (static_cast<int>(k) == l.px) p.x() = binary_value(ptr, X.type, swap);
                if (static_cast<int>(k) == l.py) p.y() = binary_value(ptr, Y.type, swap);
                if (static_cast<int>(k) == l.pz) p.z() = binary_value(ptr, Z.type, swap);
              },
              [](size_t, size_t, const char*) {});
        }
        set_positions(mesh, points);
      }
    } else if (static_cast<int>(ei) == l.element_face) {
      const PlyProperty& list = e.properties[l.pindex];
      const size_t is = ply_type_size(list.type);
      FaceSink sink(mesh, h.elements[l.element_vertex].count, path);
      mesh.triangles.reserve(std::min<uint64_t>(e.count, body.left() / (1 + 3 * is)));
      for (uint64_t i = 0; i < e.count; ++i) {
        sink.poly.clear();
        body.record(
            e, i, [](size_t, const char*) {},
            [&](size_t k, size_t n, const char* ptr) {
              if (static_cast<int>(k) != l.pindex) return;
              for (size_t c = 0; c < n; ++c) sink.add(binary_integer(ptr + c * is, list.type, swap), i);
            });
        sink.emit(i);
      }
    } else if (stride > 0) {
      body.block(e, stride);
    } else {
      for (uint64_t i = 0; i < e.count; ++i) body.record(e, i, [](size_t, const char*) {}, [](size_t, size_t, const char*) {});
    }
  }
}

// ---- ASCII -----------------------------------------------------------------

class AsciiBody {
 public:
  AsciiBody(std::string_view bytes, size_t offset, const std::string& path)
      : p_(bytes.data() + offset), end_(bytes.data() + bytes.size()), path_(path) {}

  // Next whitespace-separated token; throws at end of file.
  std::string_view token(const PlyElement& e, uint64_t i) {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    if (p_ == end_)
      throw InputError(path_, "truncated ASCII PLY: " + e.name + " " + std::to_string(i) + " of " +
                                  std::to_string(e.count) + " is incomplete at the end of the file");
    const char* b = p_;
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\n' && *p_ != '\r') ++p_;
    return {b, static_cast<size_t>(p_ - b)};
  }

  template <typename T>
  T number(const PlyElement& e, uint64_t i) {
    const std::string_view t = token(e, i);
    const char* b = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    T v{};
    auto [ptr, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size())
      throw InputError(path_, e.name + " " + std::to_string(i) + ": '" + std::string(t.substr(0, 32)) +
                                  "' is not a valid number");
    return v;
  }

 private:
  const char* p_;
  const char* end_;
  const std::string& path_;
};

void read_ascii(std::string_view bytes, const PlyHeader& h, const Layout& l, Mesh& mesh, const std::string& path) {
  AsciiBody body(bytes, h.body_offset, path);
  std::vector<Vec3d> points;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool is_vertex = static_cast<int>(ei) == l.element_vertex;
    const bool is_face = static_cast<int>(ei) == l.element_face;
    if (e.properties.empty()) continue;
    if (is_vertex) points.resize(e.count);
    FaceSink sink(mesh, h.elements[l.element_vertex].count, path);
    for (uint64_t i = 0; i < e.count; ++i) {
      sink.poly.clear();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& prop = e.properties[k];
        const int ik = static_cast<int>(k);
        if (prop.is_list) {
          const int64_t n = body.number<int64_t>(e, i);
          if (n < 0) throw InputError(path, e.name + " " + std::to_string(i) + " has a negative list length");
          for (int64_t c = 0; c < n; ++c) {
            if (is_face && ik == l.pindex) sink.add(body.number<int64_t>(e, i), i);
            else body.token(e, i);
          }
        } else if (is_vertex && (ik == l.px || ik == l.py || ik == l.pz)) {
          points[i][ik == l.px ? 0 : ik == l.py ? 1 : 2] = body.number<double>(e, i);
        } else {
          body.token(e, i);
        }
      }
      if (is_face) sink.emit(i);
    }
  }
  set_positions(mesh, points);
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& path) {
  const PlyHeader header = parse_ply_header(bytes.substr(0, 1 << 16), path);
  const Layout layout = layout_of(header);
  if (header.elements[layout.element_vertex].count > UINT32_MAX)
    throw InputError(path, "more than 2^32 vertices");
  // Bounds every element count by the file size before anything is allocated.
  const uint64_t body = bytes.size() - header.body_offset;
  const bool ascii = header.encoding == PlyEncoding::Ascii;
  const uint64_t need = ascii ? ply_min_ascii_body(header) : ply_min_binary_body(header);
  if (body < need)
    throw InputError(path, std::string("truncated ") + (ascii ? "ASCII" : "binary") + " PLY: header needs at least " +
                               std::to_string(need) + " body bytes, file has " + std::to_string(body));
  Mesh mesh;
  if (ascii) read_ascii(bytes, header, layout, mesh, path);
  else read_binary(bytes, header, layout, mesh, path);
  if (mesh.triangles.size() > UINT32_MAX) throw InputError(path, "more than 2^32 triangles");
  mesh.meta.source_path = path;
  mesh.meta.format = "ply";
  mesh.meta.input_vertices = mesh.vertex_count();
  mesh.meta.input_triangles = mesh.triangle_count();
  return mesh;
}

Mesh read_ply_fast(const std::string& path) {
  const std::string bytes = read_file(path);
  return parse_ply(bytes, path);
}

}  // namespace bodyskel
