#include "export/collada_rig_writer.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/number_text.h"

#include <pugixml.hpp>
#include <tbb/parallel_invoke.h>

#include <array>
#include <ctime>
#include <ostream>

namespace bodyskel {

namespace {

constexpr const char* kMeshId = "body-mesh";
constexpr const char* kSkinId = "body-skin";

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// A row-major 4x4 translation matrix, Collada's text order.
void append_translation(std::string& out, const Vec3& t) {
  const std::array<float, 16> m = {1, 0, 0, t.x(), 0, 1, 0, t.y(), 0, 0, 1, t.z(), 0, 0, 0, 1};
  for (size_t i = 0; i < m.size(); ++i) {
    if (i) out += ' ';
    append_number(out, m[i]);
  }
}

// <source id=...><float_array|Name_array .../><technique_common><accessor .../>.
void add_source(pugi::xml_node parent, const std::string& id, const char* array_tag, size_t values,
                const std::string& text, size_t count, size_t stride,
                std::initializer_list<std::pair<const char*, const char*>> params) {
  pugi::xml_node source = parent.append_child("source");
  source.append_attribute("id") = id.c_str();
  pugi::xml_node array = source.append_child(array_tag);
  array.append_attribute("id") = (id + "-array").c_str();
  array.append_attribute("count") = static_cast<unsigned long long>(values);
  array.text().set(text.c_str());
  pugi::xml_node accessor = source.append_child("technique_common").append_child("accessor");
  accessor.append_attribute("source") = ("#" + id + "-array").c_str();
  accessor.append_attribute("count") = static_cast<unsigned long long>(count);
  accessor.append_attribute("stride") = static_cast<unsigned long long>(stride);
  for (const auto& [name, type] : params) {
    pugi::xml_node p = accessor.append_child("param");
    p.append_attribute("name") = name;
    p.append_attribute("type") = type;
  }
}

void add_asset(pugi::xml_node root, const RigInput& rig) {
  pugi::xml_node asset = root.append_child("asset");
  asset.append_child("contributor").append_child("authoring_tool").text().set("bodyskel");
  const std::string now = utc_now();
  asset.append_child("created").text().set(now.c_str());
  asset.append_child("modified").text().set(now.c_str());
  if (rig.unit_meters) {
    pugi::xml_node unit = asset.append_child("unit");
    unit.append_attribute("name") = rig.unit_name.empty() ? "unit" : rig.unit_name.c_str();
    unit.append_attribute("meter") = *rig.unit_meters;
  }
  const SignedAxis up = rig.declared_up.value_or(rig.up);
  asset.append_child("up_axis").text().set(up.axis == Axis::X ? "X_UP" : up.axis == Axis::Y ? "Y_UP" : "Z_UP");
}

// The text of the large arrays, each built on a task of its own: a dense scan's file holds
// millions of numbers (0.2 s on one thread at 1M triangles, most of the file's time).
struct ArrayTexts {
  std::string positions;        // <float_array> of the vertex positions
  std::string triangles;        // <p>
  std::string weights;          // <float_array> of the skin weights, the non-zero ones in vertex order
  std::string vcount, v;        // <vertex_weights>: per vertex its count; pairs (joint, weight index)
  size_t weight_count = 0;
};

// "a0 a1 a2 b0 b1 b2 ...": the three values of every row, by `append`.
template <typename Rows, typename Append>
std::string triples(const Rows& rows, size_t chars_per_row, Append append) {
  std::string out;
  out.reserve(rows.size() * chars_per_row);
  for (size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < 3; ++k) {
      if (r || k) out += ' ';
      append(out, rows[r][k]);
    }
  return out;
}

ArrayTexts array_texts(const Mesh& mesh, const SkinWeights& skin) {
  ArrayTexts t;
  const auto used = [&](size_t i, int k) { return skin.weight[i][k] > 0.0f; };
  tbb::parallel_invoke(
      [&] { t.positions = triples(mesh.positions, 30, [](std::string& out, float x) { append_number(out, x); }); },
      [&] { t.triangles = triples(mesh.triangles, 24, [](std::string& out, uint32_t i) { append_index(out, i); }); },
      [&] {
        for (size_t i = 0; i < skin.joint.size(); ++i)
          for (int k = 0; k < 4; ++k)
            if (used(i, k)) {
              if (!t.weights.empty()) t.weights += ' ';
              append_number(t.weights, skin.weight[i][k]);
            }
      },
      [&] {
        size_t n = 0;
        for (size_t i = 0; i < skin.joint.size(); ++i) {
          int count = 0;
          for (int k = 0; k < 4; ++k)
            if (used(i, k)) {
              ++count;
              if (n) t.v += ' ';
              append_index(t.v, skin.joint[i][k]);
              t.v += ' ';
              append_index(t.v, n++);
            }
          if (i) t.vcount += ' ';
          append_index(t.vcount, static_cast<uint64_t>(count));
        }
        t.weight_count = n;
      });
  return t;
}

void add_geometry(pugi::xml_node root, const Mesh& mesh, const ArrayTexts& texts) {
  pugi::xml_node geometry = root.append_child("library_geometries").append_child("geometry");
  geometry.append_attribute("id") = kMeshId;
  geometry.append_attribute("name") = "body";
  pugi::xml_node m = geometry.append_child("mesh");
  add_source(m, "body-positions", "float_array", mesh.positions.size() * 3, texts.positions, mesh.positions.size(), 3,
             {{"X", "float"}, {"Y", "float"}, {"Z", "float"}});
  pugi::xml_node vertices = m.append_child("vertices");
  vertices.append_attribute("id") = "body-vertices";
  pugi::xml_node vin = vertices.append_child("input");
  vin.append_attribute("semantic") = "POSITION";
  vin.append_attribute("source") = "#body-positions";
  pugi::xml_node tris = m.append_child("triangles");
  tris.append_attribute("count") = static_cast<unsigned long long>(mesh.triangles.size());
  pugi::xml_node tin = tris.append_child("input");
  tin.append_attribute("semantic") = "VERTEX";
  tin.append_attribute("source") = "#body-vertices";
  tin.append_attribute("offset") = 0;
  tris.append_child("p").text().set(texts.triangles.c_str());
}

void add_controller(pugi::xml_node root, const RigInput& rig, const SkinWeights& skin, JointNaming naming,
                    const ArrayTexts& texts) {
  pugi::xml_node controller = root.append_child("library_controllers").append_child("controller");
  controller.append_attribute("id") = kSkinId;
  controller.append_attribute("name") = "skin";
  pugi::xml_node s = controller.append_child("skin");
  s.append_attribute("source") = (std::string("#") + kMeshId).c_str();
  s.append_child("bind_shape_matrix").text().set("1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1");

  std::string names, matrices;
  for (int j = 0; j < kJointCount; ++j) {
    if (j) {
      names += ' ';
      matrices += ' ';
    }
    names += collada_joint_sid(static_cast<Joint>(j), naming);
    append_translation(matrices, -rig.joints.position[j]);  // inverse of the joint's bind transform
  }
  add_source(s, "body-skin-joints", "Name_array", kJointCount, names, kJointCount, 1, {{"JOINT", "name"}});
  add_source(s, "body-skin-bind_poses", "float_array", kJointCount * 16, matrices, kJointCount, 16,
             {{"TRANSFORM", "float4x4"}});

  add_source(s, "body-skin-weights", "float_array", texts.weight_count, texts.weights, texts.weight_count, 1,
             {{"WEIGHT", "float"}});
  pugi::xml_node joints = s.append_child("joints");
  for (const auto& [semantic, source] : {std::pair{"JOINT", "#body-skin-joints"},
                                        std::pair{"INV_BIND_MATRIX", "#body-skin-bind_poses"}}) {
    pugi::xml_node in = joints.append_child("input");
    in.append_attribute("semantic") = semantic;
    in.append_attribute("source") = source;
  }
  pugi::xml_node vw = s.append_child("vertex_weights");
  vw.append_attribute("count") = static_cast<unsigned long long>(skin.joint.size());
  int offset = 0;
  for (const auto& [semantic, source] : {std::pair{"JOINT", "#body-skin-joints"},
                                        std::pair{"WEIGHT", "#body-skin-weights"}}) {
    pugi::xml_node in = vw.append_child("input");
    in.append_attribute("semantic") = semantic;
    in.append_attribute("source") = source;
    in.append_attribute("offset") = offset++;
  }
  vw.append_child("vcount").text().set(texts.vcount.c_str());
  vw.append_child("v").text().set(texts.v.c_str());
}

void add_joint_node(pugi::xml_node parent, const RigInput& rig, Joint j, JointNaming naming) {
  pugi::xml_node node = parent.append_child("node");
  const std::string sid = collada_joint_sid(j, naming);
  node.append_attribute("id") = sid.c_str();
  node.append_attribute("name") = std::string(exported_joint_name(j, naming)).c_str();
  node.append_attribute("sid") = sid.c_str();
  node.append_attribute("type") = "JOINT";
  std::string m;
  append_translation(m, joint_offset(rig, j));
  pugi::xml_node matrix = node.append_child("matrix");
  matrix.append_attribute("sid") = "transform";
  matrix.text().set(m.c_str());
  for (Joint c : child_joints(j)) add_joint_node(node, rig, c, naming);
}

void add_scene(pugi::xml_node root, const RigInput& rig, JointNaming naming) {
  pugi::xml_node scene = root.append_child("library_visual_scenes").append_child("visual_scene");
  scene.append_attribute("id") = "scene";
  scene.append_attribute("name") = "bodyskel";
  add_joint_node(scene, rig, Joint::Pelvis, naming);
  pugi::xml_node body = scene.append_child("node");
  body.append_attribute("id") = "body";
  body.append_attribute("name") = "body";
  body.append_attribute("type") = "NODE";
  pugi::xml_node instance = body.append_child("instance_controller");
  instance.append_attribute("url") = (std::string("#") + kSkinId).c_str();
  std::string skeleton = "#";  // appended, not "#" + sid: GCC 12 warns (-Wrestrict) on that falsely
  skeleton += collada_joint_sid(Joint::Pelvis, naming);
  instance.append_child("skeleton").text().set(skeleton.c_str());
  if (const Vec3d& o = rig.mesh->meta.origin; !o.isZero()) {  // export/rig.h: the rig stays relative to it
    std::string text;
    for (int k = 0; k < 3; ++k) {
      if (k) text += ' ';
      append_coordinate(text, o[k], 0.0f);
    }
    pugi::xml_node technique = scene.append_child("extra").append_child("technique");
    technique.append_attribute("profile") = "bodyskel";
    technique.append_child("file_origin").text().set(text.c_str());
  }
  root.append_child("scene").append_child("instance_visual_scene").append_attribute("url") = "#scene";
}

}  // namespace

std::string collada_joint_sid(Joint j, JointNaming naming) {
  std::string sid(exported_joint_name(j, naming));
  for (char& c : sid) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) c = '_';
  }
  return sid;
}

void write_collada_rig(const std::string& path, const RigInput& rig, const SkinWeights& skin, JointNaming naming) {
  check_writable(path, rig, &skin);
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "utf-8";
  pugi::xml_node root = doc.append_child("COLLADA");
  root.append_attribute("xmlns") = "http://www.collada.org/2005/11/COLLADASchema";
  root.append_attribute("version") = "1.4.1";
  add_asset(root, rig);
  const ArrayTexts texts = array_texts(*rig.mesh, skin);
  add_geometry(root, *rig.mesh, texts);
  add_controller(root, rig, skin, naming, texts);
  add_scene(root, rig, naming);
  write_atomically(path, [&](std::ostream& out) { doc.save(out, " ", pugi::format_default, pugi::encoding_utf8); });
}

}  // namespace bodyskel
