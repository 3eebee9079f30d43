"""The `matrixtree` package from /usr/bin/python3: something real from each module.

Run by ctest with PYTHONPATH at the build tree's package.
"""
import os
import unittest

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkCleanPolyData, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkCubeSource
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkImagingCore import vtkImageDifference

import matrixtree
from matrixtree import (vtkMatrixTreeOpenCLContext, vtkMatrixTreeSurfaceRayCastMapper,
                        vtkMatrixTreeSurfaceSceneSource, vtkMatrixTreeTetSceneSource,
                        vtkMatrixTreeVolumeRayCastMapper, vtkTetGenMesher)

OUTPUT = os.environ.get("MATRIXTREE_TEST_OUTPUT_DIR", ".")


def tet_volumes(mesh):
    """Signed volumes of the tetrahedra of an unstructured grid, with numpy."""
    points = numpy_support.vtk_to_numpy(mesh.GetPoints().GetData())
    cells = numpy_support.vtk_to_numpy(mesh.GetCells().GetConnectivityArray()).reshape(-1, 4)
    p0, p1, p2, p3 = (points[cells[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", p1 - p0, np.cross(p2 - p0, p3 - p0)) / 6.0


class CoreTest(unittest.TestCase):
    def test_opencl_context_reports_a_usable_device(self):
        context = vtkMatrixTreeOpenCLContext.GetDefault()
        self.assertTrue(context.IsUsable(), context.GetErrorMessage())
        self.assertGreaterEqual(vtkMatrixTreeOpenCLContext.GetNumberOfDevices(), 1)
        self.assertIn(context.GetDeviceType(), ("GPU", "CPU", "ACCELERATOR", "OTHER"))
        self.assertTrue(context.GetDeviceName())
        self.assertIn(context.GetDeviceName(), context.GetDescription())
        self.assertEqual(vtkMatrixTreeOpenCLContext.FindDeviceIndex("no-such-device"), -1)

    def test_package_has_a_version(self):
        self.assertRegex(matrixtree.__version__, r"^\d+\.\d+\.\d+$")


class FiltersTest(unittest.TestCase):
    def test_tetgen_fills_the_unit_cube_exactly(self):
        cube = vtkCubeSource()
        merged = vtkCleanPolyData()
        merged.SetInputConnection(cube.GetOutputPort())
        triangles = vtkTriangleFilter()
        triangles.SetInputConnection(merged.GetOutputPort())
        mesher = vtkTetGenMesher()
        mesher.SetInputConnection(triangles.GetOutputPort())
        mesher.SetMaximumVolume(1e-3)
        mesher.Update()
        volumes = tet_volumes(mesher.GetOutput())
        self.assertGreater(len(volumes), 1000)
        self.assertTrue((volumes > 0).all())
        self.assertAlmostEqual(volumes.sum(), 1.0, delta=1e-12)

    def test_tetgen_reports_a_self_intersecting_surface_without_crashing(self):
        # Two overlapping cubes. TetGen frees its mesh and throws; libtet's own handler, bound
        # when Python loaded it, made the destructor free it again (a segfault).
        from vtkmodules.vtkFiltersCore import vtkAppendPolyData
        append = vtkAppendPolyData()
        for center in (0.0, 0.5):
            cube = vtkCubeSource()
            cube.SetCenter(center, center, center)
            triangles = vtkTriangleFilter()
            triangles.SetInputConnection(cube.GetOutputPort())
            append.AddInputConnection(triangles.GetOutputPort())
        merged = vtkCleanPolyData()
        merged.SetInputConnection(append.GetOutputPort())
        mesher = vtkTetGenMesher()
        mesher.SetInputConnection(merged.GetOutputPort())
        errors = []
        mesher.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
        for _ in range(3):  # and again: nothing left half-freed
            mesher.Modified()
            mesher.Update()
            self.assertEqual(mesher.GetOutput().GetNumberOfCells(), 0)
            self.assertNotEqual(mesher.GetErrorCode(), 0)
        self.assertEqual(len(errors), 3)

    def test_tetgen_quality_settings_are_clamped_to_what_finishes(self):
        mesher = vtkTetGenMesher()
        mesher.SetRadiusEdgeRatio(1.0)  # never finished on a sphere
        mesher.SetMinDihedralAngle(65.0)  # never finished on a cube
        self.assertEqual(mesher.GetRadiusEdgeRatio(), 1.2)
        self.assertEqual(mesher.GetMinDihedralAngle(), 18.0)

    def test_channel_scene_carries_the_analytic_field(self):
        scene = vtkMatrixTreeTetSceneSource()
        scene.SetSceneToChannel()
        scene.SetTargetNumberOfCells(5000)
        scene.Update()
        mesh = scene.GetOutput()
        self.assertGreater(mesh.GetNumberOfCells(), 1000)
        self.assertTrue((tet_volumes(mesh) > 0).all())
        velocity = numpy_support.vtk_to_numpy(mesh.GetPointData().GetArray("velocity"))
        pressure = numpy_support.vtk_to_numpy(mesh.GetPointData().GetArray("pressure"))
        for i in range(0, mesh.GetNumberOfPoints(), max(1, mesh.GetNumberOfPoints() // 50)):
            x = mesh.GetPoint(i)
            u = [0.0, 0.0, 0.0]
            vtkMatrixTreeTetSceneSource.EvaluateChannelVelocity(x, u)
            np.testing.assert_allclose(velocity[i], u, rtol=0, atol=1e-12)
            self.assertAlmostEqual(
                pressure[i], vtkMatrixTreeTetSceneSource.EvaluateChannelPressure(x), delta=1e-12)

    def test_distributed_probe_without_mpi_is_the_serial_probe(self):
        # One process, no controller: the parallel filter probes its one piece, bit for bit as
        # the serial filter does.
        scene = vtkMatrixTreeTetSceneSource()
        scene.SetSceneToChannel()
        scene.SetTargetNumberOfCells(3000)
        scene.Update()
        mesh = scene.GetOutput()
        rng = np.random.default_rng(5)
        bounds = np.array(mesh.GetBounds())
        xyz = bounds[0::2] + rng.uniform(-0.05, 1.05, (2000, 3)) * (bounds[1::2] - bounds[0::2])
        cloud = vtkPolyData()
        cloud.SetPoints(vtkPoints())
        cloud.GetPoints().SetData(numpy_support.numpy_to_vtk(xyz, deep=1))
        outputs = []
        for probe in (matrixtree.vtkMatrixTreePProbeFilter(), matrixtree.vtkMatrixTreeProbeFilter()):
            probe.SetInputData(cloud)
            probe.SetSourceData(mesh)
            probe.OutputCellIdsOn()
            probe.Update()
            self.assertEqual(probe.GetErrorCode(), 0)
            outputs.append(probe.GetOutput().GetPointData())
        ours, serial = outputs
        self.assertEqual(ours.GetNumberOfArrays(), serial.GetNumberOfArrays())
        for name in ("pressure", "velocity", "vtkValidPointMask", "vtkCellId"):
            a = numpy_support.vtk_to_numpy(ours.GetArray(name))
            b = numpy_support.vtk_to_numpy(serial.GetArray(name))
            self.assertTrue(np.array_equal(a.view(np.uint8), b.view(np.uint8)), name)
        self.assertGreater(int(numpy_support.vtk_to_numpy(ours.GetArray("vtkValidPointMask")).sum()),
                           1000)

    def test_planar_surface_scene_has_zero_z_extent(self):
        scene = vtkMatrixTreeSurfaceSceneSource()
        scene.SetSceneToPlane()
        scene.SetTargetNumberOfCells(2000)
        scene.Update()
        bounds = scene.GetOutput().GetBounds()
        self.assertEqual(bounds[4], 0.0)
        self.assertEqual(bounds[5], 0.0)
        self.assertGreater(scene.GetOutput().GetNumberOfCells(), 500)


class RenderingTest(unittest.TestCase):
    @staticmethod
    def image(values):
        image = vtkImageData()
        image.SetDimensions(values.shape[1], values.shape[0], 1)
        array = numpy_support.numpy_to_vtk(values.reshape(-1, 3), deep=True)
        image.GetPointData().SetScalars(array)
        return image

    def test_mappers_are_vtk_mappers_and_the_test_harness_is_not_shipped(self):
        self.assertTrue(vtkMatrixTreeSurfaceRayCastMapper().IsA("vtkPolyDataMapper"))
        self.assertTrue(
            vtkMatrixTreeVolumeRayCastMapper().IsA("vtkUnstructuredGridVolumeMapper"))
        # The regression-image harness is test support (Testing/Cxx/mtImageComparison).
        self.assertFalse(hasattr(matrixtree, "vtkMatrixTreeImageComparison"))

    def test_image_difference_passes_equal_and_fails_different_images(self):
        # The measure the C++ image tests use (mtImageComparison): vtkImageDifference's
        # thresholded error against a baseline PNG, at most 10 (VTK's own threshold) to pass.
        # A smooth picture, as renders are (vtkImageDifference tolerates small shifts and
        # averages neighbourhoods, so pixel noise would not be a fair test).
        threshold = 10.0
        y, x = np.mgrid[0:64, 0:80]
        values = np.stack([x * 3, y * 4, np.full_like(x, 60)], axis=-1).astype(np.uint8)
        baseline_file = os.path.join(OUTPUT, "python_baseline.png")
        writer = vtkPNGWriter()
        writer.SetFileName(baseline_file)
        writer.SetInputData(self.image(values))
        writer.Write()
        self.assertEqual(writer.GetErrorCode(), 0)
        reader = vtkPNGReader()
        reader.SetFileName(baseline_file)
        reader.Update()
        baseline = reader.GetOutput()

        def thresholded_error(values):
            difference = vtkImageDifference()
            difference.SetInputData(self.image(values))
            difference.SetImageData(baseline)
            difference.Update()
            return difference.GetThresholdedError()

        self.assertEqual(thresholded_error(values), 0.0)

        changed = values.copy()
        changed[10:40, 20:50] = (255, 0, 255)  # a patch of another colour
        self.assertGreater(thresholded_error(changed), threshold)

if __name__ == "__main__":
    unittest.main()
