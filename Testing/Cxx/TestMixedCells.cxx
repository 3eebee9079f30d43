// Mixed linear cells in the locator and the probe filter: a hybrid lattice of hexahedra, wedges,
// pyramids and tetrahedra (conforming: every shared face split alike) answers exactly as a
// brute-force exact reference over the original cells does (smallest id on shared faces), on
// vertices, edge and face midpoints, random points and points outside; parametric coordinates
// are the cell's own; the probe agrees with vtkProbeFilter wherever VTK's cell holds the point;
// cells of lower dimension are ignored with one warning.
#include "mtCellSplit.h"
#include "mtExactPredicates.h"
#include "mtExactReference.h"
#include "mtTestSupport.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <vector>

namespace
{
constexpr int N = 6; // hexahedra per axis

// Lattice point (i, j, k), sheared: every coordinate a small dyadic number, so the faces of the
// sheared cells are exactly planar in double.
std::array<double, 3> LatticePoint(double i, double j, double k)
{
  const double h = 0.25;
  return { h * (i + 0.5 * j + 0.25 * k), h * (j + 0.25 * k), h * k };
}

vtkIdType PointId(int i, int j, int k)
{
  return (static_cast<vtkIdType>(k) * (N + 1) + j) * (N + 1) + i; // x fastest
}

// The hybrid lattice: hexahedron (i, j, k) stays a hexahedron, or becomes 2 wedges (split along
// its 0-2 / 4-6 diagonal plane), 3 pyramids (apex at its vertex 6) or 6 tetrahedra (around its
// 0-6 diagonal), by (i + 2j + 3k) mod 4. With point ids increasing in x, then y, then z, each
// of these splits a shared quadrilateral along the diagonal through its smallest id, as the
// locator does, so the mesh is conforming. A "cellIndex" cell array and a linear point field.
vtkSmartPointer<vtkUnstructuredGrid> HybridLattice()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k <= N; ++k)
  {
    for (int j = 0; j <= N; ++j)
    {
      for (int i = 0; i <= N; ++i)
      {
        points->InsertNextPoint(LatticePoint(i, j, k).data());
      }
    }
  }
  grid->SetPoints(points);
  for (int k = 0; k < N; ++k)
  {
    for (int j = 0; j < N; ++j)
    {
      for (int i = 0; i < N; ++i)
      {
        const vtkIdType v[8] = { PointId(i, j, k), PointId(i + 1, j, k), PointId(i + 1, j + 1, k),
          PointId(i, j + 1, k), PointId(i, j, k + 1), PointId(i + 1, j, k + 1),
          PointId(i + 1, j + 1, k + 1), PointId(i, j + 1, k + 1) };
        switch ((i + 2 * j + 3 * k) % 4)
        {
          case 0:
            grid->InsertNextCell(VTK_HEXAHEDRON, 8, v);
            break;
          case 1:
          {
            const vtkIdType a[6] = { v[0], v[1], v[2], v[4], v[5], v[6] };
            const vtkIdType b[6] = { v[0], v[2], v[3], v[4], v[6], v[7] };
            grid->InsertNextCell(VTK_WEDGE, 6, a);
            grid->InsertNextCell(VTK_WEDGE, 6, b);
            break;
          }
          case 2:
          {
            const vtkIdType a[5] = { v[0], v[1], v[2], v[3], v[6] };
            const vtkIdType b[5] = { v[0], v[1], v[5], v[4], v[6] };
            const vtkIdType c[5] = { v[0], v[4], v[7], v[3], v[6] };
            grid->InsertNextCell(VTK_PYRAMID, 5, a);
            grid->InsertNextCell(VTK_PYRAMID, 5, b);
            grid->InsertNextCell(VTK_PYRAMID, 5, c);
            break;
          }
          default:
          {
            const int kuhn[6][4] = { { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 },
              { 0, 4, 5, 6 }, { 0, 5, 1, 6 } };
            for (const auto& t : kuhn)
            {
              const vtkIdType tet[4] = { v[t[0]], v[t[1]], v[t[2]], v[t[3]] };
              grid->InsertNextCell(VTK_TETRA, 4, tet);
            }
            break;
          }
        }
      }
    }
  }
  vtkNew<vtkIntArray> cellIndex;
  cellIndex->SetName("cellIndex");
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    cellIndex->InsertNextValue(static_cast<int>(c));
  }
  grid->GetCellData()->AddArray(cellIndex);
  vtkNew<vtkDoubleArray> linear;
  linear->SetName("linear");
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    const double* x = grid->GetPoint(p);
    linear->InsertNextValue(1.5 + 0.75 * x[0] - 2.0 * x[1] + 0.5 * x[2]);
  }
  grid->GetPointData()->AddArray(linear);
  return grid;
}

