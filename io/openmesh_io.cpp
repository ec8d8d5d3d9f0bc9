#include "io/openmesh_io.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/obj_fast_reader.h"
#include "io/ply_header.h"

#include <Eigen/Geometry>
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/OBJReader.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/IO/reader/STLReader.hh>
#include <OpenMesh/Core/IO/writer/OBJWriter.hh>
#include <OpenMesh/Core/IO/writer/OFFWriter.hh>
#include <OpenMesh/Core/IO/writer/PLYWriter.hh>
#include <OpenMesh/Core/IO/writer/STLWriter.hh>
#include <OpenMesh/Core/Mesh/BaseKernel.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

namespace bodyskel {

namespace {

namespace omio = OpenMesh::IO;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

// OpenMesh's reader and writer modules are singletons with per-call state, and its log
// streams are global: one OpenMesh IO call at a time.
std::mutex& openmesh_mutex() {
  static std::mutex m;
  return m;
}

// Routes OpenMesh's omerr/omlog/omout into a string while a bodyskel call runs (to put
// the messages into the exception and print nothing), to std::cerr otherwise. Connected
// once for the process: OpenMesh's streams do not free a target on disconnect, so
// connecting per call would leak.
class LogRouter {
 public:
  static LogRouter& instance() {
    static LogRouter router;
    return router;
  }
  std::string* capture = nullptr;  // set only under openmesh_mutex()
  friend LogRouter& operator<<(LogRouter& r, const std::string& text) {
    if (r.capture) *r.capture += text;
    else std::cerr << text;
    return r;
  }

 private:
  LogRouter() {
    for (OpenMesh::mostream* s : {&omerr(), &omlog(), &omout()}) {
      s->disconnect(std::cerr);
      s->disconnect(std::clog);
      s->disconnect(std::cout);
      s->connect(*this);
    }
  }
};

// Captures OpenMesh's log for the duration of one call (the caller holds the mutex).
class LogCapture {
 public:
  LogCapture() { LogRouter::instance().capture = &text_; }
  ~LogCapture() {
    flush();
    LogRouter::instance().capture = nullptr;
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  // The captured text on one line, trimmed.
  std::string text() {
    flush();
    std::string s = text_;
    std::replace(s.begin(), s.end(), '\n', ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  }

 private:
  static void flush() {
    omerr().flush();
    omlog().flush();
    omout().flush();
  }
  std::string text_;
};

// Collects what OpenMesh's readers produce into flat arrays. Polygons are fan-triangulated
// here; the first out-of-range index is remembered and reported after the read.
class FlatImporter final : public omio::BaseImporter {
 public:
  explicit FlatImporter(uint64_t file_bytes) : reserve_cap_(file_bytes) {}

  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  uint64_t faces = 0;          // polygons as read
  uint64_t short_faces = 0;    // polygons with fewer than 3 corners
  int64_t bad_face = -1;       // first face with an out-of-range index
  int64_t bad_index = 0;

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    positions.emplace_back(p[0], p[1], p[2]);
    return VertexHandle(static_cast<int>(positions.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3f(0.0f, 0.0f, 0.0f)); }
  void set_point(VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.idx() >= 0 && static_cast<size_t>(vh.idx()) < positions.size())
      positions[vh.idx()] = Vec3(p[0], p[1], p[2]);
  }

  FaceHandle add_face(const VHandles& v) override {
    const int64_t f = static_cast<int64_t>(faces++);
    if (v.size() < 3) {
      ++short_faces;
      return FaceHandle(static_cast<int>(f));
    }
    for (const VertexHandle& h : v) {
      if (h.idx() < 0 || static_cast<size_t>(h.idx()) >= positions.size()) {
        if (bad_face < 0) {
          bad_face = f;
          bad_index = h.idx();
        }
        return FaceHandle(static_cast<int>(f));
      }
    }
    const uint32_t a = static_cast<uint32_t>(v[0].idx());
    for (size_t k = 1; k + 1 < v.size(); ++k)
      triangles.push_back({a, static_cast<uint32_t>(v[k].idx()), static_cast<uint32_t>(v[k + 1].idx())});
    return FaceHandle(static_cast<int>(f));
  }

  // Header counts can be forged; never reserve more elements than the file has bytes.
  void reserve(unsigned int nv, unsigned int, unsigned int nf) override {
    positions.reserve(std::min<uint64_t>(nv, reserve_cap_));
    triangles.reserve(std::min<uint64_t>(nf, reserve_cap_));
  }

  size_t n_vertices() const override { return positions.size(); }
  size_t n_faces() const override { return faces; }
  size_t n_edges() const override { return 0; }

  // Everything else a reader may report (normals, colours, texture coordinates, status,
  // the OM format's half-edge records) is not part of bodyskel's mesh.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  uint64_t reserve_cap_;
};

// Presents a flat mesh to OpenMesh's writers: positions and triangles, face normals for
// STL, nothing else.
class FlatExporter final : public omio::BaseExporter {
 public:
  explicit FlatExporter(const Mesh& m) : m_(m) {}

