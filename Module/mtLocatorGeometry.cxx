// The primitives of a data set for vtkMatrixTreeLocator: tetrahedra (checked, oriented, in
// Morton order of their centroids, leaves listing them in cell order) or triangles (of
// triangles, polygons and strips, in cell order), in parallel where the cells are uniform.
#include "mtCellSplit.h"
#include "mtExactPredicates.h"
#include "mtHostPrimitives.h"
#include "mtLocatorInternals.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace
{
using Vec3 = mt::locator::Vec3;
using mt::locator::MortonCode;

// Why cell c of a volume mesh cannot be used (a volume cell the locator does not split).
std::string DescribeUnsupportedCell(vtkUnstructuredGrid* grid, vtkIdType c)
{
  std::ostringstream os;
  const int type = grid->GetCellType(c);
  os << "Cell " << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type) << " (type " << type
     << "); a vtkUnstructuredGrid must hold linear tetrahedra, pyramids, wedges, hexahedra or "
        "voxels (cells of lower dimension are ignored).";
  return os.str();
}

// Counts the cells flagged degenerate (flag 2) and finds the first; `what` says why for the
// message when every cell is.
std::string CountSkipped(vtkMatrixTreeLocatorInternals& in, const std::vector<signed char>& flags,
  vtkIdType numCells, const char* what)
{
  in.SkippedCells = 0;
  in.FirstSkippedCell = -1;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (flags[c] == 2 && in.SkippedCells++ == 0)
    {
      in.FirstSkippedCell = c;
    }
  }
  if (in.SkippedCells == numCells)
  {
    std::ostringstream os;
    os << "Every cell (" << numCells << ") is degenerate (" << what
       << ", exactly): there is nothing to locate, and no search structure was built.";
    return os.str();
  }
  return std::string();
}

// Whether a triangle is flat: its three points collinear, exactly (every projection has zero
// area).
bool TriangleIsFlat(const double p[3][3])
{
  for (int axis = 0; axis < 3; ++axis)
  {
    const double a[2] = { p[0][(axis + 1) % 3], p[0][(axis + 2) % 3] };
    const double b[2] = { p[1][(axis + 1) % 3], p[1][(axis + 2) % 3] };
    const double d[2] = { p[2][(axis + 1) % 3], p[2][(axis + 2) % 3] };
    if (mtOrient2d(a, b, d) != 0.0)
    {
      return false;
    }
  }
  return true;
}

