#include "algo/sssp.h"

#include "core/error.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

namespace bodyskel {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Throws unless g is a well-formed CSR with finite, non-negative weights: the bucket
// arithmetic of delta-stepping relies on relaxations never lowering a bucket index.
// Returns the largest weight (0 without edges).
float check_graph(const EdgeGraph& g, const char* who) {
  const std::string prefix = std::string(who) + ": malformed EdgeGraph: ";
  if (g.offsets.empty()) {
    if (!g.targets.empty() || !g.weights.empty())
      throw Error(prefix + "edges without offsets (offsets needs vertex_count() + 1 entries)");
    return 0.0f;
  }
  const size_t edges = g.targets.size();
  if (g.weights.size() != edges)
    throw Error(prefix + std::to_string(edges) + " targets but " + std::to_string(g.weights.size()) +
                " weights (one weight per target)");
  if (g.offsets.front() != 0 || g.offsets.back() != edges)
    throw Error(prefix + "offsets must start at 0 and end at targets.size() (" + std::to_string(edges) + ")");
  const uint32_t n = g.vertex_count();
  std::atomic<bool> bad_offsets{false}, bad_target{false}, bad_weight{false};
  const float max_weight = tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, n, 4096), 0.0f,
      [&](const tbb::blocked_range<uint32_t>& r, float top) {
        for (uint32_t v = r.begin(); v != r.end(); ++v) {
          const uint32_t lo = g.offsets[v], hi = g.offsets[v + 1];
          if (lo > hi || hi > edges) {
            bad_offsets.store(true, std::memory_order_relaxed);
            continue;
          }
          for (uint32_t e = lo; e < hi; ++e) {
            if (g.targets[e] >= n) bad_target.store(true, std::memory_order_relaxed);
            const float w = g.weights[e];
            if (!(w >= 0.0f) || !std::isfinite(w)) bad_weight.store(true, std::memory_order_relaxed);
            top = std::max(top, w);
          }
        }
        return top;
      },
      [](float a, float b) { return std::max(a, b); });
  if (bad_offsets) throw Error(prefix + "offsets are not non-decreasing");
  if (bad_target) throw Error(prefix + "a target is >= vertex_count() (" + std::to_string(n) + ")");
  if (bad_weight) throw Error(prefix + "a weight is negative, NaN or infinite (shortest paths need finite weights >= 0)");
  return max_weight;
}

void check_seeds(const EdgeGraph& g, std::span<const SsspSeed> seeds, const char* who) {
  const uint32_t n = g.vertex_count();
  for (const SsspSeed& s : seeds) {
    if (s.vertex >= n)
      throw Error(std::string(who) + ": source vertex " + std::to_string(s.vertex) + " out of range (graph has " +
                  std::to_string(n) + " vertices)");
    if (!(s.distance >= 0.0f) || !std::isfinite(s.distance))
      throw Error(std::string(who) + ": seed of vertex " + std::to_string(s.vertex) + " starts at distance " +
                  std::to_string(s.distance) + " (use a finite distance >= 0)");
  }
}

std::vector<SsspSeed> at_zero(std::span<const uint32_t> sources) {
  std::vector<SsspSeed> seeds;
  seeds.reserve(sources.size());
  for (uint32_t s : sources) seeds.push_back({s, 0.0f});
  return seeds;
}

// Lowers dist to nd if nd is smaller; true when this call lowered it. Distances are
// only ever lowered, so a failed compare-exchange re-reads a smaller value and the loop
// ends after at most a few tries.
inline bool atomic_lower(float& dist, float nd) {
  std::atomic_ref<float> ref(dist);
  float cur = ref.load(std::memory_order_relaxed);
  while (nd < cur)
    if (ref.compare_exchange_weak(cur, nd, std::memory_order_relaxed)) return true;
  return false;
}