// The smallest id of the cells whose closed (convex, planar-faced) region holds p, exactly:
// p is on the inner side of, or on, every face plane (orient3d of three face corners).
class ConvexCellReference
{
public:
  explicit ConvexCellReference(vtkUnstructuredGrid* grid)
    : Grid(grid)
  {
  }
  bool Contains(vtkIdType c, const double p[3]) const
  {
    vtkNew<vtkGenericCell> cell;
    this->Grid->GetCell(c, cell);
    double center[3] = { 0, 0, 0 };
    const vtkIdType n = cell->GetNumberOfPoints();
    for (vtkIdType k = 0; k < n; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        center[a] += cell->GetPoints()->GetPoint(k)[a] / n;
      }
    }
    for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
    {
      vtkCell* face = cell->GetFace(f);
      double a[3], b[3], d[3];
      face->GetPoints()->GetPoint(0, a);
      face->GetPoints()->GetPoint(1, b);
      face->GetPoints()->GetPoint(2, d);
      const double inner = mtOrient3d(a, b, d, center);
      const double side = mtOrient3d(a, b, d, p);
      if (side != 0.0 && (side > 0.0) != (inner > 0.0))
      {
        return false;
      }
    }
    return true;
  }
  vtkIdType Locate(const double p[3]) const
  {
    for (vtkIdType c = 0; c < this->Grid->GetNumberOfCells(); ++c)
    {
      if (this->Contains(c, p))
      {
        return c;
      }
    }
    return -1;
  }

private:
  vtkUnstructuredGrid* Grid;
};

// Vertices, edge and face midpoints and cell centres of the lattice (all exact), random points
// in and around it.
vtkSmartPointer<vtkDoubleArray> HardPoints()
{
  auto points = vtkSmartPointer<vtkDoubleArray>::New();
  points->SetNumberOfComponents(3);
  for (int k = 0; k <= 2 * N; ++k)
  {
    for (int j = 0; j <= 2 * N; ++j)
    {
      for (int i = 0; i <= 2 * N; ++i)
      {
        if ((i + j + k) % 3 == 0) // a third of the half-lattice
        {
          points->InsertNextTuple(LatticePoint(0.5 * i, 0.5 * j, 0.5 * k).data());
        }
      }
    }
  }
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(-0.05, 1.05);
  for (int r = 0; r < 1500; ++r)
  {
    points->InsertNextTuple(LatticePoint(N * unit(rng), N * unit(rng), N * unit(rng)).data());
  }
  return points;
}
// The host, and OpenCL where a device is usable.
std::vector<int> UsableBackends()
{
  std::vector<int> backends = { vtkMatrixTreeLocator::HOST };
  if (vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
  {
    backends.push_back(vtkMatrixTreeLocator::OPENCL);
  }
  return backends;
}

// The cloud probed in `mesh` by our filter (with cell ids) and by vtkProbeFilter with a
// vtkStaticCellLocator prototype, VTK's usual setting.
struct ProbedBothWays
{
  vtkNew<vtkMatrixTreeProbeFilter> Ours;
  vtkNew<vtkProbeFilter> Theirs;
  ProbedBothWays(vtkDataSet* cloud, vtkDataSet* mesh)
  {
    this->Ours->SetInputData(cloud);
    this->Ours->SetSourceData(mesh);
    this->Ours->OutputCellIdsOn();
    this->Ours->Update();
    vtkNew<vtkStaticCellLocator> prototype;
    this->Theirs->SetInputData(cloud);
    this->Theirs->SetSourceData(mesh);
    this->Theirs->SetCellLocatorPrototype(prototype);
    this->Theirs->Update();
  }
};

// A locator of this kind and backend built on `data`, checked to report no error or warning.
vtkSmartPointer<vtkMatrixTreeLocator> QuietlyBuilt(vtkDataSet* data, int tree, int backend)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  auto locator = vtkSmartPointer<vtkMatrixTreeLocator>::New();
  errors->Watch(locator);
  locator->SetTreeType(tree);
  locator->SetBackend(backend);
  locator->SetDataSet(data);
  locator->BuildLocator();
  EXPECT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  EXPECT_EQ(0, errors->GetNumberOfWarnings()) << errors->GetLastWarning();
  return locator;
}

