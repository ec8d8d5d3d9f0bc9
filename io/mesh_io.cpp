#include "io/mesh_io.h"

#include "core/error.h"
#include "io/collada_reader.h"
#include "io/collada_writer.h"
#include "io/file_util.h"
#include "io/gltf_reader.h"
#include "io/mesh_cleanup.h"
#include "io/obj_fast_reader.h"
#include "io/openmesh_io.h"
#include "io/ply_fast_reader.h"
#include "io/stl_fast_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

namespace bodyskel {

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& e : v) s += (s.empty() ? "" : " ") + e;
  return s;
}

bool contains(const std::vector<std::string>& v, const std::string& e) {
  return std::find(v.begin(), v.end(), e) != v.end();
}

Mesh read_by_extension(const std::string& path, const std::string& ext, const LoadOptions& opt) {
  if (ext == ".dae") return read_collada(path);
  if (ext == ".gltf" || ext == ".glb") return read_gltf(path);
  if (!opt.use_fast_readers || ext == ".off") return read_with_openmesh(path, ext);
  if (ext == ".obj") return read_obj_fast(path);
  if (ext == ".ply") return read_ply_fast(path);
  // .stl: binary through the fast reader, ASCII through OpenMesh.
  const std::string bytes = read_file(path);
  if (is_binary_stl(bytes)) return parse_binary_stl(bytes, path);
  return read_with_openmesh(path, ext);
}

}  // namespace

std::vector<std::string> supported_extensions() { return {".obj", ".ply", ".stl", ".off", ".dae", ".gltf", ".glb"}; }

std::vector<std::string> writable_extensions() { return {".ply", ".obj", ".stl", ".off", ".dae"}; }

bool is_supported_mesh_path(const std::string& path) { return contains(supported_extensions(), lower_extension(path)); }

Mesh load_mesh(const std::string& path, const LoadOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const std::string ext = lower_extension(path);
  if (!contains(supported_extensions(), ext))
    throw InputError(path, ext.empty() ? "no file extension" : "unknown extension '" + ext + "'",
                     "bodyskel reads " + joined(supported_extensions()));
  Mesh mesh = read_by_extension(path, ext, opt);
  if (mesh.triangles.empty()) throw InputError(path, "no triangles (an empty mesh or a point cloud?)");
  const size_t read_triangles = mesh.triangles.size();
  weld_and_clean(mesh, opt);
  if (mesh.triangles.empty())
    throw InputError(path, "all " + std::to_string(read_triangles) +
                               " triangles are degenerate (zero area or repeated vertices)");
  mesh.meta.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mesh;
}

void save_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = lower_extension(path);
  if (!contains(writable_extensions(), ext))
    throw OutputError(path, "cannot write '" + ext + "' files; bodyskel writes " + joined(writable_extensions()));
  const uint32_t n = mesh.vertex_count();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& f = mesh.triangles[t];
    if (f[0] >= n || f[1] >= n || f[2] >= n)
      throw OutputError(path, "triangle " + std::to_string(t) + " references a vertex beyond the " +
                                  std::to_string(n) + " the mesh has");
  }
  // OpenMesh's writers take float points: they cannot hold a mesh far from its origin.
  if (ext != ".dae" && !mesh.meta.origin.isZero())
    throw OutputError(path, fmt::format("the mesh lies far from its file's origin (positions relative to ({:.12g}, "
                                        "{:.12g}, {:.12g})), which '{}' files written through OpenMesh's float "
                                        "points cannot hold; write .dae instead",
                                        mesh.meta.origin.x(), mesh.meta.origin.y(), mesh.meta.origin.z(), ext));
  write_atomically(path, [&](std::ostream& out) {
    if (ext == ".dae") write_collada(out, mesh);
    else write_with_openmesh(out, mesh, ext, path);
  });
}

}  // namespace bodyskel
