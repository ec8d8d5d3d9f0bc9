#include "export/bvh_writer.h"

#include "io/file_util.h"
#include "io/number_text.h"

#include <ostream>

namespace bodyskel {

namespace {

void append_offset(std::string& out, const std::string& indent, const Vec3& offset) {
  out += indent + "OFFSET";
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, offset[k]);
  }
  out += '\n';
}

// Appends joint j (which has children) and its subtree; counts the channels written.
void append_joint(std::string& out, const RigInput& rig, Joint j, JointNaming naming, int depth, int& channels) {
  const std::string indent(2 * depth, ' ');
  const bool root = depth == 0;
  out += indent + (root ? "ROOT " : "JOINT ") + std::string(exported_joint_name(j, naming)) + "\n" + indent + "{\n";
  append_offset(out, indent + "  ", root ? Vec3::Zero() : joint_offset(rig, j));
  out += indent + (root ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
  channels += root ? 6 : 3;
  for (Joint c : child_joints(j)) {
    if (child_joints(c).empty()) {
      out += indent + "  End Site\n" + indent + "  {\n";
      append_offset(out, indent + "    ", joint_offset(rig, c));
      out += indent + "  }\n";
    } else {
      append_joint(out, rig, c, naming, depth + 1, channels);
    }
  }
  out += indent + "}\n";
}

}  // namespace

void write_bvh(const std::string& path, const RigInput& rig, JointNaming naming) {
  check_writable(path, rig);
  std::string text = "HIERARCHY\n";
  int channels = 0;
  append_joint(text, rig, Joint::Pelvis, naming, 0, channels);
  text += "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
  // The root's position is the one absolute coordinate: in the file's frame.
  const Vec3& pelvis = rig.joints[Joint::Pelvis];
  for (int k = 0; k < 3; ++k) {
    append_coordinate(text, rig.mesh->meta.origin[k], pelvis[k]);
    text += ' ';
  }
  for (int c = 3; c < channels; ++c) text += c + 1 < channels ? "0 " : "0";
  text += '\n';
  write_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace bodyskel
