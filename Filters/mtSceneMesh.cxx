#include "mtSceneMesh.h"

#include "vtkTetGenMesher.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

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

//------------------------------------------------------------------------------
vtkIdType mtSurfaceBuilder::AddPoint(double x, double y, double z)
{
  const std::array<double, 3> key{ x, y, z };
  auto inserted = this->Ids.emplace(key, static_cast<vtkIdType>(this->Points.size() / 3));
  if (inserted.second)
  {
    this->Points.insert(this->Points.end(), key.begin(), key.end());
  }
  return inserted.first->second;
}

void mtSurfaceBuilder::AddTriangle(vtkIdType a, vtkIdType b, vtkIdType c, const double outward[3])
{
  const double* pa = this->Points.data() + 3 * a;
  const double* pb = this->Points.data() + 3 * b;
  const double* pc = this->Points.data() + 3 * c;
  const double u[3] = { pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2] };
  const double v[3] = { pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
    u[0] * v[1] - u[1] * v[0] };
  if (n[0] * outward[0] + n[1] * outward[1] + n[2] * outward[2] < 0.0)
  {
    std::swap(b, c);
  }
  this->Triangles.insert(this->Triangles.end(), { a, b, c });
}
void mtSurfaceBuilder::AddQuad(
  vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d, const double outward[3])
{
  const double* p[4] = { this->Points.data() + 3 * a, this->Points.data() + 3 * b,
    this->Points.data() + 3 * c, this->Points.data() + 3 * d };
  double ac = 0.0;
  double bd = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    ac += (p[2][k] - p[0][k]) * (p[2][k] - p[0][k]);
    bd += (p[3][k] - p[1][k]) * (p[3][k] - p[1][k]);
  }
  if (ac <= bd)
  {
    this->AddTriangle(a, b, c, outward);
    this->AddTriangle(a, c, d, outward);
  }
  else
  {
    this->AddTriangle(a, b, d, outward);
    this->AddTriangle(b, c, d, outward);
  }
}
vtkSmartPointer<vtkPolyData> mtSurfaceBuilder::GetPolyData() const
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(this->Points.size() / 3));
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    points->SetPoint(i, this->Points.data() + 3 * i);
  }
  vtkNew<vtkCellArray> polys;
  for (std::size_t t = 0; t < this->Triangles.size(); t += 3)
  {
    polys->InsertNextCell(3, this->Triangles.data() + t);
  }
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->SetPoints(points);
  surface->SetPolys(polys);
  return surface;
}
//------------------------------------------------------------------------------
// Runs `mesher` on `surface` (and `inserted`); on failure returns false and the mesher's error.
bool mtRunTetGen(vtkTetGenMesher* mesher, vtkPolyData* surface, vtkPolyData* inserted,
  mtSceneMesh& mesh, std::string& error)
{
  struct Recorder
  {
    std::string Message;
    static void Record(vtkObject*, unsigned long, void* clientData, void* callData)
    {
      auto* self = static_cast<Recorder*>(clientData);
      if (self->Message.empty() && callData)
      {
        self->Message = static_cast<const char*>(callData);
      }
    }
  };
  Recorder recorder;
  vtkNew<vtkCallbackCommand> observer;
  observer->SetClientData(&recorder);
  observer->SetCallback(&Recorder::Record);
  vtkNew<vtkCallbackCommand> silencer; // the executive's "returned failure": we report it
  silencer->SetCallback([](vtkObject*, unsigned long, void*, void*) {});
  const unsigned long tag = mesher->AddObserver(vtkCommand::ErrorEvent, observer);
  const unsigned long executiveTag =
    mesher->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, silencer);

  mesher->SetInputData(surface);
  mesher->SetInsertedPointsData(inserted);
  mesher->Update();
  mesher->RemoveObserver(tag);
  mesher->GetExecutive()->RemoveObserver(executiveTag);

  vtkUnstructuredGrid* output = mesher->GetOutput();
  if (!recorder.Message.empty() || output->GetNumberOfCells() == 0)
  {
    error = recorder.Message.empty() ? std::string("TetGen produced no cells.") : recorder.Message;
    return false;
  }
  const vtkIdType numPoints = output->GetNumberOfPoints();
  mesh.Points.resize(3 * numPoints);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    output->GetPoint(i, mesh.Points.data() + 3 * i);
  }
  const vtkIdType numCells = output->GetNumberOfCells();
  mesh.Cells.resize(4 * numCells);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    output->GetCellPoints(c, n, ids);
    std::copy(ids, ids + 4, mesh.Cells.data() + 4 * c);
  }
  mesher->SetInputData(nullptr);
  mesher->SetInsertedPointsData(nullptr);
  return true;
}
