#!/usr/bin/env python3
"""Turns a set of models with ground truth (../shared/datasets/real, or a generated set)
into dense scans: each mesh split 1:4 (edge midpoints) until it has at least --triangles,
then every vertex moved along its normal by a normal deviate of --noise times the
model's height. For the accuracy of the pipeline on dense, noisy surfaces of shapes the
generator did not make.

    python3 scripts/dense_scan.py ../shared/datasets/real out/dense --noise 0.0003
    build/bodyskel batch out/dense/inputs --out out/dense_pred
    python3 ../shared/tools/score.py --set out/dense/gt out/dense_pred

out/dense/inputs/<model>/mesh.ply (binary) is what is extracted; out/dense/gt/<model>/
holds the original mesh.obj and joints_gt.json (splitting moves no surface, so the
score's diagonal and the joints stay the original's). Standard library only.
"""
import argparse
import math
import os
import random
import shutil
import struct


def read_obj(path):
    """Vertices and triangles (0-based; polygons fanned) of an OBJ file."""
    verts, tris = [], []
    for line in open(path):
        if line.startswith('v '):
            verts.append([float(x) for x in line.split()[1:4]])
        elif line.startswith('f '):
            idx = [int(t.split('/')[0]) for t in line.split()[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            tris += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return verts, tris


def split(verts, tris):
    """Each triangle into four at its edges' midpoints (shared between neighbours)."""
    mid = {}

    def at(a, b):
        key = (a, b) if a < b else (b, a)
        if key not in mid:
            mid[key] = len(verts)
            verts.append([(p + q) / 2 for p, q in zip(verts[a], verts[b])])
        return mid[key]

    out = []
    for a, b, c in tris:
        ab, bc, ca = at(a, b), at(b, c), at(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return out


def add_noise(verts, tris, sigma, rnd):
    """Every vertex along its (area-weighted) normal by a normal deviate of sigma."""
    normals = [[0.0, 0.0, 0.0] for _ in verts]
    for t in tris:
        p, q, r = (verts[i] for i in t)
        u = [q[k] - p[k] for k in range(3)]
        v = [r[k] - p[k] for k in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        for i in t:
            for k in range(3):
                normals[i][k] += n[k]
    for p, n in zip(verts, normals):
        length = math.sqrt(sum(x * x for x in n))
        if length > 0:
            d = rnd.gauss(0, sigma) / length
            for k in range(3):
                p[k] += d * n[k]


def write_ply(path, verts, tris):
    header = ('ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n'
              'property float y\nproperty float z\nelement face %d\n'
              'property list uchar int vertex_indices\nend_header\n' % (len(verts), len(tris)))
    with open(path, 'wb') as f:
        f.write(header.encode())
        f.write(b''.join(struct.pack('<3f', *p) for p in verts))
        f.write(b''.join(struct.pack('<B3i', 3, *t) for t in tris))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('src', help='a set: <model>/mesh.obj + joints_gt.json')
    ap.add_argument('out')
    ap.add_argument('--triangles', type=int, default=500000, help='split until at least this many (default 500000)')
    ap.add_argument('--noise', type=float, default=0.0003, help='sigma over the model height (default 0.0003)')
    ap.add_argument('--seed', type=int, default=7)
    args = ap.parse_args()
    rnd = random.Random(args.seed)
    for name in sorted(os.listdir(args.src)):
        src = os.path.join(args.src, name)
        if not os.path.isfile(os.path.join(src, 'mesh.obj')):
            continue
        verts, tris = read_obj(os.path.join(src, 'mesh.obj'))
        while len(tris) < args.triangles:
            tris = split(verts, tris)
        height = max(max(p[k] for p in verts) - min(p[k] for p in verts) for k in range(3))
        add_noise(verts, tris, args.noise * height, rnd)
        inputs, gt = os.path.join(args.out, 'inputs', name), os.path.join(args.out, 'gt', name)
        os.makedirs(inputs, exist_ok=True)
        os.makedirs(gt, exist_ok=True)
        write_ply(os.path.join(inputs, 'mesh.ply'), verts, tris)
        for f in ('mesh.obj', 'joints_gt.json'):
            shutil.copy(os.path.join(src, f), os.path.join(gt, f))
        print('%s: %d triangles' % (name, len(tris)))


if __name__ == '__main__':
    main()
