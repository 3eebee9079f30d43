#!/usr/bin/env python3
"""Locate numpy points in a tetrahedral mesh with vtkMatrixTreeLocator (numpy in, numpy out).

    python3 locate_numpy.py channel.vtu [count]

Random points go in as a numpy array (numpy_to_vtk), one FindCellsForPoints batch locates
them all, and the cell ids and parametric coordinates come back as numpy arrays; a few are
checked against VTK's own vtkCellTreeLocator.
"""
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdTypeArray
from vtkmodules.vtkFiltersGeneral import vtkCellTreeLocator  # (CommonDataModel from VTK 9.2)
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from matrixtree import vtkMatrixTreeLocator


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(argv[1])
    reader.Update()
    mesh = reader.GetOutput()
    count = int(argv[2]) if len(argv) > 2 else 100000
    b = np.array(mesh.GetBounds()).reshape(3, 2)
    rng = np.random.default_rng(7)
    points = b[:, 0] + rng.random((count, 3)) * (b[:, 1] - b[:, 0])

    locator = vtkMatrixTreeLocator()
    locator.SetDataSet(mesh)
    locator.BuildLocator()
    ids, pcoords = vtkIdTypeArray(), vtkDoubleArray()
    locator.FindCellsForPoints(numpy_to_vtk(points, deep=True), ids, pcoords)
    cells = vtk_to_numpy(ids)
    params = vtk_to_numpy(pcoords).reshape(-1, 3)
    inside = cells >= 0
    print(f"{count} points: {inside.sum()} inside, tree height {locator.GetTreeHeight()}, "
          f"{locator.GetMemorySize() / 2**20:.1f} MiB, backend {locator.GetLastBackendUsed()}")

    # Every point found inside has barycentric weights in [0, 1] in its cell.
    weights = np.column_stack([1 - params.sum(axis=1), params])
    assert (weights[inside] > -1e-9).all(), "a point outside the cell it was given"
    # VTK's vtkCellTreeLocator agrees on points well inside a cell.
    reference = vtkCellTreeLocator()
    reference.SetDataSet(mesh)
    reference.BuildLocator()
    clear = np.flatnonzero(inside & (weights.min(axis=1) > 1e-6))[:1000]
    agree = sum(reference.FindCell(points[i].tolist()) == cells[i] for i in clear)
    print(f"vtkCellTreeLocator agrees on {agree} of {len(clear)} points well inside their cells")
    return 0 if agree == len(clear) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
