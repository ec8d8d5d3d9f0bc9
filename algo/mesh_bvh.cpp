#include "algo/mesh_bvh.h"

#include "algo/triangle_queries.h"
#include "core/error.h"
#include "core/radix_sort.h"

#include <tbb/blocked_range.h>
#include <tbb/concurrent_vector.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace bodyskel {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Below these sizes a node is built (or binned) by one thread: task overhead would
// outweigh the work.
constexpr uint32_t kParallelBuildMin = 4096;
constexpr uint32_t kParallelBinMin = 1u << 16;
// Past this depth SAH gives way to splits by count, which halve the node: the depth,
// and so the traversal stacks, stay bounded on pathological inputs.
constexpr int kMaxSahDepth = 48;
constexpr int kStackSize = 128;
// SAH costs of one node visit and one triangle test, relative.
constexpr float kTraversalCost = 1.0f;
constexpr float kTriangleCost = 1.0f;

float half_area(const Aabb& b) {
  const Vec3 e = b.extent();
  return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
}

Aabb merged(Aabb a, const Aabb& b) {
  a.lo = a.lo.cwiseMin(b.lo);
  a.hi = a.hi.cwiseMax(b.hi);
  return a;
}

struct BuildNode {
  Aabb box;
  uint32_t index = 0;  // leaf: first id; interior: first of its two children
  uint32_t count = 0;  // leaf: triangles; interior: 0
};

// Bounds of a node's triangles and of their centroids.
struct NodeBounds {
  Aabb box, centroids;
  void add(const NodeBounds& o) {
    box = merged(box, o.box);
    centroids = merged(centroids, o.centroids);
  }
};

constexpr int kMaxBins = 64;

// SAH bins of the three axes. Only the first `n` of each axis are used, and only those
// are initialised: nodes are many and small, so clearing all 64 would dominate.
struct Bins {
  struct Bin {
    Vec3 lo, hi;  // Eigen leaves these uninitialised by default
    uint32_t count;
  };
  Bin bin[3][kMaxBins];
  int n;
  explicit Bins(int bins) : n(bins) {
    for (auto& axis : bin)
      for (int i = 0; i < n; ++i) axis[i] = {Vec3::Constant(kInf), Vec3::Constant(-kInf), 0};
  }
  void add(const Bins& o) {
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < n; ++i) {
        bin[k][i].lo = bin[k][i].lo.cwiseMin(o.bin[k][i].lo);
        bin[k][i].hi = bin[k][i].hi.cwiseMax(o.bin[k][i].hi);
        bin[k][i].count += o.bin[k][i].count;
      }
  }
};

// A triangle as the builder sees it: padded box and id, moved (not indexed) while
// partitioning, so every pass over a node reads memory in order.
struct PrimRef {
  Vec3 lo;
  uint32_t id;
  Vec3 hi;
  Vec3 centroid() const { return 0.5f * (lo + hi); }
};

TriangleBvh::Node to_node(const Aabb& box, uint32_t index, uint32_t count) {
  TriangleBvh::Node n;
  for (int k = 0; k < 3; ++k) {
    n.lo[k] = box.lo[k];
    n.hi[k] = box.hi[k];
  }
  n.index = index;
  n.count = count;
  return n;
}