// The channel with its hybrid boundary layer: prisms with twisted faces, pyramids and
// tetrahedra around the cylinder, TetGen's tetrahedra outside.
vtkSmartPointer<vtkUnstructuredGrid> HybridChannel(bool far)
{
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetSceneToChannel();
  source->SetTargetNumberOfCells(8000);
  source->HybridBoundaryLayerOn();
  source->SetFarFromOrigin(far);
  source->Update();
  return source->GetOutput();
}

// Random points in and around the mesh, and the hard ones of randomly chosen cells: for each
// tetrahedron of the cell's split, a vertex, an edge midpoint, a face centroid and that
// centroid one ulp off either way, and its centroid; the centre of each quadrilateral face
// (off both diagonals of a twisted face).
vtkSmartPointer<vtkDoubleArray> ChannelHardPoints(vtkUnstructuredGrid* mesh, int count)
{
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double bounds[6];
  mesh->GetBounds(bounds);
  std::vector<double> points;
  auto add = [&](const double p[3]) { points.insert(points.end(), p, p + 3); };
  for (int i = 0; i < count; ++i)
  {
    double p[3];
    for (int a = 0; a < 3; ++a)
    {
      p[a] = bounds[2 * a] + (1.1 * unit(rng) - 0.05) * (bounds[2 * a + 1] - bounds[2 * a]);
    }
    add(p);
  }
  // Half the chosen cells from the boundary layer (after TetGen's tetrahedra).
  vtkIdType firstLayerCell = 0;
  while (
    firstLayerCell < mesh->GetNumberOfCells() && mesh->GetCellType(firstLayerCell) == VTK_TETRA)
  {
    ++firstLayerCell;
  }
  vtkNew<vtkIdList> ids;
  vtkIdType tets[4 * 6];
  for (int i = 0; i < count / 8; ++i)
  {
    const vtkIdType c = i % 2 ? static_cast<vtkIdType>(unit(rng) * firstLayerCell) % firstLayerCell
                              : firstLayerCell +
        static_cast<vtkIdType>(unit(rng) * (mesh->GetNumberOfCells() - firstLayerCell)) %
          (mesh->GetNumberOfCells() - firstLayerCell);
    mesh->GetCellPoints(c, ids);
    const int type = mesh->GetCellType(c);
    mtSplitCell(type, ids->GetPointer(0), tets);
    for (int t = 0; t < mtTetrahedraPerCell(type); ++t)
    {
      double v[4][3];
      for (int k = 0; k < 4; ++k)
      {
        mesh->GetPoint(tets[4 * t + k], v[k]);
      }
      double mid[3], face[3], center[3], up[3], down[3];
      for (int a = 0; a < 3; ++a)
      {
        mid[a] = 0.5 * (v[0][a] + v[1 + i % 3][a]);
        face[a] = (v[i % 4][a] + v[(i + 1) % 4][a] + v[(i + 2) % 4][a]) / 3.0;
        center[a] = 0.25 * (v[0][a] + v[1][a] + v[2][a] + v[3][a]);
        up[a] = std::nextafter(face[a], std::numeric_limits<double>::max());
        down[a] = std::nextafter(face[a], -std::numeric_limits<double>::max());
      }
      add(v[(i + t) % 4]);
      add(mid);
      add(face);
      add(up);
      add(down);
      add(center);
    }
    vtkNew<vtkGenericCell> cell;
    mesh->GetCell(c, cell);
    for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
    {
      vtkCell* face = cell->GetFace(f);
      if (face->GetNumberOfPoints() != 4)
      {
        continue;
      }
      double centre[3] = { 0, 0, 0 };
      for (int k = 0; k < 4; ++k)
      {
        for (int a = 0; a < 3; ++a)
        {
          centre[a] += 0.25 * face->GetPoints()->GetPoint(k)[a];
        }
      }
      add(centre);
    }
  }
  vtkNew<vtkDoubleArray> array;
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(static_cast<vtkIdType>(points.size() / 3));
  std::copy(points.begin(), points.end(), array->GetPointer(0));
  return array;
}
} // namespace

