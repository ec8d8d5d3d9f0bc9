// Shared inputs of the pipeline tests: the real models of ../shared/datasets/real, engines,
// and implicit shapes meshed by marching cubes for the negative cases.
#pragma once

#include "algo/level_sets.h"
#include "core/mesh.h"
#include "datasets_gen/marching_cubes.h"
#include "io/mesh_io.h"
#include "pipeline/extract.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace bodyskel::test {

inline const std::vector<std::string>& real_models() {
  static const std::vector<std::string> names = {"cesiumman", "mh_child", "mh_female", "mh_female_skirt",
                                                 "mh_male", "ninja", "q_adventurer"};
  return names;
}

inline std::string real_dir() { return std::string(BODYSKEL_SHARED_DIR) + "/datasets/real"; }

inline Mesh load_real(const std::string& name) { return load_mesh(real_dir() + "/" + name + "/mesh.obj"); }

// Whether one of the result's warnings holds `text`.
inline bool warned(const ExtractResult& r, const std::string& text) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

inline const LevelSetEngine& tbb_engine() {
  static const std::unique_ptr<LevelSetEngine> e = make_tbb_level_sets();
  return *e;
}

// A union of capsules (segment a-b, radius r), smoothly enough for marching cubes.
class CapsuleField : public ScalarField {
 public:
  struct Capsule {
    Vec3 a, b;
    float r;
  };
  explicit CapsuleField(std::vector<Capsule> c) : caps_(std::move(c)) {}
  Aabb bounds() const override {
    Aabb box;
    for (const Capsule& c : caps_) {
      box.extend(c.a.cwiseMin(c.b) - Vec3::Constant(c.r));
      box.extend(c.a.cwiseMax(c.b) + Vec3::Constant(c.r));
    }
    return box;
  }
  float value(const Vec3& p) const override {
    float d = std::numeric_limits<float>::infinity();
    for (const Capsule& c : caps_) {
      const Vec3 ab = c.b - c.a;
      const float t = ab.squaredNorm() > 0 ? std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f) : 0.0f;
      d = std::min(d, (c.a + t * ab - p).norm() - c.r);
    }
    return d;
  }

 private:
  std::vector<Capsule> caps_;
};

// An axis-aligned box of half-extents h (exact distance outside, negative inside).
class BoxField : public ScalarField {
 public:
  explicit BoxField(Vec3 h) : h_(h) {}
  Aabb bounds() const override { return Aabb{-h_, h_}; }
  float value(const Vec3& p) const override {
    const Vec3 q = p.cwiseAbs() - h_;
    return q.cwiseMax(0.0f).norm() + std::min(q.maxCoeff(), 0.0f);
  }

 private:
  Vec3 h_;
};

inline Mesh mesh_of(const ScalarField& f, float cell) {
  MarchingCubesOptions o;
  o.cell = cell;
  return marching_cubes(f, o);
}

}  // namespace bodyskel::test