class Builder {
 public:
  Builder(const Mesh& mesh, const BvhOptions& options, float pad)
      : options_(options), refs_(mesh.triangle_count()) {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, mesh.triangle_count(), 4096),
                      [&](const auto& r) {
                        for (uint32_t t = r.begin(); t != r.end(); ++t) {
                          Aabb b;
                          for (uint32_t v : mesh.triangles[t]) b.extend(mesh.positions[v]);
                          refs_[t] = {b.lo - Vec3::Constant(pad), t, b.hi + Vec3::Constant(pad)};
                        }
                      });
  }

  void build() {
    if (refs_.empty()) return;
    nodes_.grow_by(1);
    const uint32_t n = static_cast<uint32_t>(refs_.size());
    build_node(0, 0, n, 0, bounds_of(0, n));
  }

  // Depth-first renumbering: makes the layout independent of task scheduling and puts
  // each left child right after its parent.
  std::vector<TriangleBvh::Node> flatten() const {
    std::vector<TriangleBvh::Node> out;
    if (nodes_.empty()) return out;
    out.reserve(nodes_.size());
    struct Item {
      uint32_t build, parent;
    };
    std::vector<Item> stack{{0, UINT32_MAX}};
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const BuildNode& b = nodes_[it.build];
      const uint32_t f = static_cast<uint32_t>(out.size());
      out.push_back(to_node(b.box, b.count ? b.index : 0, b.count));
      if (it.parent != UINT32_MAX) out[it.parent].index = f;
      if (b.count == 0) {
        stack.push_back({b.index + 1, f});
        stack.push_back({b.index, UINT32_MAX});
      }
    }
    return out;
  }

  // Triangle ids in leaf order.
  std::vector<uint32_t> leaf_ids() const {
    std::vector<uint32_t> ids(refs_.size());
    tbb::parallel_for(size_t(0), refs_.size(), [&](size_t i) { ids[i] = refs_[i].id; });
    return ids;
  }

 private:
  NodeBounds bounds_of(uint32_t begin, uint32_t end) const {
    auto body = [&](uint32_t b, uint32_t e, NodeBounds acc) {
      Vec3 lo = acc.box.lo, hi = acc.box.hi, clo = acc.centroids.lo, chi = acc.centroids.hi;
      for (uint32_t i = b; i < e; ++i) {
        const PrimRef& r = refs_[i];
        lo = lo.cwiseMin(r.lo);
        hi = hi.cwiseMax(r.hi);
        const Vec3 c = r.centroid();
        clo = clo.cwiseMin(c);
        chi = chi.cwiseMax(c);
      }
      return NodeBounds{{lo, hi}, {clo, chi}};
    };
    if (end - begin < kParallelBinMin) return body(begin, end, {});
    return tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, kParallelBinMin / 4), NodeBounds{},
        [&](const auto& r, NodeBounds acc) { return body(r.begin(), r.end(), acc); },
        [](NodeBounds a, const NodeBounds& b) {
          a.add(b);
          return a;
        });
  }

  // Bin index of centroid c along axis k; the same formula decides the partition.
  struct Binning {
    Vec3 lo, scale;
    int bins;
    int bin(const Vec3& c, int k) const {
      return std::clamp(static_cast<int>((c[k] - lo[k]) * scale[k]), 0, bins - 1);
    }
  };

  // Fills bins (constructed for g.bins) from refs[begin, end).
  void bin_all(const Binning& g, uint32_t begin, uint32_t end, Bins& bins) const {
    auto body = [&](uint32_t b, uint32_t e, Bins& acc) {
      for (uint32_t i = b; i < e; ++i) {
        const PrimRef& r = refs_[i];
        const Vec3 c = r.centroid();
        for (int k = 0; k < 3; ++k) {
          Bins::Bin& bin = acc.bin[k][g.bin(c, k)];
          bin.lo = bin.lo.cwiseMin(r.lo);
          bin.hi = bin.hi.cwiseMax(r.hi);
          ++bin.count;
        }
      }
    };
    if (end - begin < kParallelBinMin) return body(begin, end, bins);
    bins = tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, kParallelBinMin / 4), bins,
        [&](const auto& r, Bins acc) {
          body(r.begin(), r.end(), acc);
          return acc;
        },
        [](Bins a, const Bins& b) {
          a.add(b);
          return a;
        });
  }

  struct Split {
    int axis = -1;
    int bin = 0;  // left side: bins [0, bin)
    float cost = kInf;
  };

  Split best_sah_split(const Binning& g, const Bins& bins, float parent_area) const {
    Split best;
    std::array<float, kMaxBins> right_area;
    std::array<uint32_t, kMaxBins> right_count;
    for (int k = 0; k < 3; ++k) {
      if (!(g.scale[k] > 0)) continue;
      Aabb acc;
      uint32_t cnt = 0;
      for (int i = g.bins - 1; i > 0; --i) {
        acc.lo = acc.lo.cwiseMin(bins.bin[k][i].lo);
        acc.hi = acc.hi.cwiseMax(bins.bin[k][i].hi);
        cnt += bins.bin[k][i].count;
        right_area[i] = half_area(acc);
        right_count[i] = cnt;
      }
      acc = Aabb{};
      cnt = 0;
      for (int i = 1; i < g.bins; ++i) {
        acc.lo = acc.lo.cwiseMin(bins.bin[k][i - 1].lo);
        acc.hi = acc.hi.cwiseMax(bins.bin[k][i - 1].hi);
        cnt += bins.bin[k][i - 1].count;
        if (cnt == 0 || right_count[i] == 0) continue;
        const float cost =
            kTraversalCost +
            kTriangleCost * (half_area(acc) * float(cnt) + right_area[i] * float(right_count[i])) /
                parent_area;
        if (cost < best.cost) best = {k, i, cost};
      }
    }
    return best;
  }

  void make_leaf(uint32_t node, uint32_t begin, uint32_t end) {
    nodes_[node].index = begin;
    nodes_[node].count = end - begin;
  }

  // Orders refs[begin, end) so the lower half (by centroid along the longest centroid
  // axis) comes first; returns the middle.
  uint32_t median_split(uint32_t begin, uint32_t end, const Aabb& centroids) {
    int axis;
    centroids.extent().maxCoeff(&axis);
    const uint32_t mid = begin + (end - begin) / 2;
    // Ties broken by id so the order, and so the tree, is deterministic.
    std::nth_element(refs_.begin() + begin, refs_.begin() + mid, refs_.begin() + end,
                     [&](const PrimRef& a, const PrimRef& b) {
                       const float ca = a.lo[axis] + a.hi[axis], cb = b.lo[axis] + b.hi[axis];
                       return ca < cb || (ca == cb && a.id < b.id);
                     });
    return mid;
  }

  // Reorders refs[begin, end) so those with left(ref) come first (deterministically),
  // returning the split point; the bounds of both sides are collected on the way, which
  // saves the children a pass over their triangles.
  template <typename Left>
  uint32_t partition(uint32_t begin, uint32_t end, Left left, NodeBounds& lb, NodeBounds& rb) {
    Vec3 llo = lb.box.lo, lhi = lb.box.hi, lclo = lb.centroids.lo, lchi = lb.centroids.hi;
    Vec3 rlo = rb.box.lo, rhi = rb.box.hi, rclo = rb.centroids.lo, rchi = rb.centroids.hi;
    auto add = [](const PrimRef& r, Vec3& lo, Vec3& hi, Vec3& clo, Vec3& chi) {
      lo = lo.cwiseMin(r.lo);
      hi = hi.cwiseMax(r.hi);
      const Vec3 c = r.centroid();
      clo = clo.cwiseMin(c);
      chi = chi.cwiseMax(c);
    };
    uint32_t i = begin, j = end;
    for (;;) {
      while (i < j && left(refs_[i])) add(refs_[i++], llo, lhi, lclo, lchi);
      while (i < j && !left(refs_[j - 1])) add(refs_[--j], rlo, rhi, rclo, rchi);
      if (i == j) break;
      std::swap(refs_[i], refs_[j - 1]);
      add(refs_[i++], llo, lhi, lclo, lchi);
      add(refs_[--j], rlo, rhi, rclo, rchi);
    }
    lb = {{llo, lhi}, {lclo, lchi}};
    rb = {{rlo, rhi}, {rclo, rchi}};
    return i;
  }

  // Builds the subtree of refs[begin, end), whose bounds are nb, into nodes_[node].
  void build_node(uint32_t node, uint32_t begin, uint32_t end, int depth, const NodeBounds& nb) {
    nodes_[node].box = nb.box;
    const uint32_t n = end - begin;
    const uint32_t max_leaf = static_cast<uint32_t>(options_.max_leaf_triangles);
    if (n == 1) return make_leaf(node, begin, end);

    uint32_t mid = 0;
    NodeBounds lb, rb;
    const bool sah = options_.split == BvhSplit::Sah && depth < kMaxSahDepth;
    if (!sah && n <= max_leaf) return make_leaf(node, begin, end);
    Split s;
    Binning g{nb.centroids.lo, Vec3::Zero(), options_.sah_bins};
    if (sah) {
      const Vec3 ext = nb.centroids.extent();
      for (int k = 0; k < 3; ++k)
        // The factor below 1 keeps the largest centroid inside the last bin.
        g.scale[k] = ext[k] > 0 ? float(g.bins) * (1.0f - 1e-6f) / ext[k] : 0.0f;
      Bins bins(g.bins);
      bin_all(g, begin, end, bins);
      s = best_sah_split(g, bins, half_area(nb.box));
      if (n <= max_leaf && !(s.cost < kTriangleCost * float(n))) return make_leaf(node, begin, end);
    }
    if (s.axis >= 0) {
      mid = partition(
          begin, end, [&](const PrimRef& r) { return g.bin(r.centroid(), s.axis) < s.bin; }, lb,
          rb);
    } else {
      // Median split, or SAH found no plane (all centroids coincide): split by count.
      mid = median_split(begin, end, nb.centroids);
      lb = bounds_of(begin, mid);
      rb = bounds_of(mid, end);
    }

    const uint32_t left = static_cast<uint32_t>(nodes_.grow_by(2) - nodes_.begin());
    nodes_[node].index = left;
    nodes_[node].count = 0;
    if (n >= kParallelBuildMin) {
      tbb::parallel_invoke([&] { build_node(left, begin, mid, depth + 1, lb); },
                           [&] { build_node(left + 1, mid, end, depth + 1, rb); });
    } else {
      build_node(left, begin, mid, depth + 1, lb);
      build_node(left + 1, mid, end, depth + 1, rb);
    }
  }

  const BvhOptions& options_;
  std::vector<PrimRef> refs_;
  tbb::concurrent_vector<BuildNode> nodes_;
};

