#!/usr/bin/env python3
"""VTK's own wheel (pip install vtk) as a peer of the benchmark's one-shot probe.

Run by `matrixtree-bench` in its own process with the wheel's interpreter (the venv that
pip_vtk_venv.sh makes, or MATRIXTREE_PIP_VTK_PYTHON):

    python pip_vtk_probe.py MESH.vtu POINTS.vtp THREADS

Reads both files, then times vtkProbeFilter with vtkCellTreeLocator and with
vtkStaticCellLocator as cell locator prototypes (a new filter each: the locator's build is part
of the time), with THREADS threads of vtkSMPTools' STDThread backend. Prints one line per method,
"PROBE <name> | <seconds> | <valid points>".
"""
import sys
import time

from vtkmodules.vtkCommonCore import vtkSMPTools, vtkVersion
from vtkmodules.vtkCommonDataModel import vtkCellTreeLocator, vtkStaticCellLocator
from vtkmodules.vtkFiltersCore import vtkProbeFilter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    vtkSMPTools.SetBackend("STDThread")
    vtkSMPTools.Initialize(int(argv[3]))
    mesh_reader = vtkXMLUnstructuredGridReader()
    mesh_reader.SetFileName(argv[1])
    mesh_reader.Update()
    points_reader = vtkXMLPolyDataReader()
    points_reader.SetFileName(argv[2])
    points_reader.Update()
    mesh, points = mesh_reader.GetOutput(), points_reader.GetOutput()
    version = vtkVersion.GetVTKVersion()
    for name, locator in (("vtkCellTreeLocator", vtkCellTreeLocator),
                          ("vtkStaticCellLocator", vtkStaticCellLocator)):
        probe = vtkProbeFilter()
        probe.SetInputData(points)
        probe.SetSourceData(mesh)
        probe.SetCellLocatorPrototype(locator())
        start = time.perf_counter()
        probe.Update()
        seconds = time.perf_counter() - start
        valid = probe.GetValidPoints().GetNumberOfTuples()
        print(f"PROBE VTK {version} wheel, vtkProbeFilter + {name}, {argv[3]} threads "
              f"| {seconds:.6f} | {valid}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
