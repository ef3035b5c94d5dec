#!/usr/bin/python3
"""Reference answers for the zonotope tests from independent tools (scipy: Qhull hulls, HiGHS LPs).

Writes, next to this script:
  containment_cases.json  random 2-D and 3-D pairs (inner, outer) with the exact answer "contained", decided by
                          the cube-vertex images of inner against the Qhull facets of the convex hull of outer's
                          vertex images; pairs within 1e-6 of the boundary are left out.
  disjointness_cases.json random 3-D zonotopes and convex prisms with the answer "disjoint", decided by the LP
                          max s s.t. xi in [-1, 1]^g, a_e.(c + G xi)_xy + s <= b_e, z_min + s <= (c + G xi)_z <=
                          z_max - s (HiGHS); s* < -1e-6 disjoint, s* > 1e-6 overlapping, others left out.
Run: /usr/bin/python3 tests/golden/zonotope/make_golden.py   (deterministic, seed 20240601)
"""
import itertools
import json
import os

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

HERE = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(20240601)


def vertex_images(c, G):
    g = G.shape[1]
    signs = np.array(list(itertools.product([-1.0, 1.0], repeat=g))) if g else np.zeros((1, 0))
    return c[None, :] + signs @ G.T


def containment_cases(n, count):
    cases = []
    while len(cases) < count:
        g_out = int(rng.integers(n, n + 4))
        g_in = int(rng.integers(0, 5))
        co = rng.normal(0.0, 0.2, n)
        Go = rng.normal(0.0, 1.0, (n, g_out))
        ci = rng.normal(0.0, 0.5, n)
        Gi = rng.normal(0.0, 0.3, (n, g_in))
        hull = ConvexHull(vertex_images(co, Go))
        # Qhull equations: unit normal a and offset b with a.x + b <= 0 inside.
        A, b = hull.equations[:, :-1], hull.equations[:, -1]
        margin = np.max(vertex_images(ci, Gi) @ A.T + b)
        if abs(margin) < 1e-6:
            continue
        cases.append({"inner_center": ci.tolist(), "inner_generators": Gi.T.tolist(),
                      "outer_center": co.tolist(), "outer_generators": Go.T.tolist(),
                      "contained": bool(margin < 0.0), "margin": float(margin)})
    return cases


def random_polygon():
    center = rng.uniform(-1.0, 1.0, 2)
    k = int(rng.integers(3, 9))
    angles = rng.uniform(0.0, 2.0 * np.pi, k)
    radii = rng.uniform(0.3, 1.3, k)
    points = center + np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)
    hull = ConvexHull(points)
    return points[hull.vertices]  # counter-clockwise


def disjointness_cases(count):
    cases = []
    while len(cases) < count:
        g = int(rng.integers(0, 6))
        c = rng.normal(0.0, 0.9, 3)
        G = rng.normal(0.0, 0.4, (3, g))
        poly = random_polygon()
        z_min = float(rng.uniform(-1.0, 1.0))
        z_max = z_min + float(rng.uniform(0.2, 1.2))
        V = len(poly)
        rows, rhs = [], []
        for e in range(V):
            p, q = poly[e], poly[(e + 1) % V]
            edge = q - p
            a = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)  # outward for counter-clockwise
            # a.(c + G xi)_xy + s <= a.p
            rows.append(np.concatenate([a @ G[:2, :], [1.0]]))
            rhs.append(a @ p - a @ c[:2])
        rows.append(np.concatenate([G[2, :], [1.0]]))   # (c + G xi)_z + s <= z_max
        rhs.append(z_max - c[2])
        rows.append(np.concatenate([-G[2, :], [1.0]]))  # z_min + s <= (c + G xi)_z
        rhs.append(c[2] - z_min)
        cost = np.zeros(g + 1)
        cost[-1] = -1.0
        bounds = [(-1.0, 1.0)] * g + [(None, None)]
        res = linprog(cost, A_ub=np.array(rows), b_ub=np.array(rhs), bounds=bounds, method="highs")
        assert res.status == 0, res.message
        s = -res.fun
        if abs(s) < 1e-6:
            continue
        cases.append({"center": c.tolist(), "generators": G.T.tolist(), "polygon": poly.tolist(),
                      "z_min": z_min, "z_max": z_max, "disjoint": bool(s < 0.0), "max_slack": float(s)})
    return cases


def main():
    with open(os.path.join(HERE, "containment_cases.json"), "w") as f:
        json.dump({"2d": containment_cases(2, 300), "3d": containment_cases(3, 200)}, f, indent=0)
    with open(os.path.join(HERE, "disjointness_cases.json"), "w") as f:
        json.dump({"cases": disjointness_cases(300)}, f, indent=0)


if __name__ == "__main__":
    main()