// Morton codes: this many bits an axis, a 1024^3 grid over the mesh's box (a 1M-triangle
// body scan has about one triangle an occupied cell).
constexpr int kMortonBits = 10;
constexpr uint32_t kMortonCells = 1u << kMortonBits;
// Subtrees over at most this many triangles are built by one task each.
constexpr uint32_t kMortonTaskTriangles = 1u << 14;

// The low 10 bits of v moved to every third bit (bit i to bit 3i).
uint32_t spread_bits(uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

// Linear BVH: triangles sorted by the Morton code of their centroids (the centre of their
// vertices' box), then split top-down where the highest differing code bit of a range
// flips. A range whose codes are all equal is coded again on its own centroids' box and
// sorted (a few far outliers cannot squeeze the rest into one cell); a small one, one
// whose centroids coincide, or one deeper than kMaxCodeDepth splits at its middle (the
// last bounds the depth). The top of the tree is split serially into subtrees of at most
// kMortonTaskTriangles, one task each. A task first finds its splits (and so its node
// count); once every task's place in the depth-first layout is known, it replays them,
// writing its nodes in place and merging boxes bottom-up from the leaves, so each
// triangle is read once after the sort. The layout is the same on any number of threads.
class MortonBuilder {
 public:
  MortonBuilder(const Mesh& mesh, const BvhOptions& options, const Aabb& box, float pad)
      : mesh_(mesh), pad_(pad), max_leaf_(static_cast<uint32_t>(options.max_leaf_triangles)) {
    const uint32_t n = mesh.triangle_count();
    if (n == 0) return;
    keys_.resize(n);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096), [&](const auto& r) {
      const MortonGrid grid(box);
      for (uint32_t t = r.begin(); t != r.end(); ++t) keys_[t] = uint64_t(grid.code(centroid(t))) << 32 | t;
    });
    // Stable on keys made in triangle order: equal codes stay in triangle order.
    radix_sort_bits(keys_, 32, 3 * kMortonBits);

    std::vector<Task> tasks;
    const Child root = plan_top(0, n, 0, tasks);
    tbb::parallel_for(size_t(0), tasks.size(), [&](size_t k) {
      Task& t = tasks[k];
      t.nodes = plan_subtree(t.begin, t.end, t.depth, t.splits);
    });
    uint32_t total = 0;
    lay_out(root, tasks, total);
    nodes_.resize(total);
    tbb::parallel_for(size_t(0), tasks.size(), [&](size_t k) {
      Task& t = tasks[k];
      const uint32_t* split = t.splits.data();
      uint32_t next = t.base;
      t.box = build_subtree(t.begin, t.end, split, next);
    });
    top_box(root, tasks);
  }

  std::vector<TriangleBvh::Node> take_nodes() { return std::move(nodes_); }
  // Triangle ids in leaf order.
  std::vector<uint32_t> leaf_ids() const {
    std::vector<uint32_t> ids(keys_.size());
    tbb::parallel_for(size_t(0), keys_.size(), [&](size_t i) { ids[i] = static_cast<uint32_t>(keys_[i]); });
    return ids;
  }

 private:
  // Past this depth ranges split at their middle: depth <= 64 + 32, within kStackSize.
  static constexpr int kMaxCodeDepth = 64;
  // Ranges of equal codes over this many triangles are coded again (smaller ones split
  // at the middle): at 5M triangles a body has 1-3 a cell, and coding those again would
  // read the mesh for every one.
  static constexpr uint32_t kRecodeMinTriangles = 32;

  // Cells of a box: kMortonCells an axis.
  struct MortonGrid {
    Vec3 lo, scale;
    explicit MortonGrid(const Aabb& b) : lo(b.lo) {
      const Vec3 ext = b.extent();
      for (int k = 0; k < 3; ++k) {
        // The factor below 1 keeps the largest coordinate in the last cell. An extent so
        // small that the scale overflows (below ~1e-35) leaves the axis out.
        scale[k] = ext[k] > 0 ? float(kMortonCells) * (1.0f - 1e-6f) / ext[k] : 0.0f;
        if (!std::isfinite(scale[k])) scale[k] = 0;
      }
    }
    uint32_t code(const Vec3& c) const {
      uint32_t code = 0;
      for (int k = 0; k < 3; ++k) {
        const float cell = std::clamp((c[k] - lo[k]) * scale[k], 0.0f, float(kMortonCells - 1));
        code |= spread_bits(static_cast<uint32_t>(cell)) << k;
      }
      return code;
    }
  };

  // A subtree built by one task: its range, its splits in depth-first order, its node
  // count, where its nodes start and its box.
  struct Task {
    uint32_t begin, end;
    int depth;
    std::vector<uint32_t> splits;
    uint32_t nodes = 0, base = 0;
    Aabb box;
  };
  // A child in the serially split top of the tree: a top node or a task.
  struct Child {
    bool task;
    uint32_t index;
  };
  struct TopNode {
    Child left, right;
    uint32_t position = 0;
  };

  Aabb triangle_box(uint32_t t) const {
    Aabb b;
    for (uint32_t v : mesh_.triangles[t]) b.extend(mesh_.positions[v]);
    return b;
  }
  Vec3 centroid(uint32_t t) const {
    const Aabb b = triangle_box(t);
    return 0.5f * (b.lo + b.hi);
  }
  static uint32_t code_of(uint64_t key) { return static_cast<uint32_t>(key >> 32); }

  // Where keys[begin, end) (more than one leaf's worth) splits; may reorder the range.
  uint32_t split(uint32_t begin, uint32_t end, int depth) {
    const uint32_t middle = begin + (end - begin) / 2;
    if (depth >= kMaxCodeDepth) return middle;
    if (code_of(keys_[begin]) == code_of(keys_[end - 1])) {
      // A few triangles in one cell are as good as together, whatever the split.
      if (end - begin <= kRecodeMinTriangles) return middle;
      Aabb box;
      for (uint32_t i = begin; i < end; ++i) box.extend(centroid(static_cast<uint32_t>(keys_[i])));
      if (!(box.extent().array() > 0).any()) return middle;
      const MortonGrid grid(box);
      for (uint32_t i = begin; i < end; ++i) {
        const auto t = static_cast<uint32_t>(keys_[i]);
        keys_[i] = uint64_t(grid.code(centroid(t))) << 32 | t;
      }
      std::sort(keys_.begin() + begin, keys_.begin() + end);
      if (code_of(keys_[begin]) == code_of(keys_[end - 1])) return middle;
    }
    // The range's codes share every bit above the highest differing one, so those with
    // that bit clear come first.
    const uint32_t bit = 1u << (31 - std::countl_zero(code_of(keys_[begin]) ^ code_of(keys_[end - 1])));
    return static_cast<uint32_t>(std::partition_point(keys_.begin() + begin, keys_.begin() + end,
                                                      [&](uint64_t k) { return !(code_of(k) & bit); }) -
                                 keys_.begin());
  }

  Child plan_top(uint32_t begin, uint32_t end, int depth, std::vector<Task>& tasks) {
    if (end - begin <= kMortonTaskTriangles) {
      tasks.push_back({begin, end, depth, {}, 0, 0, {}});
      return {true, static_cast<uint32_t>(tasks.size() - 1)};
    }
    const uint32_t mid = split(begin, end, depth);
    const auto self = static_cast<uint32_t>(top_.size());
    top_.emplace_back();
    const Child left = plan_top(begin, mid, depth + 1, tasks);
    const Child right = plan_top(mid, end, depth + 1, tasks);
    top_[self].left = left;
    top_[self].right = right;
    return {false, self};
  }

  // Splits keys[begin, end) down to leaves, appending the split points depth-first;
  // returns the subtree's node count. (Splitting may reorder keys, so the splits are
  // found once and replayed by build_subtree.)
  uint32_t plan_subtree(uint32_t begin, uint32_t end, int depth, std::vector<uint32_t>& splits) {
    if (end - begin <= max_leaf_) return 1;
    const uint32_t mid = split(begin, end, depth);
    splits.push_back(mid);
    const uint32_t left = plan_subtree(begin, mid, depth + 1, splits);
    return 1 + left + plan_subtree(mid, end, depth + 1, splits);
  }

  // Positions of the top nodes and tasks in depth-first order from `next`.
  void lay_out(const Child& c, std::vector<Task>& tasks, uint32_t& next) {
    if (c.task) {
      tasks[c.index].base = next;
      next += tasks[c.index].nodes;
      return;
    }
    TopNode& t = top_[c.index];
    t.position = next++;
    lay_out(t.left, tasks, next);
    lay_out(t.right, tasks, next);
  }
  uint32_t position(const Child& c, const std::vector<Task>& tasks) const {
    return c.task ? tasks[c.index].base : top_[c.index].position;
  }

  // Writes the subtree of keys[begin, end) at nodes_[next...] (depth-first), taking its
  // split points from `split`; returns its box.
  Aabb build_subtree(uint32_t begin, uint32_t end, const uint32_t*& split, uint32_t& next) {
    const uint32_t self = next++;
    Aabb box;
    if (end - begin <= max_leaf_) {
      for (uint32_t i = begin; i < end; ++i) box = merged(box, triangle_box(static_cast<uint32_t>(keys_[i])));
      box.lo.array() -= pad_;
      box.hi.array() += pad_;
      nodes_[self] = to_node(box, begin, end - begin);
      return box;
    }
    const uint32_t mid = *split++;
    const Aabb left = build_subtree(begin, mid, split, next);
    const uint32_t right = next;
    box = merged(left, build_subtree(mid, end, split, next));
    nodes_[self] = to_node(box, right, 0);
    return box;
  }

  // Writes the top nodes once their tasks are built; returns the child's box.
  Aabb top_box(const Child& c, const std::vector<Task>& tasks) {
    if (c.task) return tasks[c.index].box;
    const TopNode& t = top_[c.index];
    const Aabb box = merged(top_box(t.left, tasks), top_box(t.right, tasks));
    nodes_[t.position] = to_node(box, position(t.right, tasks), 0);
    return box;
  }

  const Mesh& mesh_;
  float pad_;
  uint32_t max_leaf_;
  std::vector<uint64_t> keys_;  // code << 32 | triangle, in Morton order (leaf order)
  std::vector<TopNode> top_;
  std::vector<TriangleBvh::Node> nodes_;
};

