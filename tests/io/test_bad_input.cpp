// A corpus of broken files, generated here: each must give one InputError whose one-line
// message names the file and the problem; nothing may crash or hang. The fast readers
// and the OpenMesh reference path are both run on it.
#include "core/error.h"
#include "io/mesh_io.h"

#include "io_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <random>

namespace bodyskel {
namespace {

using test::ScratchDir;

struct BadFile {
  std::string name;     // file name, extension included
  std::string bytes;
  std::string problem;  // substring the message must contain
};

std::string ply_header(const std::string& format, uint64_t nv, uint64_t nf) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(nf) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string binary_ply(bool big_endian, float nan_at_y = 0.0f, int32_t last_index = 2) {
  std::string s = ply_header(big_endian ? "binary_big_endian" : "binary_little_endian", 3, 1);
  const float v[9] = {0, 0, 0, 1, nan_at_y, 0, 0, 1, 0};
  for (float f : v) big_endian ? test::put_be(s, f) : test::put(s, f);
  s.push_back(3);
  for (int32_t i : {0, 1, last_index}) big_endian ? test::put_be(s, i) : test::put(s, i);
  return s;
}

std::string binary_stl(uint32_t declared, uint32_t actual, float x0 = 0.0f) {
  std::string s(80, ' ');
  test::put(s, declared);
  for (uint32_t t = 0; t < actual; ++t) {
    const float f[12] = {0, 0, 1, x0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float v : f) test::put(s, v);
    test::put(s, uint16_t(0));
  }
  return s;
}

std::string collada(const std::string& float_array, const std::string& p, const std::string& extra_scene = "") {
  return "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_geometries><geometry id=\"g\"><mesh>"
         "<source id=\"s\"><float_array id=\"a\" count=\"9\">" + float_array + "</float_array>"
         "<technique_common><accessor source=\"#a\" count=\"3\" stride=\"3\"/></technique_common></source>"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#s\"/></vertices>" +
         (p.empty() ? std::string() : "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" + p + "</p></triangles>") +
         "</mesh></geometry></library_geometries><library_visual_scenes><visual_scene id=\"vs\">"
         "<node id=\"n\"><instance_geometry url=\"#g\"/></node>" + extra_scene +
         "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene></COLLADA>";
}

// A one-triangle glTF with the buffer embedded; `edit` breaks it.
std::string gltf(const std::function<void(tinygltf::Model&)>& edit, bool binary = false) {
  tinygltf::Model g;
  tinygltf::Buffer b;
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[4] = {0, 1, 2, 0};
  b.data.resize(sizeof v + sizeof idx);
  std::memcpy(b.data.data(), v, sizeof v);
  std::memcpy(b.data.data() + sizeof v, idx, sizeof idx);
  g.buffers.push_back(b);
  tinygltf::BufferView pv, iv;
  pv.buffer = iv.buffer = 0;
  pv.byteLength = sizeof v;
  iv.byteOffset = sizeof v;
  iv.byteLength = 6;
  g.bufferViews = {pv, iv};
  tinygltf::Accessor pa, ia;
  pa.bufferView = 0;
  pa.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  pa.type = TINYGLTF_TYPE_VEC3;
  pa.count = 3;
  ia.bufferView = 1;
  ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  ia.type = TINYGLTF_TYPE_SCALAR;
  ia.count = 3;
  g.accessors = {pa, ia};
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  g.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  g.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  g.scenes.push_back(scene);
  g.defaultScene = 0;
  g.asset.version = "2.0";
  edit(g);
  std::ostringstream out;
  tinygltf::TinyGLTF().WriteGltfSceneToStream(&g, out, false, binary);
  return out.str();
}

std::vector<BadFile> corpus() {
  const std::string ok_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::vector<BadFile> c = {
      {"empty.obj", "", "file is empty"},
      {"empty.ply", "", "file is empty"},
      {"empty.stl", "", "file is empty"},
      {"empty.off", "", "file is empty"},
      {"empty.dae", "", "file is empty"},
      {"empty.gltf", "", "file is empty"},
      {"empty.glb", "", "file is empty"},
      {"mesh.fbx", ok_obj, "unknown extension '.fbx'"},
      {"mesh", ok_obj, "no file extension"},
      // Truncated binary bodies, and headers whose counts the file cannot hold.
      {"cut_vertices_le.ply", binary_ply(false).substr(0, ply_header("binary_little_endian", 3, 1).size() + 20), "truncated"},
      {"cut_faces_le.ply", binary_ply(false).substr(0, binary_ply(false).size() - 3), "truncated"},
      {"cut_faces_be.ply", binary_ply(true).substr(0, binary_ply(true).size() - 1), "truncated"},
      {"header_only.ply", ply_header("binary_little_endian", 3, 1), "truncated"},
      {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header"},
      {"forged_count.ply", ply_header("binary_little_endian", 4000000000ull, 4000000000ull) + "xxxx", "truncated"},
      {"forged_ascii.ply", ply_header("ascii", 4000000000ull, 1) + "0 0 0\n", "truncated"},
      {"cut_ascii.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1", "truncated"},
      {"point_cloud.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", "no 'face' element"},
      {"cut.stl", binary_stl(2, 1).substr(0, 84 + 50 + 20), "truncated binary STL"},
      {"short.stl", std::string(40, 'x'), "truncated binary STL"},
      {"forged.stl", binary_stl(0xFFFFFFFFu, 1), "truncated binary STL"},
      {"forged.off", "OFF\n1000000000 1 0\n0 0 0\n", "truncated"},
      {"cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", "truncated"},
      // Malformed structured text.
      {"broken.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry>", "malformed XML"},
      {"not_collada.dae", "<?xml version=\"1.0\"?><svg></svg>", "not a Collada file"},
      {"bad_number.dae", collada("0 0 0 1 zero 0 0 1 0", "0 1 2"), "not a valid number"},
      {"short_array.dae", collada("0 0 0 1 0 0", "0 1 2"), "array has only 6 numbers"},
      {"dangling.dae", collada("0 0 0 1 0 0 0 1 0", "0 1 2", "<node><instance_geometry url=\"#nope\"/></node>"), "does not exist"},
      {"cycle.dae", collada("0 0 0 1 0 0 0 1 0", "0 1 2", "<node id=\"loop\"><instance_node url=\"#loop\"/></node>"), "deeper than"},
      {"broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [", "malformed glTF"},
      {"not_json.gltf", "this is not json", "malformed glTF"},
      {"cut.glb", gltf([](tinygltf::Model&) {}, true).substr(0, 40), "malformed GLB"},
      {"past_buffer.gltf", gltf([](tinygltf::Model& g) { g.accessors[0].count = 300; }), "runs past the end"},
      {"node_cycle.gltf", gltf([](tinygltf::Model& g) { g.nodes[0].children = {0}; }), "reached twice"},
      // Indices out of range.
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "references vertex 4"},
      {"relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "before the first vertex"},
      {"zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0"},
      {"index_le.ply", binary_ply(false, 0.0f, 3), "references vertex 3"},
      {"index_be.ply", binary_ply(true, 0.0f, -1), "references vertex -1"},
      {"index_ascii.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "references vertex 7"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "references vertex 5"},
      {"index.dae", collada("0 0 0 1 0 0 0 1 0", "0 1 3"), "out of range"},
      {"index.gltf", gltf([](tinygltf::Model& g) { g.buffers[0].data[36 + 4] = 9; }), "out of range"},
      // Non-finite coordinates.
      {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n", "non-finite"},
      {"nan_le.ply", binary_ply(false, std::numeric_limits<float>::quiet_NaN()), "non-finite"},
      {"nan_ascii.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"inf.stl", binary_stl(1, 1, std::numeric_limits<float>::infinity()), "non-finite"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"colour.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n", "face colours are not supported"},
      {"coff.off", "COFF\n3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n", "only plain OFF"},
      {"nan.dae", collada("0 0 0 1 NaN 0 0 1 0", "0 1 2"), "non-finite"},
      {"inf.gltf", gltf([](tinygltf::Model& g) {
         const float inf = std::numeric_limits<float>::infinity();
         std::memcpy(g.buffers[0].data.data() + 4, &inf, 4);
       }), "non-finite"},
      // No triangles at all.
      {"points.obj", "v 0 0 0\nv 1 0 0\n# no faces\n", "no triangles"},
      {"no_faces.ply", ply_header("ascii", 2, 0) + "0 0 0\n1 0 0\n", "no triangles"},
      {"no_faces.off", "OFF\n2 0 0\n0 0 0\n1 0 0\n", "no triangles"},
      {"no_faces.stl", binary_stl(0, 0), "no triangles"},
      {"no_primitives.dae", collada("0 0 0 1 0 0 0 1 0", ""), "no triangles"},
      {"lines.gltf", gltf([](tinygltf::Model& g) { g.meshes[0].primitives[0].mode = TINYGLTF_MODE_LINE; }), "no triangles"},
      {"garbage.obj", std::string("\x7f" "ELF\x01\x02\x00\x00 binary junk\n", 22), "no triangles"},
      // Only zero-area triangles.
      {"collinear.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 4 4 1\n", "degenerate"},
      {"coincident.stl", binary_stl(1, 1, 0.0f).replace(84 + 24, 12, std::string(12, '\0')).replace(84 + 36, 12, std::string(12, '\0')), "degenerate"},
  };
  return c;
}

bool single_line(const std::string& s) { return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos; }

void expect_input_error(const std::string& path, const LoadOptions& opt, const std::string& problem, bool check_problem) {
  try {
    load_mesh(path, opt);
    ADD_FAILURE() << path << ": loaded without error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.path(), path);
    EXPECT_THAT(what, testing::StartsWith(path + ": "));
    EXPECT_TRUE(single_line(what)) << what;
    if (check_problem) {
      EXPECT_THAT(what, testing::HasSubstr(problem)) << path;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": threw something other than InputError: " << e.what();
  }
}

TEST(BadInput, EveryCaseIsAOneLineInputErrorNamingTheFile) {
  ScratchDir dir;
  expect_input_error(dir.path("missing.obj"), {}, "no such file", true);
  for (const BadFile& f : corpus()) {
    SCOPED_TRACE(f.name);
    const std::string path = dir.write(f.name, f.bytes);
    expect_input_error(path, {}, f.problem, true);
    const std::string ext = std::filesystem::path(f.name).extension().string();
    const bool openmesh_format = ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off";
    if (openmesh_format) {
      LoadOptions reference;
      reference.use_fast_readers = false;
      expect_input_error(path, reference, f.problem, false);  // OpenMesh's own wording differs
    }
  }
}

TEST(BadInput, RandomBytesAndTruncationsNeverCrash) {
  // Every prefix length class and random flips of valid files, in every format.
  ScratchDir dir;
  const Mesh py = test::pyramid();
  std::mt19937 rng(7);
  for (const std::string ext : {".ply", ".obj", ".stl", ".off", ".dae"}) {
    save_mesh(dir.path("valid" + ext), py);
    const std::string bytes = test::read_bytes(dir.path("valid" + ext));
    for (int trial = 0; trial < 60; ++trial) {
      std::string b = bytes;
      if (trial % 2) b.resize(rng() % b.size());
      else
        for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<char>(rng());
      const std::string path = dir.write("fuzz" + std::to_string(trial) + ext, b);
      for (bool fast : {true, false}) {
        LoadOptions o;
        o.use_fast_readers = fast;
        try {
          load_mesh(path, o);
        } catch (const InputError& e) {
          EXPECT_TRUE(single_line(e.what())) << e.what();
        }
      }
    }
  }
}

}  // namespace
}  // namespace bodyskel