TEST(MixedCells, HybridLatticeAnswersEqualTheExactReferenceOnBothBackends)
{
  auto grid = HybridLattice();
  const ConvexCellReference reference(grid);
  auto points = HardPoints();
  std::vector<vtkIdType> expected(points->GetNumberOfTuples());
  vtkIdType inside = 0;
  for (vtkIdType i = 0; i < points->GetNumberOfTuples(); ++i)
  {
    expected[i] = reference.Locate(points->GetTuple3(i));
    inside += expected[i] >= 0;
  }
  ASSERT_GT(inside, 1000);
  const std::vector<int> backends = UsableBackends();
  for (int tree : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
  {
    for (int backend : backends)
    {
      vtkSmartPointer<vtkMatrixTreeLocator> locator = QuietlyBuilt(grid, tree, backend);
      vtkNew<vtkIdTypeArray> cells;
      vtkNew<vtkDoubleArray> pcoords;
      locator->FindCellsForPoints(points, cells, pcoords);
      vtkIdType wrong = 0;
      vtkNew<vtkGenericCell> cell;
      for (vtkIdType i = 0; i < points->GetNumberOfTuples(); ++i)
      {
        double x[3];
        points->GetTuple(i, x);
        wrong += cells->GetValue(i) != expected[i];
        EXPECT_EQ(expected[i], locator->FindCell(x)) << "point " << i;
        if (cells->GetValue(i) >= 0)
        {
          // The parametric coordinates of the original cell, as its EvaluatePosition gives.
          grid->GetCell(cells->GetValue(i), cell);
          double closest[3], r[3], dist2, weights[8];
          int subId;
          cell->EvaluatePosition(x, closest, subId, r, dist2, weights);
          for (int a = 0; a < 3; ++a)
          {
            if (cell->GetCellType() == VTK_TETRA)
            {
              // A tetrahedron's come from the batch's own linear solve (to rounding).
              EXPECT_NEAR(r[a], pcoords->GetComponent(i, a), 1e-12);
            }
            else
            {
              EXPECT_EQ(r[a], pcoords->GetComponent(i, a));
            }
          }
        }
      }
      EXPECT_EQ(0, wrong) << locator->GetTreeTypeAsString() << " " << locator->GetBackendAsString();
    }
  }
}

TEST(MixedCells, TwistedFacesLeaveNoGap)
{
  // Hexahedra only, their points numbered at random and the interior points jittered (dyadic
  // offsets up to 0.3 of the spacing): the inner quadrilaterals are not planar, and two cells
  // sharing one cover the same ground only if the locator splits it the same way in both. The
  // outer boundary stays planar, so every point strictly inside the sheared box lies in a cell:
  // a face split two ways would leave gaps (misses) along it.
  std::mt19937_64 rng(8);
  const vtkIdType numPoints = static_cast<vtkIdType>(N + 1) * (N + 1) * (N + 1);
  std::vector<vtkIdType> id(numPoints);
  std::iota(id.begin(), id.end(), 0);
  std::shuffle(id.begin(), id.end(), rng);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numPoints);
  std::uniform_int_distribution<int> step(-5, 5);
  for (int k = 0; k <= N; ++k)
  {
    for (int j = 0; j <= N; ++j)
    {
      for (int i = 0; i <= N; ++i)
      {
        const bool interior = i > 0 && i < N && j > 0 && j < N && k > 0 && k < N;
        const double d = interior ? 0.06 : 0.0; // 0.06 * 5 = 0.3 of the spacing at most
        points->SetPoint(id[PointId(i, j, k)],
          LatticePoint(i + d * step(rng), j + d * step(rng), k + d * step(rng)).data());
      }
    }
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  for (int k = 0; k < N; ++k)
  {
    for (int j = 0; j < N; ++j)
    {
      for (int i = 0; i < N; ++i)
      {
        const vtkIdType v[8] = { id[PointId(i, j, k)], id[PointId(i + 1, j, k)],
          id[PointId(i + 1, j + 1, k)], id[PointId(i, j + 1, k)], id[PointId(i, j, k + 1)],
          id[PointId(i + 1, j, k + 1)], id[PointId(i + 1, j + 1, k + 1)],
          id[PointId(i, j + 1, k + 1)] };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, v);
      }
    }
  }
  vtkNew<vtkDoubleArray> queries;
  queries->SetNumberOfComponents(3);
  std::uniform_real_distribution<double> unit(1e-3, N - 1e-3);
  for (int r = 0; r < 20000; ++r)
  {
    queries->InsertNextTuple(LatticePoint(unit(rng), unit(rng), unit(rng)).data());
  }
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(grid);
  vtkNew<vtkIdTypeArray> cells;
  locator->FindCellsForPoints(queries, cells);
  vtkIdType misses = 0;
  for (vtkIdType i = 0; i < cells->GetNumberOfTuples(); ++i)
  {
    misses += cells->GetValue(i) < 0;
  }
  EXPECT_EQ(0, misses) << "points inside the box in no cell: a face split two ways";
  EXPECT_EQ(0, locator->GetNumberOfSkippedCells());
}

