// vtkTetGenMesher: closed surfaces become positively oriented tetrahedra that fill them exactly;
// bad surfaces become clear VTK errors, never a crash or a silent partial mesh.
#include "mtExactPredicates.h"
#include "mtTestSupport.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkStripper.h"
#include "vtkTetGenMesher.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
// The closed surface of the box [lo, hi]^3 as triangles (or as 6 quads).
vtkSmartPointer<vtkPolyData> Box(double lo, double hi, bool triangulate = true)
{
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(lo, hi, lo, hi, lo, hi);
  vtkNew<vtkCleanPolyData> merged; // the cube source repeats corners per face
  merged->SetInputConnection(cube->GetOutputPort());
  vtkSmartPointer<vtkPolyData> surface;
  if (triangulate)
  {
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputConnection(merged->GetOutputPort());
    triangles->Update();
    surface = triangles->GetOutput();
  }
  else
  {
    merged->Update();
    surface = merged->GetOutput();
  }
  vtkNew<vtkPolyData> bare; // geometry and polygons only
  bare->SetPoints(surface->GetPoints());
  bare->SetPolys(surface->GetPolys());
  return bare;
}

double SignedVolume(vtkUnstructuredGrid* mesh, vtkIdType cell)
{
  vtkIdType n;
  const vtkIdType* ids;
  mesh->GetCellPoints(cell, n, ids);
  double p[4][3];
  for (int k = 0; k < 4; ++k)
  {
    mesh->GetPoint(ids[k], p[k]);
  }
  double u[3], v[3], w[3];
  for (int a = 0; a < 3; ++a)
  {
    u[a] = p[1][a] - p[0][a];
    v[a] = p[2][a] - p[0][a];
    w[a] = p[3][a] - p[0][a];
  }
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
    6.0;
}

// Meshes `surface` and records errors; returns the output.
vtkSmartPointer<vtkUnstructuredGrid> Mesh(
  vtkPolyData* surface, mt::test::ErrorRecorder* errors, double maxVolume = 0.0)
{
  vtkNew<vtkTetGenMesher> mesher;
  errors->Watch(mesher);
  mesher->SetInputData(surface);
  mesher->SetMaximumVolume(maxVolume);
  mesher->Update();
  return mesher->GetOutput();
}
} // namespace

//------------------------------------------------------------------------------
TEST(TetGenMesher, UnitCubeHasTotalVolumeOneAndEveryTetPositive)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(Box(0.0, 1.0), errors, 1e-4);
  ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  ASSERT_GT(mesh->GetNumberOfCells(), 5000);
  long double volume = 0.0L;
  vtkIdType negative = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    ASSERT_EQ(VTK_TETRA, mesh->GetCellType(c));
    volume += SignedVolume(mesh, c);
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    double p[4][3];
    for (int k = 0; k < 4; ++k)
    {
      mesh->GetPoint(ids[k], p[k]);
    }
    negative += mtTetrahedronOrientation(p[0], p[1], p[2], p[3]) <= 0;
  }
  EXPECT_EQ(0, negative);
  EXPECT_NEAR(1.0, static_cast<double>(volume), 1e-12);
}

TEST(TetGenMesher, MaximumVolumeIsHonouredAndQualityAddsPoints)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  auto coarse = Mesh(Box(0.0, 2.0), errors);
  auto fine = Mesh(Box(0.0, 2.0), errors, 1e-2);
  ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  EXPECT_LT(coarse->GetNumberOfCells(), fine->GetNumberOfCells());
  double largest = 0.0;
  for (vtkIdType c = 0; c < fine->GetNumberOfCells(); ++c)
  {
    largest = std::max(largest, SignedVolume(fine, c));
  }
  EXPECT_LE(largest, 1e-2 * (1.0 + 1e-9));
  EXPECT_GE(fine->GetNumberOfCells(), 8.0 / 1e-2); // at least volume / max volume tets
}

TEST(TetGenMesher, InputPointsComeFirstInInputOrder)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  auto surface = Box(-1.0, 1.0);
  auto mesh = Mesh(surface, errors, 0.05);
  ASSERT_EQ(0, errors->GetNumberOfErrors());
  ASSERT_GT(mesh->GetNumberOfPoints(), surface->GetNumberOfPoints());
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    surface->GetPoint(i, a);
    mesh->GetPoint(i, b);
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[1], b[1]);
    EXPECT_EQ(a[2], b[2]);
  }
}

TEST(TetGenMesher, PolygonFacetsAreAccepted)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(Box(0.0, 1.0, /*triangulate=*/false), errors, 0.01);
  ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  long double volume = 0.0L;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    volume += SignedVolume(mesh, c);
  }
  EXPECT_NEAR(1.0, static_cast<double>(volume), 1e-12);
}

TEST(TetGenMesher, InsertedPointsBecomeMeshVertices)
{
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0.25, 0.5, 0.5);
  points->InsertNextPoint(0.75, 0.5, 0.5);
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  vtkNew<vtkTetGenMesher> mesher;
  mesher->SetInputData(Box(0.0, 1.0));
  mesher->SetInsertedPointsData(cloud);
  mesher->QualityMeshingOff();
  mesher->Update();
  vtkUnstructuredGrid* mesh = mesher->GetOutput();
  EXPECT_NE(std::string::npos, std::string(mesher->GetLastSwitches()).find('i'));
  int found = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    found += (p[0] == 0.25 || p[0] == 0.75) && p[1] == 0.5 && p[2] == 0.5;
  }
  EXPECT_EQ(2, found);
}