// Extraction of a volume mesh (mtCheckMesh has passed it), in parallel: every linear volume
// cell as its tetrahedra (mtSplitCell), each stored positively oriented; a flat tetrahedron (no
// volume, exactly) is left out, and a cell all of whose tetrahedra are flat is skipped and
// counted. Cells of lower dimension (vertices, lines, polygons) are ignored and counted. The
// tetrahedra lie in Morton order of their centroids (a leaf's tetrahedra then lie close together
// in memory, and the build reads them in order) while leaves list them in cell order (LeafRank,
// the tie order). Returns an empty string, or what is wrong with the first offending cell.
std::string ExtractTetrahedra(vtkMatrixTreeLocatorInternals& in, vtkUnstructuredGrid* grid)
{
  const vtkIdType numCells = grid->GetNumberOfCells();
  vtkPoints* points = grid->GetPoints();
  double bounds[6];
  points->GetBounds(bounds);
  double scale = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    scale = std::max(scale, bounds[2 * a + 1] - bounds[2 * a]);
  }
  scale = scale > 0.0 ? 1.0 / scale : 0.0;
  // The cells' first tetrahedra (an exclusive scan of their counts), and the cells ignored.
  std::vector<vtkIdType>& first = in.Fit(in.Scratch.FirstTetrahedron, numCells + 1);
  first[0] = 0;
  in.IgnoredCells = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const int type = grid->GetCellType(c);
    const int count = mtTetrahedraPerCell(type);
    if (count == 0)
    {
      if (mtCellDimension(type) == 3)
      {
        return DescribeUnsupportedCell(grid, c);
      }
      ++in.IgnoredCells;
    }
    first[c + 1] = first[c] + count;
  }
  const vtkIdType total = first[numCells];
  if (total > static_cast<vtkIdType>(std::numeric_limits<std::uint32_t>::max()))
  {
    return "The mesh splits into " + std::to_string(total) +
      " tetrahedra, more than a matrix tree indexes (2^32 - 1).";
  }
  // Per tetrahedron: its point ids, Morton code, and orientation (0: flat).
  std::vector<vtkIdType>& tetIds = in.Fit(in.Scratch.TetrahedronIds, 4 * total);
  std::vector<std::uint64_t>& codes = in.Fit(in.Scratch.Codes, total);
  std::vector<std::uint32_t>& order = in.Fit(in.Scratch.Order, total);
  std::vector<signed char>& orientation = in.Fit(in.Scratch.Flags, total);
  // A list per thread: vtkCellArray's pointer form of GetCellAtId copies into one shared
  // temporary unless the storage is shareable (32-bit ids), which threads would overwrite.
  vtkSMPThreadLocalObject<vtkIdList> lists;
  vtkSMPTools::For(0, numCells,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdList* ids = lists.Local();
      for (vtkIdType c = begin; c < end; ++c)
      {
        if (first[c + 1] == first[c])
        {
          continue;
        }
        grid->GetCellPoints(c, ids);
        mtSplitCell(grid->GetCellType(c), ids->GetPointer(0), &tetIds[4 * first[c]]);
        for (vtkIdType t = first[c]; t < first[c + 1]; ++t)
        {
          double p[4][3];
          for (int k = 0; k < 4; ++k)
          {
            points->GetPoint(tetIds[4 * t + k], p[k]);
          }
          orientation[t] =
            static_cast<signed char>(mtTetrahedronOrientation(p[0], p[1], p[2], p[3]));
          double f[3];
          for (int a = 0; a < 3; ++a)
          {
            f[a] = (0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]) - bounds[2 * a]) * scale;
          }
          codes[t] = MortonCode(f);
        }
      }
    });
  // Cells with volume but no tetrahedron of volume are degenerate (flag 2 for CountSkipped).
  std::vector<signed char>& skip = in.Fit(in.Scratch.Skip, numCells);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    bool volume = first[c + 1] == first[c]; // ignored cells are not counted as degenerate
    for (vtkIdType t = first[c]; t < first[c + 1] && !volume; ++t)
    {
      volume = orientation[t] != 0;
    }
    skip[c] = volume ? 0 : 2;
  }
  const std::string none = CountSkipped(in, skip, numCells, "zero volume");
  if (!none.empty())
  {
    return none;
  }
  if (in.SkippedCells + in.IgnoredCells == numCells)
  {
    return "The unstructured grid has no volume cells (" + std::to_string(in.IgnoredCells) +
      " cells of lower dimension, " + std::to_string(in.SkippedCells) +
      " degenerate): there is nothing to locate, and no search structure was built.";
  }
  // The tetrahedra kept, ranked in cell order (their place in leaf order), then sorted by code.
  std::vector<std::uint32_t>& rankOf = in.Fit(in.Scratch.Values, total);
  std::vector<vtkIdType>& cellOf = in.Fit(in.Scratch.CellOf, total);
  vtkIdType kept = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    for (vtkIdType t = first[c]; t < first[c + 1]; ++t)
    {
      cellOf[t] = c;
      if (orientation[t] != 0)
      {
        rankOf[t] = static_cast<std::uint32_t>(kept);
        codes[kept] = codes[t];
        order[kept++] = static_cast<std::uint32_t>(t);
      }
    }
  }
  std::vector<std::uint32_t>& sortValues = in.Fit(in.Scratch.SortValues, kept);
  mtHostRadixSort(codes.data(), order.data(), in.Fit(in.Scratch.Keys, kept).data(),
    sortValues.data(), static_cast<std::size_t>(kept), 30);
  in.Fit(in.Global, 12 * static_cast<std::size_t>(kept));
  in.Fit(in.PrimitiveCell, kept);
  in.Fit(in.LeafRank, kept);
  vtkSMPTools::For(0, kept,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType m = begin; m < end; ++m)
      {
        const vtkIdType t = order[m];
        double p[4][3];
        for (int k = 0; k < 4; ++k)
        {
          points->GetPoint(tetIds[4 * t + k], p[k]);
        }
        if (orientation[t] < 0)
        {
          std::swap(p[0], p[1]); // every tetrahedron positively oriented
        }
        std::copy(&p[0][0], &p[0][0] + 12, in.Global.data() + 12 * m);
        in.PrimitiveCell[m] = cellOf[t];
        in.LeafRank[m] = rankOf[t];
      }
    });
  return std::string();
}