// One delta-stepping run. Buckets are kept per thread, as a dense window of kWindow
// bucket bins starting at bucket `base_`, plus an overflow list for buckets beyond it;
// when the window is used up it is moved to the smallest overflow bucket. Entries carry
// the distance they were pushed with: an entry is live iff that is still the vertex's
// distance. That single test replaces the usual "bucket index of the current distance
// equals this bucket" check, so no second bucket expression can disagree with push().
class DeltaStepper {
 public:
  DeltaStepper(const EdgeGraph& g, float delta, float max_weight)
      : g_(g), delta_(delta), inv_delta_(1.0 / static_cast<double>(delta)), dist_(g.vertex_count(), kInf) {
    const uint32_t n = g.vertex_count();
    has_heavy_.assign(n, 0);
    if (max_weight <= delta) return;  // all edges light (the usual case on a mesh)
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t v = r.begin(); v != r.end(); ++v)
        for (uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
          if (g.weights[e] > delta_) {
            has_heavy_[v] = 1;
            break;
          }
    });
  }

  std::vector<float> run(std::span<const SsspSeed> seeds) {
    Bins& mine = locals_.local();
    if (seeds.empty()) return std::move(dist_);
    // The window starts at the lowest seed's bucket; later seeds go to theirs (or overflow).
    float lowest = kInf;
    for (const SsspSeed& s : seeds) lowest = std::min(lowest, s.distance);
    base_ = bucket_of(lowest);
    for (const SsspSeed& s : seeds)
      if (s.distance < dist_[s.vertex]) {
        dist_[s.vertex] = s.distance;
        push(mine, s.vertex, s.distance);
      }
    uint32_t slot = 0;  // current bucket = base_ + slot (the lowest seed's)
    for (;;) {
      while (gather(slot)) relax_frontier(slot, /*heavy=*/false);
      // Heavy edges once per bucket, from the final distances (Meyer & Sanders). Float
      // rounding may drop such a relaxation into this same bucket: then loop again.
      if (gather_settled()) {
        relax_frontier(slot, /*heavy=*/true);
        continue;
      }
      slot = next_nonempty(slot + 1);
      if (slot == kWindow) {
        if (!rebase()) break;
        slot = 0;
      }
    }
    return std::move(dist_);
  }

 private:
  static constexpr uint32_t kWindow = 128;   // dense buckets per window
  static constexpr size_t kSerialBelow = 512;  // frontier size under which one thread relaxes
  static constexpr size_t kFuseBelow = 1024;   // see relax_frontier()
  static constexpr uint64_t kMaxBucket = uint64_t(1) << 62;

  struct Entry {
    uint32_t vertex;
    float dist;
  };
  struct Bins {
    std::array<std::vector<Entry>, kWindow> bins;  // bins[b - base_]
    std::vector<Entry> overflow;                   // buckets >= base_ + kWindow
    std::vector<uint32_t> settled;                 // vertices with heavy edges seen in this bucket
    std::vector<Entry> fused;                      // scratch of relax_frontier()
  };

  // Monotone in d (so relaxations never move a vertex to an earlier bucket); in double
  // so that a tiny delta cannot overflow the index.
  uint64_t bucket_of(float d) const {
    const double q = static_cast<double>(d) * inv_delta_;
    return q < static_cast<double>(kMaxBucket) ? static_cast<uint64_t>(q) : kMaxBucket;
  }

  float load(uint32_t v) const {
    return std::atomic_ref<const float>(dist_[v]).load(std::memory_order_relaxed);
  }
  bool live(const Entry& e) const { return load(e.vertex) == e.dist; }

  void push(Bins& bins, uint32_t v, float d) const {
    const uint64_t off = bucket_of(d) - base_;  // >= current slot: relaxations never go down
    (off < kWindow ? bins.bins[off] : bins.overflow).push_back({v, d});
  }

  // Moves bucket `slot` of every thread into frontier_; false if it was empty.
  bool gather(uint32_t slot) {
    frontier_.clear();
    for (Bins& b : locals_) {
      frontier_.insert(frontier_.end(), b.bins[slot].begin(), b.bins[slot].end());
      b.bins[slot].clear();
    }
    return !frontier_.empty();
  }

  bool gather_settled() {
    frontier_.clear();
    for (Bins& b : locals_) {
      for (uint32_t v : b.settled) frontier_.push_back({v, 0.0f});
      b.settled.clear();
    }
    return !frontier_.empty();
  }

  uint32_t next_nonempty(uint32_t from) {
    for (uint32_t s = from; s < kWindow; ++s)
      for (const Bins& b : locals_)
        if (!b.bins[s].empty()) return s;
    return kWindow;
  }

  // Window used up: restart it at the smallest live overflow bucket, dropping stale
  // entries. False when nothing is left.
  bool rebase() {
    uint64_t lowest = std::numeric_limits<uint64_t>::max();
    for (Bins& b : locals_) {
      std::erase_if(b.overflow, [&](const Entry& e) { return !live(e); });
      for (const Entry& e : b.overflow) lowest = std::min(lowest, bucket_of(e.dist));
    }
    if (lowest == std::numeric_limits<uint64_t>::max()) return false;
    base_ = lowest;
    for (Bins& b : locals_) {
      spare_.swap(b.overflow);  // b.overflow is now empty (spare_ was)
      for (const Entry& e : spare_) push(b, e.vertex, e.dist);  // window or back to overflow
      spare_.clear();
    }
    return true;
  }

  // Light (heavy == false): relaxes the light edges of a live entry and remembers the
  // vertex if it also has heavy edges. Heavy: relaxes the heavy edges of a remembered
  // vertex from its current, final distance.
  void relax(Bins& bins, const Entry& entry, bool heavy) {
    const uint32_t u = entry.vertex;
    const float du = load(u);
    if (!heavy && du != entry.dist) return;  // superseded by a later push
    for (uint32_t e = g_.offsets[u]; e < g_.offsets[u + 1]; ++e) {
      const float w = g_.weights[e];
      if ((w > delta_) != heavy) continue;
      const uint32_t v = g_.targets[e];
      const float nd = du + w;
      if (atomic_lower(dist_[v], nd)) push(bins, v, nd);
    }
    if (!heavy && has_heavy_[u]) bins.settled.push_back(u);
  }

  void relax_frontier(uint32_t slot, bool heavy) {
    auto body = [&](size_t lo, size_t hi) {
      Bins& bins = locals_.local();
      for (size_t i = lo; i < hi; ++i) relax(bins, frontier_[i], heavy);
      if (heavy) return;
      // Bucket fusion: while this thread's own share of the current bucket stays small,
      // relax it right here rather than in another round over all threads.
      std::vector<Entry>& mine = bins.bins[slot];
      while (!mine.empty() && mine.size() < kFuseBelow) {
        bins.fused.swap(mine);
        for (const Entry& e : bins.fused) relax(bins, e, false);
        bins.fused.clear();
      }
    };
    if (frontier_.size() < kSerialBelow) {
      body(0, frontier_.size());
      return;
    }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frontier_.size(), kSerialBelow / 4),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
  }

  const EdgeGraph& g_;
  const float delta_;
  const double inv_delta_;
  std::vector<float> dist_;  // accessed through atomic_ref while threads relax
  std::vector<uint8_t> has_heavy_;
  tbb::enumerable_thread_specific<Bins> locals_;
  std::vector<Entry> frontier_;  // heavy phase: only .vertex is used
  std::vector<Entry> spare_;
  uint64_t base_ = 0;
};

}  // namespace

