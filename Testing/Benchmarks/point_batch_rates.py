#!/usr/bin/env python3
"""Point-location batch rates on the channel, per precision, host backend: 1M uniform random
points in the bounds, best of 5 batches after a warm-up one. A quick check of the ladder's
host path between full benchmark runs (matrixtree-bench's "points random" rows are the
reference).

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \\
        Testing/Benchmarks/point_batch_rates.py 10000
"""
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkIdTypeArray

from matrixtree import vtkMatrixTreeLocator, vtkMatrixTreeTetSceneSource

cells = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
source = vtkMatrixTreeTetSceneSource()
source.SetScene(vtkMatrixTreeTetSceneSource.CHANNEL)
source.SetTargetNumberOfCells(cells)
source.Update()
mesh = source.GetOutput()
b = mesh.GetBounds()
rng = np.random.default_rng(1)
n = 1000000
points = numpy_to_vtk(np.column_stack([rng.uniform(b[2 * a], b[2 * a + 1], n) for a in range(3)]),
                      deep=1)
for precision in (vtkMatrixTreeLocator.FLOAT32, vtkMatrixTreeLocator.FLOAT64,
                  vtkMatrixTreeLocator.ADAPTIVE):
    locator = vtkMatrixTreeLocator()
    locator.SetDataSet(mesh)
    locator.SetBackendToHost()
    locator.SetPrecision(precision)
    locator.BuildLocator()
    ids = vtkIdTypeArray()
    locator.FindCellsForPoints(points, ids)
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        locator.FindCellsForPoints(points, ids)
        best = min(best, time.perf_counter() - start)
    print("channel %d cells, %s: %.2f M points/s" % (mesh.GetNumberOfCells(),
          locator.GetPrecisionAsString(), n / best / 1e6))