void validate(const Mesh& mesh, const BvhOptions& options) {
  if (options.max_leaf_triangles < 1 || options.max_leaf_triangles > 16)
    throw std::invalid_argument("BvhOptions::max_leaf_triangles must be in 1..16, got " +
                                std::to_string(options.max_leaf_triangles));
  if (options.sah_bins < 2 || options.sah_bins > 64)
    throw std::invalid_argument("BvhOptions::sah_bins must be in 2..64, got " +
                                std::to_string(options.sah_bins));
  const std::string where = mesh.meta.source_path.empty() ? "<mesh>" : mesh.meta.source_path;
  const uint32_t nv = mesh.vertex_count();
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (v >= nv)
        throw InputError(where,
                         "triangle " + std::to_string(t) + " references vertex " +
                             std::to_string(v) + " but the mesh has " + std::to_string(nv),
                         "load meshes with load_mesh, which drops such faces");
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (!mesh.positions[v].allFinite())
      throw InputError(where, "vertex " + std::to_string(v) + " has a non-finite coordinate",
                       "remove NaN/inf vertices before building the BVH");
}

// Box padding: a few float ulps of the largest coordinate of b (the mesh's bounds), so
// round-off in the slab test (and in the projected triangle test) never misses a triangle
// on a box face.
float box_padding(const Mesh& mesh, const Aabb& b) {
  if (mesh.positions.empty()) return 0;
  const float scale = std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
  return 1e-6f * std::max(scale, std::numeric_limits<float>::min());
}

