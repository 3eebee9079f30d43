"""The ParaView plugin MatrixTree under pvpython or pvbatch: our probe on the channel, checked
against ParaView's Resample With Dataset (vtkProbeFilter inside).

  pvpython paraview_probe_channel.py --plugin MatrixTree.so [--hybrid] [--screenshot OUT.png]

Checks, each printed, the exit status nonzero if one fails:
  * LoadPlugin defines the filters MatrixTreeProbe and MatrixTreeRayCastImage and the source
    MatrixTreeChannel;
  * at the cell centres (one cell holds each): ours names that cell and is valid everywhere;
    where Resample With Dataset interpolated in the same cell (a cell-id array tells which), the
    velocity agrees to rounding; it picks that cell at almost every centre;
  * random points in and around the channel: the two agree on which points are inside, but for
    a few within vtkProbeFilter's tolerance of the boundary, and on the values where both
    interpolated in the same cell; the tree kinds and backends agree bit for bit;
  * our locator as Resample With Dataset's CellLocator (VTK 9.2 calls its FindCell with subId)
    gives Resample With Dataset's answers;
  * Matrix Tree Ray Cast Image (our mappers as a filter) makes a picture of the channel's
    surface and of its volume (with --screenshot, the surface's is written beside it);
  * --screenshot: a render view (offscreen, under X) of our probe on the mid-height plane,
    colored by speed, with the cylinder's wall from the channel; the picture is not blank.
"""
import argparse
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--hybrid", action="store_true", help="the channel's prism boundary layer")
parser.add_argument("--cells", type=int, default=20000)
parser.add_argument("--screenshot", default="")
args = parser.parse_args()

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    sys.stdout.flush()
    if not ok:
        failures.append(what)


def arrays(proxy, *names):
    proxy.UpdatePipeline()
    data = servermanager.Fetch(proxy)
    out = {}
    for name in names:
        a = data.GetPointData().GetArray(name)
        out[name] = None if a is None else vtk_to_numpy(a).astype(np.float64)
    return out


print("ParaView", GetParaViewVersion())
LoadPlugin(args.plugin, remote=False, ns=globals())
check(all(name in globals() for name in
          ("MatrixTreeProbe", "MatrixTreeRayCastImage", "MatrixTreeChannel")),
      "LoadPlugin defines MatrixTreeProbe, MatrixTreeRayCastImage and MatrixTreeChannel")

channel = MatrixTreeChannel(TargetNumberOfCells=args.cells,
                            HybridBoundaryLayer=1 if args.hybrid else 0)
# Each cell's id as cell data: Resample With Dataset copies it to the points it interpolates, so
# the cell it used is known.
ids = GenerateIds(Input=channel)
ids.CellIdsArrayName = "cellId"
ids.GeneratePointIds = 0
ids.GenerateCellIds = 1
ids.UpdatePipeline()
mesh = servermanager.Fetch(ids)
types = vtk_to_numpy(mesh.GetCellTypesArray())
print("channel: %d cells (%s), %d points" % (mesh.GetNumberOfCells(), ", ".join(
    "%d of type %d" % (np.count_nonzero(types == t), t) for t in np.unique(types)),
    mesh.GetNumberOfPoints()))
if args.hybrid:
    check(set(np.unique(types)) >= {10, 13, 14}, "the hybrid channel has tetrahedra, prisms and "
          "pyramids")

# 1. Cell centres.
centres = CellCenters(Input=ids)
ours = MatrixTreeProbe(Input=centres, Source=ids, OutputCellIds=1)
theirs = ResampleWithDataset(SourceDataArrays=ids, DestinationMesh=centres)
a = arrays(ours, "velocity", "vtkValidPointMask", "vtkCellId")
b = arrays(theirs, "velocity", "vtkValidPointMask", "cellId")
n = mesh.GetNumberOfCells()
check(np.array_equal(a["vtkCellId"], np.arange(n)) and a["vtkValidPointMask"].all(),
      "ours: every cell centre found in its own cell (%d centres)" % n)
same = (b["vtkValidPointMask"] > 0) & (b["cellId"] == np.arange(n))
diff = np.abs(a["velocity"] - b["velocity"]).max(axis=1)
check(same.mean() > 0.99 and diff[same].max() < 1e-12,
      "Resample With Dataset: the centre's own cell at %d of %d centres, the velocity there "
      "within %.2g of ours" % (same.sum(), n, diff[same].max()))

# 2. Random points in an ellipsoid through the channel (bounds [0,20]x[0,8]x[0,4]): most inside,
# some beyond its faces.
points = Transform(Input=PointSource(Radius=1.0, NumberOfPoints=50000))
points.Transform.Scale = [10.5, 4.2, 2.1]
points.Transform.Translate = [10.0, 4.0, 2.0]
theirs = ResampleWithDataset(SourceDataArrays=ids, DestinationMesh=points)
b = arrays(theirs, "velocity", "vtkValidPointMask", "cellId")
answers = []
for tree in ("Octree", "KdTree", "GeneralKdTree"):
    for backend in ("Host", "OpenCL"):
        probe = MatrixTreeProbe(Input=points, Source=ids, OutputCellIds=1)
        probe.Locator.TreeType = tree
        probe.Locator.Backend = backend
        answers.append(arrays(probe, "velocity", "vtkValidPointMask", "vtkCellId"))
        probe.UpdatePropertyInformation()
        print("  %s, %s: %s backend, %d inside" % (tree, backend,
              probe.GetProperty("LastBackendUsed").GetData(),
              np.count_nonzero(answers[-1]["vtkValidPointMask"])))
        Delete(probe)
