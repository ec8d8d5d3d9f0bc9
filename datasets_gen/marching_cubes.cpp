#include "datasets_gen/marching_cubes.h"

#include "core/error.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace bodyskel {

float ScalarField::sample(const Aabb&, float, std::span<const Vec3> points, std::span<float> out) const {
  for (size_t i = 0; i < points.size(); ++i) out[i] = value(points[i]);
  return lipschitz();
}

namespace {

// ---- Cube numbering -------------------------------------------------------------------
// Corner c has coordinates (c & 1, c >> 1 & 1, c >> 2 & 1). Edge e = 4 * axis + u + 2 * v
// runs along `axis` from the corner with coordinate 0 there; (u, v) are its coordinates on
// the two other axes, in increasing axis order. Face f = 2 * axis + side.

constexpr std::array<int, 2> other_axes(int a) {
  return a == 0 ? std::array<int, 2>{1, 2} : a == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1};
}
constexpr int corner_coord(int c, int axis) { return (c >> axis) & 1; }
constexpr int edge_axis(int e) { return e / 4; }
// Offset of the edge's start corner from the cell's min corner, per axis.
constexpr std::array<int, 3> edge_offset(int e) {
  std::array<int, 3> o{0, 0, 0};
  auto oa = other_axes(edge_axis(e));
  o[oa[0]] = e & 1;
  o[oa[1]] = (e >> 1) & 1;
  return o;
}
constexpr int edge_start_corner(int e) {
  auto o = edge_offset(e);
  return o[0] | (o[1] << 1) | (o[2] << 2);
}
constexpr int edge_end_corner(int e) { return edge_start_corner(e) | (1 << edge_axis(e)); }
// The edge between two corners that differ in exactly one coordinate.
int edge_between(int c0, int c1) {
  int diff = c0 ^ c1;
  int axis = diff == 1 ? 0 : diff == 2 ? 1 : 2;
  int start = c0 & c1;
  auto oa = other_axes(axis);
  return 4 * axis + corner_coord(start, oa[0]) + 2 * corner_coord(start, oa[1]);
}
// The two faces an edge lies on.
std::array<int, 2> edge_faces(int e) {
  auto oa = other_axes(edge_axis(e));
  auto o = edge_offset(e);
  return {2 * oa[0] + o[oa[0]], 2 * oa[1] + o[oa[1]]};
}
bool share_face(int e0, int e1) {
  auto f0 = edge_faces(e0), f1 = edge_faces(e1);
  return f0[0] == f1[0] || f0[0] == f1[1] || f0[1] == f1[0] || f0[1] == f1[1];
}
// Corners of face f in its own cyclic order: (0,0), (1,0), (1,1), (0,1) on the two other
// axes in increasing order. Both cells sharing a face list the same grid points in the
// same order, which makes the decider below agree across the face.
std::array<int, 4> face_corners(int f) {
  int a = f / 2, s = f % 2;
  auto oa = other_axes(a);
  auto corner = [&](int u, int v) { return (s << a) | (u << oa[0]) | (v << oa[1]); };
  return {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
}

// ---- Cell triangulations, generated from the face rules --------------------------------
// Vertex ids in a triangulation: 0..11 = the vertex on that cube edge, 12 + k = the
// centroid of loop k (whose edges are centroid_edges[k]).
struct CellCase {
  uint8_t triangle_count = 0;
  uint8_t centroid_count = 0;
  std::array<std::array<uint8_t, 3>, 12> triangles{};
  std::array<uint16_t, 4> centroid_edges{};
};

struct CaseTable {
  // Index: corner-inside bits (bit c set = corner c has f < 0) | face decisions << 8,
  // where decision bit f (ambiguous faces only, else 0) = the face's two outside corners
  // connect across it.
  std::vector<CellCase> cases;
  std::array<uint8_t, 256> ambiguous_faces{};  // per corner case, bit f = face f ambiguous
};

CellCase build_case(int inside_bits, int decisions) {
  auto inside = [&](int c) { return (inside_bits >> c) & 1; };
  auto corner_pos = [](int c) -> Vec3 { return Vec3(corner_coord(c, 0), corner_coord(c, 1), corner_coord(c, 2)); };
  auto edge_mid = [&](int e) -> Vec3 { return 0.5f * (corner_pos(edge_start_corner(e)) + corner_pos(edge_end_corner(e))); };

  std::array<int, 12> next;
  next.fill(-1);
  std::array<int, 12> prev_count{};
  auto add_segment = [&](int e0, int e1, const Vec3& toward_outside, int face) {
    // Direction = t x n (t: in-face direction toward f > 0, n: outward face normal): the
    // loops then run counter-clockwise seen from outside the solid, so fans face outward.
    Vec3 n = Vec3::Zero();
    n[face / 2] = face % 2 ? 1.0f : -1.0f;
    Vec3 d = toward_outside.cross(n);
    if ((edge_mid(e1) - edge_mid(e0)).dot(d) < 0) std::swap(e0, e1);
    if (next[e0] != -1) throw std::logic_error("marching cubes table: edge with two outgoing segments");
    next[e0] = e1;
    ++prev_count[e1];
  };

  for (int f = 0; f < 6; ++f) {
    auto q = face_corners(f);
    std::array<int, 4> fe;  // fe[i] between q[i] and q[i+1]
    int crossings = 0;
    for (int i = 0; i < 4; ++i) {
      fe[i] = edge_between(q[i], q[(i + 1) % 4]);
      crossings += inside(q[i]) != inside(q[(i + 1) % 4]);
    }
    if (crossings == 2) {
      int ends[2], m = 0;
      Vec3 in_c = Vec3::Zero(), out_c = Vec3::Zero();
      int n_in = 0;
      for (int i = 0; i < 4; ++i) {
        if (inside(q[i]) != inside(q[(i + 1) % 4])) ends[m++] = fe[i];
        if (inside(q[i])) { in_c += corner_pos(q[i]); ++n_in; } else { out_c += corner_pos(q[i]); }
      }
      Vec3 t = out_c / float(4 - n_in) - in_c / float(n_in);
      add_segment(ends[0], ends[1], t, f);
    } else if (crossings == 4) {
      // Cut off the corners of the kind that does not connect across the face.
      bool outside_connected = (decisions >> f) & 1;
      for (int i = 0; i < 4; ++i) {
        bool corner_inside = inside(q[i]);
        if (corner_inside != outside_connected) continue;
        int e0 = fe[(i + 3) % 4], e1 = fe[i];
        Vec3 mid = 0.5f * (edge_mid(e0) + edge_mid(e1));
        Vec3 t = corner_inside ? Vec3(mid - corner_pos(q[i])) : Vec3(corner_pos(q[i]) - mid);
        add_segment(e0, e1, t, f);
      }
    }
  }

  CellCase out;
  std::array<bool, 12> seen{};
  for (int start = 0; start < 12; ++start) {
    if (next[start] == -1 || seen[start]) continue;
    std::vector<int> loop;
    for (int e = start; !seen[e]; e = next[e]) {
      if (next[e] == -1 || prev_count[e] != 1) throw std::logic_error("marching cubes table: open loop");
      seen[e] = true;
      loop.push_back(e);
    }
    if (loop.front() != start || next[loop.back()] != start) throw std::logic_error("marching cubes table: bad loop");
    const int n = static_cast<int>(loop.size());
    auto emit = [&](int a, int b, int c) {
      out.triangles[out.triangle_count++] = {uint8_t(a), uint8_t(b), uint8_t(c)};
    };
    int apex = -1;
    for (int k = 0; k < n && apex < 0 && n > 3; ++k) {
      bool ok = true;
      for (int j = 2; j <= n - 2 && ok; ++j) ok = !share_face(loop[k], loop[(k + j) % n]);
      if (ok) apex = k;
    }
    if (n == 3) {
      emit(loop[0], loop[1], loop[2]);
    } else if (apex >= 0) {
      for (int j = 1; j <= n - 2; ++j) emit(loop[apex], loop[(apex + j) % n], loop[(apex + j + 1) % n]);
    } else {
      int c = 12 + out.centroid_count;
      uint16_t mask = 0;
      for (int e : loop) mask |= uint16_t(1u << e);
      out.centroid_edges[out.centroid_count++] = mask;
      for (int j = 0; j < n; ++j) emit(c, loop[j], loop[(j + 1) % n]);
    }
  }
  for (int e = 0; e < 12; ++e) {
    bool crossing = inside(edge_start_corner(e)) != inside(edge_end_corner(e));
    if (crossing != seen[e]) throw std::logic_error("marching cubes table: crossing edge not on a loop");
  }
  return out;
}

const CaseTable& case_table() {
  static const CaseTable table = [] {
    CaseTable t;
    t.cases.resize(256 * 64);
    for (int c = 0; c < 256; ++c) {
      uint8_t amb = 0;
      for (int f = 0; f < 6; ++f) {
        auto q = face_corners(f);
        auto in = [&](int i) { return (c >> q[i]) & 1; };
        if (in(0) == in(2) && in(1) == in(3) && in(0) != in(1)) amb |= uint8_t(1u << f);
      }
      t.ambiguous_faces[c] = amb;
      for (int d = 0; d < 64; ++d) {
        if ((d & ~amb) != 0) continue;  // decisions only exist for ambiguous faces
        t.cases[c | (d << 8)] = build_case(c, d);
      }
    }
    return t;
  }();
  return table;
}

// Asymptotic decider on one face: do its two outside (f >= 0) corners connect? Values in
// face order; the saddle of the bilinear interpolant has the sign of the connected pair.
bool outside_connected(float a, float b, float c, float d) {
  double num = double(a) * double(c) - double(b) * double(d);
  double den = double(a) + double(c) - double(b) - double(d);
  double saddle = num / den;  // den != 0: a, c have one sign, b, d the other
  return saddle >= 0.0;
}

// Table key of a cell from its eight corner values (corner order as above).
int cell_key(const std::array<float, 8>& v, const CaseTable& table) {
  int bits = 0;
  for (int c = 0; c < 8; ++c) bits |= (v[c] < 0.0f) << c;
  uint8_t amb = table.ambiguous_faces[bits];
  int decisions = 0;
  for (int f = 0; f < 6; ++f) {
    if (!((amb >> f) & 1)) continue;
    auto q = face_corners(f);
    decisions |= outside_connected(v[q[0]], v[q[1]], v[q[2]], v[q[3]]) << f;
  }
  return bits | (decisions << 8);
}

Vec3 lattice_point(const McGrid& g, uint32_t i, uint32_t j, uint32_t k) {
  return Vec3(g.origin.x() + g.cell * float(i), g.origin.y() + g.cell * float(j), g.origin.z() + g.cell * float(k));
}

// The vertex on the grid edge from lattice corner `lo` along `axis`, with values v0 at lo
// and v1 at the other end (one negative, one not). Every path computes it this way.
Vec3 edge_vertex(const McGrid& g, std::array<uint32_t, 3> lo, int axis, float v0, float v1, float min_t) {
  float t = v0 / (v0 - v1);
  t = std::clamp(t, min_t, 1.0f - min_t);
  Vec3 p = lattice_point(g, lo[0], lo[1], lo[2]);
  p[axis] += t * g.cell;
  return p;
}

Vec3 centroid_vertex(const McGrid& g, std::array<uint32_t, 3> cell, const std::array<float, 8>& v,
                     uint16_t edges, float min_t) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int e = 0; e < 12; ++e) {
    if (!((edges >> e) & 1)) continue;
    auto o = edge_offset(e);
    std::array<uint32_t, 3> lo{cell[0] + o[0], cell[1] + o[1], cell[2] + o[2]};
    sum += edge_vertex(g, lo, edge_axis(e), v[edge_start_corner(e)], v[edge_end_corner(e)], min_t);
    ++n;
  }
  return sum / float(n);
}

