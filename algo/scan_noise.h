// Scan noise: on a dense scan, vertex positions averaged with their neighbours' within a
// fixed fraction of the stature, before the method measures lengths along the surface.
//
// A scanner scatters vertices about the true surface by its noise whatever the mesh's
// spacing, so where the spacing is finer than the noise (the fingers of a 1M-triangle
// scan: ~0.4 mm edges under ~0.5 mm of noise) the surface zigzags, and every length
// measured along it grows with the density there: geodesic distances, and the isolines'
// lengths by up to 1.7x on the fingers against 1.1x on the forearm. The wrist is the
// isoline narrowest relative to the hand before it, so the bias moved it: the seven real
// models split to 0.9-1.8M triangles with normal noise of 0.03 % of their height
// (scripts/dense_scan.py) lost 0.18 % of mean core error against the same meshes without
// noise, mostly at wrists and elbows.
//
// Each pass moves every vertex to the weighted mean of itself (weight 1) and its one-ring
// neighbours, a neighbour at distance d weighing (1 - (d / radius)^2)^2 and nothing beyond
// radius. A vertex's own noise averages away, a shape many edges across barely moves, and
// an edge longer than radius does not count. A modelled character is no scan: a mesh
// whose median edge, and the edge its triangle count gives a body's surface, are at least
// max_median_edge of stature (the MakeHuman models' 27k triangles: 0.004 and 0.007) is
// left exactly as it is, since its few short edges are details (straps, seams, a face),
// not noise; smoothed, the 6.8k-triangle q_adventurer's moved its shoulders by 0.14 % of
// its diagonal. Heavy noise widens the radius (ScanNoiseOptions::noise_radius).
#pragma once

#include "core/mesh.h"

namespace bodyskel {

struct ScanNoiseOptions {
  // The weights' support, a fraction of stature. Default 0.004 (7 mm on a 1.75 m body:
  // a body scanner's noise is 0.5-2 mm). Measured 2026-12-13, mean core error of the real
  // models made dense scans (scripts/dense_scan.py) without -> with smoothing: 1.3-1.7M
  // triangles, noise 0.03 % of height 1.54 -> 1.37 %; noise 0.1 % 1.93 -> 1.42 %; 0.2-0.45M
  // triangles, noise 0.05 % 1.52 -> 1.35 %; no noise 1.36 -> 1.36 %; a generated archive of
  // 0.3-0.7M-triangle bodies with every artefact 1.02 -> 0.97 %, ten noise-free 1M-triangle
  // generated bodies 0.91 -> 0.94 %. 0.003 / 0.005 gave 1.60 / 1.36 % at noise 0.1 %, and
  // 0.95 % for the 1M bodies at 0.005.
  float radius = 0.004f;
  // Meshes whose median edge (one edge per triangle, sampled) and count edge (below) are
  // both at least this fraction of stature are left as they are. Default 0.003: the dense
  // scans above have median edges of 0.0007-0.0029, the real models 0.004-0.034, the
  // generator's 100k-triangle bodies 0.004 (count edge 0.0037; 0.003 is ~150k
  // triangles). A mesh just under it is smoothed little anyway: its edges are most of
  // radius long.
  float max_median_edge = 0.003f;
  // Heavier noise (consumer sensors: 3-5 mm) lengthens the edges (to sqrt(e^2 + 2 sigma^2)
  // under noise sigma along the normals) past the 3 mm gate and past the radius, so that
  // nothing would be averaged. The gate therefore also takes the spacing the triangle
  // count gives a body's surface, and the radius grows to noise_radius times the noise
  // the edges show against that spacing. Default 8 (forced radii of 0.008 / 0.012 / 0.016
  // gave 1.53 / 1.45 / 1.39 % at noise 0.2 %). Measured 2026-12-25, the real models made
  // 0.9-1.8M-triangle scans (scripts/dense_scan.py), mean core error before -> after:
  // noise 0.2 % of height 2.00 -> 1.38 %; 0.3 % 6.49 -> 4.21 % (mh_male's facing reversed,
  // 19.8 %; the other six 1.01-2.71 %, all smoothed, none before); 0.1 % 1.27 -> 1.23 %;
  // 0.03 % 1.20 % and the same joints (the edges show less noise than radius /
  // noise_radius). Split to 0.4M and moved by isotropic noise: 0.1 % 1.37 -> 1.29, 0.2 %
  // 1.87 -> 1.59 %. Unchanged: the real models, a 1M-triangle generated body (the same
  // joints), ten 0.5M-triangle generated bodies with every artefact (0.87 -> 0.86 %).
  float noise_radius = 8.0f;
  // Passes. Default 2: each divides a vertex's own noise by about sqrt(valence + 1).
  uint32_t passes = 2;
};

// Smooths `mesh` in place when it is a dense scan (see above); returns whether it did.
// `adjacency` = vertex_adjacency(mesh). TBB-parallel over the vertices, each pass reading
// the previous pass's positions.
bool smooth_scan_noise(Mesh& mesh, const Csr& adjacency, float stature, const ScanNoiseOptions& options = {});

// The same one vertex at a time, the neighbours from the triangles themselves: the
// reference for tests.
bool smooth_scan_noise_reference(Mesh& mesh, float stature, const ScanNoiseOptions& options = {});

}  // namespace bodyskel