//------------------------------------------------------------------------------
TEST(TetGenMesher, EmptyInputIsAnError)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkPolyData> empty;
  auto mesh = Mesh(empty, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("empty")) << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, OpenSurfaceIsAnErrorNamingTheEdge)
{
  auto surface = Box(0.0, 1.0);
  vtkNew<vtkCellArray> open; // drop the first triangle: a hole
  const vtkIdType numCells = surface->GetPolys()->GetNumberOfCells();
  for (vtkIdType c = 1; c < numCells; ++c)
  {
    vtkNew<vtkIdList> ids;
    surface->GetPolys()->GetCellAtId(c, ids);
    open->InsertNextCell(ids);
  }
  surface->SetPolys(open);
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(surface, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("not closed")) << errors->GetLastError();
  EXPECT_NE(std::string::npos, errors->GetLastError().find("edge (")) << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, SelfIntersectingSurfaceIsATetGenErrorNotACrash)
{
  // Two overlapping closed boxes in one polydata: closed and manifold, but intersecting.
  vtkNew<vtkAppendPolyData> both;
  both->AddInputData(Box(0.0, 1.0));
  both->AddInputData(Box(0.5, 1.5));
  both->Update();
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(both->GetOutput(), errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("intersects itself"))
    << errors->GetLastError();
  EXPECT_NE(std::string::npos, errors->GetLastError().find("TetGen error 3"))
    << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, NonFiniteCoordinateIsAnErrorNamingThePoint)
{
  auto surface = Box(0.0, 1.0);
  surface->GetPoints()->SetPoint(3, 0.0, std::numeric_limits<double>::quiet_NaN(), 1.0);
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(surface, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("Point 3")) << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());

  surface->GetPoints()->SetPoint(3, 0.0, std::numeric_limits<double>::infinity(), 1.0);
  surface->Modified();
  errors->Clear();
  mesh = Mesh(surface, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, LineCellsAreAnError)
{
  auto surface = Box(0.0, 1.0);
  vtkNew<vtkCellArray> lines;
  const vtkIdType line[2] = { 0, 1 };
  lines->InsertNextCell(2, line);
  surface->SetLines(lines);
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(surface, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("line")) << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, DegenerateTriangleIsAnErrorNamingTheCell)
{
  auto surface = Box(0.0, 1.0);
  // Collapse triangle 5 by moving a point onto the segment of the other two.
  vtkNew<vtkIdList> ids;
  surface->GetPolys()->GetCellAtId(5, ids);
  double a[3], b[3];
  surface->GetPoint(ids->GetId(0), a);
  surface->GetPoint(ids->GetId(1), b);
  vtkNew<vtkPoints> points;
  points->DeepCopy(surface->GetPoints());
  const vtkIdType extra =
    points->InsertNextPoint((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2);
  surface->SetPoints(points);
  vtkNew<vtkCellArray> polys;
  for (vtkIdType c = 0; c < surface->GetPolys()->GetNumberOfCells(); ++c)
  {
    vtkNew<vtkIdList> cell;
    surface->GetPolys()->GetCellAtId(c, cell);
    if (c == 5)
    {
      cell->SetId(2, extra);
    }
    polys->InsertNextCell(cell);
  }
  surface->SetPolys(polys);
  vtkNew<mt::test::ErrorRecorder> errors;
  auto mesh = Mesh(surface, errors);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("cell 5")) << errors->GetLastError();
  EXPECT_EQ(0, mesh->GetNumberOfCells());
}

TEST(TetGenMesher, TriangleStripsAreMeshedLikeTheirTriangles)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(12);
  sphere->SetRadius(1.0);
  vtkNew<vtkStripper> stripper;
  stripper->SetInputConnection(sphere->GetOutputPort());
  stripper->Update();
  ASSERT_GT(stripper->GetOutput()->GetNumberOfStrips(), 0);
  ASSERT_EQ(0, stripper->GetOutput()->GetNumberOfPolys());
  sphere->Update();

  vtkNew<mt::test::ErrorRecorder> errors;
  auto fromStrips = Mesh(stripper->GetOutput(), errors);
  auto fromTriangles = Mesh(sphere->GetOutput(), errors);
  ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  long double stripVolume = 0.0L, triangleVolume = 0.0L;
  for (vtkIdType c = 0; c < fromStrips->GetNumberOfCells(); ++c)
  {
    stripVolume += SignedVolume(fromStrips, c);
  }
  for (vtkIdType c = 0; c < fromTriangles->GetNumberOfCells(); ++c)
  {
    triangleVolume += SignedVolume(fromTriangles, c);
  }
  EXPECT_GT(static_cast<double>(triangleVolume), 3.0); // a polyhedral sphere of radius 1
  EXPECT_NEAR(static_cast<double>(triangleVolume), static_cast<double>(stripVolume), 1e-12);
}