TEST(MixedCells, ProbeAgreesWithVtkProbeFilterWhereItsCellHoldsThePoint)
{
  auto grid = HybridLattice();
  const ConvexCellReference reference(grid);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto hard = HardPoints();
  points->SetData(hard);
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  const ProbedBothWays probed(cloud, grid);
  vtkPointData* a = probed.Ours->GetOutput()->GetPointData();
  vtkPointData* b = probed.Theirs->GetOutput()->GetPointData();
  vtkDataArray* mask = b->GetArray("vtkValidPointMask");
  vtkDataArray* theirCell = b->GetArray("cellIndex");
  vtkIdType compared = 0;
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    double x[3];
    cloud->GetPoint(i, x);
    // Ours: exactly the reference's cell, and a linear field reproduced to rounding.
    const vtkIdType cell = reference.Locate(x);
    ASSERT_EQ(cell, a->GetArray("vtkCellId")->GetComponent(i, 0)) << "point " << i;
    if (cell >= 0)
    {
      const double exact = 1.5 + 0.75 * x[0] - 2.0 * x[1] + 0.5 * x[2];
      EXPECT_NEAR(exact, a->GetArray("linear")->GetComponent(i, 0), 1e-12);
    }
    if (!mask->GetComponent(i, 0) ||
      !reference.Contains(static_cast<vtkIdType>(theirCell->GetComponent(i, 0)), x))
    {
      continue;
    }
    ++compared;
    EXPECT_NEAR(
      b->GetArray("linear")->GetComponent(i, 0), a->GetArray("linear")->GetComponent(i, 0), 1e-12);
  }
  EXPECT_GT(compared, 1000);
}

