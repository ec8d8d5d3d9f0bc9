#include "io/collada_reader.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/local_origin.h"

#include <Eigen/Geometry>
#include <pugixml.hpp>

#include <charconv>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace bodyskel {

namespace {

using Mat4 = Eigen::Matrix4d;

// Deeper node nesting than any real file, bounded so a forged file cannot exhaust the
// stack.
constexpr int kMaxDepth = 512;

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

class ColladaReader {
 public:
  ColladaReader(const pugi::xml_document& doc, const std::string& path) : doc_(doc), path_(path) {}

  Mesh read() {
    const pugi::xml_node root = doc_.child("COLLADA");
    if (!root) throw InputError(path_, "not a Collada file (no <COLLADA> root element)");
    index_ids(root);
    read_asset(root.child("asset"));

    pugi::xml_node scene;
    if (const pugi::xml_node ivs = root.child("scene").child("instance_visual_scene")) {
      scene = resolve(ivs, "url", "instance_visual_scene");
    } else {
      scene = root.child("library_visual_scenes").child("visual_scene");
    }
    if (scene) {
      for (const pugi::xml_node n : scene.children("node")) walk(n, Mat4::Identity(), {}, 0);
    } else {
      for (const pugi::xml_node g : root.child("library_geometries").children("geometry"))
        add_geometry(g, Mat4::Identity());
    }
    set_positions(mesh_, points_);
    mesh_.meta.source_path = path_;
    mesh_.meta.format = "dae";
    mesh_.meta.input_vertices = mesh_.vertex_count();
    mesh_.meta.input_triangles = mesh_.triangle_count();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(path_, problem); }

  static std::string name_of(const pugi::xml_node& n) {
    const char* id = n.attribute("id").value();
    return std::string("<") + n.name() + (*id ? std::string(" id='") + id + "'" : std::string()) + ">";
  }

  // Every element with an id, without recursion (nesting depth is the file's choice).
  void index_ids(const pugi::xml_node& root) {
    std::vector<pugi::xml_node> stack{root};
    while (!stack.empty()) {
      const pugi::xml_node n = stack.back();
      stack.pop_back();
      if (const pugi::xml_attribute id = n.attribute("id")) ids_.emplace(id.value(), n);
      for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling())
        if (c.type() == pugi::node_element) stack.push_back(c);
    }
  }

  pugi::xml_node resolve(const pugi::xml_node& from, const char* attribute, const char* what) const {
    const std::string url = from.attribute(attribute).value();
    if (url.empty()) fail(std::string("<") + what + "> has no " + attribute);
    if (url[0] != '#') fail("<" + std::string(what) + "> refers to '" + url + "' in another file, which is not supported");
    const auto it = ids_.find(url.substr(1));
    if (it == ids_.end()) fail("<" + std::string(what) + "> refers to '" + url + "', which does not exist");
    return it->second;
  }

  void read_asset(const pugi::xml_node& asset) {
    if (!asset) return;
    if (const pugi::xml_node up = asset.child("up_axis")) {
      const std::string_view v = up.text().get();
      if (v == "X_UP") mesh_.meta.declared_up = SignedAxis{Axis::X, 1};
      else if (v == "Y_UP") mesh_.meta.declared_up = SignedAxis{Axis::Y, 1};
      else if (v == "Z_UP") mesh_.meta.declared_up = SignedAxis{Axis::Z, 1};
      else fail("<up_axis> is '" + std::string(v) + "', not X_UP, Y_UP or Z_UP");
    }
    if (const pugi::xml_node unit = asset.child("unit")) {
      if (const pugi::xml_attribute m = unit.attribute("meter")) {
        const double meters = numbers(m.value(), "<unit meter>", 1).front();
        if (!(meters > 0.0) || !std::isfinite(meters)) fail("<unit meter> must be a positive number");
        mesh_.meta.unit_meters = meters;
      }
      mesh_.meta.unit_name = unit.attribute("name").value();
    }
  }

