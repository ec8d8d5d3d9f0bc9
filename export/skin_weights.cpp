#include "export/skin_weights.h"

#include "core/error.h"
#include "core/segment.h"
#include "export/vertex_clustering.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace bodyskel {

namespace {

constexpr int kInfluenceCount = 16;  // joints with a child

bool in_chain(Part p, Joint j) {
  const auto chain = limb_chain(p);
  return std::find(chain.begin(), chain.end(), j) != chain.end();
}

// Whether bone b belongs to part p: a limb owns the bones ending in its chain, the torso
// all others (and so also chest -> shoulder and pelvis -> hip, which the limbs share).
bool bone_in_part(const Bone& b, Part p) {
  if (p != Part::Torso) return in_chain(p, b.tail);
  for (int q = 1; q < kPartCount; ++q) {
    const auto chain = limb_chain(static_cast<Part>(q));
    if (std::find(chain.begin() + 1, chain.end(), b.tail) != chain.end()) return false;
  }
  return true;
}

struct BoneTables {
  std::vector<Bone> all;
  std::vector<Bone> per_part[kPartCount];
  bool allowed[kPartCount][kJointCount] = {};
  std::array<int, kJointCount> column{};  // Joint -> influence column, -1 for leaves
  std::array<Joint, kInfluenceCount> influence{};

  BoneTables() {
    column.fill(-1);
    for (int j = 0; j < kJointCount; ++j)
      if (auto parent = joint_parent(static_cast<Joint>(j))) all.push_back({*parent, static_cast<Joint>(j)});
    int next = 0;
    for (int j = 0; j < kJointCount; ++j)
      for (const Bone& b : all)
        if (b.head == static_cast<Joint>(j)) {
          influence[next] = b.head;
          column[j] = next++;
          break;
        }
    for (int p = 0; p < kPartCount; ++p) {
      for (const Bone& b : all)
        if (bone_in_part(b, static_cast<Part>(p))) {
          per_part[p].push_back(b);
          allowed[p][static_cast<int>(b.head)] = true;
        }
    }
    // The torso may follow the limb roots where it meets the limbs (by diffusion only: no
    // torso vertex has a limb bone as its nearest bone).
    for (int q = 1; q < kPartCount; ++q)
      allowed[static_cast<int>(Part::Torso)][static_cast<int>(limb_chain(static_cast<Part>(q))[0])] = true;
  }
};

const BoneTables& tables() {
  static const BoneTables t;
  return t;
}

// Unrelated parts (two different limbs) share no Laplacian edge and no weights.
bool parts_related(uint8_t a, uint8_t b) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  return a == b || a == torso || b == torso || a == kNoPart || b == kNoPart;
}


struct NearestBone {
  Joint head = Joint::Pelvis;
  float distance = std::numeric_limits<float>::infinity();
};

NearestBone nearest_bone(const Vec3& p, uint8_t part, const JointPositions& joints) {
  NearestBone best;
  for (const Bone& b : part_bones(part)) {
    const float d = nearest_on_segment(p, joints[b.head], joints[b.tail]).distance;
    if (d < best.distance) best = {b.head, d};
  }
  return best;
}

std::vector<NearestBone> nearest_bones(std::span<const Vec3> positions, std::span<const uint8_t> labels,
                                       const JointPositions& joints) {
  std::vector<NearestBone> out(positions.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, positions.size()), [&](const auto& r) {
    for (size_t v = r.begin(); v != r.end(); ++v)
      out[v] = nearest_bone(positions[v], labels.empty() ? kNoPart : labels[v], joints);
  });
  return out;
}

using Heat = Eigen::Matrix<double, Eigen::Dynamic, kInfluenceCount, Eigen::RowMajor>;

