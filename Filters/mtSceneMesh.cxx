#include "mtSceneMesh.h"

#include "vtkIdTypeArray.h"
#include "vtkMath.h"

#include <algorithm>
#include <cmath>

//------------------------------------------------------------------------------
void mtFarTransform::Apply(double* xyz, vtkIdType count) const
{
  for (vtkIdType i = 0; i < count; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      xyz[3 * i + k] = (xyz[3 * i + k] - this->Center[k]) * this->Scale + this->Target;
    }
  }
}

//------------------------------------------------------------------------------
mtFarTransform mtSceneMesh::ComputeFarTransform(double meanEdgeLength, double target) const
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MIN, VTK_DOUBLE_MIN };
  for (vtkIdType i = 0; i < this->GetNumberOfPoints(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], this->GetPoint(i)[k]);
      hi[k] = std::max(hi[k], this->GetPoint(i)[k]);
    }
  }
  // Every pair of a cell's points is an edge, for triangles and tetrahedra alike.
  long double sum = 0.0L;
  long double edges = 0.0L;
  for (vtkIdType c = 0; c < this->GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids = this->GetCell(c);
    for (int a = 0; a < this->CellSize; ++a)
    {
      for (int b = a + 1; b < this->CellSize; ++b)
      {
        sum += std::sqrt(
          vtkMath::Distance2BetweenPoints(this->GetPoint(ids[a]), this->GetPoint(ids[b])));
        edges += 1.0L;
      }
    }
  }
  mtFarTransform transform;
  for (int k = 0; k < 3; ++k)
  {
    transform.Center[k] = 0.5 * (lo[k] + hi[k]);
  }
  transform.Scale = meanEdgeLength / static_cast<double>(sum / edges);
  transform.Target = target;
  return transform;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPoints> mtSceneMesh::NewPoints() const
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(this->GetNumberOfPoints());
  std::copy(this->Points.begin(), this->Points.end(),
    static_cast<double*>(points->GetData()->GetVoidPointer(0)));
  return points;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkCellArray> mtSceneMesh::NewCells() const
{
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(this->Cells.size()));
  std::copy(this->Cells.begin(), this->Cells.end(), connectivity->GetPointer(0));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(this->CellSize, connectivity);
  return cells;
}