// A ray's slab-test constants. Axes whose direction is (numerically) zero are tested
// by the origin's position alone, avoiding 0 * inf.
struct RayBox {
  Vec3 origin, inv;
  bool flat[3];
  RayBox(const Vec3& o, const Vec3& d) : origin(o) {
    for (int k = 0; k < 3; ++k) {
      inv[k] = 1.0f / d[k];
      flat[k] = !std::isfinite(inv[k]);
    }
  }
  // Entry t of the box within [t_min, t_max], or +inf when it is missed. The slab
  // interval is widened by a few ulps (as PBRT's robust slab test) so round-off never
  // rejects a box the ray grazes.
  [[gnu::always_inline]] float enter(const TriangleBvh::Node& n, float t_min, float t_max) const {
    float t_near = -kInf, t_far = kInf;
    for (int k = 0; k < 3; ++k) {
      if (flat[k]) {
        if (origin[k] < n.lo[k] || origin[k] > n.hi[k]) return kInf;
        continue;
      }
      const float t0 = (n.lo[k] - origin[k]) * inv[k], t1 = (n.hi[k] - origin[k]) * inv[k];
      t_near = std::max(t_near, std::min(t0, t1));
      t_far = std::min(t_far, std::max(t0, t1));
    }
    t_near = std::max(t_min, t_near - 4e-7f * std::abs(t_near));
    t_far = std::min(t_max, t_far + 4e-7f * std::abs(t_far));
    return t_near <= t_far ? t_near : kInf;
  }
};