void check_options(const MarchingCubesOptions& o) {
  if (!(o.min_edge_fraction >= 0.0f && o.min_edge_fraction < 0.5f))
    throw InputError("marching cubes options", "min_edge_fraction must be in [0, 0.5)");
}

// Value that field samples must reproduce exactly: a corner next to a negative one along a
// grid edge is at most L * cell (and the decider and interpolation read only such corners).
float exact_threshold(const ScalarField& f, float cell) { return 1.5f * f.lipschitz() * cell; }

}  // namespace

McGrid grid_for(const ScalarField& field, float cell) {
  if (!(cell > 0.0f) || !std::isfinite(cell))
    throw InputError("marching cubes options", "cell size must be positive and finite, got " + std::to_string(cell));
  Aabb b = field.bounds();
  if (!(b.lo.allFinite() && b.hi.allFinite()) || (b.hi.array() < b.lo.array()).any())
    throw InputError("marching cubes", "field bounds are empty or not finite");
  McGrid g;
  g.cell = cell;
  g.origin = b.lo - Vec3::Constant(1.5f * cell);
  for (int a = 0; a < 3; ++a) {
    double n = std::ceil((double(b.hi[a]) - b.lo[a]) / cell + 3.0);
    n = std::ceil(n / kBlockCells) * kBlockCells;  // whole blocks
    if (n > double(1u << 20))
      throw InputError("marching cubes options", "cell size " + std::to_string(cell) + " gives " +
                                                     std::to_string(uint64_t(n)) + " cells on an axis",
                       "use a larger cell");
    g.cells[a] = static_cast<uint32_t>(n);
  }
  return g;
}