// Solves (L + M H) W = M H P on `mesh` (labels per vertex or empty): row v of the result
// holds the heat of every influence joint at v.
Heat solve_bone_heat(const Mesh& mesh, std::span<const uint8_t> labels, const JointPositions& joints,
                     const SkinWeightOptions& options, float min_distance) {
  const uint32_t n = mesh.vertex_count();
  const auto label = [&](uint32_t v) { return labels.empty() ? kNoPart : labels[v]; };
  const std::vector<NearestBone> nearest = nearest_bones(mesh.positions, labels, joints);

  // Cotangent stiffness matrix. Negative cotangents (obtuse angles) are clamped to 0 so
  // the operator keeps the maximum principle (weights stay in [0, 1]) on the slivers
  // that scans and clustered copies are full of; huge ones are capped for conditioning.
  constexpr double kMaxCot = 1e3;
  std::vector<double> area(n, 0.0);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(mesh.triangles.size() * 6 + n);
  std::vector<double> diagonal(n, 0.0);
  for (const Tri& f : mesh.triangles) {
    const Vec3d p[3] = {mesh.positions[f[0]].cast<double>(), mesh.positions[f[1]].cast<double>(),
                        mesh.positions[f[2]].cast<double>()};
    const double double_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(double_area > 0.0)) continue;
    for (int k = 0; k < 3; ++k) area[f[k]] += double_area / 6.0;
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = f[(k + 1) % 3], j = f[(k + 2) % 3];
      if (!parts_related(label(i), label(j))) continue;
      const Vec3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double w = 0.5 * std::clamp(a.dot(b) / a.cross(b).norm(), 0.0, kMaxCot);
      if (w == 0.0) continue;
      entries.emplace_back(i, j, -w);
      entries.emplace_back(j, i, -w);
      diagonal[i] += w;
      diagonal[j] += w;
    }
  }
  // Unreferenced or degenerate-only vertices have no area; a small floor keeps them
  // pinned to their nearest bone instead of making the system singular.
  double total_area = 0.0;
  for (double a : area) total_area += a;
  const double area_floor = 1e-9 * std::max(total_area / std::max<uint32_t>(n, 1), 1e-300);

  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, kInfluenceCount);
  const BoneTables& t = tables();
  const double min_d2 = static_cast<double>(min_distance) * min_distance;
  for (uint32_t v = 0; v < n; ++v) {
    const double d2 = std::max(static_cast<double>(nearest[v].distance) * nearest[v].distance, min_d2);
    const double mh = std::max(area[v], area_floor) * options.heat_constant / d2;
    entries.emplace_back(v, v, diagonal[v] + mh);
    rhs(v, t.column[static_cast<int>(nearest[v].head)]) = mh;
  }
  Eigen::SparseMatrix<double> system(n, n);
  system.setFromTriplets(entries.begin(), entries.end());
  entries = {};

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(system);
  if (cholesky.info() != Eigen::Success)
    throw Error("compute_skin_weights: the bone-heat system (" + std::to_string(n) +
                " vertices) could not be factorised; try a larger heat_constant");
  Eigen::MatrixXd solved(n, kInfluenceCount);
  tbb::parallel_for(0, kInfluenceCount, [&](int c) {
    if (rhs.col(c).isZero()) {  // no vertex has this joint's bone nearest: no heat anywhere
      solved.col(c).setZero();
      return;
    }
    solved.col(c) = cholesky.solve(rhs.col(c));
  });
  return solved;
}

// Up to 4 allowed influences, largest first, normalised. False (and nothing written) when
// the heat of every allowed joint is zero.
bool pick_influences(const double* heat, uint8_t part, float min_weight,
                     std::array<uint8_t, 4>& joint, std::array<float, 4>& weight) {
  const BoneTables& t = tables();
  std::array<std::pair<double, int>, kInfluenceCount> cand;
  int count = 0;
  for (int c = 0; c < kInfluenceCount; ++c)
    if (part_allows_joint(part, t.influence[c]) && heat[c] > 0.0) cand[count++] = {heat[c], c};
  const int keep = std::min(count, 4);
  std::partial_sort(cand.begin(), cand.begin() + keep, cand.begin() + count,
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double sum = 0.0;
  for (int k = 0; k < keep; ++k) sum += cand[k].first;
  int used = 0;
  double kept_sum = 0.0;
  for (int k = 0; k < keep; ++k)
    if (k == 0 || cand[k].first >= min_weight * sum) {
      kept_sum += cand[k].first;
      ++used;
    }
  if (used == 0 || !(kept_sum > 0.0)) return false;
  joint.fill(0);
  weight.fill(0.0f);
  float rest = 0.0f;
  for (int k = 1; k < used; ++k) {
    joint[k] = static_cast<uint8_t>(t.influence[cand[k].second]);
    weight[k] = static_cast<float>(cand[k].first / kept_sum);
    rest += weight[k];
  }
  // The largest takes the rounding, so the float weights sum to 1 as closely as floats can.
  joint[0] = static_cast<uint8_t>(t.influence[cand[0].second]);
  weight[0] = 1.0f - rest;
  return true;
}

void rigid_influence(Joint j, std::array<uint8_t, 4>& joint, std::array<float, 4>& weight) {
  joint = {static_cast<uint8_t>(j), 0, 0, 0};
  weight = {1.0f, 0.0f, 0.0f, 0.0f};
}

// Barycentric coordinates of the point of triangle (a, b, c) closest to p.
Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const float denom = va + vb + vc;
  if (!(denom > 0)) return {1, 0, 0};  // degenerate triangle: its first corner
  const float v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

}  // namespace

