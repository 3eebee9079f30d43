#!/usr/bin/env python3
"""Repeat one batch of point location, for profilers (perf record -g ...): the build once, then
REPEATS calls of FindCellsForPoints on the same uniform random points.

    matrixtree scene --cells 1000000 --out channel.vtu
    PYTHONPATH=build/lib/python3/dist-packages perf record -g /usr/bin/python3 \\
        Testing/Benchmarks/profile_point_location.py channel.vtu 10
"""
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkIdTypeArray
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from matrixtree import vtkMatrixTreeLocator


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    repeats = int(argv[2]) if len(argv) > 2 else 5
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(argv[1])
    reader.Update()
    mesh = reader.GetOutput()
    b = np.array(mesh.GetBounds()).reshape(3, 2)
    points = b[:, 0] + np.random.default_rng(1).random((1000000, 3)) * (b[:, 1] - b[:, 0])
    locator = vtkMatrixTreeLocator()
    locator.SetDataSet(mesh)
    locator.SetBackendToHost()
    start = time.perf_counter()
    locator.BuildLocator()
    build = time.perf_counter() - start
    array, ids = numpy_to_vtk(points, deep=True), vtkIdTypeArray()
    locator.FindCellsForPoints(array, ids)  # warm
    start = time.perf_counter()
    for _ in range(repeats):
        locator.FindCellsForPoints(array, ids)
    seconds = (time.perf_counter() - start) / repeats
    print(f"build {build:.3f} s; {len(points) / seconds / 1e6:.2f} M points/s; "
          f"tests/query {locator.GetLastPrimitiveTests() / len(points):.1f}, "
          f"lookups/query {locator.GetLastNodeLookups() / len(points):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