// Extraction of a surface made of triangles only (what VTK's sources and filters mostly
// give), in parallel and in cell order. Returns false when the surface holds other cells (the
// general path triangulates polygons and strips); `problem` names the first cell with no
// area (mtCheckMesh has checked the ids).
bool ExtractTriangles(vtkMatrixTreeLocatorInternals& in, vtkPolyData* surface, std::string& problem)
{
  const vtkIdType numCells = surface->GetNumberOfCells();
  if (surface->GetNumberOfPolys() != numCells || surface->GetPolys()->IsHomogeneous() != 3)
  {
    return false;
  }
  vtkCellArray* polys = surface->GetPolys();
  vtkPoints* points = surface->GetPoints();
  in.Fit(in.Global, 9 * static_cast<std::size_t>(numCells));
  in.Fit(in.PrimitiveCell, numCells);
  std::vector<signed char>& bad = in.Fit(in.Scratch.Flags, numCells);
  vtkSMPThreadLocalObject<vtkIdList> lists;
  vtkSMPTools::For(0, numCells,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdList* ids = lists.Local();
      for (vtkIdType c = begin; c < end; ++c)
      {
        polys->GetCellAtId(c, ids);
        double p[3][3];
        for (int k = 0; k < 3; ++k)
        {
          points->GetPoint(ids->GetId(k), p[k]);
        }
        bad[c] = TriangleIsFlat(p) ? 2 : 0;
        std::copy(&p[0][0], &p[0][0] + 9, in.Global.data() + 9 * c);
        in.PrimitiveCell[c] = c;
      }
    });
  problem = CountSkipped(in, bad, numCells, "zero area");
  if (problem.empty() && in.SkippedCells > 0)
  {
    // Leave the flat triangles out (in cell order).
    std::size_t kept = 0;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (!bad[c])
      {
        std::copy_n(in.Global.data() + 9 * c, 9, in.Global.data() + 9 * kept);
        in.PrimitiveCell[kept++] = c;
      }
    }
    in.Global.resize(9 * kept);
    in.PrimitiveCell.resize(kept);
  }
  return true;
}
} // namespace

