// libFuzzer target: bytes -> a mesh (points, cells of any type with any ids, NaN and huge
// coordinates) -> mtCheckMesh -> vtkMatrixTreeLocator build and queries. Whatever the bytes,
// the locator must answer or refuse with an error: never crash, hang or read out of bounds.
//
// Layout: byte 0 picks a vtkUnstructuredGrid (even) or a vtkPolyData (odd); byte 1 the number
// of points (mod 64), byte 2 the number of cells (mod 32); then per point three int16
// coordinates (/64; INT16_MAX is NaN, INT16_MIN 1e300), per cell a type byte, a count byte and
// that many signed id bytes; what remains are query points. Missing bytes read as zero.
#include "mtMeshCheck.h"
#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace
{
struct Bytes
{
  const std::uint8_t* Data;
  std::size_t Size, At = 0;
  std::uint8_t Byte() { return this->At < this->Size ? this->Data[this->At++] : 0; }
  double Coordinate()
  {
    const std::int16_t v = static_cast<std::int16_t>(this->Byte() | (this->Byte() << 8));
    if (v == std::numeric_limits<std::int16_t>::max())
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return v == std::numeric_limits<std::int16_t>::min() ? 1e300 : v / 64.0;
  }
};

const int CellTypes[] = { VTK_TETRA, VTK_TRIANGLE, VTK_QUAD, VTK_POLYGON, VTK_HEXAHEDRON,
  VTK_VERTEX, VTK_LINE, VTK_TRIANGLE_STRIP, VTK_WEDGE };
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  vtkObject::GlobalWarningDisplayOff(); // errors are the expected answer to most inputs
  Bytes in{ data, size };
  const bool surface = in.Byte() & 1;
  const int numPoints = in.Byte() % 64;
  const int numCells = in.Byte() % 32;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < numPoints; ++i)
  {
    const double x = in.Coordinate(), y = in.Coordinate(), z = in.Coordinate();
    points->InsertNextPoint(x, y, z);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPolyData> polys;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIdList> ids;
  for (int c = 0; c < numCells; ++c)
  {
    const int type = CellTypes[in.Byte() % (sizeof(CellTypes) / sizeof(int))];
    const int count = in.Byte() % 10;
    ids->Reset();
    for (int k = 0; k < count; ++k)
    {
      ids->InsertNextId(static_cast<std::int8_t>(in.Byte()));
    }
    if (surface)
    {
      cells->InsertNextCell(ids);
    }
    else
    {
      grid->InsertNextCell(type, ids);
    }
  }
  vtkDataSet* mesh = grid;
  if (surface)
  {
    polys->SetPoints(points);
    polys->SetPolys(cells);
    mesh = polys;
  }
  else
  {
    grid->SetPoints(points);
  }
  mtCheckMesh(mesh);

  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->SetLeafBudget(1 + in.Byte() % 16);
  locator->BuildLocator();
  vtkNew<vtkDoubleArray> queries;
  queries->SetNumberOfComponents(3);
  while (in.At < in.Size && queries->GetNumberOfTuples() < 16)
  {
    const double x = in.Coordinate(), y = in.Coordinate(), z = in.Coordinate();
    queries->InsertNextTuple3(x, y, z);
  }
  vtkNew<vtkIdTypeArray> found;
  vtkNew<vtkDoubleArray> t;
  for (vtkIdType q = 0; q < queries->GetNumberOfTuples(); ++q)
  {
    double x[3];
    queries->GetTuple(q, x);
    locator->FindCell(x);
    const double origin[3] = { 0.0, 0.0, 0.0 };
    double hit[3], pc[3], tt;
    int subId;
    vtkIdType cell;
    locator->IntersectWithLine(origin, x, 0.0, tt, hit, pc, subId, cell);
  }
  if (surface)
  {
    locator->IntersectRays(queries, queries, 10.0, found, t);
  }
  else
  {
    locator->FindCellsForPoints(queries, found);
  }
  return 0;
}
