#include "io/stl_fast_reader.h"

#include "core/error.h"

#include <tbb/parallel_for.h>

#include <cstring>

namespace bodyskel {

namespace {
constexpr size_t kHeader = 84, kRecord = 50;

uint32_t declared_triangles(std::string_view bytes) {
  uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);  // little endian, as on every host bodyskel targets
  return n;
}
}  // namespace

bool is_binary_stl(std::string_view bytes) {
  return bytes.size() >= kHeader && kHeader + kRecord * uint64_t(declared_triangles(bytes)) == bytes.size();
}

Mesh parse_binary_stl(std::string_view bytes, const std::string& path) {
  if (bytes.size() < kHeader)
    throw InputError(path, "truncated binary STL: " + std::to_string(bytes.size()) +
                               " bytes, shorter than the 84-byte header");
  const uint64_t n = declared_triangles(bytes);
  if (!is_binary_stl(bytes))
    throw InputError(path, "truncated binary STL: header declares " + std::to_string(n) + " triangles (" +
                               std::to_string(kHeader + kRecord * n) + " bytes), file has " +
                               std::to_string(bytes.size()) + " bytes");
  if (3 * n > UINT32_MAX) throw InputError(path, "more than 2^32 vertices");
  Mesh mesh;
  mesh.positions.resize(3 * n);
  mesh.triangles.resize(n);
  const char* base = bytes.data() + kHeader;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t < r.end(); ++t) {
      const char* rec = base + t * kRecord + 12;  // skip the stored normal
      for (uint32_t k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 * k, 12);
        mesh.positions[3 * t + k] = Vec3(xyz[0], xyz[1], xyz[2]);
      }
      const uint32_t v = static_cast<uint32_t>(3 * t);
      mesh.triangles[t] = {v, v + 1, v + 2};
    }
  });
  mesh.meta.source_path = path;
  mesh.meta.format = "stl";
  mesh.meta.input_vertices = mesh.vertex_count();
  mesh.meta.input_triangles = mesh.triangle_count();
  return mesh;
}

}  // namespace bodyskel
