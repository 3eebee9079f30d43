#!/usr/bin/env python3
"""Distributed probing, one row per rank count: vtkMatrixTreePProbeFilter against VTK's
vtkPProbeFilter on the same pieces, the same points.

    /usr/bin/python3 distributed_probe_bench.py [--ranks 1,2,4] [--cells 200000]
        [--points 400000] [--out docs/distributed-benchmark.md]

The driver runs itself under mpirun once per rank count (--worker) and writes the table.
Each run: rank 0 makes the channel (with global ids), vtkPDistributedDataFilter spreads it over
the ranks. Our filter: every rank holds points/ranks of a random cloud over the channel's
bounds (2% outside), probes them once cold (the tree of its piece is built) and once warm
(moved points, no build). vtkPProbeFilter (with a vtkStaticCellLocator prototype, its usual
setting) probes the whole cloud on every rank (its input is the same everywhere) and gathers
the answers on rank 0. Wall times are the slowest rank's, between barriers. Bytes: ours are
counted by the filter (queries, answers, agreed tables); vtkPProbeFilter's are the array
bytes of the outputs the other ranks send to rank 0 (a lower bound: VTK marshals whole
datasets). Answers: the points where the two masks agree; of the points both found, those where
both used the same cell (elsewhere a tie was decided across another face, or vtkPProbeFilter's
tolerance took a cell that does not hold the point), and of these, the points whose pressure
differs by more than 1e-12 of its range.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def worker(args):
    from mpi4py import MPI
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkIdTypeArray, vtkPoints
    from vtkmodules.vtkCommonDataModel import (vtkPolyData, vtkStaticCellLocator,
                                               vtkUnstructuredGrid)
    from vtkmodules.vtkFiltersParallel import vtkPProbeFilter
    from vtkmodules.vtkFiltersParallelGeometry import vtkPDistributedDataFilter
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    from vtkmodules.vtkParallelMPI import vtkMPIController
    from matrixtree import vtkMatrixTreePProbeFilter, vtkMatrixTreeTetSceneSource

    comm = MPI.COMM_WORLD
    controller = vtkMPIController()
    controller.Initialize()
    vtkMultiProcessController.SetGlobalController(controller)
    rank, ranks = comm.Get_rank(), comm.Get_size()

    mesh = vtkUnstructuredGrid()
    if rank == 0:
        source = vtkMatrixTreeTetSceneSource()
        source.SetSceneToChannel()
        source.SetTargetNumberOfCells(args.cells)
        source.Update()
        mesh.ShallowCopy(source.GetOutput())
        for attributes, count, name in ((mesh.GetCellData(), mesh.GetNumberOfCells(), "gc"),
                                        (mesh.GetPointData(), mesh.GetNumberOfPoints(), "gp")):
            ids = vtkIdTypeArray()
            ids.SetName(name)
            ids.SetNumberOfTuples(count)
            vtk_to_numpy(ids)[:] = np.arange(count)
            attributes.SetGlobalIds(ids)
    total_cells = comm.bcast(mesh.GetNumberOfCells(), root=0)
    bounds = comm.bcast(list(mesh.GetBounds()), root=0)
    distribute = vtkPDistributedDataFilter()
    distribute.SetController(controller)
    distribute.SetInputData(mesh)
    distribute.SetBoundaryModeToAssignToOneRegion()
    distribute.Update()
    piece = vtkUnstructuredGrid()
    piece.ShallowCopy(distribute.GetOutput())
    del mesh, distribute

    def cloud(seed, first, count):
        rng = np.random.default_rng(seed)
        lo, hi = np.array(bounds[0::2]), np.array(bounds[1::2])
        xyz = lo + rng.uniform(-0.02, 1.02, size=(args.points, 3)) * (hi - lo)
        xyz = np.ascontiguousarray(xyz[first:first + count])
        points = vtkPoints()
        points.SetDataTypeToDouble()
        points.SetNumberOfPoints(len(xyz))
        vtk_to_numpy(points.GetData())[:] = xyz
        data = vtkPolyData()
        data.SetPoints(points)
        return data

    share = args.points // ranks
    first = rank * share
    count = args.points - first if rank == ranks - 1 else share

    def timed(update):
        comm.Barrier()
        start = time.perf_counter()
        update()
        comm.Barrier()
        return comm.allreduce(time.perf_counter() - start, op=MPI.MAX)

    ours = vtkMatrixTreePProbeFilter()
    ours.OutputCellIdsOn()
    ours.SetSourceData(piece)
    ours.SetInputData(cloud(1, first, count))
    cold = timed(ours.Update)
    build = comm.allreduce(ours.GetLastBuildSeconds(), op=MPI.MAX)
    warm_points = cloud(2, first, count)
    ours.SetInputData(warm_points)
    warm = timed(ours.Update)
    exchange = comm.allreduce(ours.GetLastExchangeSeconds(), op=MPI.MAX)
    sent = comm.allreduce(ours.GetLastBytesSent(), op=MPI.SUM)
    routed = comm.allreduce(ours.GetLastNumberOfRoutedPoints(), op=MPI.SUM)
    tree_bytes = comm.gather(ours.GetLocatorMemorySize(), root=0)
    piece_cells = comm.gather(piece.GetNumberOfCells(), root=0)
    backend = ours.GetLastBackendUsed()
    our_out = ours.GetOutput().GetPointData()
    our_mask = comm.gather(vtk_to_numpy(our_out.GetArray("vtkValidPointMask")).copy(), root=0)
    our_pressure = comm.gather(vtk_to_numpy(our_out.GetArray("pressure")).copy(), root=0)
    our_cells = comm.gather(vtk_to_numpy(our_out.GetArray("vtkCellId")).copy(), root=0)

    # vtkPProbeFilter: the whole cloud on every rank, answers gathered on rank 0.
    everything = cloud(2, 0, args.points)
    theirs = vtkPProbeFilter()
    theirs.SetController(controller)
    theirs.SetSourceData(piece)
    theirs.SetInputData(everything)
    theirs.SetCellLocatorPrototype(vtkStaticCellLocator())
    their_time = timed(theirs.Update)
    # What each other rank ships to rank 0: its whole probe output, the points' coordinates and
    # every array for every point (rank 0's output has the same layout).
    their_bytes = 0
    if rank == 0:
        out = theirs.GetOutput()
        their_bytes = 24 * out.GetNumberOfPoints()
        pd = out.GetPointData()
        for k in range(pd.GetNumberOfArrays()):
            a = pd.GetArray(k)
            if a is not None:
                their_bytes += a.GetNumberOfValues() * a.GetDataTypeSize()
        their_bytes *= ranks - 1

    if rank == 0:
        mask = np.concatenate(our_mask)
        pressure = np.concatenate(our_pressure)
        pd = theirs.GetOutput().GetPointData()
        their_mask = vtk_to_numpy(pd.GetArray("vtkValidPointMask"))
        their_pressure = vtk_to_numpy(pd.GetArray("pressure"))
        # The cell each used: ours in vtkCellId, theirs in the probed global id array "gc".
        cells = np.concatenate(our_cells)
        their_cells = vtk_to_numpy(pd.GetArray("gc"))
        both = (mask == 1) & (their_mask == 1)
        same = both & (cells == their_cells)
        span = float(np.ptp(their_pressure[both])) if both.any() else 1.0
        differ = int(np.count_nonzero(np.abs(pressure[same] - their_pressure[same]) > 1e-12 * span))
        print(json.dumps({
            "ranks": ranks, "cells": total_cells, "points": args.points, "backend": backend,
            "cold_s": cold, "build_s": build, "warm_s": warm, "exchange_s": exchange,
            "bytes_sent": sent, "routed": routed, "tree_bytes_max": max(tree_bytes),
            "tree_bytes_sum": sum(tree_bytes), "piece_cells_max": max(piece_cells),
            "theirs_s": their_time, "their_bytes": their_bytes,
            "masks_agree": int(np.count_nonzero(mask == their_mask)),
            "found_ours": int(mask.sum()), "found_theirs": int(their_mask.sum()),
            "both_found": int(both.sum()), "same_cell": int(same.sum()),
            "pressure_differs": differ}))
        sys.stdout.flush()
    return 0


def driver(args):
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    rows = []
    for ranks in [int(r) for r in args.ranks.split(",")]:
        command = ["mpirun", "-np", str(ranks), "--oversubscribe", sys.executable,
                   os.path.abspath(__file__), "--worker", "--cells", str(args.cells),
                   "--points", str(args.points)]
        print("running:", " ".join(command), file=sys.stderr)
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1800)
        lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
        if done.returncode != 0 or not lines:
            print(done.stdout[-4000:], done.stderr[-4000:], file=sys.stderr)
            return 1
        rows.append(json.loads(lines[-1]))
    r1 = rows[0]
    text = [
        "# Distributed probing: measured",
        "",
        f"`/usr/bin/python3 Testing/Benchmarks/distributed_probe_bench.py --ranks {args.ranks} "
        f"--cells {args.cells} --points {args.points} --out {args.out}`, on this machine "
        f"({os.cpu_count()} cores: more ranks than cores are oversubscribed, so wall times grow "
        "with the ranks here; on a cluster each rank has its own cores). The channel of "
        f"{r1['cells']} cells, spread by vtkPDistributedDataFilter; {args.points} random points "
        "over its bounds (2% beyond), split evenly over the ranks for ours, on every rank for "
        "vtkPProbeFilter. See docs/distributed.md for what the columns mean at scale.",
        "",
        "| ranks | cells per rank (max) | tree bytes per rank (max) | ours cold s | of it build s "
        "| ours warm s | exchange s | bytes per point | routed per point | vtkPProbeFilter s "
        "| its bytes per point | masks agree | same cell | of these, pressure differs |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        text.append(
            f"| {r['ranks']} | {r['piece_cells_max']} | {r['tree_bytes_max']} | {r['cold_s']:.3f} "
            f"| {r['build_s']:.3f} | {r['warm_s']:.3f} | {r['exchange_s']:.3f} "
            f"| {r['bytes_sent'] / r['points']:.1f} | {r['routed'] / r['points']:.3f} "
            f"| {r['theirs_s']:.3f} | {r['their_bytes'] / r['points']:.1f} "
            f"| {r['masks_agree']} of {r['points']} | {r['same_cell']} of {r['both_found']} "
            f"| {r['pressure_differs']} |")
    text += [
        "",
        f"Backend of our locate: {r1['backend']}. Points found: ours "
        + ", ".join(str(r["found_ours"]) for r in rows) + "; vtkPProbeFilter "
        + ", ".join(str(r["found_theirs"]) for r in rows)
        + " (its locator's tolerance takes some points just outside the mesh).",
        "",
    ]
    report = "\n".join(text)
    print(report)
    if args.out:
        with open(args.out, "w") as out:
            out.write(report)
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--ranks", default="1,2,4")
    parser.add_argument("--cells", type=int, default=200000)
    parser.add_argument("--points", type=int, default=400000)
    parser.add_argument("--out")
    args = parser.parse_args()
    return worker(args) if args.worker else driver(args)


if __name__ == "__main__":
    sys.exit(main())