  // Whitespace-separated numbers of `text`; at least `at_least` of them.
  template <typename T = double>
  std::vector<T> numbers(std::string_view text, const std::string& what, size_t at_least) const {
    std::vector<T> out;
    const char* p = text.data();
    const char* end = p + text.size();
    while (true) {
      while (p < end && is_space(*p)) ++p;
      if (p == end) break;
      const char* b = p + (*p == '+' ? 1 : 0);
      T v{};
      auto [next, ec] = std::from_chars(b, end, v);
      if (ec != std::errc() || next == b || (next < end && !is_space(*next))) {
        const char* e = p;
        while (e < end && !is_space(*e) && e - p < 32) ++e;
        fail(what + ": '" + std::string(p, e) + "' is not a valid number");
      }
      out.push_back(v);
      p = next;
    }
    if (out.size() < at_least)
      fail(what + " has " + std::to_string(out.size()) + " numbers, needs " + std::to_string(at_least));
    return out;
  }

  // Product of the node's transform elements, in document order.
  Mat4 local_transform(const pugi::xml_node& node, std::string& unsupported) const {
    Mat4 m = Mat4::Identity();
    for (const pugi::xml_node c : node.children()) {
      const std::string_view tag = c.name();
      const std::string what = std::string(tag).insert(0, 1, '<') + "> of " + name_of(node);
      if (tag == "matrix") {
        const std::vector<double> v = numbers(c.text().get(), what, 16);
        Mat4 t;
        for (int r = 0; r < 4; ++r)
          for (int k = 0; k < 4; ++k) t(r, k) = v[4 * r + k];  // Collada matrices are row-major
        m = m * t;
      } else if (tag == "translate") {
        const std::vector<double> v = numbers(c.text().get(), what, 3);
        m = m * Eigen::Affine3d(Eigen::Translation3d(v[0], v[1], v[2])).matrix();
      } else if (tag == "rotate") {
        const std::vector<double> v = numbers(c.text().get(), what, 4);
        const Eigen::Vector3d axis(v[0], v[1], v[2]);
        if (axis.norm() > 0.0)
          m = m * Eigen::Affine3d(Eigen::AngleAxisd(v[3] * M_PI / 180.0, axis.normalized())).matrix();
      } else if (tag == "scale") {
        const std::vector<double> v = numbers(c.text().get(), what, 3);
        m = m * Eigen::Affine3d(Eigen::Scaling(v[0], v[1], v[2])).matrix();
      } else if (tag == "lookat" || tag == "skew") {
        unsupported = what;
      }
    }
    return m;
  }

  // `unsupported` names a transform above this node that bodyskel cannot apply; it only
  // matters if an instance lies below it.
  void walk(const pugi::xml_node& node, const Mat4& parent, std::string unsupported, int depth) {
    if (depth > kMaxDepth) fail("node nesting deeper than " + std::to_string(kMaxDepth) + " (an <instance_node> cycle?)");
    const Mat4 m = parent * local_transform(node, unsupported);
    for (const pugi::xml_node c : node.children()) {
      const std::string_view tag = c.name();
      const bool instance = tag == "instance_geometry" || tag == "instance_controller";
      if (instance && !unsupported.empty())
        fail(unsupported + " is above " + name_of(node) + "'s geometry; bodyskel reads only matrix, translate, rotate and scale");
      if (tag == "instance_geometry") {
        add_geometry(resolve(c, "url", "instance_geometry"), m);
      } else if (tag == "instance_controller") {
        add_controller(resolve(c, "url", "instance_controller"), m, 0);
      } else if (tag == "node") {
        walk(c, m, unsupported, depth + 1);
      } else if (tag == "instance_node") {
        const pugi::xml_node target = resolve(c, "url", "instance_node");
        if (std::string_view(target.name()) != "node") fail("<instance_node> refers to " + name_of(target) + ", not a <node>");
        walk(target, m, unsupported, depth + 1);
      }
    }
  }

