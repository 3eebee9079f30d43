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
    # VTK's vtkCellTreeLocator agrees on points well inside a cell, except where it takes a
    # neighbor that misses the point by less than its parametric tolerance (1e-3).
    reference = vtkCellTreeLocator()
    reference.SetDataSet(mesh)
    reference.BuildLocator()
    clear = np.flatnonzero(inside & (weights.min(axis=1) > 1e-6))[:1000]
    agree = tolerated = 0
    for i in clear:
        theirs = reference.FindCell(points[i].tolist())
        if theirs == cells[i]:
            agree += 1
        elif -1e-3 < barycentric(mesh, theirs, points[i]).min() < 0:
            tolerated += 1
    print(f"vtkCellTreeLocator agrees on {agree} of {len(clear)} points well inside their cells; "
          f"{tolerated} it placed in a neighbor within its tolerance outside")
    return 0 if agree + tolerated == len(clear) else 1


def barycentric(mesh, cell_id, x):
    """The barycentric weights of x in tetrahedron cell_id."""
    ids = mesh.GetCell(cell_id).GetPointIds()
    corners = np.array([mesh.GetPoint(ids.GetId(k)) for k in range(4)])
    lam = np.linalg.solve((corners[1:] - corners[0]).T, x - corners[0])
    return np.concatenate([[1.0 - lam.sum()], lam])

if __name__ == "__main__":
    sys.exit(main(sys.argv))