float EdgeGraph::mean_weight() const {
  if (weights.empty()) return 0.0f;
  // Deterministic split and order: the automatic delta is the same on every run.
  const double sum = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, weights.size(), 1 << 16), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        return std::accumulate(weights.begin() + r.begin(), weights.begin() + r.end(), acc);
      },
      std::plus<>());
  return static_cast<float>(sum / static_cast<double>(weights.size()));
}

EdgeGraph mesh_edge_graph(const Mesh& mesh, std::span<const uint8_t> keep) {
  const uint32_t n = mesh.vertex_count();
  if (!keep.empty() && keep.size() != n)
    throw Error("mesh_edge_graph: keep mask has " + std::to_string(keep.size()) + " entries, the mesh " +
                std::to_string(n) + " vertices (one flag per vertex, or empty for all)");
  const bool out_of_range = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, mesh.triangles.size(), 8192), false,
      [&](const tbb::blocked_range<size_t>& r, bool bad) {
        for (size_t t = r.begin(); t != r.end() && !bad; ++t) {
          const Tri& f = mesh.triangles[t];
          bad = f[0] >= n || f[1] >= n || f[2] >= n;
        }
        return bad;
      },
      std::logical_or<>());
  if (out_of_range)
    throw Error("mesh_edge_graph: a triangle index is >= the vertex count (" + std::to_string(n) +
                "); the mesh is corrupt");

  return mesh_edge_graph(mesh, vertex_adjacency(mesh), keep);
}