  void add_controller(const pugi::xml_node& controller, const Mat4& m, int depth) {
    if (depth > kMaxDepth) fail("controller chain deeper than " + std::to_string(kMaxDepth) + " (a cycle?)");
    if (std::string_view(controller.name()) != "controller")
      fail("<instance_controller> refers to " + name_of(controller) + ", not a <controller>");
    pugi::xml_node body = controller.child("skin");
    Mat4 bind = Mat4::Identity();
    if (body) {
      if (const pugi::xml_node bsm = body.child("bind_shape_matrix")) {
        const std::vector<double> v = numbers(bsm.text().get(), "<bind_shape_matrix> of " + name_of(controller), 16);
        for (int r = 0; r < 4; ++r)
          for (int k = 0; k < 4; ++k) bind(r, k) = v[4 * r + k];
      }
    } else {
      body = controller.child("morph");  // base mesh only: morph targets have weight 0 in bind pose
      if (!body) fail(name_of(controller) + " has neither <skin> nor <morph>");
    }
    const pugi::xml_node source = resolve(body, "source", body.name());
    const std::string_view kind = source.name();
    if (kind == "geometry") add_geometry(source, m * bind);
    else if (kind == "controller") add_controller(source, m * bind, depth + 1);
    else fail(name_of(controller) + " source is " + name_of(source) + ", not a geometry or controller");
  }