  OpenMesh::Vec3f point(VertexHandle vh) const override {
    const Vec3& p = m_.positions[vh.idx()];
    return {p.x(), p.y(), p.z()};
  }
  OpenMesh::Vec3d pointd(VertexHandle vh) const override {
    const Vec3& p = m_.positions[vh.idx()];
    return {p.x(), p.y(), p.z()};
  }
  bool is_point_double() const override { return false; }
  unsigned int get_vhandles(FaceHandle fh, std::vector<VertexHandle>& v) const override {
    const Tri& t = m_.triangles[fh.idx()];
    v.assign({VertexHandle(static_cast<int>(t[0])), VertexHandle(static_cast<int>(t[1])),
              VertexHandle(static_cast<int>(t[2]))});
    return 3;
  }
  OpenMesh::Vec3f normal(FaceHandle fh) const override {
    const Tri& t = m_.triangles[fh.idx()];
    Vec3 n = (m_.positions[t[1]] - m_.positions[t[0]]).cross(m_.positions[t[2]] - m_.positions[t[0]]);
    const float len = n.norm();
    if (len > 0.0f) n /= len;
    return {n.x(), n.y(), n.z()};
  }
  OpenMesh::Vec3d normald(FaceHandle fh) const override {
    const OpenMesh::Vec3f n = normal(fh);
    return {n[0], n[1], n[2]};
  }
  bool has_face_normals() const override { return true; }
  bool is_triangle_mesh() const override { return true; }
  size_t n_vertices() const override { return m_.positions.size(); }
  size_t n_faces() const override { return m_.triangles.size(); }
  size_t n_edges() const override { return 0; }
  // The PLY writer walks the kernel's custom properties without a null check; an empty
  // kernel has none.
  const OpenMesh::BaseKernel* kernel() override { return &empty_kernel_; }

