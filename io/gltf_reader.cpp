#include "io/gltf_reader.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/local_origin.h"

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>

namespace bodyskel {

namespace {

using Mat4 = Eigen::Matrix4d;

// Images are not needed for geometry: accept them undecoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// File access for external buffers: reads only when a base folder was given (user_data
// non-null), uses paths as written (tinygltf's default expansion runs wordexp on them),
// never writes.
bool fs_exists(const std::string& abs, void* base) { return base && std::filesystem::is_regular_file(abs); }
std::string fs_expand(const std::string& p, void*) { return p; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* base) {
  if (!base) {
    if (err) *err += "external buffer '" + p + "' not read (no base folder)";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, p, base);
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is disabled";
  return false;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& path) : g_(model), path_(path) {}

  Mesh read(bool binary) {
    std::vector<int> roots;
    const int scene = g_.defaultScene >= 0 ? g_.defaultScene : (g_.scenes.empty() ? -1 : 0);
    if (scene >= static_cast<int>(g_.scenes.size())) fail("default scene " + std::to_string(scene) + " does not exist");
    if (scene >= 0) {
      roots = g_.scenes[scene].nodes;
    } else {  // no scene: every node that is nobody's child
      std::vector<uint8_t> is_child(g_.nodes.size(), 0);
      for (const tinygltf::Node& n : g_.nodes)
        for (int c : n.children)
          if (c >= 0 && static_cast<size_t>(c) < g_.nodes.size()) is_child[c] = 1;
      for (size_t i = 0; i < g_.nodes.size(); ++i)
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
    visited_.assign(g_.nodes.size(), 0);
    for (int r : roots) walk(r, Mat4::Identity());

    set_positions(mesh_, points_);
    mesh_.meta.source_path = path_;
    mesh_.meta.format = binary ? "glb" : "gltf";
    mesh_.meta.declared_up = SignedAxis{Axis::Y, 1};
    mesh_.meta.unit_meters = 1.0;
    mesh_.meta.unit_name = "meter";
    mesh_.meta.input_vertices = mesh_.vertex_count();
    mesh_.meta.input_triangles = mesh_.triangle_count();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(path_, problem); }

  static Mat4 local_transform(const tinygltf::Node& n) {
    Mat4 m = Mat4::Identity();
    if (n.matrix.size() == 16) {
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[4 * c + r];  // glTF matrices are column-major
      return m;
    }
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    if (n.translation.size() == 3) a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) {
      Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // stored x y z w
      if (q.norm() > 0.0) a.rotate(q.normalized());
    }
    if (n.scale.size() == 3) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
    return a.matrix();
  }

  void walk(int index, const Mat4& parent) {
    if (index < 0 || static_cast<size_t>(index) >= g_.nodes.size()) fail("node " + std::to_string(index) + " does not exist");
    // glTF node hierarchies are trees: a second visit means a cycle or a shared child.
    if (visited_[index]) fail("node " + std::to_string(index) + " is reached twice (a cycle in the node hierarchy?)");
    visited_[index] = 1;
    const tinygltf::Node& node = g_.nodes[index];
    const Mat4 m = parent * local_transform(node);
    if (node.mesh >= 0) {
      if (static_cast<size_t>(node.mesh) >= g_.meshes.size()) fail("node " + std::to_string(index) + " uses a missing mesh");
      add_mesh(g_.meshes[node.mesh], node.skin >= 0 ? Mat4::Identity() : m, node.mesh);
    }
    for (int c : node.children) walk(c, m);
  }

  // Bytes of accessor `a`, checked to lie inside its buffer view and buffer; `p(i)` is
  // element i's first byte. No buffer view: every element is zero (glTF 2.0, 3.6.2.1).
  struct View {
    const unsigned char* base = nullptr;
    size_t stride = 0;
    size_t count = 0;
    const unsigned char* p(size_t i) const { return base + i * stride; }
  };
  View view_of(int accessor, int type, const std::string& what) const {
    if (accessor < 0 || static_cast<size_t>(accessor) >= g_.accessors.size())
      fail(what + " accessor " + std::to_string(accessor) + " does not exist");
    const tinygltf::Accessor& a = g_.accessors[accessor];
    if (a.sparse.isSparse) fail(what + " accessor " + std::to_string(accessor) + " is sparse, which is not supported");
    if (a.type != type) fail(what + " accessor " + std::to_string(accessor) + " has the wrong type");
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    const int ncomp = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    if (csize <= 0 || ncomp <= 0) fail(what + " accessor " + std::to_string(accessor) + " has an invalid component type");
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
    View v;
    v.count = a.count;
    if (a.bufferView < 0) {
      static const unsigned char zeros[16] = {};
      v.base = zeros;  // stride 0: every element reads the same zeros
      return v;
    }
    if (static_cast<size_t>(a.bufferView) >= g_.bufferViews.size())
      fail(what + " accessor " + std::to_string(accessor) + " uses a missing buffer view");
    const tinygltf::BufferView& bv = g_.bufferViews[a.bufferView];
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= g_.buffers.size())
      fail(what + " buffer view " + std::to_string(a.bufferView) + " uses a missing buffer");
    const std::vector<unsigned char>& buf = g_.buffers[bv.buffer].data;
    v.stride = bv.byteStride ? bv.byteStride : elem;
    if (v.stride < elem) fail(what + " buffer view " + std::to_string(a.bufferView) + " stride is below the element size");
    const bool view_fits = bv.byteOffset <= buf.size() && bv.byteLength <= buf.size() - bv.byteOffset;
    const size_t view_left = view_fits ? bv.byteLength : 0;
    const bool fits = view_fits && (a.count == 0 || (a.byteOffset <= view_left && elem <= view_left - a.byteOffset &&
                                                     (a.count - 1) <= (view_left - a.byteOffset - elem) / v.stride));
    if (!fits)
      fail(what + " accessor " + std::to_string(accessor) + " (" + std::to_string(a.count) +
           " elements) runs past the end of its buffer (truncated or missing .bin?)");
    v.base = buf.data() + bv.byteOffset + a.byteOffset;
    return v;
  }

