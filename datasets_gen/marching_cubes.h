// Marching cubes of a scalar field on a regular grid, narrow-band and TBB-parallel, with a
// dense single-threaded reference beside it.
//
// Output is a closed, consistently oriented 2-manifold (every edge in exactly two
// triangles, once in each direction; every vertex a single fan; normals point to f > 0)
// whenever f > 0 on the grid's boundary, which the grid placement guarantees for a field
// whose surface lies inside ScalarField::bounds(). How:
//  - vertices live on grid edges and are shared by the (up to four) cells around an edge;
//  - each cube face is split into in/out regions by a rule that depends only on that
//    face's four corner values (the asymptotic decider: the saddle of the bilinear
//    interpolant decides whether diagonal corners connect), evaluated in the face's own
//    corner order, so the two cells sharing a face always agree;
//  - the face segments chain into closed loops per cell; a loop becomes a triangle fan,
//    never with a diagonal between two vertices of one cube face (such a diagonal would
//    lie in the face and could meet the neighbour's); a loop with no such fan gets a
//    vertex at its centroid instead.
// The 256 x 64 (corner signs x face decisions) cell triangulations are generated once from
// these rules, not typed in.
//
// Narrow band: the grid is cut into blocks of kBlockCells^3 cells; a block is meshed only
// if the field could vanish in it, judged from the value at its centre and a Lipschitz
// bound (|f(centre)| > L * half-diagonal means no zero inside). A field can make a block
// cheap by dropping far-away parts (see ScalarField::sample), so the cost grows with the
// surface area, not the volume.
//
// Deterministic: vertices and triangles come out in block order, cells in a block in
// x-fastest order, whatever the thread count.
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <span>

namespace bodyskel {

// f : R^3 -> R, negative inside the solid, positive outside; the surface is f = 0.
class ScalarField {
 public:
  virtual ~ScalarField() = default;

  // A box containing every point with f <= 0. The grid covers it with a margin.
  virtual Aabb bounds() const = 0;

  // The field at p: the definition every faster path must reproduce.
  virtual float value(const Vec3& p) const = 0;

  // A bound on |grad f| over all space (used to decide which values must be exact).
  virtual float lipschitz() const { return 1.0f; }

  // Values at `points`, all inside `region`, into `out` (same size). Contract: for every
  // point, out == value(p) bit for bit where value(p) < exact_below, and out >=
  // exact_below (so it has the same sign) elsewhere. Returns a bound on |grad| of the
  // function actually evaluated, valid on `region` (it is what decides block skipping).
  // The default evaluates value() at each point and returns lipschitz().
  virtual float sample(const Aabb& region, float exact_below, std::span<const Vec3> points,
                       std::span<float> out) const;
};

// The lattice: corner (i, j, k) sits at origin + cell * (i, j, k); cells[a] cells per axis.
struct McGrid {
  Vec3 origin = Vec3::Zero();
  float cell = 0.0f;
  std::array<uint32_t, 3> cells{0, 0, 0};
};

// Grid for a field: its bounds grown by 1.5 cells on every side, so the outermost
// lattice corners lie outside the surface. Throws InputError for a cell size that is not
// positive and finite, or a grid beyond 2^20 cells on an axis.
McGrid grid_for(const ScalarField& field, float cell);

struct MarchingCubesOptions {
  // Grid spacing in the field's units. Required (> 0); triangle count scales ~ 1/cell^2.
  float cell = 0.0f;
  // A vertex on a grid edge is kept at least this fraction of a cell away from both
  // corners, so no two vertices ever coincide (welding loaders would merge them and break
  // the manifold). Default 0.02: moves the surface by at most 2 % of a cell.
  float min_edge_fraction = 0.02f;
};

struct MarchingCubesStats {
  McGrid grid;
  uint64_t blocks = 0;             // blocks in the grid
  uint64_t active_blocks = 0;      // blocks meshed (the narrow band)
  uint64_t field_samples = 0;      // points the field was evaluated at
};

inline constexpr uint32_t kBlockCells = 8;  // cells per block edge

// Fast path: narrow band, parallel over blocks.
Mesh marching_cubes(const ScalarField& field, const MarchingCubesOptions& options,
                    MarchingCubesStats* stats = nullptr);

// Reference: every lattice corner through value(), one thread, one global edge table.
// Same grid, same cell triangulations, same vertex positions as the fast path (only the
// order of vertices and triangles differs); for tests on small grids.
Mesh marching_cubes_reference(const ScalarField& field, const MarchingCubesOptions& options);

}  // namespace bodyskel
