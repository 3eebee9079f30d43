#include "mtTestSupport.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <initializer_list>

namespace mt
{
namespace test
{
std::string OutputDirectory()
{
  return MATRIXTREE_TEST_OUTPUT_DIR;
}

std::string BaselineDirectory()
{
  return MATRIXTREE_BASELINE_DIR;
}

void ErrorRecorder::Execute(vtkObject*, unsigned long event, void* data)
{
  const char* text = static_cast<const char*>(data);
  if (event == vtkCommand::ErrorEvent)
  {
    ++this->Errors;
    this->LastError = text ? text : "";
  }
  else if (event == vtkCommand::WarningEvent)
  {
    ++this->Warnings;
    this->LastWarning = text ? text : "";
  }
}

void ErrorRecorder::Watch(vtkObject* object)
{
  object->AddObserver(vtkCommand::ErrorEvent, this);
  object->AddObserver(vtkCommand::WarningEvent, this);
}

void ErrorRecorder::Clear()
{
  this->Errors = 0;
  this->Warnings = 0;
  this->LastError.clear();
  this->LastWarning.clear();
}
namespace
{
// The eight corners of the unit cube (double), with a point scalar.
vtkSmartPointer<vtkPoints> CubeCorners()
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (int k = 0; k < 8; ++k)
  {
    points->InsertNextPoint(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  }
  return points;
}

void AddScalars(vtkDataSet* data, vtkIdType tuples)
{
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(tuples);
  s->Fill(0.5);
  data->GetPointData()->SetScalars(s);
}

// A cube split into 5 tetrahedra, then `extra` (a VTK_TETRA with the given ids).
vtkSmartPointer<vtkUnstructuredGrid> Tetrahedra(std::initializer_list<vtkIdType> extra)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(CubeCorners());
  const vtkIdType tets[5][4] = { { 0, 1, 2, 4 }, { 1, 2, 3, 7 }, { 1, 4, 5, 7 }, { 2, 4, 6, 7 },
    { 1, 2, 4, 7 } };
  for (const auto& t : tets)
  {
    grid->InsertNextCell(VTK_TETRA, 4, t);
  }
  if (extra.size() > 0)
  {
    grid->InsertNextCell(VTK_TETRA, static_cast<vtkIdType>(extra.size()), extra.begin());
  }
  AddScalars(grid, 8);
  return grid;
}

// Two triangles of the cube's bottom face, then `extra` as a polygon.
vtkSmartPointer<vtkPolyData> Polygons(std::initializer_list<vtkIdType> extra)
{
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->SetPoints(CubeCorners());
  vtkNew<vtkCellArray> polys;
  const vtkIdType a[3] = { 0, 1, 3 }, b[3] = { 0, 3, 2 };
  polys->InsertNextCell(3, a);
  polys->InsertNextCell(3, b);
  if (extra.size() > 0)
  {
    polys->InsertNextCell(static_cast<vtkIdType>(extra.size()), extra.begin());
  }
  surface->SetPolys(polys);
  AddScalars(surface, 8);
  return surface;
}
} // namespace

std::vector<BadMesh> BadTetrahedralMeshes()
{
  std::vector<BadMesh> meshes = {
    { "id far out of range", Tetrahedra({ 0, 1, 2, 1000000000 }),
      "Cell 5 (a vtkTetra) names point 1000000000" },
    { "id one past the end", Tetrahedra({ 0, 1, 2, 8 }),
      "names point 8, but the data set has 8 points" },
    { "negative id", Tetrahedra({ 0, -1, 2, 4 }), "names point -1" },
    { "tetrahedron with three ids", Tetrahedra({ 0, 1, 2 }),
      "has 3 point ids, but a vtkTetra has 4" },
    { "tetrahedron with five ids", Tetrahedra({ 0, 1, 2, 4, 7 }), "has 5 point ids" },
  };
  auto shortArray = Tetrahedra({});
  AddScalars(shortArray, 5);
  meshes.push_back({ "short point array", shortArray, "has 5 tuples for 8 points" });
  return meshes;
}

std::vector<BadMesh> BadSurfaces()
{
  return {
    { "triangle id out of range", Polygons({ 0, 1, 1000000000 }),
      "Cell 2 (a vtkPolygon) names point 1000000000" },
    { "quad id out of range", Polygons({ 4, 5, 7, 9 }), "names point 9" },
    { "one-point polygon", Polygons({ 5 }), "has 1 point ids, but one needs at least 3" },
    { "two-point polygon", Polygons({ 5, 6 }), "has 2 point ids, but one needs at least 3" },
  };
}
} // namespace test
} // namespace mt