  void add_mesh(const tinygltf::Mesh& gm, const Mat4& m, int mesh_index) {
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = gm.primitives[pi];
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        continue;
      const std::string what = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(pi);
      if (prim.extensions.count("KHR_draco_mesh_compression"))
        fail(what + " is Draco-compressed, which is not supported");
      const auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) fail(what + " has no POSITION attribute");
      const View pv = view_of(pos->second, TINYGLTF_TYPE_VEC3, what + " POSITION");
      if (g_.accessors[pos->second].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(what + " POSITION is not float (quantized positions are not supported)");

      const uint64_t base = points_.size();
      if (base + pv.count > UINT32_MAX) fail("more than 2^32 vertices");
      points_.reserve(base + pv.count);
      for (size_t i = 0; i < pv.count; ++i) {
        float xyz[3];
        std::memcpy(xyz, pv.p(i), sizeof xyz);
        const Eigen::Vector4d q = m * Eigen::Vector4d(xyz[0], xyz[1], xyz[2], 1.0);
        points_.push_back(q.head<3>());
      }

      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        const View iv = view_of(prim.indices, TINYGLTF_TYPE_SCALAR, what + " indices");
        const int ct = g_.accessors[prim.indices].componentType;
        idx.resize(iv.count);
        for (size_t i = 0; i < iv.count; ++i) {
          uint32_t v = 0;
          if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
            v = *iv.p(i);
          } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
            uint16_t s;
            std::memcpy(&s, iv.p(i), 2);
            v = s;
          } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            std::memcpy(&v, iv.p(i), 4);
          } else {
            fail(what + " indices are not unsigned byte, short or int");
          }
          if (v >= pv.count)
            fail(what + " index " + std::to_string(v) + " is out of range (" + std::to_string(pv.count) + " positions)");
          idx[i] = static_cast<uint32_t>(base) + v;
        }
      } else {
        idx.resize(pv.count);
        for (size_t i = 0; i < pv.count; ++i) idx[i] = static_cast<uint32_t>(base + i);
      }
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t t = 0; t + 2 < idx.size(); t += 3) mesh_.triangles.push_back({idx[t], idx[t + 1], idx[t + 2]});
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t k = 2; k < idx.size(); ++k)
          mesh_.triangles.push_back(k % 2 == 0 ? Tri{idx[k - 2], idx[k - 1], idx[k]} : Tri{idx[k - 1], idx[k - 2], idx[k]});
      } else {
        for (size_t k = 2; k < idx.size(); ++k) mesh_.triangles.push_back({idx[0], idx[k - 1], idx[k]});
      }
      if (mesh_.triangles.size() > UINT32_MAX) fail("more than 2^32 triangles");
    }
  }

  const tinygltf::Model& g_;
  const std::string& path_;
  std::vector<uint8_t> visited_;
  Mesh mesh_;                  // triangles; positions from points_ at the end
  std::vector<Vec3d> points_;  // world positions in double (io/local_origin.h)
};

}  // namespace

Mesh parse_gltf(std::string_view bytes, const std::string& path, const std::string& base_dir) {
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (bytes.size() > UINT32_MAX) throw InputError(path, "larger than 4 GiB, which tinygltf cannot read");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string base = base_dir;  // must outlive the load: it is the callbacks' user data
  loader.SetFsCallbacks({fs_exists, fs_expand, fs_read, fs_write, base_dir.empty() ? nullptr : &base});
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const auto n = static_cast<unsigned int>(bytes.size());
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, n, base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), n, base_dir);
  } catch (const std::exception& e) {
    throw InputError(path, std::string(binary ? "malformed GLB: " : "malformed glTF: ") + e.what());
  }
  if (!ok)
    throw InputError(path, std::string(binary ? "malformed GLB: " : "malformed glTF: ") +
                               (err.empty() ? std::string("tinygltf gave no reason") : one_line(err)));
  return GltfReader(model, path).read(binary);
}

Mesh read_gltf(const std::string& path) {
  const std::string bytes = read_file(path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return parse_gltf(bytes, path, dir.empty() ? std::filesystem::current_path().string() : dir.string());
}

}  // namespace bodyskel