TEST(MixedCells, CellsOfLowerDimensionAreIgnoredWithOneWarning)
{
  auto grid = HybridLattice();
  const vtkIdType vertex[1] = { 3 };
  const vtkIdType triangle[3] = { 0, 1, 8 };
  const vtkIdType line[2] = { 0, 9 };
  grid->InsertNextCell(VTK_VERTEX, 1, vertex);
  grid->InsertNextCell(VTK_TRIANGLE, 3, triangle);
  grid->InsertNextCell(VTK_LINE, 2, line);
  grid->GetCellData()->Initialize();
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreeLocator> locator;
  errors->Watch(locator);
  locator->SetDataSet(grid);
  locator->BuildLocator();
  EXPECT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
  EXPECT_NE(std::string::npos, errors->GetLastWarning().find("Ignored 3 of"))
    << errors->GetLastWarning();
  // Their points are found in volume cells, never in them.
  for (vtkIdType p : { 0, 1, 3, 8, 9 })
  {
    double x[3];
    grid->GetPoint(p, x);
    const vtkIdType found = locator->FindCell(x);
    EXPECT_GE(found, 0);
    EXPECT_LT(found, grid->GetNumberOfCells() - 3);
  }
}

TEST(MixedCells, HybridChannelAnswersEqualTheExactReferenceNearAndFar)
{
  for (bool far : { false, true })
  {
    auto mesh = HybridChannel(far);
    std::map<int, vtkIdType> types;
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      ++types[mesh->GetCellType(c)];
    }
    ASSERT_GT(types[VTK_WEDGE], 0);
    ASSERT_GT(types[VTK_PYRAMID], 0);
    ASSERT_GT(types[VTK_TETRA], 0);
    const mt::test::ExactPointReference reference(mesh);
    auto points = ChannelHardPoints(mesh, 4000);
    const vtkIdType n = points->GetNumberOfTuples();
    std::vector<vtkIdType> expected(n);
    vtkIdType inside = 0, inLayer = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      expected[i] = reference.Locate(points->GetTuple3(i));
      inside += expected[i] >= 0;
      inLayer += expected[i] >= 0 && mesh->GetCellType(expected[i]) != VTK_TETRA;
    }
    ASSERT_GT(inside, n / 2);
    ASSERT_LT(inside, n);
    ASSERT_GT(inLayer, n / 4) << "the hard points cover the prisms and pyramids";
    double bounds[6];
    mesh->GetBounds(bounds);
    const double extent =
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    const std::vector<int> backends = UsableBackends();
    for (int tree : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
    {
      for (int backend : backends)
      {
        vtkSmartPointer<vtkMatrixTreeLocator> locator = QuietlyBuilt(mesh, tree, backend);
        vtkNew<vtkIdTypeArray> cells;
        vtkNew<vtkDoubleArray> pcoords;
        locator->FindCellsForPoints(points, cells, pcoords);
        vtkIdType misses = 0, wrong = 0, singleWrong = 0;
        double worst = 0.0;
        vtkNew<vtkGenericCell> cell;
        for (vtkIdType i = 0; i < n; ++i)
        {
          const vtkIdType got = cells->GetValue(i);
          misses += expected[i] >= 0 && got < 0;
          wrong += got != expected[i];
          double x[3];
          points->GetTuple(i, x);
          if (i % 5 == 0)
          {
            singleWrong += locator->FindCell(x) != expected[i];
          }
          if (got >= 0)
          {
            // The original cell's parametric coordinates give the point back.
            mesh->GetCell(got, cell);
            double r[3], y[3], weights[8];
            int subId = 0;
            pcoords->GetTuple(i, r);
            cell->EvaluateLocation(subId, r, y, weights);
            for (int a = 0; a < 3; ++a)
            {
              worst = std::max(worst, std::abs(y[a] - x[a]));
            }
          }
        }
        std::printf("hybrid channel%s, %s %s: %lld points (%lld inside, %lld in prisms or "
                    "pyramids): misses %lld, wrong %lld; decided exactly %lld; largest distance "
                    "of x(pcoords) from x %.2g (extent %.2g)\n",
          far ? " far" : "", locator->GetTreeTypeAsString(), locator->GetBackendAsString(),
          static_cast<long long>(n), static_cast<long long>(inside),
          static_cast<long long>(inLayer), static_cast<long long>(misses),
          static_cast<long long>(wrong), static_cast<long long>(locator->GetLastDecidedExactly()),
          worst, extent);
        EXPECT_EQ(0, misses);
        EXPECT_EQ(0, wrong);
        EXPECT_EQ(0, singleWrong);
        EXPECT_GT(locator->GetLastDecidedExactly(), 0) << "points on faces need exact predicates";
        // As the tetrahedral scenes' test: to rounding, and at 1e6 to rounding of coordinates
        // whose ulp is 1.2e-10 (measured 4.7e-10).
        EXPECT_LT(worst, 1e-9 * extent + (far ? 1e-8 : 0.0));
      }
    }
  }
}