a = answers[0]
check(all(np.array_equal(x["vtkCellId"], a["vtkCellId"]) and
          np.array_equal(x["velocity"], a["velocity"]) for x in answers),
      "every tree kind and backend gives the same cells and values")
ma, mb = a["vtkValidPointMask"] > 0, b["vtkValidPointMask"] > 0
check(np.count_nonzero(ma != mb) <= 0.002 * len(ma),
      "inside/outside: %d inside for ours, %d for Resample With Dataset, %d differ (its "
      "tolerance at the boundary)" % (ma.sum(), mb.sum(), np.count_nonzero(ma != mb)))
same = ma & mb & (a["vtkCellId"] == b["cellId"])
diff = np.abs(a["velocity"] - b["velocity"]).max(axis=1)
check(same.sum() > 0.9 * ma.sum() and diff[same].max() < 1e-12,
      "the same cell at %d of %d points inside both, the velocity there within %.2g"
      % (same.sum(), (ma & mb).sum(), diff[same].max()))

# 3. Our locator inside Resample With Dataset (not in its list of locators: set the proxy).
locator = servermanager._getPyProxy(
    servermanager.CreateProxy("matrixtree_locators", "MatrixTreeLocator"))
resample = ResampleWithDataset(SourceDataArrays=ids, DestinationMesh=points)
resample.CellLocator = locator
c = arrays(resample, "velocity", "vtkValidPointMask", "cellId")
mc = c["vtkValidPointMask"] > 0
inside = ma & mc
check(np.count_nonzero(mc != mb) <= 0.002 * len(mc) and
      np.abs(c["velocity"] - a["velocity"]).max(axis=1)[inside].max() < 1e-9,
      "Resample With Dataset with our locator: %d inside (%d differ from its own locator's), "
      "values within %.2g of our probe's" % (mc.sum(), np.count_nonzero(mc != mb),
      np.abs(c["velocity"] - a["velocity"]).max(axis=1)[inside].max()))

# 4. The ray-cast image filter (our mappers as a filter): the channel's surface and its volume,
# colored by pressure.
for mode in ("Surface", "Volume"):
    cast = MatrixTreeRayCastImage(Input=channel, Mode=mode, ColorArrayName="pressure",
                                  ImageSize=[320, 200])
    cast.UpdatePipeline()
    image = servermanager.Fetch(cast)
    rgba = vtk_to_numpy(image.GetPointData().GetArray("RGBA"))
    covered = np.count_nonzero(rgba[:, 3]) / len(rgba)
    colors = len(np.unique(rgba[rgba[:, 3] > 0, :3] // 8, axis=0))
    cast.UpdatePropertyInformation()
    check(image.GetDimensions() == (320, 200, 1) and 0.05 < covered < 0.95 and colors > 20,
          "Matrix Tree Ray Cast Image, %s: 320 x 200 pixels, %.0f%% covered, %d colors, "
          "traced in %.3f s" % (mode, 100 * covered, colors,
                                cast.GetProperty("LastTraceSeconds").GetData()))
    if args.screenshot and mode == "Surface":
        from vtkmodules.vtkIOImage import vtkPNGWriter
        writer = vtkPNGWriter()
        writer.SetFileName(args.screenshot.replace(".png", "-raycast.png"))
        writer.SetInputData(image)
        writer.Write()
    Delete(cast)

# 5. A picture in ParaView's render view.
if args.screenshot:
    view = CreateRenderView()
    view.ViewSize = [960, 540]
    view.OrientationAxesVisibility = 0
    view.Background = [0.12, 0.12, 0.16]
    plane = Plane(Origin=[0.0, 0.0, 2.0], Point1=[20.0, 0.0, 2.0], Point2=[0.0, 8.0, 2.0],
                  XResolution=400, YResolution=160)
    probed = MatrixTreeProbe(Input=plane, Source=channel)
    speed = Calculator(Input=probed, ResultArrayName="speed", Function="mag(velocity)")
    shown = Show(speed, view)
    ColorBy(shown, ("POINTS", "speed"))
    shown.LookupTable = GetColorTransferFunction("speed")
    shown.LookupTable.ApplyPreset("Viridis (matplotlib)", True)
    shown.LookupTable.RescaleTransferFunction(0.4, 1.6)
    shown.SetScalarBarVisibility(view, True)
    wall = Show(ExtractSurface(Input=channel), view)
    wall.SetRepresentationType("Outline")
    wall.AmbientColor = wall.DiffuseColor = [0.9, 0.9, 0.9]
    Render(view)  # the first render resets the camera (from +z, y up): tilt it after
    camera = view.GetActiveCamera()
    camera.Elevation(-50.0)  # from above the wall y = 0
    camera.OrthogonalizeViewUp()
    view.ResetCamera()
    camera.Zoom(1.6)
    Render(view)
    SaveScreenshot(args.screenshot, view, ImageResolution=[960, 540])
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(args.screenshot)
    reader.Update()
    image = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).astype(float)
    colors = len(np.unique(image[:, :3].astype(int) // 8, axis=0))
    check(image.std() > 10 and colors > 50,
          "the screenshot %s is a picture (%d colors, spread %.1f)"
          % (args.screenshot, colors, image.std()))

print("%d checks failed" % len(failures) if failures else "all checks passed")
sys.stdout.flush()
# Debian's ParaView 5.11 dies in teardown when sys.exit() runs with the session connected after
# a render (SIGSEGV, or GLXBadContext and exit code 1): disconnect first.
Disconnect()
sys.exit(1 if failures else 0)