  // Positions of a <source> through its accessor, cached per source element.
  const std::vector<Eigen::Vector3d>& positions_of(const pugi::xml_node& source) {
    const auto cached = positions_.find(source.internal_object());
    if (cached != positions_.end()) return cached->second;
    const std::string what = name_of(source);
    const pugi::xml_node accessor = source.child("technique_common").child("accessor");
    if (!accessor) fail(what + " has no <technique_common><accessor>");
    pugi::xml_node array = source.child("float_array");
    if (accessor.attribute("source")) array = resolve(accessor, "source", "accessor");
    if (!array || std::string_view(array.name()) != "float_array") fail(what + " has no <float_array>");
    const std::vector<double> values = numbers(array.text().get(), name_of(array), 0);
    const uint64_t count = accessor.attribute("count").as_ullong();
    const uint64_t stride = accessor.attribute("stride").as_ullong(1);
    const uint64_t offset = accessor.attribute("offset").as_ullong(0);
    if (stride < 3) fail(what + " accessor stride " + std::to_string(stride) + " is below 3 (x y z)");
    if (count > 0 && (offset > values.size() || count - 1 > (values.size() - offset) / stride ||
                      offset + (count - 1) * stride + 3 > values.size()))
      fail(what + " accessor needs " + std::to_string(count) + " points of stride " + std::to_string(stride) +
           ", its array has only " + std::to_string(values.size()) + " numbers");
    std::vector<Eigen::Vector3d> pts(count);
    for (uint64_t i = 0; i < count; ++i) {
      const double* v = values.data() + offset + i * stride;
      pts[i] = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    return positions_.emplace(source.internal_object(), std::move(pts)).first->second;
  }

  void add_geometry(const pugi::xml_node& geometry, const Mat4& m) {
    if (std::string_view(geometry.name()) != "geometry") fail("reference to " + name_of(geometry) + ", not a <geometry>");
    const pugi::xml_node mesh = geometry.child("mesh");
    if (!mesh) return;  // <convex_mesh>, <spline>, <brep>: no triangles to take
    const std::string what = name_of(geometry);
    const pugi::xml_node vertices = mesh.child("vertices");
    if (!vertices) fail(what + " <mesh> has no <vertices>");
    const pugi::xml_node position_input = vertices.find_child_by_attribute("input", "semantic", "POSITION");
    if (!position_input) fail(what + " <vertices> has no POSITION input");
    const std::vector<Eigen::Vector3d>& pts = positions_of(resolve(position_input, "source", "input"));

    const uint64_t base = points_.size();
    if (base + pts.size() > UINT32_MAX) fail("more than 2^32 vertices");
    points_.reserve(base + pts.size());
    for (const Eigen::Vector3d& p : pts) {
      const Eigen::Vector4d q = m * p.homogeneous();
      points_.push_back(q.head<3>());
    }
    for (const pugi::xml_node prim : mesh.children()) {
      const std::string_view tag = prim.name();
      if (tag == "triangles" || tag == "polylist" || tag == "polygons" || tag == "trifans" || tag == "tristrips")
        add_primitive(prim, what, base, pts.size());
    }
  }

  void add_primitive(const pugi::xml_node& prim, const std::string& geometry, uint64_t base, uint64_t npos) {
    const std::string what = geometry + " <" + prim.name() + ">";
    uint64_t stride = 1;
    int64_t vertex_offset = -1;
    for (const pugi::xml_node in : prim.children("input")) {
      const uint64_t off = in.attribute("offset").as_ullong(0);
      if (off > 1024) fail(what + " input offset " + std::to_string(off) + " is implausible");
      stride = std::max(stride, off + 1);
      if (std::string_view(in.attribute("semantic").value()) == "VERTEX") vertex_offset = static_cast<int64_t>(off);
    }
    if (vertex_offset < 0) fail(what + " has no VERTEX input");

    // Corner c of a <p> list -> mesh vertex index, range-checked.
    auto corner = [&](const std::vector<int64_t>& p, uint64_t c) -> uint32_t {
      const int64_t idx = p[c * stride + static_cast<uint64_t>(vertex_offset)];
      if (idx < 0 || static_cast<uint64_t>(idx) >= npos)
        fail(what + " index " + std::to_string(idx) + " is out of range (" + std::to_string(npos) + " positions)");
      return static_cast<uint32_t>(base + static_cast<uint64_t>(idx));
    };
    auto corners_in = [&](const std::vector<int64_t>& p) { return p.size() / stride; };
    auto fan = [&](const std::vector<int64_t>& p, uint64_t first, uint64_t n) {
      if (n < 3) return;
      const uint32_t a = corner(p, first);
      for (uint64_t k = 1; k + 1 < n; ++k) mesh_.triangles.push_back({a, corner(p, first + k), corner(p, first + k + 1)});
    };
    auto p_of = [&](const pugi::xml_node& pnode) { return numbers<int64_t>(pnode.text().get(), what + " <p>", 0); };

    const std::string_view tag = prim.name();
    if (tag == "triangles") {
      const std::vector<int64_t> p = p_of(prim.child("p"));
      const uint64_t count = prim.attribute("count").as_ullong();
      if (corners_in(p) / 3 < count)
        fail(what + " count is " + std::to_string(count) + " but <p> holds " + std::to_string(corners_in(p) / 3) + " triangles");
      for (uint64_t t = 0; t < count; ++t) fan(p, 3 * t, 3);
    } else if (tag == "polylist") {
      const std::vector<int64_t> p = p_of(prim.child("p"));
      const std::vector<int64_t> vcount = numbers<int64_t>(prim.child("vcount").text().get(), what + " <vcount>", 0);
      uint64_t first = 0;
      for (const int64_t n : vcount) {
        if (n < 0 || static_cast<uint64_t>(n) > corners_in(p) - first)
          fail(what + " <vcount> needs more corners than <p> holds");
        fan(p, first, static_cast<uint64_t>(n));
        first += static_cast<uint64_t>(n);
      }
    } else if (tag == "polygons" || tag == "trifans") {
      for (const pugi::xml_node c : prim.children()) {
        const std::string_view ct = c.name();
        const pugi::xml_node pnode = ct == "p" ? c : ct == "ph" ? c.child("p") : pugi::xml_node();
        if (!pnode) continue;
        const std::vector<int64_t> p = p_of(pnode);
        fan(p, 0, corners_in(p));
      }
    } else {  // tristrips: every corner after the second closes a triangle, winding alternates
      for (const pugi::xml_node pnode : prim.children("p")) {
        const std::vector<int64_t> p = p_of(pnode);
        for (uint64_t k = 2; k < corners_in(p); ++k) {
          const uint32_t a = corner(p, k - 2), b = corner(p, k - 1), c = corner(p, k);
          mesh_.triangles.push_back(k % 2 == 0 ? Tri{a, b, c} : Tri{b, a, c});
        }
      }
    }
    if (mesh_.triangles.size() > UINT32_MAX) fail("more than 2^32 triangles");
  }

  const pugi::xml_document& doc_;
  const std::string& path_;
  std::unordered_map<std::string, pugi::xml_node> ids_;
  std::unordered_map<const void*, std::vector<Eigen::Vector3d>> positions_;
  Mesh mesh_;                  // triangles; positions from points_ at the end
  std::vector<Vec3d> points_;  // world positions in double (io/local_origin.h)
};

}  // namespace

Mesh parse_collada(std::string_view xml, const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_auto);
  if (!res)
    throw InputError(path, std::string("malformed XML: ") + res.description() + " at byte " + std::to_string(res.offset));
  return ColladaReader(doc, path).read();
}

Mesh read_collada(const std::string& path) {
  const std::string xml = read_file(path);
  return parse_collada(xml, path);
}

}  // namespace bodyskel
