#!/usr/bin/env python3
"""Probe a tetrahedral mesh along a line and write the samples as CSV (pvpython style).

    python3 probe_line.py channel.vtu probe.csv [x0,y0,z0 x1,y1,z1] [samples]

The mesh is read with VTK's XML reader, the line sampled with vtkLineSource, the points
located and the mesh's point arrays interpolated in one batch by vtkMatrixTreeProbeFilter,
and the result leaves through numpy (vtkmodules.util.numpy_support) into a CSV file.
"""
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersSources import vtkLineSource
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from matrixtree import vtkMatrixTreeProbeFilter


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    mesh_file, csv_file = argv[1], argv[2]
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh_file)
    reader.Update()
    mesh = reader.GetOutput()
    if mesh.GetNumberOfCells() == 0:
        print(f"{mesh_file}: no cells", file=sys.stderr)
        return 1
    bounds = mesh.GetBounds()
    if len(argv) >= 5:
        p0 = [float(v) for v in argv[3].split(",")]
        p1 = [float(v) for v in argv[4].split(",")]
    else:  # along the channel, through the middle
        mid_y, mid_z = 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])
        p0, p1 = [bounds[0], mid_y, mid_z], [bounds[1], mid_y, mid_z]
    samples = int(argv[5]) if len(argv) >= 6 else 200

    line = vtkLineSource()
    line.SetPoint1(p0)
    line.SetPoint2(p1)
    line.SetResolution(samples - 1)
    probe = vtkMatrixTreeProbeFilter()
    probe.SetInputConnection(line.GetOutputPort())
    probe.SetSourceData(mesh)
    probe.Update()
    out = probe.GetOutput()

    points = vtk_to_numpy(out.GetPoints().GetData())
    valid = vtk_to_numpy(out.GetPointData().GetArray("vtkValidPointMask")).astype(bool)
    columns, names = [points], ["x", "y", "z"]
    for k in range(out.GetPointData().GetNumberOfArrays()):
        array = out.GetPointData().GetArray(k)
        name = out.GetPointData().GetArrayName(k)
        if array is None or name == "vtkValidPointMask":
            continue
        values = vtk_to_numpy(array).reshape(len(points), -1)
        columns.append(values)
        names += [name] if values.shape[1] == 1 else [f"{name}_{c}" for c in range(values.shape[1])]
    table = np.hstack(columns + [valid.reshape(-1, 1)])
    names.append("valid")
    np.savetxt(csv_file, table, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
    print(f"{csv_file}: {len(points)} samples, {valid.sum()} inside the mesh, "
          f"columns {', '.join(names)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
