#!/usr/bin/env python3
"""Probe a tetrahedral mesh spread over MPI ranks (pvbatch style), one matrix tree per piece.

    mpirun -np 4 /usr/bin/python3 distributed_probe.py [--cells N] [--points N]
        [--pvtu FILE | --write-pieces FILE] [--check]

Without --pvtu, rank 0 makes the channel scene (about N cells, default 100000), gives its cells
and points global ids, and VTK's vtkPDistributedDataFilter spreads it over the ranks.
--write-pieces FILE.pvtu then writes the pieces as a partitioned .pvtu (one .vtu per rank).
With --pvtu, every rank reads its share of the pieces of such a file (VTK's XML reader, piece by
piece: the filter asks its source for piece rank of ranks).

Every rank probes its own share of a plane of points through the channel (rank r takes every
ranks-th point), with vtkMatrixTreePProbeFilter: the points travel only to the pieces that can
hold them, and the answers come back in each rank's order. Rank 0 prints what each rank sent,
received and kept. --check compares every rank's output, bit for bit, with the serial
vtkMatrixTreeProbeFilter on the whole mesh (which each rank then reads or receives) and exits 1
on any difference.

MPI is initialized by mpi4py (Debian's python3-mpi4py) before VTK's vtkMPIController.
"""
import argparse
import sys

from mpi4py import MPI  # initializes MPI first; also the script's own small reductions

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import VTK_ID_TYPE, VTK_UNSIGNED_CHAR, vtkIdTypeArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkFiltersParallelGeometry import vtkPDistributedDataFilter
from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.vtkParallelMPI import vtkMPIController

from matrixtree import (vtkMatrixTreePProbeFilter, vtkMatrixTreeProbeFilter,
                        vtkMatrixTreeTetSceneSource)


def channel_with_global_ids(cells):
    source = vtkMatrixTreeTetSceneSource()
    source.SetSceneToChannel()
    source.SetTargetNumberOfCells(cells)
    source.Update()
    mesh = vtkUnstructuredGrid()
    mesh.ShallowCopy(source.GetOutput())
    for attributes, count, name in ((mesh.GetCellData(), mesh.GetNumberOfCells(), "GlobalCellIds"),
                                    (mesh.GetPointData(), mesh.GetNumberOfPoints(),
                                     "GlobalPointIds")):
        ids = vtkIdTypeArray()
        ids.SetName(name)
        ids.SetNumberOfTuples(count)
        vtk_to_numpy(ids)[:] = np.arange(count)
        attributes.SetGlobalIds(ids)  # vtkPDistributedDataFilter merges points by these
    return mesh


def in_global_id_order(mesh):
    """The mesh with its cells in global id order (a .pvtu read whole holds them piece after
    piece): the serial filter's tie rule, smallest id, is then the smallest global id."""
    gids = vtk_to_numpy(mesh.GetCellData().GetArray("GlobalCellIds"))
    order = np.argsort(gids, kind="stable")
    cells = mesh.GetCells()
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    connectivity = vtk_to_numpy(cells.GetConnectivityArray())
    sizes = np.diff(offsets)[order]
    starts = offsets[:-1][order]
    permuted = np.concatenate([connectivity[b:b + n] for b, n in zip(starts, sizes)])
    new_offsets = np.concatenate([[0], np.cumsum(sizes)])
    cell_array = vtkCellArray()
    cell_array.SetData(numpy_to_vtk(new_offsets.astype(np.int64), deep=1, array_type=VTK_ID_TYPE),
                       numpy_to_vtk(permuted.astype(np.int64), deep=1, array_type=VTK_ID_TYPE))
    types = vtk_to_numpy(mesh.GetCellTypesArray())[order]
    sorted_mesh = vtkUnstructuredGrid()
    sorted_mesh.SetPoints(mesh.GetPoints())
    sorted_mesh.GetPointData().ShallowCopy(mesh.GetPointData())
    sorted_mesh.SetCells(numpy_to_vtk(types.astype(np.uint8), deep=1, array_type=VTK_UNSIGNED_CHAR),
                         cell_array)
    for k in range(mesh.GetCellData().GetNumberOfArrays()):
        array = mesh.GetCellData().GetArray(k)
        values = vtk_to_numpy(array)[order]
        copy = numpy_to_vtk(np.ascontiguousarray(values), deep=1, array_type=array.GetDataType())
        copy.SetName(array.GetName())
        sorted_mesh.GetCellData().AddArray(copy)
    return sorted_mesh


