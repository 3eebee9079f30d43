// Links MatrixTree::Core from an install prefix and uses it through its public headers only, as
// a user would: the OpenCL context, and vtkMatrixTreeLocator on a small tetrahedral grid (single
// and batch point location, on the host and in OpenCL). Exit code 0 means every check held.
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

namespace
{
int Failures = 0;

void Check(bool ok, const char* what)
{
  if (!ok)
  {
    std::cout << "FAILED: " << what << "\n";
    ++Failures;
  }
}

// n^3 unit cubes, each split into the 6 tetrahedra of its main diagonal (Kuhn), positively
// oriented: a conforming mesh of [0, n]^3.
void MakeGrid(int n, vtkUnstructuredGrid* grid)
{
  vtkNew<vtkPoints> points;
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        points->InsertNextPoint(i, j, k);
      }
    }
  }
  grid->SetPoints(points);
  auto id = [n](int i, int j, int k)
  { return static_cast<vtkIdType>(i + (n + 1) * (j + (n + 1) * k)); };
  const int axes[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  grid->Allocate(6 * n * n * n);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        for (const auto& order : axes)
        {
          int c[3] = { i, j, k };
          vtkIdType tet[4];
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[order[s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          // An odd permutation of the axes gives a negative volume: swap two vertices.
          const bool odd = (order[0] == 0 && order[1] == 2) || (order[0] == 1 && order[1] == 0) ||
            (order[0] == 2 && order[1] == 1);
          if (odd)
          {
            std::swap(tet[2], tet[3]);
          }
          grid->InsertNextCell(VTK_TETRA, 4, tet);
        }
      }
    }
  }
}
} // namespace

int main()
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  std::cout << "OpenCL: " << context->GetDescription() << "\n";
  Check(context->IsUsable(), "the default OpenCL device is usable");

  vtkNew<vtkUnstructuredGrid> grid;
  MakeGrid(3, grid);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  Check(locator->GetNumberOfNodes() > 0, "the locator built a tree");

  // Every cell's centroid lies inside that cell only; points off the mesh are outside.
  vtkNew<vtkDoubleArray> queries;
  queries->SetNumberOfComponents(3);
  std::vector<vtkIdType> expected;
  vtkNew<vtkGenericCell> cell;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    double centroid[3] = { 0, 0, 0 };
    vtkIdType npts;
    const vtkIdType* pts;
    grid->GetCellPoints(c, npts, pts);
    for (vtkIdType v = 0; v < npts; ++v)
    {
      double x[3];
      grid->GetPoint(pts[v], x);
      for (int a = 0; a < 3; ++a)
      {
        centroid[a] += 0.25 * x[a];
      }
    }
    queries->InsertNextTuple(centroid);
    expected.push_back(c);
    double pcoords[3], weights[4];
    const vtkIdType found = locator->FindCell(centroid, 0.0, cell, pcoords, weights);
    Check(found == c, "FindCell finds the cell of each centroid");
    Check(std::abs(pcoords[0] - 0.25) < 1e-12 && std::abs(pcoords[1] - 0.25) < 1e-12 &&
        std::abs(pcoords[2] - 0.25) < 1e-12,
      "the parametric coordinates of a centroid are (1/4, 1/4, 1/4)");
  }
  const double outside[3][3] = { { -0.5, 1.5, 1.5 }, { 1.5, 1.5, 3.25 }, { 100, 100, 100 } };
  for (const auto& x : outside)
  {
    queries->InsertNextTuple(x);
    expected.push_back(-1);
    double p[3] = { x[0], x[1], x[2] };
    Check(locator->FindCell(p) == -1, "FindCell finds no cell off the mesh");
  }

  // The batch gives the same answers on the host and in OpenCL.
  for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
  {
    locator->SetBackend(backend);
    vtkNew<vtkIdTypeArray> ids;
    locator->FindCellsForPoints(queries, ids);
    bool same = ids->GetNumberOfTuples() == static_cast<vtkIdType>(expected.size());
    for (vtkIdType q = 0; same && q < ids->GetNumberOfTuples(); ++q)
    {
      same = ids->GetValue(q) == expected[q];
    }
    Check(same,
      backend == vtkMatrixTreeLocator::HOST ? "FindCellsForPoints on the host"
                                            : "FindCellsForPoints in OpenCL");
  }

  std::cout << (Failures == 0 ? "downstream checks passed" : "downstream checks FAILED") << "\n";
  return Failures == 0 ? 0 : 1;
}
