#include "io/obj_fast_reader.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/local_origin.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cstring>

namespace bodyskel {

namespace {

// What one chunk of lines yields. Negative (relative) indices depend on how many vertices
// came before the chunk, which is known only after all chunks are parsed; such corners
// hold (chunk-local vertex count + index) and are listed in `relative` to be offset.
struct ObjChunk {
  std::vector<Vec3d> positions;    // in double: the origin is chosen from all chunks' box
  Eigen::AlignedBox3d box;
  std::vector<int64_t> corners;    // 3 per triangle, 0-based
  std::vector<size_t> relative;    // positions in `corners` still to be offset
  uint64_t lines = 0;              // lines fully parsed
  bool failed = false;
  std::string error;               // problem on line (lines + 1) of the chunk
};

struct Corner {
  int64_t index;
  bool relative;
};

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

inline const char* skip_blanks(const char* p, const char* e) {
  while (p < e && is_blank(*p)) ++p;
  return p;
}

// One number after optional blanks; `p` moves past it. from_chars rejects a leading '+',
// which some exporters write.
template <typename T>
bool next_number(const char*& p, const char* e, T& out) {
  p = skip_blanks(p, e);
  if (p < e && *p == '+') ++p;
  auto [next, ec] = std::from_chars(p, e, out);
  if (ec != std::errc() || next == p) return false;
  p = next;
  return true;
}

void parse_chunk(const char* begin, const char* end, ObjChunk& out) {
  std::vector<Corner> poly;
  const char* line = begin;
  while (line < end) {
    const char* eol = static_cast<const char*>(std::memchr(line, '\n', static_cast<size_t>(end - line)));
    if (!eol) eol = end;
    const char* p = skip_blanks(line, eol);
    if (eol - p >= 2 && is_blank(p[1])) {
      if (p[0] == 'v') {
        double xyz[3];
        p += 1;
        for (double& c : xyz) {
          if (!next_number(p, eol, c)) {
            out.failed = true;
            out.error = "'v' needs three numbers";
            return;
          }
        }
        out.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
        out.box.extend(out.positions.back());
      } else if (p[0] == 'f') {
        poly.clear();
        p += 1;
        while (true) {
          p = skip_blanks(p, eol);
          if (p == eol) break;
          int64_t idx = 0;
          const bool parsed = next_number(p, eol, idx);
          if (!parsed || idx == 0) {
            out.failed = true;
            out.error = parsed ? "face index 0 (OBJ indices start at 1)" : "face corner is not an index";
            return;
          }
          while (p < eol && !is_blank(*p)) ++p;  // "/t/n" part
          if (idx > 0) poly.push_back({idx - 1, false});
          else poly.push_back({static_cast<int64_t>(out.positions.size()) + idx, true});
        }
        if (poly.size() < 3) {
          out.failed = true;
          out.error = "face with fewer than three corners";
          return;
        }
        for (size_t k = 1; k + 1 < poly.size(); ++k) {
          for (const Corner& c : {poly[0], poly[k], poly[k + 1]}) {
            if (c.relative) out.relative.push_back(out.corners.size());
            out.corners.push_back(c.index);
          }
        }
      }
    }
    ++out.lines;
    line = eol + 1;
  }
}

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& path) {
  // Chunks of ~1 MiB, cut after a newline; several per core for load balance.
  constexpr size_t kChunk = size_t(1) << 20;
  std::vector<const char*> cuts{text.data()};
  const char* end = text.data() + text.size();
  while (end - cuts.back() > static_cast<ptrdiff_t>(kChunk)) {
    const char* probe = cuts.back() + kChunk;
    const char* nl = static_cast<const char*>(std::memchr(probe, '\n', static_cast<size_t>(end - probe)));
    if (!nl) break;
    cuts.push_back(nl + 1);
  }
  cuts.push_back(end);
  const size_t n = cuts.size() - 1;

  std::vector<ObjChunk> chunks(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) { parse_chunk(cuts[i], cuts[i + 1], chunks[i]); });

  std::vector<uint64_t> vertex_offset(n + 1, 0), corner_offset(n + 1, 0);
  uint64_t line_base = 0;
  Eigen::AlignedBox3d box;
  for (size_t i = 0; i < n; ++i) {
    box.extend(chunks[i].box);
    if (chunks[i].failed)
      throw InputError(path, "line " + std::to_string(line_base + chunks[i].lines + 1) + ": " + chunks[i].error);
    line_base += chunks[i].lines;
    vertex_offset[i + 1] = vertex_offset[i] + chunks[i].positions.size();
    corner_offset[i + 1] = corner_offset[i] + chunks[i].corners.size();
  }
  const uint64_t nv = vertex_offset[n];
  if (nv > UINT32_MAX || corner_offset[n] / 3 > UINT32_MAX)
    throw InputError(path, "more than 2^32 vertices or triangles");

  Mesh mesh;
  mesh.meta.origin = local_origin(box);
  mesh.positions.resize(nv);
  mesh.triangles.resize(corner_offset[n] / 3);
  std::vector<int64_t> bad(n, -1);  // per chunk: first corner out of range
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    ObjChunk& c = chunks[i];
    std::transform(c.positions.begin(), c.positions.end(), mesh.positions.begin() + vertex_offset[i],
                   [&](const Vec3d& p) { return mesh.meta.local_point(p); });
    for (size_t r : c.relative) c.corners[r] += static_cast<int64_t>(vertex_offset[i]);
    uint32_t* dst = mesh.triangles.empty() ? nullptr : mesh.triangles[0].data() + corner_offset[i];
    for (size_t k = 0; k < c.corners.size(); ++k) {
      const int64_t v = c.corners[k];
      if (v < 0 || static_cast<uint64_t>(v) >= nv) {
        bad[i] = static_cast<int64_t>(corner_offset[i] + k);
        return;
      }
      dst[k] = static_cast<uint32_t>(v);
    }
  });
  for (size_t i = 0; i < n; ++i) {
    if (bad[i] < 0) continue;
    const size_t k = static_cast<size_t>(bad[i] - static_cast<int64_t>(corner_offset[i]));
    const int64_t v = chunks[i].corners[k];
    const std::string tri = "triangle " + std::to_string(bad[i] / 3);
    if (v < 0) throw InputError(path, tri + " has a relative (negative) index before the first vertex");
    throw InputError(path, tri + " references vertex " + std::to_string(v + 1) +
                               " (OBJ numbering), but the file has " + std::to_string(nv) + " vertices");
  }
  mesh.meta.source_path = path;
  mesh.meta.format = "obj";
  mesh.meta.input_vertices = mesh.vertex_count();
  mesh.meta.input_triangles = mesh.triangle_count();
  return mesh;
}

Mesh read_obj_fast(const std::string& path) {
  const std::string text = read_file(path);
  return parse_obj(text, path);
}

}  // namespace bodyskel