// ---- Fast path --------------------------------------------------------------------------
namespace {

constexpr uint32_t kB = kBlockCells;
constexpr uint32_t kC = kB + 1;                 // corners per block axis
constexpr uint32_t kSuper = 4;                  // blocks per super-block axis (coarse skip test)
constexpr uint32_t kExternal = 1u << 31;        // triangle reference into a neighbour block

struct BlockMesh {
  std::vector<Vec3> positions;      // edge vertices (slot order), then centroids
  std::vector<uint16_t> edge_slots; // slot of each edge vertex, ascending
  std::vector<Tri> triangles;       // local indices, or kExternal | nb << 12 | slot
};

uint32_t slot_of(uint32_t i, uint32_t j, uint32_t k, int axis) { return ((k * kB + j) * kB + i) * 3 + axis; }

class FastMc {
 public:
  FastMc(const ScalarField& f, const MarchingCubesOptions& o)
      : field_(f), opt_(o), grid_(grid_for(f, o.cell)), table_(case_table()),
        exact_(exact_threshold(f, o.cell)) {
    for (int a = 0; a < 3; ++a) nb_[a] = grid_.cells[a] / kB;
  }

  Mesh run(MarchingCubesStats* stats) {
    std::vector<uint64_t> active = find_active_blocks();
    const size_t nblocks = size_t(nb_[0]) * nb_[1] * nb_[2];
    std::vector<int32_t> slot_of_block(nblocks, -1);
    for (size_t s = 0; s < active.size(); ++s) slot_of_block[active[s]] = int32_t(s);

    std::vector<BlockMesh> meshes(active.size());
    tbb::parallel_for(size_t(0), active.size(), [&](size_t s) { mesh_block(active[s], meshes[s]); });

    std::vector<uint64_t> voff(active.size() + 1, 0), toff(active.size() + 1, 0);
    for (size_t s = 0; s < active.size(); ++s) {
      voff[s + 1] = voff[s] + meshes[s].positions.size();
      toff[s + 1] = toff[s] + meshes[s].triangles.size();
    }
    if (voff.back() >= (uint64_t(1) << 32) || toff.back() >= (uint64_t(1) << 32))
      throw InputError("marching cubes", "more than 2^32 vertices or triangles", "use a larger cell");
    Mesh mesh;
    mesh.positions.resize(voff.back());
    mesh.triangles.resize(toff.back());
    tbb::parallel_for(size_t(0), active.size(), [&](size_t s) {
      const BlockMesh& bm = meshes[s];
      std::copy(bm.positions.begin(), bm.positions.end(), mesh.positions.begin() + voff[s]);
      auto [bx, by, bz] = block_coords(active[s]);
      for (size_t t = 0; t < bm.triangles.size(); ++t) {
        Tri out;
        for (int c = 0; c < 3; ++c) {
          uint32_t r = bm.triangles[t][c];
          if (!(r & kExternal)) {
            out[c] = uint32_t(voff[s] + r);
            continue;
          }
          uint32_t nb = (r >> 12) & 7, slot = r & 0xfff;
          uint64_t nbi = block_index(bx + (nb & 1), by + ((nb >> 1) & 1), bz + ((nb >> 2) & 1));
          int32_t ns = slot_of_block[nbi];
          const BlockMesh& other = meshes[ns];
          auto it = std::lower_bound(other.edge_slots.begin(), other.edge_slots.end(), uint16_t(slot));
          out[c] = uint32_t(voff[ns] + (it - other.edge_slots.begin()));
        }
        mesh.triangles[toff[s] + t] = out;
      }
    });
    if (stats) {
      stats->grid = grid_;
      stats->blocks = nblocks;
      stats->active_blocks = active.size();
      stats->field_samples = samples_;
    }
    return mesh;
  }

