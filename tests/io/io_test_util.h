// Helpers shared by the io tests: a scratch folder per test, file writers, small meshes.
#pragma once

#include "core/mesh.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace bodyskel::test {

// A fresh folder under the GoogleTest temp dir, removed when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "bodyskel_io_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                       std::to_string(::getpid());
    // Parameterised tests' names hold '/' ("Formats/RoundTrip"): one folder, not a tree
    // whose parents would outlive the test.
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = std::filesystem::path(testing::TempDir()) / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

  // Writes `bytes` to `name` and returns the full path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

 private:
  std::filesystem::path dir_;
};

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string shared_dir() { return BODYSKEL_SHARED_DIR; }
inline std::string real_model(const std::string& name) { return shared_dir() + "/datasets/real/" + name; }

// A square pyramid: 5 vertices, a quad base split in two + 4 sides = 6 triangles, closed.
inline Mesh pyramid() {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5f, 0.5f, 1)};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

// A UV sphere with `rings` x `segments` quads (poles fanned): closed, one component.
Mesh uv_sphere(uint32_t rings, uint32_t segments, float radius = 1.0f);

// Appends little-endian bytes of a trivially copyable value (tests run on x86/ARM LE).
template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
// Big-endian bytes of a 2/4/8-byte value.
template <typename T>
void put_be(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  for (size_t i = 0; i < sizeof v; ++i) s.push_back(b[sizeof v - 1 - i]);
}

// Positions of `a` each matched to the nearest position of `b`: the largest distance.
double max_nearest_distance(const Mesh& a, const Mesh& b);

}  // namespace bodyskel::test
