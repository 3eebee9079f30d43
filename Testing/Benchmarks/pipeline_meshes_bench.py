#!/usr/bin/env python3
"""Probing the meshes real pipelines feed the locator (issue 15): a few bad cells, mixed cells.

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \\
        Testing/Benchmarks/pipeline_meshes_bench.py [--cells 200000] [--points 1000000] \\
        [--out docs/pipeline-meshes-benchmark.md]

Meshes: the channel (TetGen's tetrahedra and the Kuhn boundary layer); the same with one
hexahedron appended (the mesh that once took 37 s for 2000 points through vtkProbeFilter with our
locator, re-validated and re-reported at every query); the same with ten flat tetrahedra
appended (skipped with one warning); and the hybrid channel (prisms, pyramids and tetrahedra in
the boundary layer). Points: uniform random over the channel's bounds, the same for every mesh.
Methods, each on each mesh, wall seconds of one update (locator build included; one untimed
update per method first warms the OpenCL context and the kernels):
vtkMatrixTreeProbeFilter; vtkProbeFilter with a vtkMatrixTreeLocator prototype (VTK clones it);
vtkProbeFilter with a vtkStaticCellLocator prototype (VTK's usual setting), as the peer. The
ratio column is each time over the same method's time on the clean channel; "inside" counts the
points each found a cell for.
"""
import argparse
import os
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkPoints, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_TETRA, vtkPolyData,
                                           vtkStaticCellLocator, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersCore import vtkProbeFilter

import matrixtree


def channel(cells, hybrid=False):
    source = matrixtree.vtkMatrixTreeTetSceneSource()
    source.SetSceneToChannel()
    source.SetTargetNumberOfCells(cells)
    source.SetHybridBoundaryLayer(hybrid)
    source.Update()
    return source.GetOutput()


def with_extra_cells(clean, kind):
    grid = vtkUnstructuredGrid()
    grid.DeepCopy(clean)
    ids = [grid.GetCell(10).GetPointId(k) for k in range(4)]
    if kind == "hexahedron":
        # One hexahedron appended: a box of new points in a corner of the channel.
        base = grid.GetNumberOfPoints()
        points = grid.GetPoints()
        for z in (0.0, 0.2):
            for y, x in ((0.0, 0.0), (0.0, 0.2), (0.2, 0.2), (0.2, 0.0)):
                points.InsertNextPoint(19.8 + x, 7.8 + y, 3.8 + z)
        data = grid.GetPointData()
        for a in range(data.GetNumberOfArrays()):
            for _ in range(8):
                data.GetArray(a).InsertNextTuple(data.GetArray(a).GetTuple(0))
        grid.InsertNextCell(VTK_HEXAHEDRON, 8, list(range(base, base + 8)))
    else:
        for k in range(10):  # flat: a repeated point
            grid.InsertNextCell(VTK_TETRA, 4, [ids[0], ids[0], ids[1], ids[2 + k % 2]])
    return grid


def cloud(bounds, n, seed=5):
    rng = np.random.default_rng(seed)
    lo = np.array(bounds[0::2])
    hi = np.array(bounds[1::2])
    xyz = lo + (hi - lo) * rng.random((n, 3))
    points = vtkPoints()
    points.SetData(numpy_to_vtk(xyz, deep=True))
    data = vtkPolyData()
    data.SetPoints(points)
    return data


def run(method, mesh, points):
    if method == "vtkMatrixTreeProbeFilter":
        probe = matrixtree.vtkMatrixTreeProbeFilter()
    else:
        probe = vtkProbeFilter()
        if method.endswith("vtkMatrixTreeLocator prototype"):
            probe.SetCellLocatorPrototype(matrixtree.vtkMatrixTreeLocator())
        else:
            probe.SetCellLocatorPrototype(vtkStaticCellLocator())
    probe.SetInputData(points)
    probe.SetSourceData(mesh)
    start = time.perf_counter()
    probe.Update()
    seconds = time.perf_counter() - start
    mask = vtk_to_numpy(probe.GetOutput().GetPointData().GetArray("vtkValidPointMask"))
    return seconds, int(np.count_nonzero(mask))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cells", type=int, default=200000)
    parser.add_argument("--points", type=int, default=1000000)
    parser.add_argument("--out", default="")
    args = parser.parse_args()
    clean = channel(args.cells)
    meshes = [("channel", clean), ("channel + 1 hexahedron", with_extra_cells(clean, "hexahedron")),
              ("channel + 10 flat tetrahedra", with_extra_cells(clean, "flat")),
              ("hybrid channel (prisms, pyramids)", channel(args.cells, hybrid=True))]
    points = cloud(clean.GetBounds(), args.points)
    methods = ["vtkMatrixTreeProbeFilter", "vtkProbeFilter + vtkMatrixTreeLocator prototype",
               "vtkProbeFilter + vtkStaticCellLocator prototype"]
    warm = cloud(clean.GetBounds(), 1000, seed=1)
    for method in methods:  # untimed: the OpenCL context and kernels, the first allocations
        run(method, clean, warm)
    messages = vtkStringOutputWindow()
    previous = vtkOutputWindow.GetInstance()
    vtkOutputWindow.SetInstance(messages)  # the flat cells' one warning, counted below
    rows = []
    clean_seconds = {}
    for name, mesh in meshes:
        for method in methods:
            seconds, inside = run(method, mesh, points)
            clean_seconds.setdefault(method, seconds)
            rows.append((name, mesh.GetNumberOfCells(), method, seconds,
                         seconds / clean_seconds[method], inside))
            print("%-34s %-48s %7.3f s %6.2fx inside %d"
                  % (name, method, seconds, seconds / clean_seconds[method], inside), flush=True)
    vtkOutputWindow.SetInstance(previous)
    warnings = messages.GetOutput().count("Skipped 10 of")
    lines = ["# Probing the meshes real pipelines feed the locator", "",
             "Generated by `PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 "
             "Testing/Benchmarks/pipeline_meshes_bench.py --cells %d --points %d --out "
             "docs/pipeline-meshes-benchmark.md` on this machine (%d cores); one update each, "
             "the locator built inside it, after one untimed warm-up update per method. Ratio: "
             "over the same method on the clean channel."
             % (args.cells, args.points, os.cpu_count()), "",
             "| mesh | cells | method | seconds | ratio to the clean channel | points inside |",
             "|---|---:|---|---:|---:|---:|"]
    for name, cells, method, seconds, ratio, inside in rows:
        lines.append("| %s | %d | %s | %.3f | %.2fx | %d |" % (name, cells, method, seconds, ratio,
                                                           inside))
    lines += ["", "The ten flat tetrahedra gave %d warning(s) in all: one per matrix-tree locator "
              "built (one in our filter, one in the clone vtkProbeFilter builds from our "
              "prototype; vtkStaticCellLocator does not warn)." % warnings, ""]
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