float box_distance2(const TriangleBvh::Node& n, const Vec3& p) {
  float d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const float d = std::max({n.lo[k] - p[k], 0.0f, p[k] - n.hi[k]});
    d2 += d * d;
  }
  return d2;
}

// Lexicographic (t, triangle) order of hits: ties between coincident triangles are
// decided the same way in the BVH and in the reference.
bool before(double t, uint32_t tri, double best_t, uint32_t best_tri) {
  return t < best_t || (t == best_t && tri < best_tri);
}

bool hit_order(const TriangleBvh::Hit& a, const TriangleBvh::Hit& b) {
  return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
}

template <typename F>
void for_each_triangle_hit(const Mesh& mesh, const WatertightRay& ray, uint32_t tri, double t_min,
                           double t_max, F&& f) {
  const Tri& v = mesh.triangles[tri];
  if (auto h = ray.intersect(mesh.positions[v[0]], mesh.positions[v[1]], mesh.positions[v[2]],
                             t_min, t_max))
    f(*h);
}

bool usable_ray(const Vec3& origin, const Vec3& dir) {
  return origin.allFinite() && dir.allFinite() && !dir.isZero(0);
}

TriangleBvh::Hit to_hit(const RayTriangleHit& h, uint32_t tri) {
  return {static_cast<float>(h.t), tri, h.u, h.v};
}

}  // namespace

