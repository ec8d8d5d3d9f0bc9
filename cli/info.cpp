#include "cli/info.h"

#include "io/mesh_io.h"
#include "io/mesh_stats.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>

namespace bodyskel::cli {

namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
};

void print_human(const MeshStats& s, const MeshMetadata& m) {
  const Vec3 size = s.box.extent();
  const Vec3d lo = m.file_point(s.box.lo), hi = m.file_point(s.box.hi);
  const int digits = m.origin.isZero() ? 6 : 12;  // far from the origin, enough to tell the corners apart
  fmt::print("file                {} ({})\n", m.source_path, m.format);
  fmt::print("vertices            {} ({} read, {} welded)\n", s.vertices, m.input_vertices, m.welded_vertices);
  fmt::print("triangles           {} ({} read, {} dropped)\n", s.triangles, m.input_triangles, m.dropped_triangles);
  fmt::print("bounding box        min ({:.{}g}, {:.{}g}, {:.{}g})  max ({:.{}g}, {:.{}g}, {:.{}g})\n", lo.x(), digits,
             lo.y(), digits, lo.z(), digits, hi.x(), digits, hi.y(), digits, hi.z(), digits);
  fmt::print("                    size ({:.6g}, {:.6g}, {:.6g})  diagonal {:.6g}\n", size.x(), size.y(), size.z(),
             s.box.diagonal());
  if (!m.origin.isZero())
    fmt::print("kept relative to    ({:.12g}, {:.12g}, {:.12g}): too far from the file's origin for float\n",
               m.origin.x(), m.origin.y(), m.origin.z());
  fmt::print("components          {}\n", s.components);
  fmt::print("boundary edges      {}\n", s.boundary_edges);
  fmt::print("non-manifold edges  {}\n", s.non_manifold_edges);
  fmt::print("degenerate faces    {} (dropped on load: {})\n", s.degenerate_faces + m.dropped_triangles,
             m.dropped_triangles);
  fmt::print("duplicate faces     {}\n", s.duplicate_faces);
  fmt::print("up axis             {}\n", m.declared_up ? m.declared_up->name() + " (declared by the file)" : "not declared");
  if (m.unit_meters)
    fmt::print("units               {} ({:g} m per unit)\n", m.unit_name.empty() ? "unnamed" : m.unit_name, *m.unit_meters);
  else
    fmt::print("units               not declared\n");
  fmt::print("load time           {:.1f} ms\n", 1e3 * m.load_seconds);
}

void run_info(const InfoArgs& a) {
  const Mesh mesh = load_mesh(a.input);  // InputError propagates: main prints it, exit 1
  const MeshStats stats = mesh_stats(mesh);
  if (a.json) fmt::print("{}\n", to_json(stats, mesh.meta).dump(2));
  else print_human(stats, mesh.meta);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a mesh: counts, bounding box, topology, declared up axis and units");
  cmd->add_option("mesh", args->input, "Input mesh: .obj .ply .stl .off .dae .gltf .glb")->required();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->callback([args] { run_info(*args); });
}

}  // namespace bodyskel::cli