 private:
  std::array<uint32_t, 3> block_coords(uint64_t b) const {
    return {uint32_t(b % nb_[0]), uint32_t((b / nb_[0]) % nb_[1]), uint32_t(b / (uint64_t(nb_[0]) * nb_[1]))};
  }
  uint64_t block_index(uint32_t x, uint32_t y, uint32_t z) const {
    return (uint64_t(z) * nb_[1] + y) * nb_[0] + x;
  }

  // Lattice box [lo, lo + n] (in corners) as a world box.
  Aabb corner_box(std::array<uint32_t, 3> lo, uint32_t n) const {
    Aabb b;
    b.extend(lattice_point(grid_, lo[0], lo[1], lo[2]));
    b.extend(lattice_point(grid_, lo[0] + n, lo[1] + n, lo[2] + n));
    return b;
  }

  // Can the field vanish in the box of n cells starting at lattice corner lo?
  bool may_contain_surface(std::array<uint32_t, 3> lo, uint32_t n) const {
    Aabb box = corner_box(lo, n);
    Vec3 c = box.center();
    float v;
    float lip = field_.sample(box, exact_, std::span<const Vec3>(&c, 1), std::span<float>(&v, 1));
    samples_ += 1;
    float radius = 0.5f * box.diagonal();
    return std::abs(v) <= lip * radius * 1.001f + 1e-6f * radius;
  }