TriangleBvh::TriangleBvh(const Mesh& mesh, const BvhOptions& options) : mesh_(mesh) {
  validate(mesh, options);
  const Aabb box = bounds(mesh);
  const float pad = box_padding(mesh, box);
  if (options.split == BvhSplit::Morton) {
    MortonBuilder builder(mesh, options, box, pad);
    nodes_ = builder.take_nodes();
    ids_ = builder.leaf_ids();
    return;
  }
  Builder builder(mesh, options, pad);
  builder.build();
  nodes_ = builder.flatten();
  ids_ = builder.leaf_ids();
}

// Visits the leaves whose boxes the ray enters within [t_min, t_max], nearer child
// first. leaf(node, t_max) may lower t_max (closest-hit) and returns true to stop.
template <typename Leaf>
void TriangleBvh::traverse_ray(const Vec3& origin, const Vec3& dir, float t_min, float t_max,
                               Leaf&& leaf) const {
  if (nodes_.empty()) return;
  const RayBox rb(origin, dir);
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[kStackSize];
  int top = 0;
  const float t_root = rb.enter(nodes_[0], t_min, t_max);
  if (t_root == kInf) return;
  stack[top++] = {0, t_root};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t > t_max) continue;
    const Node& n = nodes_[e.node];
    if (n.count) {
      if (leaf(n, t_max)) return;
      continue;
    }
    const uint32_t l = e.node + 1, r = n.index;
    const float tl = rb.enter(nodes_[l], t_min, t_max), tr = rb.enter(nodes_[r], t_min, t_max);
    // Push the far child first so the near one is visited next.
    if (tl <= tr) {
      if (tr != kInf) stack[top++] = {r, tr};
      if (tl != kInf) stack[top++] = {l, tl};
    } else {
      if (tl != kInf) stack[top++] = {l, tl};
      stack[top++] = {r, tr};
    }
  }
}

std::optional<TriangleBvh::Hit> TriangleBvh::first_hit(const Vec3& origin, const Vec3& dir,
                                                       float t_max) const {
  if (!usable_ray(origin, dir) || !(t_max >= 0)) return std::nullopt;
  const WatertightRay ray(origin, dir);
  double best_t = std::numeric_limits<double>::infinity();
  uint32_t best_tri = UINT32_MAX;
  RayTriangleHit best{};
  traverse_ray(origin, dir, 0.0f, t_max, [&](const Node& n, float& t_cap) {
    for (uint32_t i = n.index; i < n.index + n.count; ++i) {
      const uint32_t tri = ids_[i];
      for_each_triangle_hit(mesh_, ray, tri, 0.0, t_max, [&](const RayTriangleHit& h) {
        if (before(h.t, tri, best_t, best_tri)) {
          best_t = h.t;
          best_tri = tri;
          best = h;
          // Boxes entered exactly at best_t may still hold a lower-index tie.
          t_cap = std::nextafter(static_cast<float>(h.t), kInf);
        }
      });
    }
    return false;
  });
  if (best_tri == UINT32_MAX) return std::nullopt;
  return to_hit(best, best_tri);
}

void TriangleBvh::ray_hits(const Vec3& origin, const Vec3& dir, float t_min, float t_max,
                           std::vector<Hit>& out) const {
  if (!usable_ray(origin, dir) || !(t_min <= t_max)) return;
  const WatertightRay ray(origin, dir);
  traverse_ray(origin, dir, t_min, t_max, [&](const Node& n, float&) {
    for (uint32_t i = n.index; i < n.index + n.count; ++i) {
      const uint32_t tri = ids_[i];
      for_each_triangle_hit(mesh_, ray, tri, t_min, t_max,
                            [&](const RayTriangleHit& h) { out.push_back(to_hit(h, tri)); });
    }
    return false;
  });
}

void TriangleBvh::all_hits(const Vec3& a, const Vec3& b, std::vector<Hit>& out) const {
  out.clear();
  ray_hits(a, b - a, 0.0f, 1.0f, out);
  std::sort(out.begin(), out.end(), hit_order);
}

