#!/usr/bin/env python3
"""Puts each body of a generated set into a scan's setting: turned at random (a third of
them), leaning 4-12 degrees (a third), and standing on a floor (apart, or welded to the
soles), on a platform box, or bare. For the robustness of drop_specks' ground plane and
orientation's tilted, rolled and floor paths.

    build/bodyskel gen --out out/syn --count 30 --seed 71 --random-frame --format obj --artefacts all
    python3 scripts/scan_settings.py out/syn out/scan [--seed 42]
    build/bodyskel batch out/scan/inputs --out out/scan_pred
    python3 ../shared/tools/score.py --set out/scan/gt out/scan_pred

out/scan/inputs/<body>/mesh.obj is what is extracted; out/scan/gt/<body>/ holds the turned
body alone with its turned joints (so the score's diagonal is the body's, not the
floor's); out/scan/kinds.txt says what each body got. Standard library only.
"""
import argparse
import json
import math
import os
import random


def random_rotation(rnd):
    """A uniformly random rotation (from a random unit quaternion), as rows."""
    q = [rnd.gauss(0, 1) for _ in range(4)]
    n = math.sqrt(sum(x * x for x in q))
    w, x, y, z = [t / n for t in q]
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def axis_rotation(axis, degrees):
    """The rotation by `degrees` about the unit vector `axis` (Rodrigues), as rows."""
    x, y, z = axis
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def floor_grid(lo_up, centre, up, across, side, n, noise, rnd):
    """Vertices and 1-based triangles (offset later) of an n x n grid, `side` across."""
    verts, tris = [], []
    for i in range(n + 1):
        for j in range(n + 1):
            p = [0.0, 0.0, 0.0]
            p[up] = lo_up + rnd.gauss(0, noise)
            p[across[0]] = centre[across[0]] - side / 2 + side * i / n
            p[across[1]] = centre[across[1]] - side / 2 + side * j / n
            verts.append(p)
    for i in range(n):
        for j in range(n):
            q = i * (n + 1) + j
            tris += [(q, q + n + 1, q + 1), (q + 1, q + n + 1, q + n + 2)]
    return verts, tris


def platform_box(top, centre, up, across, half, depth):
    """A closed box under the feet: 8 corners, 12 triangles wound outward."""
    verts = []
    for h in (top - depth, top):
        for v in (centre[across[1]] - half, centre[across[1]] + half):
            for u in (centre[across[0]] - half, centre[across[0]] + half):
                p = [0.0, 0.0, 0.0]
                p[across[0]], p[across[1]], p[up] = u, v, h
                verts.append(p)
    tris = []
    for f in [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]:
        tris += [(f[0], f[1], f[2]), (f[0], f[2], f[3])]
    return verts, tris


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('src', help='a generated set (bodyskel gen --format obj): <body>/mesh.obj + joints_gt.json')
    ap.add_argument('out')
    ap.add_argument('--seed', type=int, default=42)
    args = ap.parse_args()
    rnd = random.Random(args.seed)
    kinds = []
    for name in sorted(os.listdir(args.src)):
        body_dir = os.path.join(args.src, name)
        if not os.path.isfile(os.path.join(body_dir, 'mesh.obj')):
            continue
        lines = open(os.path.join(body_dir, 'mesh.obj')).read().split('\n')
        V = [[float(x) for x in l.split()[1:4]] for l in lines if l.startswith('v ')]
        F = [l for l in lines if l.startswith('f ')]
        gt = json.load(open(os.path.join(body_dir, 'joints_gt.json')))
        up = 1 if gt.get('up_axis', 'y').lower().lstrip('+') == 'y' else 2
        across = [i for i in range(3) if i != up]
        lo = [min(v[i] for v in V) for i in range(3)]
        hi = [max(v[i] for v in V) for i in range(3)]
        H = hi[up] - lo[up]
        centre = [(lo[i] + hi[i]) / 2 for i in range(3)]
        # The soles: the lowest vertices near the ground-truth ankles and not far below them
        # (a speck of the set may float lower).
        roles = gt.get('semantic', {})  # role -> joint name (real sets name joints their own way)
        ankles = [gt['joints'][roles.get(r, r.replace('l_', 'left_').replace('r_', 'right_'))]
                  for r in ('l_ankle', 'r_ankle')]
        near_feet = [k for k in range(len(V))
                     if min(math.hypot(V[k][across[0]] - q[across[0]], V[k][across[1]] - q[across[1]]) for q in ankles) < 0.12 * H
                     and V[k][up] >= min(q[up] for q in ankles) - 0.06 * H]
        sole = min(V[k][up] for k in near_feet)
        kind = rnd.choice(['bare', 'floor', 'welded', 'platform'])
        extra_v, extra_f, welds = [], [], []  # extra_f indexes extra_v; welds: (body vertex, floor, floor)
        if kind in ('floor', 'welded'):
            n, side = 60, 2.5 * H
            extra_v, extra_f = floor_grid(sole - (0.004 * H if kind == 'floor' else 0.0), centre, up, across, side, n,
                                          0.001 * H, rnd)
            if kind == 'welded':  # a triangle from each of the ten lowest sole vertices to the floor
                for k in sorted(near_feet, key=lambda k: V[k][up])[:10]:
                    i = min(n - 1, max(0, round((V[k][across[0]] - (centre[across[0]] - side / 2)) / side * n)))
                    j = min(n - 1, max(0, round((V[k][across[1]] - (centre[across[1]] - side / 2)) / side * n)))
                    q = i * (n + 1) + j
                    welds.append((k, q, q + 1))
        elif kind == 'platform':
            extra_v, extra_f = platform_box(sole, centre, up, across, 0.45 * H, 0.08 * H)
        # A third turned any way (a scanner's own frame), a third leaning 4-12 degrees about a
        # horizontal axis (within orientation's axis_snap_deg: the input's axis is its first
        # guess of up), a third upright.
        pick = rnd.random()
        if pick < 1 / 3:
            R, frame = random_rotation(rnd), 'turned'
        elif pick < 2 / 3:
            a = rnd.uniform(0, 2 * math.pi)
            axis = [0.0, 0.0, 0.0]
            axis[across[0]], axis[across[1]] = math.cos(a), math.sin(a)
            lean = rnd.uniform(4, 12)
            R, frame = axis_rotation(axis, lean), 'leaning %.1f deg' % lean
        else:
            R, frame = [[1, 0, 0], [0, 1, 0], [0, 0, 1]], 'upright'
        turn = lambda p: [sum(R[i][k] * p[k] for k in range(3)) for i in range(3)]
        base = len(V)
        faces = (F + ['f %d %d %d' % tuple(base + x + 1 for x in t) for t in extra_f] +
                 ['f %d %d %d' % (k + 1, base + q + 1, base + r + 1) for k, q, r in welds])
        gt['joints'] = {k: turn(v) for k, v in gt['joints'].items()}
        for sub, verts, fs in (('gt', V, F), ('inputs', V + extra_v, faces)):
            d = os.path.join(args.out, sub, name)
            os.makedirs(d, exist_ok=True)
            with open(os.path.join(d, 'mesh.obj'), 'w') as f:
                f.write('\n'.join(['v %f %f %f' % tuple(turn(v)) for v in verts] + fs) + '\n')
        json.dump(gt, open(os.path.join(args.out, 'gt', name, 'joints_gt.json'), 'w'))
        kinds.append('%s %s %s' % (name, kind, frame))
    os.makedirs(args.out, exist_ok=True)
    open(os.path.join(args.out, 'kinds.txt'), 'w').write('\n'.join(kinds) + '\n')


if __name__ == '__main__':
    main()