  // Attributes the mesh does not have.
  OpenMesh::Vec3f normal(VertexHandle) const override { return {0.0f, 0.0f, 0.0f}; }
  OpenMesh::Vec3d normald(VertexHandle) const override { return {0.0, 0.0, 0.0}; }
  bool is_normal_double() const override { return false; }
  OpenMesh::Vec3uc color(VertexHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(VertexHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3ui colori(VertexHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(VertexHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3f colorf(VertexHandle) const override { return {0.0f, 0.0f, 0.0f}; }
  OpenMesh::Vec4f colorAf(VertexHandle) const override { return {0.0f, 0.0f, 0.0f, 1.0f}; }
  OpenMesh::Vec2f texcoord(VertexHandle) const override { return {0.0f, 0.0f}; }
  OpenMesh::Vec2f texcoord(HalfedgeHandle) const override { return {0.0f, 0.0f}; }
  OpenMesh::Attributes::StatusInfo status(VertexHandle) const override { return {}; }
  HalfedgeHandle getHeh(FaceHandle, VertexHandle) const override { return HalfedgeHandle(); }
  unsigned int get_face_texcoords(std::vector<OpenMesh::Vec2f>&) const override { return 0; }
  OpenMesh::Vec3uc color(FaceHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(FaceHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3ui colori(FaceHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(FaceHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3f colorf(FaceHandle) const override { return {0.0f, 0.0f, 0.0f}; }
  OpenMesh::Vec4f colorAf(FaceHandle) const override { return {0.0f, 0.0f, 0.0f, 1.0f}; }
  OpenMesh::Attributes::StatusInfo status(FaceHandle) const override { return {}; }
  OpenMesh::Vec3uc color(OpenMesh::EdgeHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(OpenMesh::EdgeHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3ui colori(OpenMesh::EdgeHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(OpenMesh::EdgeHandle) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3f colorf(OpenMesh::EdgeHandle) const override { return {0.0f, 0.0f, 0.0f}; }
  OpenMesh::Vec4f colorAf(OpenMesh::EdgeHandle) const override { return {0.0f, 0.0f, 0.0f, 1.0f}; }
  OpenMesh::Attributes::StatusInfo status(OpenMesh::EdgeHandle) const override { return {}; }
  int get_halfedge_id(VertexHandle) override { return -1; }
  int get_halfedge_id(FaceHandle) override { return -1; }
  int get_next_halfedge_id(HalfedgeHandle) override { return -1; }
  int get_to_vertex_id(HalfedgeHandle) override { return -1; }
  int get_face_id(HalfedgeHandle) override { return -1; }
  OpenMesh::Attributes::StatusInfo status(HalfedgeHandle) const override { return {}; }

 private:
  const Mesh& m_;
  OpenMesh::BaseKernel empty_kernel_;
};

std::string om_format(const std::string& ext) { return ext.substr(1); }  // ".obj" -> "obj"

// What the header promises, to compare with what OpenMesh delivered.
struct Expected {
  bool known = false;
  uint64_t vertices = 0;
  uint64_t faces = 0;
};

Expected check_ply(const std::string& path, uint64_t size, omio::Options& opt) {
  std::ifstream in(path, std::ios::binary);
  std::string head(static_cast<size_t>(std::min<uint64_t>(size, 1 << 16)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const PlyHeader h = parse_ply_header(head, path);
  const PlyElement& face = h.elements[h.find("face")];
  if (face.properties.front().name != "vertex_indices")
    throw InputError(path, "OpenMesh's PLY reader misreads faces whose first property is not vertex_indices",
                     "read it with LoadOptions::use_fast_readers");
  const uint64_t body = size - h.body_offset;
  if (h.encoding != PlyEncoding::Ascii) {
    opt += omio::Options::Binary;
    const uint64_t need = ply_min_binary_body(h);
    if (body < need)
      throw InputError(path, "truncated binary PLY: header needs at least " + std::to_string(need) +
                                 " body bytes, file has " + std::to_string(body));
  } else {
    if (body < ply_min_ascii_body(h))
      throw InputError(path, "truncated ASCII PLY: header declares more values than the file holds");
  }
  return {true, h.elements[h.find("vertex")].count, h.elements[h.find("face")].count};
}

// OpenMesh's OFF reader does not skip '#' comments (it reads them as numbers), so they
// are blanked out before the text reaches it.
std::string strip_comments(std::string text) {
  bool in_comment = false;
  for (char& c : text) {
    if (c == '#') in_comment = true;
    else if (c == '\n') in_comment = false;
    if (in_comment) c = ' ';
  }
  return text;
}

// Non-empty lines of a text, each split into whitespace-separated words.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::vector<std::string_view>& words) {
    while (pos_ < text_.size()) {
      size_t eol = text_.find('\n', pos_);
      if (eol == std::string_view::npos) eol = text_.size();
      const std::string_view line = text_.substr(pos_, eol - pos_);
      pos_ = eol + 1;
      ++line_;
      words.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) words.push_back(line.substr(i, j - i));
        i = j;
      }
      if (!words.empty()) return true;
    }
    return false;
  }
  uint64_t line() const { return line_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  uint64_t line_ = 0;
};

bool to_uint(std::string_view w, uint64_t& v) {
  auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  return ec == std::errc() && p == w.data() + w.size();
}

// Checks the OFF structure line by line before OpenMesh reads it: OpenMesh reads past
// the end of a short body (making faces of whatever memory it finds) and trusts each
// face's corner count (a forged one allocates gigabytes). Header: OFF alone on a line,
// then "nv nf ne"; then nv lines "x y z"; then nf lines "n i1 .. in".
Expected check_off(const std::string& path, const std::string& text) {
  Lines lines(text);
  std::vector<std::string_view> w;
  if (!lines.next(w) || w[0].size() < 3 || w[0].substr(w[0].size() - 3) != "OFF")
    throw InputError(path, "OFF file does not start with an OFF keyword");
  // Variants with per-vertex normals, colours or texture coordinates change how many
  // values OpenMesh reads per line; a mismatch makes it read one face's values as the
  // next face's corner count. Only plain OFF is accepted, and checked value by value.
  if (w[0] != "OFF")
    throw InputError(path, "only plain OFF is supported, not '" + std::string(w[0].substr(0, 16)) + "'",
                     "convert it to PLY or OBJ");
  // OpenMesh reads the counts from the line after the keyword, whatever follows it.
  if (w.size() > 1) throw InputError(path, "OFF keyword must be alone on the first line, counts on the next");
  std::vector<std::string_view> counts;
  if (!lines.next(counts)) throw InputError(path, "OFF header has no vertex and face counts");
  if (counts[0] == "BINARY") throw InputError(path, "binary OFF is not supported; convert to PLY");
  Expected e;
  uint64_t edges = 0;
  if (counts.size() != 3 || !to_uint(counts[0], e.vertices) || !to_uint(counts[1], e.faces) || !to_uint(counts[2], edges))
    throw InputError(path, "OFF counts line must be 'vertices faces edges'");
  const std::string declared = "header declares " + std::to_string(e.vertices) + " vertices and " +
                               std::to_string(e.faces) + " faces";
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line at least 8.
  const uint64_t size = text.size();
  if (e.vertices > size / 6 || e.faces > size / 8 || e.vertices * 6 + e.faces * 8 > size)
    throw InputError(path, "truncated OFF: " + declared + ", more than the file can hold");
  // Every value must parse: a failed extraction leaves OpenMesh's stream failing and its
  // loops running on stale counts.
  auto where = [&] { return "OFF line " + std::to_string(lines.line()) + ": "; };
  auto all_numbers = [&] {
    for (size_t k = 0; k < w.size(); ++k) {
      double x = 0.0;
      const char* b = w[k].data() + (w[k][0] == '+' ? 1 : 0);
      auto [p, ec] = std::from_chars(b, w[k].data() + w[k].size(), x);
      if (ec != std::errc() || p != w[k].data() + w[k].size())
        throw InputError(path, where() + "'" + std::string(w[k].substr(0, 32)) + "' is not a number");
      if (!std::isfinite(x)) throw InputError(path, where() + "non-finite coordinate '" + std::string(w[k].substr(0, 32)) + "'");
    }
  };
  for (uint64_t v = 0; v < e.vertices; ++v) {
    if (!lines.next(w)) throw InputError(path, "truncated OFF: " + declared + ", vertex " + std::to_string(v) + " is missing");
    if (w.size() != 3) throw InputError(path, where() + "a vertex line must hold exactly three coordinates");
    all_numbers();
  }
  for (uint64_t f = 0; f < e.faces; ++f) {
    if (!lines.next(w)) throw InputError(path, "truncated OFF: " + declared + ", face " + std::to_string(f) + " is missing");
    uint64_t n = 0;
    if (!to_uint(w[0], n) || n != w.size() - 1)
      throw InputError(path, where() + "face " + std::to_string(f) + " must list exactly the " +
                                 "corners it declares (face colours are not supported)");
    for (size_t k = 1; k <= n; ++k) {
      uint64_t idx = 0;
      if (!to_uint(w[k], idx) || idx >= e.vertices)
        throw InputError(path, where() + "face " + std::to_string(f) + " references vertex " + std::string(w[k].substr(0, 32)) +
                                   ", but the file has " + std::to_string(e.vertices) + " vertices");
    }
  }
  e.known = true;
  return e;
}

void check_stl(const std::string& path, uint64_t size, omio::Options& opt) {
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, 84);
  const bool ascii_keyword = size >= 5 && std::string_view(head, 5) == "solid";
  if (size >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, head + 80, 4);  // little endian on every platform bodyskel targets
    if (84 + 50 * static_cast<uint64_t>(n) == size) {
      opt += omio::Options::Binary;
      return;
    }
    if (!ascii_keyword)
      throw InputError(path, "truncated binary STL: header declares " + std::to_string(n) + " triangles (" +
                                 std::to_string(84 + 50 * static_cast<uint64_t>(n)) + " bytes), file has " +
                                 std::to_string(size) + " bytes");
  } else if (!ascii_keyword) {
    throw InputError(path, "truncated binary STL: " + std::to_string(size) + " bytes, shorter than the 84-byte header");
  }
  // "solid" and not an exact binary size: ASCII.
}

}  // namespace

Mesh read_with_openmesh(const std::string& path, const std::string& ext) {
  const uint64_t size = checked_file_size(path);
  omio::Options opt = omio::Options::Default;
  Expected expected;
  bool expected_triangles = false;  // expected.faces counts triangles (OBJ), not polygons
  std::unique_ptr<std::istream> in;
  if (ext == ".off") {
    std::string text = strip_comments(read_file(path));
    expected = check_off(path, text);
    in = std::make_unique<std::istringstream>(std::move(text));
  } else if (ext == ".obj") {
    // OpenMesh's OBJ reader aborts (an assert) on some malformed face lines and skips
    // vertex lines it cannot parse (nan, inf), silently shifting later indices. The
    // fast parser checks the file first and gives the counts OpenMesh must reach.
    const Mesh check = parse_obj(read_file(path), path);
    expected = {true, check.positions.size(), check.triangles.size()};
    expected_triangles = true;
    in = std::make_unique<std::ifstream>(path, std::ios::binary);
  } else {
    if (ext == ".ply") expected = check_ply(path, size, opt);
    else if (ext == ".stl") check_stl(path, size, opt);
    else throw InputError(path, "OpenMesh path does not read '" + ext + "'");
    in = std::make_unique<std::ifstream>(path, std::ios::binary);
  }
  if (!*in) throw InputError(path, "cannot open file");

  FlatImporter importer(size);
  std::string log;
  bool ok = false;
  {
    std::lock_guard<std::mutex> lock(openmesh_mutex());
    LogCapture capture;
    // Stream API: the format comes from `ext`, not from the file name, and the OBJ reader
    // does not go looking for material files.
    try {
      ok = omio::IOManager().read(*in, om_format(ext), importer, opt);
    } catch (const std::exception& e) {
      throw InputError(path, std::string("OpenMesh failed: ") + e.what());
    }
    log = capture.text();
  }
  if (!ok)
    throw InputError(path, "OpenMesh could not read it as " + om_format(ext) +
                               (log.empty() ? std::string() : ": " + log));
  if (importer.bad_face >= 0)
    throw InputError(path, "face " + std::to_string(importer.bad_face) + " references vertex " +
                               std::to_string(importer.bad_index) + ", but the file has " +
                               std::to_string(importer.positions.size()) + " vertices");
  if (expected_triangles && (importer.positions.size() != expected.vertices || importer.triangles.size() != expected.faces))
    throw InputError(path, "OpenMesh read " + std::to_string(importer.positions.size()) + " vertices and " +
                               std::to_string(importer.triangles.size()) + " triangles, the file has " +
                               std::to_string(expected.vertices) + " and " + std::to_string(expected.faces) +
                               " (OpenMesh skips lines it cannot parse, such as nan or inf)");
  if (!expected_triangles && expected.known &&
      (importer.positions.size() < expected.vertices || importer.faces < expected.faces))
    throw InputError(path, "truncated: header declares " + std::to_string(expected.vertices) + " vertices and " +
                               std::to_string(expected.faces) + " faces, file holds " +
                               std::to_string(importer.positions.size()) + " and " + std::to_string(importer.faces));
  if (importer.positions.size() > UINT32_MAX || importer.triangles.size() > UINT32_MAX)
    throw InputError(path, "more than 2^32 vertices or triangles");

  Mesh mesh;
  mesh.positions = std::move(importer.positions);
  mesh.triangles = std::move(importer.triangles);
  mesh.meta.source_path = path;
  mesh.meta.format = om_format(ext);
  mesh.meta.input_vertices = mesh.vertex_count();
  mesh.meta.input_triangles = mesh.triangle_count();
  return mesh;
}

void write_with_openmesh(std::ostream& out, const Mesh& mesh, const std::string& ext, const std::string& path) {
  omio::Options opt = omio::Options::Default;
  if (ext == ".ply" || ext == ".stl") opt += omio::Options::Binary;
  if (ext == ".ply") opt += omio::Options::LSB;
  FlatExporter exporter(mesh);
  std::string log;
  bool ok = false;
  {
    std::lock_guard<std::mutex> lock(openmesh_mutex());
    LogCapture capture;
    try {
      ok = omio::IOManager().write(out, om_format(ext), exporter, opt, 9);
    } catch (const std::exception& e) {
      throw OutputError(path, std::string("OpenMesh failed: ") + e.what());
    }
    log = capture.text();
  }
  if (!ok || !out)
    throw OutputError(path, "OpenMesh could not write " + om_format(ext) + (log.empty() ? std::string() : ": " + log));
}

}  // namespace bodyskel
