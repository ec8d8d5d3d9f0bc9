#include "io/collada_writer.h"

#include "io/number_text.h"

#include <charconv>
#include <ostream>
#include <string>

namespace bodyskel {

namespace {

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Streams a long number list in pieces so memory stays bounded on big meshes.
class Chunked {
 public:
  explicit Chunked(std::ostream& out) : out_(out) {}
  std::string& text() { return buf_; }
  void maybe_flush() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  std::ostream& out_;
  std::string buf_;
};

}  // namespace

void write_collada(std::ostream& out, const Mesh& mesh) {
  const MeshMetadata& meta = mesh.meta;
  Chunked w(out);
  std::string& s = w.text();
  s += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
       "  <asset>\n"
       "    <contributor><authoring_tool>bodyskel</authoring_tool></contributor>\n"
       "    <created>1970-01-01T00:00:00Z</created>\n"
       "    <modified>1970-01-01T00:00:00Z</modified>\n";
  if (meta.unit_meters) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, *meta.unit_meters);
    s += "    <unit name=\"" + xml_escape(meta.unit_name.empty() ? "unit" : meta.unit_name) + "\" meter=\"" +
         std::string(buf, r.ptr) + "\"/>\n";
  }
  if (meta.declared_up && meta.declared_up->sign > 0)
    s += std::string("    <up_axis>") + "XYZ"[static_cast<int>(meta.declared_up->axis)] + "_UP</up_axis>\n";
  s += "  </asset>\n"
       "  <library_geometries>\n"
       "    <geometry id=\"mesh\" name=\"mesh\">\n"
       "      <mesh>\n"
       "        <source id=\"mesh-positions\">\n"
       "          <float_array id=\"mesh-positions-array\" count=\"";
  append_index(s, uint64_t(3) * mesh.positions.size());
  s += "\">";
  const Vec3d& origin = mesh.meta.origin;  // the file's coordinates: io/local_origin.h
  for (const Vec3& p : mesh.positions) {
    s += '\n';
    append_coordinate(s, origin.x(), p.x());
    s += ' ';
    append_coordinate(s, origin.y(), p.y());
    s += ' ';
    append_coordinate(s, origin.z(), p.z());
    w.maybe_flush();
  }
  s += "</float_array>\n"
       "          <technique_common>\n"
       "            <accessor source=\"#mesh-positions-array\" count=\"";
  append_index(s, mesh.positions.size());
  s += "\" stride=\"3\">\n"
       "              <param name=\"X\" type=\"float\"/>\n"
       "              <param name=\"Y\" type=\"float\"/>\n"
       "              <param name=\"Z\" type=\"float\"/>\n"
       "            </accessor>\n"
       "          </technique_common>\n"
       "        </source>\n"
       "        <vertices id=\"mesh-vertices\">\n"
       "          <input semantic=\"POSITION\" source=\"#mesh-positions\"/>\n"
       "        </vertices>\n"
       "        <triangles count=\"";
  append_index(s, mesh.triangles.size());
  s += "\">\n"
       "          <input semantic=\"VERTEX\" source=\"#mesh-vertices\" offset=\"0\"/>\n"
       "          <p>";
  for (const Tri& t : mesh.triangles) {
    s += '\n';
    append_index(s, t[0]);
    s += ' ';
    append_index(s, t[1]);
    s += ' ';
    append_index(s, t[2]);
    w.maybe_flush();
  }
  s += "</p>\n"
       "        </triangles>\n"
       "      </mesh>\n"
       "    </geometry>\n"
       "  </library_geometries>\n"
       "  <library_visual_scenes>\n"
       "    <visual_scene id=\"scene\" name=\"scene\">\n"
       "      <node id=\"mesh-node\" name=\"mesh\" type=\"NODE\">\n"
       "        <instance_geometry url=\"#mesh\"/>\n"
       "      </node>\n"
       "    </visual_scene>\n"
       "  </library_visual_scenes>\n"
       "  <scene>\n"
       "    <instance_visual_scene url=\"#scene\"/>\n"
       "  </scene>\n"
       "</COLLADA>\n";
  w.flush();
}

}  // namespace bodyskel