//------------------------------------------------------------------------------
std::string vtkMatrixTreeLocatorInternals::ExtractPrimitives(vtkDataSet* data)
{
  auto& in = *this;
  in.IgnoredCells = 0;
  vtkPolyData* surface = vtkPolyData::SafeDownCast(data);
  vtkUnstructuredGrid* volume = vtkUnstructuredGrid::SafeDownCast(data);
  const vtkIdType numCells = data->GetNumberOfCells();
  in.N = surface ? 3 : 4;
  if (volume)
  {
    return ExtractTetrahedra(in, volume);
  }
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> triangles;
  bool triangulate = surface != nullptr;
  if (surface)
  {
    // vtkPolyData builds its cell table lazily on first access, which is not thread safe: build
    // it here, so that queries on several threads (GetCell of the cells they find) may follow.
    if (surface->NeedToBuildCells())
    {
      surface->BuildCells();
    }
    std::string problem;
    triangulate = !ExtractTriangles(in, surface, problem);
    if (!problem.empty())
    {
      return problem;
    }
    if (triangulate)
    {
      in.Global.clear();
      in.PrimitiveCell.clear();
      in.Global.reserve(static_cast<std::size_t>(numCells) * 9);
    }
  }
  if (triangulate)
  {
    in.SkippedCells = 0;
    in.FirstSkippedCell = -1;
  }
  for (vtkIdType c = 0; triangulate && c < numCells; ++c)
  {
    const int type = data->GetCellType(c);
    if (type != VTK_TRIANGLE && type != VTK_POLYGON && type != VTK_QUAD &&
      type != VTK_TRIANGLE_STRIP)
    {
      std::ostringstream os;
      os << "Cell " << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type) << " (type "
         << type << "); a vtkPolyData must hold triangles, polygons or strips.";
      return os.str();
    }
    data->GetCell(c, cell);
    ids->Reset();
    triangles->Reset();
    if (type == VTK_TRIANGLE)
    {
      for (int k = 0; k < 3; ++k)
      {
        ids->InsertNextId(cell->GetPointId(k));
      }
    }
    else
    {
      cell->Triangulate(0, ids, triangles);
    }
    // A cell that cannot be triangulated, or whose triangles are all flat, has no area: it is
    // skipped. Flat triangles of a cell that has others are left out too.
    bool area = false;
    for (vtkIdType k = 0; ids->GetNumberOfIds() % 3 == 0 && k < ids->GetNumberOfIds(); k += 3)
    {
      double p[3][3];
      for (int j = 0; j < 3; ++j)
      {
        data->GetPoint(ids->GetId(k + j), p[j]);
      }
      if (TriangleIsFlat(p))
      {
        continue;
      }
      area = true;
      for (int j = 0; j < 3; ++j)
      {
        in.Global.insert(in.Global.end(), p[j], p[j] + 3);
      }
      in.PrimitiveCell.push_back(c);
    }
    if (!area && in.SkippedCells++ == 0)
    {
      in.FirstSkippedCell = c;
    }
  }
  if (triangulate && in.SkippedCells == numCells)
  {
    std::ostringstream os;
    os << "Every cell (" << numCells << ") is degenerate (zero area, exactly): there is nothing "
       << "to locate, and no search structure was built.";
    return os.str();
  }
  return std::string();
}

//------------------------------------------------------------------------------
// The face planes of the tetrahedra (local coordinates, double, rounded to float).
void vtkMatrixTreeLocatorInternals::ComputePlanes()
{
  const std::size_t n = this->PrimitiveCell.size();
  this->Fit(this->Planes, 16 * n);
  static const int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  vtkSMPTools::For(0, static_cast<vtkIdType>(n),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType t = b; t < e; ++t)
      {
        for (int f = 0; f < 4; ++f)
        {
          const Vec3 a = this->LocalPoint(t, faces[f][0]), u = this->LocalPoint(t, faces[f][1]),
                     w = this->LocalPoint(t, faces[f][2]), opposite = this->LocalPoint(t, f);
          Vec3 normal = (u - a).cross(w - a).normalized();
          double d = -normal.dot(a);
          if (normal.dot(opposite) + d > 0.0)
          {
            normal = -normal;
            d = -d;
          }
          float* q = this->Planes.data() + 16 * t + 4 * f;
          q[0] = static_cast<float>(normal[0]);
          q[1] = static_cast<float>(normal[1]);
          q[2] = static_cast<float>(normal[2]);
          q[3] = static_cast<float>(d);
        }
      }
    });
  // |n| = 1 and |p|, |d| <= sqrt(3) E in the domain [0, E]^3: the stored coefficients, the
  // query's float coordinates and the four float operations each err by a few ulps of
  // sqrt(3) E (10 sqrt(3) in all, see mtTetrahedronContainsPlanes); twice that for safety,
  // and the double plane's own error.
  const double extent =
    std::max({ this->Tree.Extent[0], this->Tree.Extent[1], this->Tree.Extent[2] });
  this->PlaneBound = 20.0 * std::sqrt(3.0) * mt::UnitFloat * extent + 1e-12 * extent;
}
