// A minimal OBJ reader for the real-model tests ("v x y z" and "f a b c ..." lines,
// polygons as fans, "a/b/c" corners, 1-based or negative indices). Stands in until
// io/mesh_io.h provides load_mesh().
#pragma once

#include "core/mesh.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace bodyskel::test_obj {

inline Mesh load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Mesh m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Vec3 p;
      ls >> p.x() >> p.y() >> p.z();
      m.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<uint32_t> corners;
      std::string c;
      while (ls >> c) {
        const long i = std::stol(c.substr(0, c.find('/')));
        corners.push_back(uint32_t(i < 0 ? long(m.positions.size()) + i : i - 1));
      }
      for (size_t k = 2; k < corners.size(); ++k)
        m.triangles.push_back({corners[0], corners[k - 1], corners[k]});
    }
  }
  return m;
}

}  // namespace bodyskel::test_obj
