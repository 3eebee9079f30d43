"""vtkMatrixTreeLocator from Python: numpy arrays in and out of the batch queries through VTK's
numpy support, as a pvpython-style script would use them."""
import unittest

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkGenericCell, vtkStaticCellLocator

from matrixtree import (vtkMatrixTreeLocator, vtkMatrixTreeSurfaceSceneSource,
                        vtkMatrixTreeTetSceneSource)


def as_vtk(points):
    return numpy_support.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True)


class LocatorTest(unittest.TestCase):
    def setUp(self):
        scene = vtkMatrixTreeTetSceneSource()
        scene.SetSceneToChannel()
        scene.SetTargetNumberOfCells(20000)
        scene.Update()
        self.mesh = scene.GetOutput()

    def test_batch_location_with_numpy_agrees_with_single_queries(self):
        rng = np.random.default_rng(4)
        lo = np.array(self.mesh.GetBounds()[0::2])
        hi = np.array(self.mesh.GetBounds()[1::2])
        points = lo + rng.random((5000, 3)) * (hi - lo)
        for backend in (vtkMatrixTreeLocator.HOST, vtkMatrixTreeLocator.OPENCL):
            locator = vtkMatrixTreeLocator()
            locator.SetDataSet(self.mesh)
            locator.SetBackend(backend)
            locator.BuildLocator()
            from vtkmodules.vtkCommonCore import vtkIdTypeArray, vtkDoubleArray
            ids = vtkIdTypeArray()
            pcoords = vtkDoubleArray()
            locator.FindCellsForPoints(as_vtk(points), ids, pcoords)
            found = numpy_support.vtk_to_numpy(ids)
            self.assertEqual(found.shape, (5000,))
            self.assertGreater((found >= 0).mean(), 0.9)  # the cylinder is a hole
            cell = vtkGenericCell()
            for i in range(0, 5000, 50):
                self.assertEqual(found[i], locator.FindCell(points[i].tolist()))
            # Parametric coordinates reproduce the points.
            pc = numpy_support.vtk_to_numpy(pcoords)
            inside = np.nonzero(found >= 0)[0][:200]
            for i in inside:
                ids_list = self.mesh.GetCell(int(found[i])).GetPointIds()
                v = np.array([self.mesh.GetPoint(ids_list.GetId(k)) for k in range(4)])
                x = v[0] + pc[i] @ (v[1:] - v[0])
                np.testing.assert_allclose(x, points[i], atol=1e-9)
            self.assertGreaterEqual(locator.GetLastCertifiedFloat() +
                                    locator.GetLastRedoneInDouble() +
                                    locator.GetLastDecidedExactly(), 5000)

    def test_containment_agrees_with_vtk(self):
        locator = vtkMatrixTreeLocator()
        locator.SetDataSet(self.mesh)
        locator.BuildLocator()
        reference = vtkStaticCellLocator()
        reference.SetDataSet(self.mesh)
        reference.BuildLocator()
        rng = np.random.default_rng(8)
        lo = np.array(self.mesh.GetBounds()[0::2])
        hi = np.array(self.mesh.GetBounds()[1::2])
        agree = 0
        for p in lo + rng.random((500, 3)) * (hi - lo):
            agree += (locator.FindCell(p.tolist()) >= 0) == (reference.FindCell(p.tolist()) >= 0)
        self.assertGreaterEqual(agree, 495)  # VTK's tolerance errs on a few boundary-layer points

    def test_vtks_clipped_mandelbrot_case_answers_cell_209(self):
        # VTK's TestStaticCellLocator.py: a clipped image gives tetrahedra and wedges; the line's
        # first cell is 209, with vtkStaticCellLocator and with ours (mixed cells split inside).
        from vtkmodules.vtkCommonCore import reference
        from vtkmodules.vtkCommonDataModel import vtkSphere
        from vtkmodules.vtkFiltersGeneral import vtkClipDataSet
        from vtkmodules.vtkImagingSources import vtkImageMandelbrotSource
        mandel = vtkImageMandelbrotSource()
        mandel.SetWholeExtent(-15, 15, -15, 15, -15, 15)
        mandel.Update()
        sphere = vtkSphere()
        sphere.SetCenter(mandel.GetOutput().GetCenter())
        sphere.SetRadius(mandel.GetOutput().GetLength() / 4)
        clipper = vtkClipDataSet()
        clipper.SetInputConnection(mandel.GetOutputPort())
        clipper.SetClipFunction(sphere)
        clipper.InsideOutOn()
        clipper.Update()
        output = clipper.GetOutput()
        types = {output.GetCellType(c) for c in range(output.GetNumberOfCells())}
        self.assertEqual(types, {10, 13})  # VTK_TETRA and VTK_WEDGE
        answers = []
        for locator in (vtkStaticCellLocator(), vtkMatrixTreeLocator()):
            locator.SetDataSet(output)
            locator.BuildLocator()
            t, x, pc = reference(0.0), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
            sub_id, cell_id = reference(0), reference(0)
            hit = locator.IntersectWithLine([-7.5, -5, -5], [2.5, 2, 2.5], 0.001, t, x, pc, sub_id,
                                            cell_id, vtkGenericCell())
            self.assertEqual(hit, 1)
            answers.append((int(cell_id), float(t), x))
        self.assertEqual(answers[0][0], 209)
        self.assertEqual(answers[1][0], 209)
        self.assertAlmostEqual(answers[0][1], answers[1][1], delta=1e-12)
        # Every cell center is found in its own cell.
        locator = vtkMatrixTreeLocator()
        locator.SetDataSet(output)
        cell = vtkGenericCell()
        for c in range(0, output.GetNumberOfCells(), 97):
            output.GetCell(c, cell)
            center = np.mean([cell.GetPoints().GetPoint(k)
                              for k in range(cell.GetNumberOfPoints())], axis=0)
            self.assertEqual(locator.FindCell(list(center)), c)

    def test_rays_with_numpy(self):
        sphere = vtkMatrixTreeSurfaceSceneSource()
        sphere.SetSceneToSphere()
        sphere.SetTargetNumberOfCells(4000)
        sphere.Update()
        locator = vtkMatrixTreeLocator()
        locator.SetDataSet(sphere.GetOutput())
        locator.BuildLocator()
        n = 1000
        rng = np.random.default_rng(2)
        targets = rng.normal(size=(n, 3))
        targets *= 0.5 / np.linalg.norm(targets, axis=1)[:, None]  # inside the unit sphere
        origins = targets * 6.0
        from vtkmodules.vtkCommonCore import vtkIdTypeArray, vtkDoubleArray
        ids = vtkIdTypeArray()
        t = vtkDoubleArray()
        locator.IntersectRays(as_vtk(origins), as_vtk(targets - origins), 1.0, ids, t)
        hit = numpy_support.vtk_to_numpy(ids)
        tt = numpy_support.vtk_to_numpy(t)
        self.assertTrue((hit >= 0).all())
        # Entering the sphere of radius ~1 from distance 3: t close to (3 - 1) / (3 - 0.5).
        np.testing.assert_allclose(tt, 2.0 / 2.5, atol=0.01)
        # Occlusion: the same rays stopped short of the sphere hit nothing; full length, all hit.
        any_ids = vtkIdTypeArray()
        locator.IntersectRaysAny(as_vtk(origins), as_vtk(targets - origins), 0.7, any_ids)
        self.assertTrue((numpy_support.vtk_to_numpy(any_ids) < 0).all())
        locator.IntersectRaysAny(as_vtk(origins), as_vtk(targets - origins), 1.0, any_ids)
        self.assertTrue((numpy_support.vtk_to_numpy(any_ids) >= 0).all())


if __name__ == "__main__":
    unittest.main()