std::span<const Bone> skeleton_bones() { return tables().all; }

bool is_influence_joint(Joint j) { return tables().column[static_cast<int>(j)] >= 0; }

std::span<const Bone> part_bones(uint8_t part) {
  if (part == kNoPart) return tables().all;
  return tables().per_part[part];
}

bool part_allows_joint(uint8_t part, Joint j) {
  if (part == kNoPart) return is_influence_joint(j);
  return tables().allowed[part][static_cast<int>(j)];
}

SkinWeights compute_skin_weights(const RigInput& rig, const SkinWeightOptions& options) {
  check_rig_input(rig, "compute_skin_weights");
  if (!(options.heat_constant > 0.0) || options.coarse_vertices == 0)
    throw Error("compute_skin_weights: heat_constant must be > 0 and coarse_vertices >= 1");
  const Mesh& mesh = *rig.mesh;
  const uint32_t n = mesh.vertex_count();
  SkinWeights out;
  out.joint.resize(n);
  out.weight.resize(n);
  if (n == 0) return out;
  const float min_distance = 1e-3f * std::max(bounds(mesh).diagonal(), 1e-30f);
  const auto finish = [&](uint32_t v, const double* heat) {
    const uint8_t part = vertex_part_of(rig, v);
    if (!pick_influences(heat, part, options.min_weight, out.joint[v], out.weight[v]))
      rigid_influence(nearest_bone(mesh.positions[v], part, rig.joints).head, out.joint[v], out.weight[v]);
  };

  if (n <= options.max_solve_vertices) {
    const Heat heat = solve_bone_heat(mesh, rig.vertex_part, rig.joints, options, min_distance);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n), [&](const auto& r) {
      for (uint32_t v = r.begin(); v != r.end(); ++v) finish(v, heat.row(v).data());
    });
    return out;
  }

  const ClusteredMesh coarse = cluster_vertices(mesh, rig.vertex_part, options.coarse_vertices);
  const std::span<const uint8_t> coarse_labels =
      rig.vertex_part.empty() ? std::span<const uint8_t>() : std::span<const uint8_t>(coarse.label);
  const Heat heat = solve_bone_heat(coarse.mesh, coarse_labels, rig.joints, options, min_distance);
  const Csr around = vertex_triangles(coarse.mesh);
  // Each vertex takes the heat at its closest point on the coarse triangles around its
  // cluster (among those whose corners are all related to its part).
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n), [&](const auto& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v) {
      const uint32_t c = coarse.cluster_of[v];
      const uint8_t part = vertex_part_of(rig, v);
      const Vec3& p = mesh.positions[v];
      Eigen::Matrix<double, 1, kInfluenceCount> value = heat.row(c);
      float best = std::numeric_limits<float>::infinity();
      for (uint32_t t : around.row(c)) {
        const Tri& f = coarse.mesh.triangles[t];
        if (!coarse_labels.empty() && !std::all_of(f.begin(), f.end(), [&](uint32_t u) {
              return parts_related(part, coarse.label[u]);
            }))
          continue;
        const Vec3& a = coarse.mesh.positions[f[0]];
        const Vec3& b = coarse.mesh.positions[f[1]];
        const Vec3& q = coarse.mesh.positions[f[2]];
        const Vec3 bary = closest_barycentric(p, a, b, q);
        const float d = (bary.x() * a + bary.y() * b + bary.z() * q - p).squaredNorm();
        if (d < best) {
          best = d;
          value = bary.x() * heat.row(f[0]) + bary.y() * heat.row(f[1]) + bary.z() * heat.row(f[2]);
        }
      }
      finish(v, value.data());
    }
  });
  return out;
}

SkinWeights compute_rigid_skin_weights(const RigInput& rig) {
  check_rig_input(rig, "compute_rigid_skin_weights");
  const Mesh& mesh = *rig.mesh;
  SkinWeights out;
  out.joint.resize(mesh.vertex_count());
  out.weight.resize(mesh.vertex_count());
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, mesh.vertex_count()), [&](const auto& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v)
      rigid_influence(nearest_bone(mesh.positions[v], vertex_part_of(rig, v), rig.joints).head,
                      out.joint[v], out.weight[v]);
  });
  return out;
}

}  // namespace bodyskel
