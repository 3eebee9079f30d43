#include "mtMeshCheck.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace
{
// How many point ids a cell of a type may have: [Min, Max], Max < 0 for no limit.
struct SizeRule
{
  vtkIdType Min, Max;
};

SizeRule RuleForType(int type)
{
  switch (type)
  {
    case VTK_EMPTY_CELL:
      return { 0, 0 };
    case VTK_VERTEX:
      return { 1, 1 };
    case VTK_LINE:
      return { 2, 2 };
    case VTK_TRIANGLE:
      return { 3, 3 };
    case VTK_PIXEL:
    case VTK_QUAD:
    case VTK_TETRA:
      return { 4, 4 };
    case VTK_PYRAMID:
      return { 5, 5 };
    case VTK_WEDGE:
      return { 6, 6 };
    case VTK_VOXEL:
    case VTK_HEXAHEDRON:
      return { 8, 8 };
    case VTK_PENTAGONAL_PRISM:
      return { 10, 10 };
    case VTK_HEXAGONAL_PRISM:
      return { 12, 12 };
    case VTK_QUADRATIC_EDGE:
      return { 3, 3 };
    case VTK_QUADRATIC_TRIANGLE:
      return { 6, 6 };
    case VTK_QUADRATIC_QUAD:
      return { 8, 8 };
    case VTK_QUADRATIC_TETRA:
      return { 10, 10 };
    case VTK_QUADRATIC_PYRAMID:
      return { 13, 13 };
    case VTK_QUADRATIC_WEDGE:
      return { 15, 15 };
    case VTK_QUADRATIC_HEXAHEDRON:
      return { 20, 20 };
    case VTK_POLY_VERTEX:
      return { 1, -1 };
    case VTK_POLY_LINE:
      return { 2, -1 };
    case VTK_POLYGON:
    case VTK_TRIANGLE_STRIP:
      return { 3, -1 };
    case VTK_POLYHEDRON:
      return { 4, -1 };
    default:
      return { 0, -1 }; // other cells: their ids are checked, not their number
  }
}

// What is wrong with one cell of a cell array, if anything.
enum class CellFault
{
  None,
  Offsets,
  Size,
  PointId
};

// The first cell in [begin, end) of a cell array's storage with a fault, in parallel; `rule`
// gives each cell's size rule. Returns the cell (or `count`) and its fault.
template <class Array, class RuleOf>
vtkIdType FirstBadCell(Array* offsetsArray, Array* connectivityArray, vtkIdType count,
  vtkIdType numPoints, RuleOf rule, CellFault& fault, vtkIdType& badId)
{
  const auto* offsets = offsetsArray->GetPointer(0);
  const auto* connectivity = connectivityArray->GetPointer(0);
  const vtkIdType size = connectivityArray->GetNumberOfValues();
  if (count > 0 && offsets[0] != 0)
  {
    fault = CellFault::Offsets;
    return 0;
  }
  vtkSMPThreadLocal<vtkIdType> first(count);
  vtkSMPTools::For(0, count,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& mine = first.Local();
      for (vtkIdType c = begin; c < end && c < mine; ++c)
      {
        const vtkIdType lo = offsets[c], hi = offsets[c + 1];
        const SizeRule r = rule(c);
        if (hi < lo || hi > size || hi - lo < r.Min || (r.Max >= 0 && hi - lo > r.Max))
        {
          mine = c;
          break;
        }
        for (vtkIdType k = lo; k < hi; ++k)
        {
          const vtkIdType id = connectivity[k];
          if (id < 0 || id >= numPoints)
          {
            mine = c;
            break;
          }
        }
      }
    });
  vtkIdType bad = count;
  for (vtkIdType f : first)
  {
    bad = std::min(bad, f);
  }
  if (bad < count)
  {
    const vtkIdType lo = offsets[bad], hi = offsets[bad + 1];
    const SizeRule r = rule(bad);
    if (hi < lo || hi > size)
    {
      fault = CellFault::Offsets;
    }
    else if (hi - lo < r.Min || (r.Max >= 0 && hi - lo > r.Max))
    {
      fault = CellFault::Size;
      badId = hi - lo;
    }
    else
    {
      fault = CellFault::PointId;
      badId = *std::find_if(connectivity + lo, connectivity + hi,
        [&](vtkIdType id) { return id < 0 || id >= numPoints; });
    }
  }
  return bad;
}

template <class RuleOf>
vtkIdType FirstBadCell(
  vtkCellArray* cells, vtkIdType numPoints, RuleOf rule, CellFault& fault, vtkIdType& badId)
{
  const vtkIdType count = cells->GetNumberOfCells();
  if (cells->IsStorage64Bit())
  {
    return FirstBadCell(cells->GetOffsetsArray64(), cells->GetConnectivityArray64(), count,
      numPoints, rule, fault, badId);
  }
  return FirstBadCell(cells->GetOffsetsArray32(), cells->GetConnectivityArray32(), count, numPoints,
    rule, fault, badId);
}

