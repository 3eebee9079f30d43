#!/usr/bin/env python3
"""Render a tetrahedral mesh to PNG with the matrix-tree ray-cast mappers (pvpython style).

    python3 render_png.py channel.vtu picture.png [array]

The surface of the mesh is ray traced (vtkMatrixTreeSurfaceRayCastMapper) and colored by the
point array, the volume ray cast (vtkMatrixTreeVolumeRayCastMapper) through a transfer
function, both in one renderer; needs an X display (run under xvfb-run -a).
"""
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the OpenGL render window)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from matrixtree import vtkMatrixTreeSurfaceRayCastMapper, vtkMatrixTreeVolumeRayCastMapper


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(argv[1])
    reader.Update()
    mesh = reader.GetOutput()
    name = argv[3] if len(argv) > 3 else mesh.GetPointData().GetArrayName(0)
    array = mesh.GetPointData().GetArray(name)
    if array is None:
        print(f"{argv[1]}: no point array {name!r}", file=sys.stderr)
        return 1
    lo, hi = array.GetRange(0)

    surface = vtkDataSetSurfaceFilter()
    surface.SetInputData(mesh)
    surface_mapper = vtkMatrixTreeSurfaceRayCastMapper()
    surface_mapper.SetInputConnection(surface.GetOutputPort())
    surface_mapper.SetScalarModeToUsePointFieldData()
    surface_mapper.SelectColorArray(name)
    surface_mapper.SetScalarRange(lo, hi)
    actor = vtkActor()
    actor.SetMapper(surface_mapper)

    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.23, 0.30, 0.75)
    color.AddRGBPoint(hi, 0.71, 0.02, 0.15)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.4)
    opacity.AddPoint(hi, 0.4)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    b = mesh.GetBounds()
    prop.SetScalarOpacityUnitDistance(0.1 * (b[1] - b[0]))
    volume_mapper = vtkMatrixTreeVolumeRayCastMapper()
    volume_mapper.SetInputData(mesh)
    volume_mapper.SetScalarModeToUsePointFieldData()
    volume_mapper.SelectScalarArray(name)
    volume = vtkVolume()
    volume.SetMapper(volume_mapper)
    volume.SetProperty(prop)

    renderer = vtkRenderer()
    renderer.SetBackground(0.1, 0.1, 0.15)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(480, 320)
    window.AddRenderer(renderer)
    for side, prop3d in (("surface", actor), ("volume", volume)):
        renderer.RemoveAllViewProps()
        renderer.AddViewProp(prop3d)
        renderer.ResetCamera()
        renderer.GetActiveCamera().Elevation(30)
        renderer.ResetCamera()
        window.Render()
        capture = vtkWindowToImageFilter()
        capture.SetInput(window)
        capture.ReadFrontBufferOff()
        out = argv[2].replace(".png", f"-{side}.png")
        writer = vtkPNGWriter()
        writer.SetFileName(out)
        writer.SetInputConnection(capture.GetOutputPort())
        writer.Write()
        print(f"{out}: {side} ray cast")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