EdgeGraph mesh_edge_graph(const Mesh& mesh, const Csr& adj, std::span<const uint8_t> keep) {
  const uint32_t n = mesh.vertex_count();
  if (adj.rows() != n || (!keep.empty() && keep.size() != n))
    throw Error("mesh_edge_graph: adjacency or keep mask does not match the mesh's " + std::to_string(n) +
                " vertices");
  // Sorted unique neighbours; what is left is dropping self-loops (degenerate
  // triangles) and edges to dropped vertices, and the lengths.
  auto kept = [&](uint32_t v, uint32_t u) { return u != v && (keep.empty() || (keep[v] && keep[u])); };
  std::vector<uint32_t> degree(n);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v) {
      const auto row = adj.row(v);
      degree[v] = static_cast<uint32_t>(std::count_if(row.begin(), row.end(), [&](uint32_t u) { return kept(v, u); }));
    }
  });
  EdgeGraph g;
  g.offsets.assign(n + 1, 0);
  std::partial_sum(degree.begin(), degree.end(), g.offsets.begin() + 1);
  if (g.offsets[n] == adj.targets.size()) {
    g.targets = adj.targets;  // nothing dropped: rows are already final
  } else {
    g.targets.resize(g.offsets[n]);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t v = r.begin(); v != r.end(); ++v) {
        const auto row = adj.row(v);
        std::copy_if(row.begin(), row.end(), g.targets.begin() + g.offsets[v], [&](uint32_t u) { return kept(v, u); });
      }
    });
  }
  g.weights.resize(g.offsets[n]);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v)
      for (uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
        g.weights[e] = (mesh.positions[g.targets[e]] - mesh.positions[v]).norm();
  });
  return g;
}

std::vector<float> dijkstra(const EdgeGraph& g, std::span<const uint32_t> sources) {
  return dijkstra(g, at_zero(sources));
}

std::vector<float> dijkstra(const EdgeGraph& g, std::span<const SsspSeed> seeds) {
  check_graph(g, "dijkstra");
  check_seeds(g, seeds, "dijkstra");
  std::vector<float> dist(g.vertex_count(), kInf);
  using Item = std::pair<float, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (const SsspSeed& s : seeds)
    if (s.distance < dist[s.vertex]) {
      dist[s.vertex] = s.distance;
      heap.push({s.distance, s.vertex});
    }
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[u]) continue;  // stale: u was reached more cheaply since
    for (uint32_t e = g.offsets[u]; e < g.offsets[u + 1]; ++e) {
      const uint32_t v = g.targets[e];
      const float nd = d + g.weights[e];
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.push({nd, v});
      }
    }
  }
  return dist;
}

std::vector<float> delta_stepping(const EdgeGraph& g, std::span<const uint32_t> sources,
                                  const DeltaSteppingOptions& opt) {
  return delta_stepping(g, at_zero(sources), opt);
}

std::vector<float> delta_stepping(const EdgeGraph& g, std::span<const SsspSeed> seeds,
                                  const DeltaSteppingOptions& opt) {
  const float max_weight = check_graph(g, "delta_stepping");
  check_seeds(g, seeds, "delta_stepping");
  if (!(opt.delta >= 0.0f))
    throw Error("delta_stepping: delta is " + std::to_string(opt.delta) + " (use > 0, or 0 for automatic)");
  float delta = opt.delta;
  if (delta == 0.0f) {
    if (!(opt.delta_factor > 0.0f))
      throw Error("delta_stepping: delta_factor is " + std::to_string(opt.delta_factor) +
                  " (use > 0; the default is 3)");
    const float mean = g.mean_weight();
    // All weights 0 (or no edges): every delta gives the same single bucket.
    delta = mean > 0.0f ? opt.delta_factor * mean : 1.0f;
  }
  // Isolated: while this call waits on its own loops, its threads take no unrelated
  // task (such as a sibling part's whole SSSP) that would hold up this one.
  return tbb::this_task_arena::isolate([&] { return DeltaStepper(g, delta, max_weight).run(seeds); });
}

}  // namespace bodyskel