  std::vector<uint64_t> find_active_blocks() const {
    std::array<uint32_t, 3> ns;
    for (int a = 0; a < 3; ++a) ns[a] = (nb_[a] + kSuper - 1) / kSuper;
    const size_t nsuper = size_t(ns[0]) * ns[1] * ns[2];
    std::vector<std::vector<uint64_t>> found(nsuper);
    tbb::parallel_for(size_t(0), nsuper, [&](size_t s) {
      uint32_t sx = uint32_t(s % ns[0]), sy = uint32_t((s / ns[0]) % ns[1]), sz = uint32_t(s / (size_t(ns[0]) * ns[1]));
      if (!may_contain_surface({sx * kSuper * kB, sy * kSuper * kB, sz * kSuper * kB}, kSuper * kB)) return;
      for (uint32_t z = sz * kSuper; z < std::min(nb_[2], (sz + 1) * kSuper); ++z)
        for (uint32_t y = sy * kSuper; y < std::min(nb_[1], (sy + 1) * kSuper); ++y)
          for (uint32_t x = sx * kSuper; x < std::min(nb_[0], (sx + 1) * kSuper); ++x)
            if (may_contain_surface({x * kB, y * kB, z * kB}, kB)) found[s].push_back(block_index(x, y, z));
    });
    std::vector<uint64_t> active;
    for (auto& f : found) active.insert(active.end(), f.begin(), f.end());
    std::sort(active.begin(), active.end());
    return active;
  }

