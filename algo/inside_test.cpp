#include "algo/inside_test.h"

#include "algo/triangle_queries.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace bodyskel {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A crossing of one line, as component * 2 + (1 on the backward half).
using Crossing = uint64_t;
Crossing crossing(uint32_t component, float t) { return Crossing(component) * 2 + (t < 0); }

// The votes of the lines tested so far (see the rule in the header).
class Votes {
 public:
  explicit Votes(int lines) : lines_(lines) {}

  // Adds one line's crossings (reordered).
  void add_line(std::vector<Crossing>& crossings) {
    ++done_;
    std::sort(crossings.begin(), crossings.end());
    bool half_odd[2] = {false, false};  // some component crossed an odd number of times
    for (size_t i = 0; i < crossings.size();) {
      const uint64_t component = crossings[i] >> 1;
      bool odd[2] = {false, false};
      for (; i < crossings.size() && (crossings[i] >> 1) == component; ++i) odd[crossings[i] & 1] ^= true;
      half_odd[0] |= odd[0];
      half_odd[1] |= odd[1];
    }
    if (half_odd[0] && half_odd[1]) ++inside_;
    else if (!half_odd[0] && !half_odd[1]) ++outside_;
  }

  // The final answer if the lines left cannot change it, else empty.
  std::optional<bool> decided() const {
    const int left = lines_ - done_;
    if (inside_ > outside_ + left) return true;
    if (inside_ + left <= outside_) return false;
    return std::nullopt;
  }

 private:
  int lines_, done_ = 0;
  int inside_ = 0, outside_ = 0;
};

void check_options(const InsideTestOptions& options) {
  if (options.rays < 1 || options.rays > 64)
    throw std::invalid_argument("InsideTestOptions::rays must be in 1..64, got " +
                                std::to_string(options.rays));
}

std::vector<uint32_t> triangle_components(const Mesh& mesh, uint32_t* count) {
  const Components c = connected_components(mesh);
  std::vector<uint32_t> out(mesh.triangle_count());
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t)
    out[t] = c.vertex_component[mesh.triangles[t][0]];
  *count = c.count;
  return out;
}

}  // namespace

std::vector<Vec3> inside_test_directions(int lines) {
  check_options({lines});
  // Golden-angle spiral over the upper hemisphere (a line covers both halves of the
  // sphere), then a fixed rotation, found by a small search, that keeps the directions
  // off the coordinate planes: for 7 lines every component is >= 0.083 (4.8 degrees
  // from each plane), for the other odd counts up to 15 but 13, >= 0.068.
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(1.2694, Eigen::Vector3d(0.3488, 0.6490, -2.4291).normalized())
          .toRotationMatrix();
  std::vector<Vec3> dirs(lines);
  for (int i = 0; i < lines; ++i) {
    const double z = 1.0 - (i + 0.5) / lines;
    const double r = std::sqrt(1.0 - z * z), phi = 0.3 + i * golden_angle;
    dirs[i] = (turn * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z)).cast<float>();
  }
  return dirs;
}

InsideTest::InsideTest(const Mesh& mesh, const TriangleBvh& bvh, const InsideTestOptions& options)
    : mesh_(mesh), bvh_(bvh), directions_(inside_test_directions(options.rays)) {
  if (&bvh.mesh() != &mesh)
    throw std::invalid_argument("InsideTest: the BVH was built on a different mesh");
  triangle_component_ = triangle_components(mesh, &component_count_);
  box_ = bounds(mesh);
  // Widened by more than the ray tests' round-off, so the shortcut never disagrees
  // with the full test.
  if (mesh.positions.empty()) return;  // the empty box rejects every point
  const float pad = 1e-5f * std::max(box_.lo.cwiseAbs().maxCoeff(), box_.hi.cwiseAbs().maxCoeff());
  box_.lo.array() -= pad;
  box_.hi.array() += pad;
}

bool InsideTest::inside(const Vec3& p) const {
  if ((p.array() < box_.lo.array()).any() || (p.array() > box_.hi.array()).any()) return false;
  Votes votes(static_cast<int>(directions_.size()));
  std::vector<TriangleBvh::Hit> hits;
  std::vector<Crossing> crossings;
  for (const Vec3& d : directions_) {
    hits.clear();
    bvh_.ray_hits(p, d, -kInf, kInf, hits);
    crossings.clear();
    for (const TriangleBvh::Hit& h : hits)
      crossings.push_back(crossing(triangle_component_[h.triangle], h.t));
    votes.add_line(crossings);
    if (auto answer = votes.decided()) return *answer;
  }
  return false;  // unreachable: decided() answers once every line is in
}

float InsideTest::outside_fraction(const Vec3& a, const Vec3& b, int samples) const {
  if (samples < 1)
    throw std::invalid_argument("InsideTest::outside_fraction: samples must be >= 1, got " +
                                std::to_string(samples));
  // The samples in parallel: the joint stage tests one bone at a time.
  const int outside = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, samples, 1), 0,
      [&](const tbb::blocked_range<int>& r, int count) {
        for (int i = r.begin(); i != r.end(); ++i) {
          const float s = samples == 1 ? 0.0f : float(i) / float(samples - 1);
          count += !inside(a + s * (b - a));
        }
        return count;
      },
      std::plus<>());
  return float(outside) / float(samples);
}

std::vector<uint8_t> InsideTest::inside_many(std::span<const Vec3> points) const {
  std::vector<uint8_t> out(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 64), [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) out[i] = inside(points[i]);
  });
  return out;
}

bool reference_inside(const Mesh& mesh, const InsideTestOptions& options, const Vec3& p) {
  uint32_t count = 0;
  const std::vector<uint32_t> component = triangle_components(mesh, &count);
  const std::vector<Vec3> dirs = inside_test_directions(options.rays);
  Votes votes(static_cast<int>(dirs.size()));
  std::vector<Crossing> crossings;
  for (const Vec3& d : dirs) {
    const WatertightRay ray(p, d);
    crossings.clear();
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
      const Tri& v = mesh.triangles[t];
      if (auto h = ray.intersect(mesh.positions[v[0]], mesh.positions[v[1]], mesh.positions[v[2]],
                                 -kInf, kInf))
        crossings.push_back(crossing(component[t], static_cast<float>(h->t)));
    }
    votes.add_line(crossings);
  }
  return *votes.decided();
}

}  // namespace bodyskel