def plane_points(bounds, rank, ranks, count):
    """A plane across the channel at mid-height, every ranks-th point from `rank` on."""
    side = max(2, int(np.sqrt(count)))
    x = np.linspace(bounds[0] - 0.5, bounds[1] + 0.5, side)  # some points outside
    y = np.linspace(bounds[2], bounds[3], side)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    xyz = np.stack([xx.ravel(), yy.ravel(), np.full(xx.size, 0.5 * (bounds[4] + bounds[5]))], 1)
    mine = np.ascontiguousarray(xyz[rank::ranks])
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetNumberOfPoints(len(mine))
    vtk_to_numpy(points.GetData())[:] = mine
    cloud = vtkPolyData()
    cloud.SetPoints(points)
    return cloud


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=100000)
    parser.add_argument("--points", type=int, default=100000)
    parser.add_argument("--pvtu", help="read the pieces of this partitioned file")
    parser.add_argument("--write-pieces", help="write the pieces as this .pvtu")
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args(argv[1:])

    controller = vtkMPIController()
    controller.Initialize()
    vtkMultiProcessController.SetGlobalController(controller)
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    comm = MPI.COMM_WORLD

    probe = vtkMatrixTreePProbeFilter()  # the global controller, by default
    probe.OutputCellIdsOn()
    whole = None
    if args.pvtu:
        reader = vtkXMLPUnstructuredGridReader()
        reader.SetFileName(args.pvtu)
        probe.SetSourceConnection(reader.GetOutputPort())  # piece `rank` of `ranks`
        probe.SetGlobalCellIdArrayName("GlobalCellIds")
        reader.UpdatePiece(rank, ranks, 0)
        bounds = np.array(reader.GetOutput().GetBounds() if reader.GetOutput().GetNumberOfCells()
                          else [np.inf, -np.inf] * 3)
        low, high = np.empty(3), np.empty(3)
        comm.Allreduce(np.ascontiguousarray(bounds[0::2]), low, op=MPI.MIN)
        comm.Allreduce(np.ascontiguousarray(bounds[1::2]), high, op=MPI.MAX)
        bounds = [low[0], high[0], low[1], high[1], low[2], high[2]]
        if args.check:
            whole_reader = vtkXMLPUnstructuredGridReader()
            whole_reader.SetFileName(args.pvtu)
            whole_reader.UpdatePiece(0, 1, 0)
            whole = in_global_id_order(whole_reader.GetOutput())
    else:
        mesh = channel_with_global_ids(args.cells) if rank == 0 else vtkUnstructuredGrid()
        distribute = vtkPDistributedDataFilter()
        distribute.SetController(controller)
        distribute.SetInputData(mesh)
        distribute.SetBoundaryModeToAssignToOneRegion()
        distribute.Update()
        piece = vtkUnstructuredGrid()
        piece.ShallowCopy(distribute.GetOutput())
        probe.SetSourceData(piece)
        bounds = comm.bcast(list(mesh.GetBounds()) if rank == 0 else None, root=0)
        if args.write_pieces:
            writer = vtkXMLPUnstructuredGridWriter()
            writer.SetController(controller)
            writer.SetInputData(piece)
            writer.SetFileName(args.write_pieces)
            writer.SetNumberOfPieces(ranks)
            writer.SetStartPiece(rank)
            writer.SetEndPiece(rank)
            writer.SetDataModeToAppended()
            writer.EncodeAppendedDataOff()
            writer.Write()
        if args.check:
            whole = mesh
            controller.Broadcast(whole, 0)

    cloud = plane_points(bounds, rank, ranks, args.points)
    probe.SetInputData(cloud)
    probe.Update()
    if probe.GetErrorCode():
        return 1
    out = probe.GetOutput().GetPointData()
    found = int(vtk_to_numpy(out.GetArray("vtkValidPointMask")).sum())
    mine = [cloud.GetNumberOfPoints(), found, probe.GetLastNumberOfRoutedPoints(),
            probe.GetLastNumberOfReceivedPoints(), probe.GetLastBytesSent(),
            probe.GetLastBytesReceived(), probe.GetLocatorMemorySize(),
            probe.GetSource().GetNumberOfCells()]
    table = comm.gather(mine, root=0)
    if rank == 0:
        print(f"{'rank':>4} {'points':>8} {'found':>8} {'routed':>8} {'located':>8} "
              f"{'sent B':>10} {'recv B':>10} {'tree B':>10} {'cells':>8}")
        for r, row in enumerate(table):
            print(f"{r:>4} " + " ".join(f"{int(v):>{w}}" for v, w in
                                        zip(row, (8, 8, 8, 8, 10, 10, 10, 8))))
        sys.stdout.flush()

    status = 0
    if args.check:
        serial = vtkMatrixTreeProbeFilter()
        serial.OutputCellIdsOn()
        serial.SetInputData(cloud)
        serial.SetSourceData(whole)
        serial.Update()
        reference = serial.GetOutput().GetPointData()
        for k in range(reference.GetNumberOfArrays()):
            name = reference.GetArrayName(k)
            theirs = vtk_to_numpy(reference.GetArray(k))
            ours = out.GetArray(name)
            if ours is None or not np.array_equal(theirs.view(np.uint8),
                                                  vtk_to_numpy(ours).view(np.uint8)):
                print(f"rank {rank}: array {name} differs from the serial filter's",
                      file=sys.stderr)
                status = 1
        status = comm.allreduce(status, op=MPI.MAX)
        if rank == 0:
            print("check: every rank's output is bit for bit the serial filter's"
                  if not status else "check FAILED")
    return status


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except Exception:
        # An exception on one rank would leave the others waiting in a collective: say why, then
        # stop them all.
        import traceback
        traceback.print_exc()
        sys.stderr.flush()
        MPI.COMM_WORLD.Abort(1)