  void mesh_block(uint64_t b, BlockMesh& out) const {
    auto [bx, by, bz] = block_coords(b);
    const std::array<uint32_t, 3> base{bx * kB, by * kB, bz * kB};
    std::array<Vec3, kC * kC * kC> pts;
    std::array<float, kC * kC * kC> val;
    for (uint32_t k = 0; k < kC; ++k)
      for (uint32_t j = 0; j < kC; ++j)
        for (uint32_t i = 0; i < kC; ++i)
          pts[(k * kC + j) * kC + i] = lattice_point(grid_, base[0] + i, base[1] + j, base[2] + k);
    field_.sample(corner_box(base, kB), exact_, pts, val);
    samples_ += pts.size();
    auto V = [&](uint32_t i, uint32_t j, uint32_t k) { return val[(k * kC + j) * kC + i]; };

    // Edge vertices owned by this block's cells, in slot order.
    std::array<int32_t, kB * kB * kB * 3> local;
    local.fill(-1);
    for (uint32_t k = 0; k < kB; ++k)
      for (uint32_t j = 0; j < kB; ++j)
        for (uint32_t i = 0; i < kB; ++i) {
          float v0 = V(i, j, k);
          std::array<float, 3> v1{V(i + 1, j, k), V(i, j + 1, k), V(i, j, k + 1)};
          for (int a = 0; a < 3; ++a) {
            if ((v0 < 0.0f) == (v1[a] < 0.0f)) continue;
            uint32_t slot = slot_of(i, j, k, a);
            local[slot] = int32_t(out.positions.size());
            out.edge_slots.push_back(uint16_t(slot));
            out.positions.push_back(edge_vertex(grid_, {base[0] + i, base[1] + j, base[2] + k}, a, v0, v1[a],
                                                opt_.min_edge_fraction));
          }
        }
    // (A block may own no vertex and still have cells whose crossings all lie on its
    // upper faces, owned by neighbours: no early exit here.)

    for (uint32_t k = 0; k < kB; ++k)
      for (uint32_t j = 0; j < kB; ++j)
        for (uint32_t i = 0; i < kB; ++i) {
          std::array<float, 8> v;
          for (int c = 0; c < 8; ++c) v[c] = V(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          int key = cell_key(v, table_);
          if ((key & 255) == 0 || (key & 255) == 255) continue;
          const CellCase& cc = table_.cases[key];
          std::array<uint32_t, 4> centroid_ref;
          for (int q = 0; q < cc.centroid_count; ++q) {
            centroid_ref[q] = uint32_t(out.positions.size());
            out.positions.push_back(centroid_vertex(grid_, {base[0] + i, base[1] + j, base[2] + k}, v,
                                                    cc.centroid_edges[q], opt_.min_edge_fraction));
          }
          for (int t = 0; t < cc.triangle_count; ++t) {
            Tri tri;
            for (int c = 0; c < 3; ++c) {
              int id = cc.triangles[t][c];
              if (id >= 12) {
                tri[c] = centroid_ref[id - 12];
                continue;
              }
              auto o = edge_offset(id);
              std::array<uint32_t, 3> owner{i + o[0], j + o[1], k + o[2]};
              uint32_t nb = 0;
              for (int a = 0; a < 3; ++a)
                if (owner[a] == kB) { nb |= 1u << a; owner[a] = 0; }
              uint32_t slot = slot_of(owner[0], owner[1], owner[2], edge_axis(id));
              tri[c] = nb ? (kExternal | (nb << 12) | slot) : uint32_t(local[slot]);
            }
            out.triangles.push_back(tri);
          }
        }
  }

  const ScalarField& field_;
  MarchingCubesOptions opt_;
  McGrid grid_;
  const CaseTable& table_;
  float exact_;
  std::array<uint32_t, 3> nb_;
  mutable std::atomic<uint64_t> samples_{0};
};

}  // namespace

Mesh marching_cubes(const ScalarField& field, const MarchingCubesOptions& options, MarchingCubesStats* stats) {
  check_options(options);
  FastMc mc(field, options);
  return mc.run(stats);
}

// ---- Reference --------------------------------------------------------------------------
Mesh marching_cubes_reference(const ScalarField& field, const MarchingCubesOptions& options) {
  check_options(options);
  const McGrid g = grid_for(field, options.cell);
  const CaseTable& table = case_table();
  const uint64_t nx = g.cells[0] + 1ull, ny = g.cells[1] + 1ull, nz = g.cells[2] + 1ull;
  if (nx * ny * nz > (uint64_t(1) << 28))
    throw InputError("marching cubes reference", "grid too large for the dense reference", "use a larger cell");
  auto idx = [&](uint64_t i, uint64_t j, uint64_t k) { return (k * ny + j) * nx + i; };
  std::vector<float> val(nx * ny * nz);
  for (uint32_t k = 0; k < nz; ++k)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i) val[idx(i, j, k)] = field.value(lattice_point(g, i, j, k));

