#include "export/gltf_writer.h"

#include "core/error.h"
#include "io/file_util.h"

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include <cstring>
#include <ostream>

namespace bodyskel {

namespace {

// Appends typed arrays to the one binary buffer, each as its own 4-byte aligned view.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  int add(const void* data, size_t bytes, int target, int component, int type, size_t count) {
    std::vector<unsigned char>& buf = model_.buffers[0].data;
    const size_t offset = buf.size();
    buf.resize(offset + ((bytes + 3) & ~size_t(3)), 0);
    std::memcpy(buf.data() + offset, data, bytes);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = bytes;
    view.target = target;
    model_.bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    acc.componentType = component;
    acc.type = type;
    acc.count = count;
    model_.accessors.push_back(acc);
    return static_cast<int>(model_.accessors.size() - 1);
  }

 private:
  tinygltf::Model& model_;
};

// Column-major 4x4 of a translation by t.
std::array<float, 16> translation_matrix(const Vec3& t) {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, t.x(), t.y(), t.z(), 1};
}

tinygltf::Model build_model(const RigInput& rig, const SkinWeights& skin, JointNaming naming) {
  const Mesh& mesh = *rig.mesh;
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "bodyskel";
  BufferBuilder buffer(model);

  const size_t n = mesh.positions.size();
  const int positions = buffer.add(mesh.position_data(), n * sizeof(Vec3), TINYGLTF_TARGET_ARRAY_BUFFER,
                                   TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  const Aabb box = bounds(mesh);
  model.accessors[positions].minValues = {box.lo.x(), box.lo.y(), box.lo.z()};
  model.accessors[positions].maxValues = {box.hi.x(), box.hi.y(), box.hi.z()};
  const int joints = buffer.add(skin.joint.data(), n * 4, TINYGLTF_TARGET_ARRAY_BUFFER,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
  const int weights = buffer.add(skin.weight.data(), n * 16, TINYGLTF_TARGET_ARRAY_BUFFER,
                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
  const int indices = buffer.add(mesh.index_data(), mesh.triangles.size() * sizeof(Tri),
                                 TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                 TINYGLTF_TYPE_SCALAR, mesh.triangles.size() * 3);
  std::vector<std::array<float, 16>> inverse_bind(kJointCount);
  for (int j = 0; j < kJointCount; ++j) inverse_bind[j] = translation_matrix(-rig.joints.position[j]);
  const int ibm = buffer.add(inverse_bind.data(), inverse_bind.size() * 64, 0, TINYGLTF_COMPONENT_TYPE_FLOAT,
                             TINYGLTF_TYPE_MAT4, kJointCount);
  model.buffers[0].name = "bodyskel";

  tinygltf::Primitive prim;
  prim.attributes = {{"POSITION", positions}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}};
  prim.indices = indices;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gmesh;
  gmesh.name = "body";
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);

  // Nodes: 0 = body, 1 = rig, 2 + j = joint j.
  constexpr int kFirstJoint = 2;
  tinygltf::Node body;
  body.name = "body";
  body.mesh = 0;
  body.skin = 0;
  model.nodes.push_back(body);

  // Input frame -> glTF frame: rows left, up, forward (glTF: +X left of a character that
  // faces +Z with +Y up), then metres.
  const RigAxes axes = rig_axes(rig);
  Eigen::Matrix3d rotation;
  rotation.row(0) = axes.left.cast<double>();
  rotation.row(1) = axes.up.cast<double>();
  rotation.row(2) = axes.forward.cast<double>();
  const Eigen::Quaterniond q = Eigen::Quaterniond(rotation).normalized();
  const double scale = rig.unit_meters.value_or(1.0);
  tinygltf::Node root;
  root.name = "rig";
  root.children = {kFirstJoint + static_cast<int>(Joint::Pelvis)};
  if (!q.isApprox(Eigen::Quaterniond::Identity())) root.rotation = {q.x(), q.y(), q.z(), q.w()};
  if (scale != 1.0) root.scale = {scale, scale, scale};
  if (const Vec3d& o = mesh.meta.origin; !o.isZero()) {  // export/rig.h: the rig stays relative to it
    root.extras = tinygltf::Value(tinygltf::Value::Object{
        {"file_origin", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(o.x()), tinygltf::Value(o.y()),
                                                               tinygltf::Value(o.z())})}});
  }
  model.nodes.push_back(root);

  tinygltf::Skin gskin;
  gskin.name = "skin";
  gskin.inverseBindMatrices = ibm;
  gskin.skeleton = kFirstJoint + static_cast<int>(Joint::Pelvis);
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    tinygltf::Node node;
    node.name = std::string(exported_joint_name(joint, naming));
    const Vec3 t = joint_offset(rig, joint);
    node.translation = {t.x(), t.y(), t.z()};
    for (Joint c : child_joints(joint)) node.children.push_back(kFirstJoint + static_cast<int>(c));
    model.nodes.push_back(node);
    gskin.joints.push_back(kFirstJoint + j);
  }
  model.skins.push_back(gskin);

  tinygltf::Scene scene;
  scene.name = "bodyskel";
  scene.nodes = {0, 1};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

}  // namespace

void write_glb(const std::string& path, const RigInput& rig, const SkinWeights& skin, JointNaming naming) {
  check_writable(path, rig, &skin);
  const tinygltf::Model model = build_model(rig, skin, naming);
  write_atomically(path, [&](std::ostream& out) {
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, out, false, true))
      throw OutputError(path, "tinygltf could not serialise the model");
  });
}

}  // namespace bodyskel