bool TriangleBvh::segment_crosses_surface(const Vec3& a, const Vec3& b) const {
  const Vec3 dir = b - a;
  if (!usable_ray(a, dir)) return false;
  const WatertightRay ray(a, dir);
  bool found = false;
  traverse_ray(a, dir, 0.0f, 1.0f, [&](const Node& n, float&) {
    for (uint32_t i = n.index; i < n.index + n.count && !found; ++i)
      for_each_triangle_hit(mesh_, ray, ids_[i], 0.0, 1.0,
                            [&](const RayTriangleHit&) { found = true; });
    return found;
  });
  return found;
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3& p) const {
  Nearest best{kInf, UINT32_MAX, p};
  if (nodes_.empty() || !p.allFinite()) return best;
  float best_d2 = kInf;
  struct Entry {
    uint32_t node;
    float d2;
  };
  Entry stack[kStackSize];
  int top = 0;
  stack[top++] = {0, box_distance2(nodes_[0], p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > best_d2) continue;
    const Node& n = nodes_[e.node];
    if (n.count) {
      for (uint32_t i = n.index; i < n.index + n.count; ++i) {
        const uint32_t tri = ids_[i];
        const Tri& v = mesh_.triangles[tri];
        const Vec3 q = closest_point_on_triangle(p, mesh_.positions[v[0]], mesh_.positions[v[1]],
                                                 mesh_.positions[v[2]]);
        const float d2 = (q - p).squaredNorm();
        if (before(d2, tri, best_d2, best.triangle)) {
          best_d2 = d2;
          best.triangle = tri;
          best.point = q;
        }
      }
      continue;
    }
    const uint32_t l = e.node + 1, r = n.index;
    const float dl = box_distance2(nodes_[l], p), dr = box_distance2(nodes_[r], p);
    if (dl <= dr) {
      stack[top++] = {r, dr};
      stack[top++] = {l, dl};
    } else {
      stack[top++] = {l, dl};
      stack[top++] = {r, dr};
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

TriangleBvh::Stats TriangleBvh::stats() const {
  Stats s;
  s.nodes = static_cast<uint32_t>(nodes_.size());
  if (nodes_.empty()) return s;
  auto area = [](const Node& n) {
    Aabb b;
    b.lo = Vec3(n.lo[0], n.lo[1], n.lo[2]);
    b.hi = Vec3(n.hi[0], n.hi[1], n.hi[2]);
    return half_area(b);
  };
  const float root_area = area(nodes_[0]);
  struct Item {
    uint32_t node, depth;
  };
  std::vector<Item> stack{{0, 0}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const Node& n = nodes_[it.node];
    s.max_depth = std::max(s.max_depth, it.depth);
    const double rel = root_area > 0 ? area(n) / root_area : 1.0;
    if (n.count) {
      ++s.leaves;
      s.sah_cost += rel * kTriangleCost * n.count;
    } else {
      s.sah_cost += rel * kTraversalCost;
      stack.push_back({it.node + 1, it.depth + 1});
      stack.push_back({n.index, it.depth + 1});
    }
  }
  return s;
}

std::optional<TriangleBvh::Hit> reference_first_hit(const Mesh& mesh, const Vec3& origin,
                                                    const Vec3& dir, float t_max) {
  if (!usable_ray(origin, dir) || !(t_max >= 0)) return std::nullopt;
  const WatertightRay ray(origin, dir);
  std::optional<TriangleBvh::Hit> best;
  double best_t = std::numeric_limits<double>::infinity();
  for (uint32_t tri = 0; tri < mesh.triangle_count(); ++tri)
    for_each_triangle_hit(mesh, ray, tri, 0.0, t_max, [&](const RayTriangleHit& h) {
      if (before(h.t, tri, best_t, best ? best->triangle : UINT32_MAX)) {
        best_t = h.t;
        best = to_hit(h, tri);
      }
    });
  return best;
}

void reference_all_hits(const Mesh& mesh, const Vec3& a, const Vec3& b,
                        std::vector<TriangleBvh::Hit>& out) {
  out.clear();
  const Vec3 dir = b - a;
  if (!usable_ray(a, dir)) return;
  const WatertightRay ray(a, dir);
  for (uint32_t tri = 0; tri < mesh.triangle_count(); ++tri)
    for_each_triangle_hit(mesh, ray, tri, 0.0, 1.0,
                          [&](const RayTriangleHit& h) { out.push_back(to_hit(h, tri)); });
  std::sort(out.begin(), out.end(), hit_order);
}

TriangleBvh::Nearest reference_nearest(const Mesh& mesh, const Vec3& p) {
  TriangleBvh::Nearest best{kInf, UINT32_MAX, p};
  float best_d2 = kInf;
  for (uint32_t tri = 0; tri < mesh.triangle_count(); ++tri) {
    const Tri& v = mesh.triangles[tri];
    const Vec3 q = closest_point_on_triangle(p, mesh.positions[v[0]], mesh.positions[v[1]],
                                             mesh.positions[v[2]]);
    const float d2 = (q - p).squaredNorm();
    if (before(d2, tri, best_d2, best.triangle)) {
      best_d2 = d2;
      best.triangle = tri;
      best.point = q;
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace bodyskel