  Mesh mesh;
  std::vector<uint32_t> edge_vertex_id(val.size() * 3, UINT32_MAX);
  auto vertex_on = [&](uint32_t i, uint32_t j, uint32_t k, int a) {
    uint32_t& id = edge_vertex_id[idx(i, j, k) * 3 + a];
    if (id == UINT32_MAX) {
      std::array<uint32_t, 3> hi{i, j, k};
      hi[a] += 1;
      id = mesh.vertex_count();
      mesh.positions.push_back(edge_vertex(g, {i, j, k}, a, val[idx(i, j, k)], val[idx(hi[0], hi[1], hi[2])],
                                           options.min_edge_fraction));
    }
    return id;
  };
  for (uint32_t k = 0; k < g.cells[2]; ++k)
    for (uint32_t j = 0; j < g.cells[1]; ++j)
      for (uint32_t i = 0; i < g.cells[0]; ++i) {
        std::array<float, 8> v;
        for (int c = 0; c < 8; ++c) v[c] = val[idx(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
        int key = cell_key(v, table);
        if ((key & 255) == 0 || (key & 255) == 255) continue;
        const CellCase& cc = table.cases[key];
        std::array<uint32_t, 4> centroid_id;
        for (int q = 0; q < cc.centroid_count; ++q) {
          centroid_id[q] = mesh.vertex_count();
          mesh.positions.push_back(centroid_vertex(g, {i, j, k}, v, cc.centroid_edges[q], options.min_edge_fraction));
        }
        for (int t = 0; t < cc.triangle_count; ++t) {
          Tri tri;
          for (int c = 0; c < 3; ++c) {
            int id = cc.triangles[t][c];
            if (id >= 12) {
              tri[c] = centroid_id[id - 12];
            } else {
              auto o = edge_offset(id);
              tri[c] = vertex_on(i + o[0], j + o[1], k + o[2], edge_axis(id));
            }
          }
          mesh.triangles.push_back(tri);
        }
      }
  return mesh;
}

}  // namespace bodyskel