TEST(MixedCells, HybridChannelProbeAgreesWithVtkProbeFilterWhereItsCellHoldsThePoint)
{
  // The mesh with each cell's id as cell data: vtkProbeFilter copies it to each point it
  // interpolates, so the cell VTK used is known (it keeps no cell ids of its own).
  vtkNew<vtkUnstructuredGrid> mesh;
  mesh->ShallowCopy(HybridChannel(false));
  vtkNew<vtkDoubleArray> cellIndex;
  cellIndex->SetName("cellIndex");
  cellIndex->SetNumberOfTuples(mesh->GetNumberOfCells());
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    cellIndex->SetValue(c, static_cast<double>(c));
  }
  mesh->GetCellData()->AddArray(cellIndex);
  const mt::test::ExactPointReference reference(mesh);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetData(ChannelHardPoints(mesh, 2000));
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  const ProbedBothWays probed(cloud, mesh);
  vtkPointData* a = probed.Ours->GetOutput()->GetPointData();
  vtkPointData* b = probed.Theirs->GetOutput()->GetPointData();
  vtkDataArray* mask = b->GetArray("vtkValidPointMask");
  vtkIdType compared = 0, comparedInLayer = 0, otherCell = 0;
  double worstSameCell = 0.0, worstOtherCell = 0.0;
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    double x[3];
    cloud->GetPoint(i, x);
    const vtkIdType ourCell = static_cast<vtkIdType>(a->GetArray("vtkCellId")->GetComponent(i, 0));
    ASSERT_EQ(reference.Locate(x), ourCell) << "point " << i;
    const vtkIdType theirCell =
      static_cast<vtkIdType>(b->GetArray("cellIndex")->GetComponent(i, 0));
    if (!mask->GetComponent(i, 0) || !reference.Contains(theirCell, x))
    {
      continue;
    }
    ++compared;
    comparedInLayer += mesh->GetCellType(theirCell) != VTK_TETRA;
    otherCell += theirCell != ourCell;
    double& worst = theirCell == ourCell ? worstSameCell : worstOtherCell;
    for (int k = 0; k < 3; ++k)
    {
      worst = std::max(worst,
        std::abs(b->GetArray("velocity")->GetComponent(i, k) -
          a->GetArray("velocity")->GetComponent(i, k)));
    }
  }
  std::printf("probe: %lld points compared with vtkProbeFilter (%lld in prisms or pyramids); "
              "in the same cell, largest velocity difference %.2g; in another cell that holds "
              "the point too (%lld points, on shared faces), %.2g\n",
    static_cast<long long>(compared), static_cast<long long>(comparedInLayer), worstSameCell,
    static_cast<long long>(otherCell), worstOtherCell);
  EXPECT_GT(compared, 1000);
  EXPECT_GT(comparedInLayer, 200);
  // The same cell's interpolation functions at the same parametric coordinates: rounding.
  EXPECT_LT(worstSameCell, 1e-12);
  // Another cell holding the point (on a shared face, which vtkProbeFilter's threads may pick by
  // their cell hints): its interpolation agrees there up to the face's twist (bilinear on the
  // face against the split); measured 7e-14 here.
  EXPECT_LT(worstOtherCell, 1e-6);
}
