#!/usr/bin/env python3
"""Are the aimed rays the report counts as leaks real leaks? For the rays the benchmark aims at
vertices and edge midpoints (the construction of mtBenchReport's AimedRays) that our locator
(ADAPTIVE, host) does not hit by the aimed point, decide with exact rational arithmetic what the
ray does there: passes through the interior of faces (an odd count is a crossing, so a leak; an
even count is in and out again), touches only edges or vertices (then a parallel ray moved by
1e-9 of the length decides: an odd count of face crossings means the surface is crossed there,
a leak; even, the ray grazes), or touches nothing (only a tolerance would hit).

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \\
        Testing/Benchmarks/aimed_ray_misses.py torus 2000
    ... needles 1000
"""
import sys
from collections import Counter
from fractions import Fraction

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdList, vtkIdTypeArray

from matrixtree import vtkMatrixTreeLocator, vtkMatrixTreeSurfaceSceneSource


def scene(name, cells):
    source = vtkMatrixTreeSurfaceSceneSource()
    if name == "torus":
        source.SetSceneToNonConvex()
    else:
        source.SetSceneToNeedles()
    source.SetTargetNumberOfCells(cells)
    source.Update()
    surface = source.GetOutput()
    points = vtk_to_numpy(surface.GetPoints().GetData()).astype(float)
    ids = vtkIdList()
    triangles = []
    for c in range(surface.GetNumberOfCells()):
        surface.GetCellPoints(c, ids)
        triangles.append([ids.GetId(k) for k in range(3)])
    return surface, points, np.array(triangles)


def aimed_rays(points, triangles, bounds, n=4000, seed=3):
    b = np.array(bounds).reshape(3, 2)
    center, radius = b.mean(axis=1), np.linalg.norm(b[:, 1] - b[:, 0]) / 2
    rng = np.random.default_rng(seed)
    origins, directions = [], []
    for k in range(n):
        a, e = points[triangles[(k * 7919) % len(triangles)][:2]]
        target = a if k % 2 else 0.5 * (a + e)
        out = target - center
        out /= np.linalg.norm(out) + 1e-300
        o = target + 0.5 * radius * (out + 0.3 * rng.uniform(-1, 1, 3))
        origins.append(o)
        directions.append(target - o)  # the aimed point at t = 1
    return np.array(origins), np.array(directions)


def cross(x, y):
    return [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]


def dot(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]


def touches(o, d, points, triangles):
    """Exact hits (t, u, v, normal . d) of the ray near the aimed point, closed triangles."""
    a, b, c = (points[triangles[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    p = np.cross(np.broadcast_to(d, e2.shape), e2)
    det = np.einsum("ij,ij->i", e1, p)
    safe = np.where(det == 0, 1, det)
    s = o - a
    q = np.cross(s, e1)
    u = np.einsum("ij,ij->i", s, p) / safe
    v = np.einsum("j,ij->i", d, q) / safe
    t = np.einsum("ij,ij->i", e2, q) / safe
    near = (det != 0) & (u > -1e-6) & (v > -1e-6) & (u + v < 1 + 1e-6) & (abs(t - 1.0) < 1e-6)
    hits = []
    for j in np.flatnonzero(near):  # exact from here on
        va, vb, vc = ([Fraction(x) for x in points[i]] for i in triangles[j])
        oo, dd = [Fraction(x) for x in o], [Fraction(x) for x in d]
        f1 = [vb[k] - va[k] for k in range(3)]
        f2 = [vc[k] - va[k] for k in range(3)]
        fs = [oo[k] - va[k] for k in range(3)]
        pv, qv = cross(dd, f2), cross(fs, f1)
        det_exact = dot(f1, pv)
        if det_exact == 0:
            continue
        uu, vv, tt = dot(fs, pv) / det_exact, dot(dd, qv) / det_exact, dot(f2, qv) / det_exact
        if uu >= 0 and vv >= 0 and uu + vv <= 1 and abs(float(tt) - 1.0) < 1e-6:
            hits.append((tt, uu, vv, dot(cross(f1, f2), dd)))
    return hits


def main(argv):
    name, cells = (argv[1], int(argv[2])) if len(argv) > 2 else ("torus", 2000)
    surface, points, triangles = scene(name, cells)
    origins, directions = aimed_rays(points, triangles, surface.GetBounds())
    locator = vtkMatrixTreeLocator()
    locator.SetDataSet(surface)
    locator.SetBackendToHost()
    locator.BuildLocator()
    ids, t = vtkIdTypeArray(), vtkDoubleArray()
    locator.IntersectRays(
        numpy_to_vtk(origins, deep=True), numpy_to_vtk(directions, deep=True), 2.0, ids, t)
    ids, t = vtk_to_numpy(ids), vtk_to_numpy(t)
    verdicts = Counter()
    faces_touched = Counter()
    for i in np.flatnonzero((ids < 0) | (t > 1.0 + 1e-9)):
        hits = touches(origins[i], directions[i], points, triangles)
        interior = [h for h in hits if h[1] > 0 and h[2] > 0 and h[1] + h[2] < 1]
        if interior:
            verdicts["LEAK: crosses a face" if len(interior) % 2 else "in and out again"] += 1
        elif hits:
            # Exactly through edges or vertices: the parity of face crossings of a slightly
            # moved, parallel ray decides (odd: the ray crosses the surface there, a leak).
            rng = np.random.default_rng(int(i))
            shift = 1e-9 * np.linalg.norm(directions[i]) * rng.uniform(-1, 1, 3)
            moved = touches(origins[i] + shift, directions[i], points, triangles)
            crossings = sum(1 for h in moved if h[1] > 0 and h[2] > 0 and h[1] + h[2] < 1)
            verdicts["LEAK: crosses at an edge or vertex" if crossings % 2 else "grazes"] += 1
            faces_touched[len(hits)] += 1
        else:
            verdicts["touches nothing"] += 1
    print(f"{name} ({len(triangles)} triangles): {len(origins)} aimed rays, "
          f"{sum(verdicts.values())} not hit by the aimed point: {dict(verdicts)}; "
          f"faces touched by the grazing ones: {dict(faces_touched)}")
    return 1 if any(k.startswith("LEAK") for k in verdicts) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
