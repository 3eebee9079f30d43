#!/usr/bin/env python3
"""First hits on the needles scene (long thin triangles spanning the domain) for several maximum
heights of the octree: build time, bytes, rays per second and triangle tests per ray. Shows why
the automatic height (from the median triangle's largest extent) stays low there, and that a
deeper tree alone does not help while a needle is tested again in every leaf a ray crosses.

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \\
        Testing/Benchmarks/needles_height_sweep.py
"""
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdTypeArray

from matrixtree import vtkMatrixTreeLocator, vtkMatrixTreeSurfaceSceneSource


def main():
    scene = vtkMatrixTreeSurfaceSceneSource()
    scene.SetSceneToNeedles()
    scene.SetTargetNumberOfCells(10000)
    scene.Update()
    surface = scene.GetOutput()
    b = np.array(surface.GetBounds()).reshape(3, 2)
    rng = np.random.default_rng(3)
    n = 50000
    origins = b[:, 0] + rng.random((n, 3)) * (b[:, 1] - b[:, 0])
    directions = b[:, 0] + rng.random((n, 3)) * (b[:, 1] - b[:, 0]) - origins
    for height in (0, 4, 5, 6, 7, 8):  # 0: automatic
        locator = vtkMatrixTreeLocator()
        locator.SetDataSet(surface)
        locator.SetBackendToHost()
        locator.SetMaxHeight(height)
        start = time.perf_counter()
        locator.BuildLocator()
        build = time.perf_counter() - start
        ids, t = vtkIdTypeArray(), vtkDoubleArray()
        start = time.perf_counter()
        locator.IntersectRays(
            numpy_to_vtk(origins, deep=True), numpy_to_vtk(directions, deep=True), 1.0, ids, t)
        seconds = time.perf_counter() - start
        print(f"max height {height or 'auto'}: height {locator.GetTreeHeight()}, build {build:.3f} s, "
              f"{locator.GetMemorySize() / 2**20:.1f} MiB, {n / seconds / 1e6:.3f} M rays/s, "
              f"{locator.GetLastPrimitiveTests() / n:.0f} tests/ray")


if __name__ == "__main__":
    main()