std::string DescribeBadCell(
  vtkIdType cell, int type, CellFault fault, vtkIdType badId, vtkIdType numPoints)
{
  std::ostringstream os;
  os << "Cell " << cell << " (a " << vtkCellTypes::GetClassNameFromTypeId(type) << ")";
  const SizeRule r = RuleForType(type);
  switch (fault)
  {
    case CellFault::Offsets:
      os << " has corrupt offsets in its cell array (its ids lie outside the connectivity)";
      break;
    case CellFault::Size:
      os << " has " << badId << " point ids, but ";
      if (r.Max == r.Min)
      {
        os << "a " << vtkCellTypes::GetClassNameFromTypeId(type) << " has " << r.Min;
      }
      else
      {
        os << "one needs at least " << r.Min;
      }
      break;
    default:
      os << " names point " << badId << ", but the data set has " << numPoints << " points";
      break;
  }
  os << "; the mesh was not used.";
  return os.str();
}

std::string CheckPoints(vtkPoints* points)
{
  const vtkIdType numPoints = points->GetNumberOfPoints();
  vtkSMPThreadLocal<vtkIdType> firstBad(numPoints);
  vtkSMPTools::For(0, numPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& first = firstBad.Local();
      for (vtkIdType i = begin; i < end && i < first; ++i)
      {
        double x[3];
        points->GetPoint(i, x);
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          first = i;
        }
      }
    });
  vtkIdType bad = numPoints;
  for (vtkIdType first : firstBad)
  {
    bad = std::min(bad, first);
  }
  if (bad == numPoints)
  {
    return std::string();
  }
  double x[3];
  points->GetPoint(bad, x);
  std::ostringstream os;
  os << "Point " << bad << " has a non-finite coordinate (" << x[0] << ", " << x[1] << ", " << x[2]
     << "); the mesh was not used.";
  return os.str();
}

// The first point or cell data array shorter than the points or cells it describes (what
// interpolation would read past).
std::string CheckAttributes(vtkDataSet* data)
{
  const struct
  {
    vtkFieldData* Arrays;
    vtkIdType Count;
    const char* Kind;
  } fields[2] = { { data->GetPointData(), data->GetNumberOfPoints(), "point" },
    { data->GetCellData(), data->GetNumberOfCells(), "cell" } };
  for (const auto& field : fields)
  {
    for (int a = 0; field.Arrays && a < field.Arrays->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = field.Arrays->GetAbstractArray(a);
      if (array && array->GetNumberOfTuples() < field.Count)
      {
        std::ostringstream os;
        os << "The " << field.Kind << " data array '" << (array->GetName() ? array->GetName() : "")
           << "' has " << array->GetNumberOfTuples() << " tuples for " << field.Count << " "
           << field.Kind << "s; the mesh was not used.";
        return os.str();
      }
    }
  }
  return std::string();
}
} // namespace

std::string mtCheckMesh(vtkDataSet* data)
{
  if (!data)
  {
    return "No data set.";
  }
  vtkPolyData* surface = vtkPolyData::SafeDownCast(data);
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!surface && !grid)
  {
    return std::string();
  }
  vtkPoints* points = surface ? surface->GetPoints() : grid->GetPoints();
  const vtkIdType numPoints = points ? points->GetNumberOfPoints() : 0;
  if (points)
  {
    const std::string problem = CheckPoints(points);
    if (!problem.empty())
    {
      return problem;
    }
  }
  {
    const std::string problem = CheckAttributes(data);
    if (!problem.empty())
    {
      return problem;
    }
  }
  CellFault fault = CellFault::None;
  vtkIdType badId = 0;
  if (grid)
  {
    vtkCellArray* cells = grid->GetCells();
    vtkUnsignedCharArray* typesArray = grid->GetCellTypesArray();
    if (!cells || cells->GetNumberOfCells() == 0)
    {
      return std::string();
    }
    if (!typesArray || typesArray->GetNumberOfValues() != cells->GetNumberOfCells())
    {
      return "The unstructured grid's cell types do not match its cells; the mesh was not used.";
    }
    const unsigned char* types = typesArray->GetPointer(0);
    const vtkIdType bad = FirstBadCell(
      cells, numPoints, [&](vtkIdType c) { return RuleForType(types[c]); }, fault, badId);
    return bad < cells->GetNumberOfCells()
      ? DescribeBadCell(bad, types[bad], fault, badId, numPoints)
      : std::string();
  }
  // A vtkPolyData numbers its cells vertices first, then lines, polygons and strips.
  const struct
  {
    vtkCellArray* Cells;
    int Type;
  } arrays[4] = { { surface->GetVerts(), VTK_POLY_VERTEX }, { surface->GetLines(), VTK_POLY_LINE },
    { surface->GetPolys(), VTK_POLYGON }, { surface->GetStrips(), VTK_TRIANGLE_STRIP } };
  vtkIdType first = 0;
  for (const auto& a : arrays)
  {
    if (!a.Cells || a.Cells->GetNumberOfCells() == 0)
    {
      continue;
    }
    const SizeRule rule = RuleForType(a.Type);
    const vtkIdType bad = FirstBadCell(
      a.Cells, numPoints, [&](vtkIdType) { return rule; }, fault, badId);
    if (bad < a.Cells->GetNumberOfCells())
    {
      return DescribeBadCell(first + bad, a.Type, fault, badId, numPoints);
    }
    first += a.Cells->GetNumberOfCells();
  }
  return std::string();
}
