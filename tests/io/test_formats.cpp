// Each reader on small files built in the test, with the answer known: OBJ features,
// PLY in all encodings and layouts, STL both kinds, OFF, Collada scene graphs, glTF
// node hierarchies. Fast readers are compared with the OpenMesh reference.
#include "core/error.h"
#include "io/mesh_io.h"
#include "io/openmesh_io.h"

#include "io_test_util.h"

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <sstream>

namespace bodyskel {
namespace {

using test::ScratchDir;

LoadOptions openmesh_path() {
  LoadOptions o;
  o.use_fast_readers = false;
  return o;
}

void expect_same(const Mesh& a, const Mesh& b, float tol = 0.0f) {
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  ASSERT_EQ(a.triangle_count(), b.triangle_count());
  for (uint32_t v = 0; v < a.vertex_count(); ++v)
    EXPECT_LE((a.positions[v] - b.positions[v]).norm(), tol) << "vertex " << v;
  for (uint32_t t = 0; t < a.triangle_count(); ++t) EXPECT_EQ(a.triangles[t], b.triangles[t]) << "triangle " << t;
}

// ---- OBJ ---------------------------------------------------------------------

TEST(ObjReader, CommentsGroupsTexcoordsNegativeIndicesQuadsAndNgons) {
  ScratchDir dir;
  const std::string path = dir.write("features.OBJ",
                                     "# exported by hand\n"
                                     "mtllib missing.mtl\n"
                                     "o body\n"
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                     "g part\nusemtl skin\ns 1\n"
                                     "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                                     "v 0.5 0.5 1 1.0\n"  // w component ignored
                                     "f -5//1 -4//1 -1//1\n"
                                     "f 2/2 3/3 5/1\n"
                                     "v 3 0 0\nv 4 1 0\nv 3.5 2 0\nv 2.5 2 0\nv 2 1 0\n"
                                     "f 6 7 8 9 10\n"
                                     "l 1 2\n");
  const Mesh m = load_mesh(path);
  EXPECT_EQ(m.meta.format, "obj");
  ASSERT_EQ(m.vertex_count(), 10u);
  EXPECT_EQ(m.positions[4], Vec3(0.5f, 0.5f, 1.0f));
  const std::vector<Tri> want = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {5, 6, 7}, {5, 7, 8}, {5, 8, 9}};
  EXPECT_EQ(m.triangles, want);
  expect_same(m, load_mesh(path, openmesh_path()));
}

TEST(ObjReader, ChunkedParseMatchesOpenMeshOnALargeFile) {
  // Several 1 MiB chunks, with relative indices that reach back across chunk borders.
  ScratchDir dir;
  const Mesh sphere = test::uv_sphere(300, 300);
  std::ostringstream s;
  s.precision(9);
  for (const Vec3& p : sphere.positions) s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << "\nvt 0 0\n";
  const int64_t n = sphere.vertex_count();
  for (size_t t = 0; t < sphere.triangles.size(); ++t) {
    const Tri& f = sphere.triangles[t];
    if (t % 2) s << "f " << f[0] - n << ' ' << f[1] - n << ' ' << f[2] - n << '\n';
    else s << "f " << f[0] + 1 << "/1 " << f[1] + 1 << "/1 " << f[2] + 1 << "/1\n";
  }
  const std::string path = dir.write("sphere.obj", s.str());
  ASSERT_GT(s.str().size(), size_t(3) << 20);
  const Mesh fast = load_mesh(path);
  expect_same(fast, load_mesh(path, openmesh_path()));
  EXPECT_EQ(fast.triangle_count(), sphere.triangle_count());
}

// ---- PLY ---------------------------------------------------------------------

enum class Enc { Ascii, Le, Be };

struct PlyCase {
  const char* name;
  Enc enc;
  bool double_coords;
  bool vertex_extras;     // normals + colours between and after x y z
  bool face_flag_first;   // a face property before vertex_indices
  bool extra_element;     // an "edge" element after the faces
  const char* count_type; // list length type
  const char* index_type; // list item type
};

template <typename T>
void put_value(std::string& s, Enc e, T v) {
  if (e == Enc::Be) test::put_be(s, v);
  else test::put(s, v);
}

std::string make_ply(const PlyCase& c, const Mesh& m, const std::vector<std::vector<uint32_t>>& faces) {
  std::ostringstream h;
  h << "ply\nformat " << (c.enc == Enc::Ascii ? "ascii" : c.enc == Enc::Le ? "binary_little_endian" : "binary_big_endian")
    << " 1.0\ncomment made by test_formats\nobj_info none\n";
  h << "element vertex " << m.vertex_count() << '\n';
  const char* ct = c.double_coords ? "double" : "float";
  h << "property " << ct << " x\n";
  if (c.vertex_extras) h << "property float nx\n";
  h << "property " << ct << " y\nproperty " << ct << " z\n";
  if (c.vertex_extras) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  h << "element face " << faces.size() << '\n';
  if (c.face_flag_first) h << "property uchar flags\n";
  h << "property list " << c.count_type << ' ' << c.index_type << " vertex_indices\n";
  if (c.extra_element) h << "element edge 1\nproperty int vertex1\nproperty int vertex2\n";
  h << "end_header\n";
  std::string s = h.str();
  const std::string ctype = c.count_type, itype = c.index_type;
  auto number = [&](double v, const std::string& type) {
    if (c.enc == Enc::Ascii) {
      std::ostringstream o;
      o.precision(17);
      o << v << ' ';
      s += o.str();
    } else if (type == "double") put_value(s, c.enc, v);
    else if (type == "float") put_value(s, c.enc, float(v));
    else if (type == "uchar") put_value(s, c.enc, uint8_t(v));
    else if (type == "ushort") put_value(s, c.enc, uint16_t(v));
    else if (type == "int") put_value(s, c.enc, int32_t(v));
    else if (type == "uint") put_value(s, c.enc, uint32_t(v));
  };
  for (const Vec3& p : m.positions) {
    number(p.x(), ct);
    if (c.vertex_extras) number(0.25, "float");
    number(p.y(), ct);
    number(p.z(), ct);
    if (c.vertex_extras) {
      number(10, "uchar");
      number(20, "uchar");
      number(30, "uchar");
    }
    if (c.enc == Enc::Ascii) s += '\n';
  }
  for (const auto& f : faces) {
    if (c.face_flag_first) number(7, "uchar");
    number(double(f.size()), ctype);
    for (uint32_t v : f) number(v, itype);
    if (c.enc == Enc::Ascii) s += '\n';
  }
  if (c.extra_element) {
    number(0, "int");
    number(1, "int");
  }
  return s;
}

class PlyReader : public testing::TestWithParam<PlyCase> {};

TEST_P(PlyReader, ReadsPyramidWithQuadBase) {
  const PlyCase& c = GetParam();
  Mesh py = test::pyramid();
  const std::vector<std::vector<uint32_t>> faces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  ScratchDir dir;
  const std::string path = dir.write(std::string(c.name) + ".ply", make_ply(c, py, faces));
  const Mesh m = load_mesh(path);
  EXPECT_EQ(m.meta.format, "ply");
  ASSERT_EQ(m.vertex_count(), 5u);
  for (uint32_t v = 0; v < 5; ++v) EXPECT_EQ(m.positions[v], py.positions[v]);
  const std::vector<Tri> want = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(m.triangles, want);
  if (c.face_flag_first) {
    // OpenMesh misreads this layout; the reference path says so instead of guessing.
    EXPECT_THAT([&] { load_mesh(path, openmesh_path()); },
                testing::ThrowsMessage<InputError>(testing::HasSubstr("first property is not vertex_indices")));
  } else {
    expect_same(m, load_mesh(path, openmesh_path()));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, PlyReader,
    testing::Values(PlyCase{"ascii", Enc::Ascii, false, false, false, false, "uchar", "int"},
                    PlyCase{"le", Enc::Le, false, false, false, false, "uchar", "int"},
                    PlyCase{"be", Enc::Be, false, false, false, false, "uchar", "int"},
                    PlyCase{"le_double_extras", Enc::Le, true, true, false, true, "uchar", "uint"},
                    PlyCase{"be_double_extras", Enc::Be, true, true, false, true, "int", "int"},
                    PlyCase{"ascii_extras", Enc::Ascii, true, true, false, true, "uchar", "int"},
                    PlyCase{"le_flag_first", Enc::Le, false, false, true, false, "uchar", "int"},
                    PlyCase{"be_flag_first_ushort", Enc::Be, false, true, true, true, "uchar", "ushort"},
                    PlyCase{"ascii_flag_first", Enc::Ascii, false, false, true, false, "uchar", "int"}),
    [](const testing::TestParamInfo<PlyCase>& i) { return std::string(i.param.name); });

// ---- STL and OFF -------------------------------------------------------------

// Vertices in order of first use by the triangles: what welding an STL must give.
Mesh first_use_order(const Mesh& m) {
  Mesh out;
  std::vector<uint32_t> id(m.vertex_count(), UINT32_MAX);
  for (Tri t : m.triangles) {
    for (uint32_t& v : t) {
      if (id[v] == UINT32_MAX) {
        id[v] = out.vertex_count();
        out.positions.push_back(m.positions[v]);
      }
      v = id[v];
    }
    out.triangles.push_back(t);
  }
  return out;
}

std::string binary_stl(const Mesh& m, const std::string& header80) {
  std::string s = header80;
  s.resize(80, ' ');
  test::put(s, uint32_t(m.triangle_count()));
  for (const Tri& t : m.triangles) {
    for (int k = 0; k < 3; ++k) test::put(s, 0.0f);
    for (uint32_t v : t)
      for (int k = 0; k < 3; ++k) test::put(s, m.positions[v][k]);
    test::put(s, uint16_t(0));
  }
  return s;
}

TEST(StlReader, BinaryAndAsciiWeldToFirstUseOrder) {
  ScratchDir dir;
  const Mesh py = test::pyramid();
  const Mesh want = first_use_order(py);
  // A binary header that starts with "solid" must still be read as binary.
  const std::string bin = dir.write("pyramid_bin.stl", binary_stl(py, "solid but binary"));
  std::ostringstream a;
  a << "solid pyramid\n";
  for (const Tri& t : py.triangles) {
    a << "  facet normal 0 0 1\n    outer loop\n";
    for (uint32_t v : t) a << "      vertex " << py.positions[v].x() << ' ' << py.positions[v].y() << ' ' << py.positions[v].z() << '\n';
    a << "    endloop\n  endfacet\n";
  }
  a << "endsolid pyramid\n";
  const std::string ascii = dir.write("pyramid_ascii.STL", a.str());
  for (const std::string& p : {bin, ascii}) {
    const Mesh fast = load_mesh(p);
    EXPECT_EQ(fast.meta.format, "stl");
    expect_same(fast, want);
    expect_same(load_mesh(p, openmesh_path()), want);
  }
  EXPECT_EQ(load_mesh(bin).meta.input_vertices, 18u);  // three per triangle before welding
  EXPECT_EQ(load_mesh(bin).meta.welded_vertices, 13u);
}

TEST(OffReader, CommentsAndPolygons) {
  ScratchDir dir;
  const std::string path = dir.write("pyramid.off",
                                     "OFF\n# a comment line\n5 5 0\n"
                                     "0 0 0\n1 0 0 # trailing comment\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                                     "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  const Mesh m = load_mesh(path);
  EXPECT_EQ(m.meta.format, "off");
  const Mesh py = test::pyramid();
  ASSERT_EQ(m.vertex_count(), 5u);
  for (uint32_t v = 0; v < 5; ++v) EXPECT_EQ(m.positions[v], py.positions[v]);
  const std::vector<Tri> want = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(m.triangles, want);
}

// ---- Collada -----------------------------------------------------------------

std::string float_list(const Mesh& m) {
  std::ostringstream s;
  s.precision(9);
  for (const Vec3& p : m.positions) s << p.x() << ' ' << p.y() << ' ' << p.z() << ' ';
  return s.str();
}

std::string collada_geometry(const std::string& id, const Mesh& m, const std::string& primitives) {
  return "<geometry id=\"" + id + "\"><mesh>"
         "<source id=\"" + id + "-pos\"><float_array id=\"" + id + "-arr\" count=\"" + std::to_string(3 * m.vertex_count()) +
         "\">" + float_list(m) + "</float_array><technique_common><accessor source=\"#" + id + "-arr\" count=\"" +
         std::to_string(m.vertex_count()) + "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
         "<source id=\"" + id + "-nrm\"><float_array id=\"" + id + "-narr\" count=\"3\">0 0 1</float_array></source>"
         "<vertices id=\"" + id + "-vtx\"><input semantic=\"POSITION\" source=\"#" + id + "-pos\"/></vertices>" +
         primitives + "</mesh></geometry>";
}

TEST(ColladaReader, PrimitivesOffsetsNodeTransformsInstancesAndSkins) {
  const Mesh py = test::pyramid();
  // Same pyramid three ways; the VERTEX input sits at a different offset in each.
  const std::string tri =
      "<triangles count=\"6\"><input semantic=\"VERTEX\" source=\"#tri-vtx\" offset=\"0\"/>"
      "<input semantic=\"NORMAL\" source=\"#tri-nrm\" offset=\"1\"/>"
      "<p>0 0 2 0 1 0  0 0 3 0 2 0  0 0 1 0 4 0  1 0 2 0 4 0  2 0 3 0 4 0  3 0 0 0 4 0</p></triangles>";
  const std::string poly =
      "<polylist count=\"5\"><input semantic=\"TEXCOORD\" source=\"#poly-nrm\" offset=\"0\"/>"
      "<input semantic=\"VERTEX\" source=\"#poly-vtx\" offset=\"1\"/><vcount>4 3 3 3 3</vcount>"
      "<p>9 0 9 3 9 2 9 1  9 0 9 1 9 4  9 1 9 2 9 4  9 2 9 3 9 4  9 3 9 0 9 4</p></polylist>";
  const std::string polys =
      "<polygons count=\"5\"><input semantic=\"VERTEX\" source=\"#polys-vtx\" offset=\"0\"/>"
      "<ph><p>0 3 2 1</p><h>0 1 2</h></ph><p>0 1 4</p><p>1 2 4</p><p>2 3 4</p><p>3 0 4</p></polygons>";
  const std::string doc =
      "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
      "<asset><unit name=\"centimeter\" meter=\"0.01\"/><up_axis>Y_UP</up_axis></asset>"
      "<library_geometries>" + collada_geometry("tri", py, tri) + collada_geometry("poly", py, poly) +
      collada_geometry("polys", py, polys) + "</library_geometries>"
      "<library_controllers><controller id=\"skin\"><skin source=\"#polys\">"
      "<bind_shape_matrix>1 0 0 0  0 1 0 0  0 0 1 3  0 0 0 1</bind_shape_matrix></skin></controller>"
      "<controller id=\"morph\"><morph source=\"#skin\" method=\"NORMALIZED\"/></controller></library_controllers>"
      "<library_nodes><node id=\"lib\"><scale>1 1 2</scale><instance_controller url=\"#morph\"/></node></library_nodes>"
      "<library_visual_scenes><visual_scene id=\"vs\">"
      "<node id=\"A\"><translate>10 0 0</translate><rotate>0 0 1 90</rotate><scale>2 2 2</scale>"
      "<instance_geometry url=\"#tri\"/>"
      "<node id=\"B\"><matrix>1 0 0 0  0 1 0 5  0 0 1 0  0 0 0 1</matrix><instance_geometry url=\"#poly\"/></node></node>"
      "<node id=\"C\"><translate>0 0 -1</translate><instance_node url=\"#lib\"/></node>"
      "<node id=\"Cam\"><lookat>0 0 5 0 0 0 0 1 0</lookat></node>"
      "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/></scene></COLLADA>";
  ScratchDir dir;
  LoadOptions raw;
  raw.weld = false;
  const Mesh m = load_mesh(dir.write("scene.DAE", doc), raw);
  EXPECT_EQ(m.meta.format, "dae");
  ASSERT_TRUE(m.meta.declared_up);
  EXPECT_EQ(*m.meta.declared_up, (SignedAxis{Axis::Y, 1}));
  EXPECT_DOUBLE_EQ(m.meta.unit_meters.value_or(0), 0.01);
  EXPECT_EQ(m.meta.unit_name, "centimeter");
  ASSERT_EQ(m.vertex_count(), 15u);
  ASSERT_EQ(m.triangle_count(), 18u);

  const Eigen::Affine3d a = Eigen::Translation3d(10, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                            Eigen::Scaling(2.0, 2.0, 2.0);
  const Eigen::Affine3d b = a * Eigen::Translation3d(0, 5, 0);
  const Eigen::Affine3d c = Eigen::Translation3d(0, 0, -1) * Eigen::Scaling(1.0, 1.0, 2.0) * Eigen::Translation3d(0, 0, 3);
  const Eigen::Affine3d* xf[3] = {&a, &b, &c};
  const std::vector<Tri> want = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  const std::vector<Tri> want_quad = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  for (uint32_t inst = 0; inst < 3; ++inst) {
    for (uint32_t v = 0; v < 5; ++v) {
      const Eigen::Vector3d expect = *xf[inst] * py.positions[v].cast<double>();
      EXPECT_LE((m.positions[5 * inst + v].cast<double>() - expect).norm(), 1e-5) << inst << " " << v;
    }
    for (uint32_t t = 0; t < 6; ++t) {
      Tri w = (inst == 0 ? want : want_quad)[t];
      for (uint32_t& k : w) k += 5 * inst;
      EXPECT_EQ(m.triangles[6 * inst + t], w) << inst << " " << t;
    }
  }
}

TEST(ColladaReader, NoVisualSceneReadsEveryGeometry) {
  const Mesh py = test::pyramid();
  const std::string tri =
      "<triangles count=\"6\"><input semantic=\"VERTEX\" source=\"#g-vtx\" offset=\"0\"/>"
      "<p>0 2 1 0 3 2 0 1 4 1 2 4 2 3 4 3 0 4</p></triangles>";
  ScratchDir dir;
  const Mesh m = load_mesh(dir.write("bare.dae", "<COLLADA><library_geometries>" + collada_geometry("g", py, tri) +
                                                     "</library_geometries></COLLADA>"));
  expect_same(m, py, 1e-7f);
  EXPECT_FALSE(m.meta.declared_up);
  EXPECT_FALSE(m.meta.unit_meters);
}

// ---- glTF --------------------------------------------------------------------

// A model with the pyramid in one buffer (positions, u8/u16/u32 indices) and a node tree.
tinygltf::Model gltf_model() {
  const Mesh py = test::pyramid();
  tinygltf::Model g;
  tinygltf::Buffer buf;
  auto append = [&](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    buf.data.insert(buf.data.end(), b, b + n);
    while (buf.data.size() % 4) buf.data.push_back(0);
  };
  auto view = [&](size_t offset, size_t length) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = length;
    g.bufferViews.push_back(v);
    return int(g.bufferViews.size() - 1);
  };
  auto accessor = [&](int view_index, int component, int type, size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view_index;
    a.componentType = component;
    a.type = type;
    a.count = count;
    g.accessors.push_back(a);
    return int(g.accessors.size() - 1);
  };
  append(py.positions.data(), 5 * sizeof(Vec3));
  const int pos = accessor(view(0, 60), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 5);
  g.accessors[pos].minValues = {0, 0, 0};
  g.accessors[pos].maxValues = {1, 1, 1};
  std::vector<uint8_t> i8;
  std::vector<uint16_t> i16;
  std::vector<uint32_t> i32;
  for (const Tri& t : py.triangles)
    for (uint32_t v : t) {
      i8.push_back(uint8_t(v));
      i16.push_back(uint16_t(v));
      i32.push_back(v);
    }
  size_t off = buf.data.size();
  append(i8.data(), i8.size());
  const int a8 = accessor(view(off, i8.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR, 18);
  off = buf.data.size();
  append(i16.data(), 2 * i16.size());
  const int a16 = accessor(view(off, 2 * i16.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 18);
  off = buf.data.size();
  append(i32.data(), 4 * i32.size());
  const int a32 = accessor(view(off, 4 * i32.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 18);
  g.buffers.push_back(buf);

  auto mesh_with = [&](int indices, int mode) {
    tinygltf::Primitive p;
    p.attributes["POSITION"] = pos;
    p.indices = indices;
    p.mode = mode;
    tinygltf::Mesh m;
    m.primitives.push_back(p);
    g.meshes.push_back(m);
    return int(g.meshes.size() - 1);
  };
  const int m16 = mesh_with(a16, TINYGLTF_MODE_TRIANGLES);
  const int m8 = mesh_with(a8, TINYGLTF_MODE_TRIANGLES);
  const int m32 = mesh_with(a32, TINYGLTF_MODE_TRIANGLES);
  const int strip = mesh_with(-1, TINYGLTF_MODE_TRIANGLE_STRIP);  // 5 points, 3 triangles
  tinygltf::Primitive lines;
  lines.attributes["POSITION"] = pos;
  lines.mode = TINYGLTF_MODE_LINE;
  g.meshes[strip].primitives.push_back(lines);  // skipped

  tinygltf::Node root, child, skinned, joint, unused;
  root.translation = {10, 0, 0};
  root.rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};  // 90 degrees about z
  root.scale = {2, 2, 2};
  root.mesh = m16;
  root.children = {1};
  child.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1};  // column-major: translate y 5
  child.mesh = m8;
  skinned.translation = {100, 100, 100};  // ignored: a skinned mesh is placed by its joints
  skinned.mesh = m32;
  skinned.skin = 0;
  joint.mesh = strip;
  unused.mesh = m16;  // in no scene
  g.nodes = {root, child, skinned, joint, unused};
  tinygltf::Skin skin;
  skin.joints = {3};
  g.skins.push_back(skin);
  tinygltf::Scene other, scene;
  other.nodes = {4};
  scene.nodes = {0, 2, 3};
  g.scenes = {other, scene};
  g.defaultScene = 1;
  g.asset.version = "2.0";
  return g;
}

void check_gltf_mesh(const Mesh& m) {
  const Mesh py = test::pyramid();
  ASSERT_EQ(m.vertex_count(), 20u);
  ASSERT_EQ(m.triangle_count(), 21u);
  EXPECT_EQ(*m.meta.declared_up, (SignedAxis{Axis::Y, 1}));
  EXPECT_DOUBLE_EQ(m.meta.unit_meters.value_or(0), 1.0);
  const Eigen::Affine3d a = Eigen::Translation3d(10, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                            Eigen::Scaling(2.0, 2.0, 2.0);
  const Eigen::Affine3d b = a * Eigen::Translation3d(0, 5, 0);
  const Eigen::Affine3d id = Eigen::Affine3d::Identity();
  const Eigen::Affine3d* xf[4] = {&a, &b, &id, &id};
  for (uint32_t inst = 0; inst < 4; ++inst)
    for (uint32_t v = 0; v < 5; ++v)
      EXPECT_LE((m.positions[5 * inst + v].cast<double>() - *xf[inst] * py.positions[v].cast<double>()).norm(), 1e-5)
          << inst << " " << v;
  for (uint32_t inst = 0; inst < 3; ++inst)
    for (uint32_t t = 0; t < 6; ++t) {
      Tri w = py.triangles[t];
      for (uint32_t& k : w) k += 5 * inst;
      EXPECT_EQ(m.triangles[6 * inst + t], w);
    }
  const std::vector<Tri> strip = {{15, 16, 17}, {17, 16, 18}, {17, 18, 19}};
  EXPECT_EQ(std::vector<Tri>(m.triangles.begin() + 18, m.triangles.end()), strip);
}

TEST(GltfReader, DefaultSceneNodeTransformsSkinsAndIndexTypes) {
  ScratchDir dir;
  tinygltf::Model g = gltf_model();
  tinygltf::TinyGLTF writer;
  const std::string gltf = dir.path("embedded.gltf"), glb = dir.path("binary.GLB"), ext = dir.path("external.gltf");
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&g, gltf, true, true, true, false));
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&g, glb, true, true, false, true));
  g.buffers[0].uri = "external.bin";
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&g, ext, true, false, true, false));
  LoadOptions raw;
  raw.weld = false;
  raw.drop_degenerate = false;
  const Mesh a = load_mesh(gltf, raw);
  EXPECT_EQ(a.meta.format, "gltf");
  check_gltf_mesh(a);
  const Mesh b = load_mesh(glb, raw);
  EXPECT_EQ(b.meta.format, "glb");
  check_gltf_mesh(b);
  check_gltf_mesh(load_mesh(ext, raw));
  // Without its .bin the external file is an error, not an empty mesh.
  std::filesystem::remove(dir.path("external.bin"));
  EXPECT_THROW(load_mesh(ext), InputError);
}

}  // namespace
}  // namespace bodyskel
