#include "mtPieceRouting.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <numeric>

namespace mt
{
namespace pieces
{
namespace
{
// `to` gets every array of `from`, tuple k of each being tuple order[k] of the original, with
// the same attribute roles.
void PermuteAttributes(
  vtkDataSetAttributes* from, vtkDataSetAttributes* to, const std::vector<vtkIdType>& order)
{
  vtkNew<vtkIdList> sourceIds;
  sourceIds->SetNumberOfIds(static_cast<vtkIdType>(order.size()));
  std::copy(order.begin(), order.end(), sourceIds->begin());
  for (int a = 0; a < from->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = from->GetAbstractArray(a);
    vtkSmartPointer<vtkAbstractArray> copy =
      vtkSmartPointer<vtkAbstractArray>::Take(array->NewInstance());
    copy->SetName(array->GetName());
    copy->SetNumberOfComponents(array->GetNumberOfComponents());
    copy->SetNumberOfTuples(static_cast<vtkIdType>(order.size())); // GetTuples writes into it
    array->GetTuples(sourceIds, copy);
    to->AddArray(copy);
    const int attribute = from->IsArrayAnAttribute(a);
    if (attribute >= 0 && array->GetName())
    {
      to->SetActiveAttribute(array->GetName(), attribute);
    }
  }
}
} // namespace

void CellBounds(vtkUnstructuredGrid* piece, vtkIdType c, double low[3], double high[3])
{
  vtkIdType count;
  const vtkIdType* ids;
  piece->GetCellPoints(c, count, ids);
  for (int a = 0; a < 3; ++a)
  {
    low[a] = std::numeric_limits<double>::infinity();
    high[a] = -std::numeric_limits<double>::infinity();
  }
  for (vtkIdType k = 0; k < count; ++k)
  {
    double p[3];
    piece->GetPoints()->GetPoint(ids[k], p);
    for (int a = 0; a < 3; ++a)
    {
      low[a] = std::min(low[a], p[a]);
      high[a] = std::max(high[a], p[a]);
    }
  }
}

std::vector<unsigned char> OccupiedBins(vtkUnstructuredGrid* piece, const RoutingGrid& grid)
{
  std::vector<unsigned char> bits((grid.Bins() + 7) / 8, 0);
  const int n = grid.Resolution;
  for (vtkIdType c = 0; c < piece->GetNumberOfCells(); ++c)
  {
    double low[3], high[3];
    CellBounds(piece, c, low, high);
    const int i0 = grid.Axis(low[0], 0), i1 = grid.Axis(high[0], 0);
    const int j0 = grid.Axis(low[1], 1), j1 = grid.Axis(high[1], 1);
    const int k0 = grid.Axis(low[2], 2), k1 = grid.Axis(high[2], 2);
    for (int k = k0; k <= k1; ++k)
    {
      for (int j = j0; j <= j1; ++j)
      {
        for (int i = i0; i <= i1; ++i)
        {
          const std::size_t bin = (static_cast<std::size_t>(k) * n + j) * n + i;
          bits[bin >> 3] |= static_cast<unsigned char>(1u << (bin & 7));
        }
      }
    }
  }
  return bits;
}

vtkSmartPointer<vtkUnstructuredGrid> SortedByGlobalId(vtkUnstructuredGrid* piece,
  const std::vector<long long>& globalIds, std::vector<long long>& sorted)
{
  const vtkIdType n = piece->GetNumberOfCells();
  std::vector<vtkIdType> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
    [&](vtkIdType a, vtkIdType b) { return globalIds[a] < globalIds[b]; });
  sorted.resize(n);
  for (vtkIdType k = 0; k < n; ++k)
  {
    sorted[k] = globalIds[order[k]];
  }
  const bool cellsInOrder = std::is_sorted(globalIds.begin(), globalIds.end());
  // The points' global ids, when there are usable ones.
  const vtkIdType numPoints = piece->GetNumberOfPoints();
  std::vector<vtkIdType> pointOrder, newPointId;
  vtkDataArray* pointIds = piece->GetPointData()->GetGlobalIds();
  if (pointIds && pointIds->GetNumberOfComponents() == 1 &&
    pointIds->GetNumberOfTuples() == numPoints && pointIds->GetDataType() != VTK_FLOAT &&
    pointIds->GetDataType() != VTK_DOUBLE)
  {
    std::vector<long long> g(numPoints);
    for (vtkIdType p = 0; p < numPoints; ++p)
    {
      g[p] = static_cast<long long>(pointIds->GetComponent(p, 0));
    }
    if (!std::is_sorted(g.begin(), g.end()))
    {
      pointOrder.resize(numPoints);
      std::iota(pointOrder.begin(), pointOrder.end(), 0);
      std::stable_sort(pointOrder.begin(), pointOrder.end(),
        [&](vtkIdType a, vtkIdType b) { return g[a] < g[b]; });
      newPointId.resize(numPoints);
      for (vtkIdType k = 0; k < numPoints; ++k)
      {
        newPointId[pointOrder[k]] = k;
      }
    }
  }
  if (cellsInOrder && pointOrder.empty())
  {
    return piece;
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (pointOrder.empty())
  {
    grid->SetPoints(piece->GetPoints());
    grid->GetPointData()->ShallowCopy(piece->GetPointData());
  }
  else
  {
    vtkSmartPointer<vtkPoints> points =
      vtkSmartPointer<vtkPoints>::Take(piece->GetPoints()->NewInstance());
    points->SetDataType(piece->GetPoints()->GetDataType());
    points->SetNumberOfPoints(numPoints);
    for (vtkIdType k = 0; k < numPoints; ++k)
    {
      points->SetPoint(k, piece->GetPoint(pointOrder[k]));
    }
    grid->SetPoints(points);
    PermuteAttributes(piece->GetPointData(), grid->GetPointData(), pointOrder);
  }
  grid->GetFieldData()->ShallowCopy(piece->GetFieldData());
  grid->Allocate(n);
  std::vector<vtkIdType> mapped;
  for (vtkIdType k = 0; k < n; ++k)
  {
    vtkIdType count;
    const vtkIdType* ids;
    piece->GetCellPoints(order[k], count, ids);
    mapped.assign(ids, ids + count);
    if (!newPointId.empty())
    {
      for (vtkIdType& id : mapped)
      {
        id = newPointId[id];
      }
    }
    grid->InsertNextCell(piece->GetCellType(order[k]), count, mapped.data());
  }
  PermuteAttributes(piece->GetCellData(), grid->GetCellData(), order);
  return grid;
}

std::string ReadGlobalIds(
  vtkUnstructuredGrid* piece, const char* arrayName, int ranks, std::vector<long long>& globalIds)
{
  const vtkIdType n = piece->GetNumberOfCells();
  vtkDataArray* array =
    arrayName ? piece->GetCellData()->GetArray(arrayName) : piece->GetCellData()->GetGlobalIds();
  globalIds.resize(n);
  if (!array)
  {
    if (ranks == 1)
    {
      std::iota(globalIds.begin(), globalIds.end(), 0LL); // one piece: its ids are global
      return {};
    }
    return arrayName
      ? std::string("its piece has no cell array \"") + arrayName + "\" of global cell ids"
      : "its piece has no global cell ids (a cell data array set as the global "
        "ids attribute, as vtkGenerateGlobalIds makes, or name one with "
        "SetGlobalCellIdArrayName)";
  }
  if (array->GetNumberOfComponents() != 1 || array->GetNumberOfTuples() != n ||
    array->GetDataType() == VTK_FLOAT || array->GetDataType() == VTK_DOUBLE)
  {
    return std::string("its global cell id array \"") +
      (array->GetName() ? array->GetName() : "(unnamed)") + "\" must be one integer per cell";
  }
  for (vtkIdType c = 0; c < n; ++c)
  {
    globalIds[c] = static_cast<long long>(array->GetComponent(c, 0));
    if (globalIds[c] < 0)
    {
      return "cell " + std::to_string(c) + " of its piece has a negative global id";
    }
  }
  std::vector<long long> copy = globalIds;
  std::sort(copy.begin(), copy.end());
  const auto repeated = std::adjacent_find(copy.begin(), copy.end());
  if (repeated != copy.end())
  {
    return "global cell id " + std::to_string(*repeated) + " appears twice in its piece";
  }
  return {};
}

} // namespace pieces
} // namespace mt
