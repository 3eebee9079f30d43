// vtkMatrixTreeLocator's single queries, as vtkAbstractCellLocator defines them (FindCell,
// FindClosestPoint, IntersectWithLine, FindCellsWithinBounds / AlongLine / AlongPlane), and the
// representation of its tree. Each answer names the data set's cell and is evaluated by it, as
// VTK's locators do.
#include "vtkMatrixTreeLocator.h"

#include "mtLocatorBatch.h"
#include "mtLocatorInternals.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

using mt::locator::AllFinite;
using mt::locator::SegmentMeetsBox;
using Vec3 = mt::locator::Vec3;

//------------------------------------------------------------------------------
vtkIdType vtkMatrixTreeLocator::FindCell(
  double x[3], double tol2, vtkGenericCell* cell, double pcoords[3], double* weights)
{
  if (!AllFinite(x, 3) || std::isnan(tol2) || !this->EnsureBuilt())
  {
    return -1;
  }
  auto& in = *this->Internals;
  vtkIdType found = -1;
  if (in.N == 4)
  {
    const vtkIdType t = mt::locator::LocatePoint(in, x);
    found = t >= 0 ? in.PrimitiveCell[t] : -1;
  }
  if (found < 0 && (in.N == 3 || tol2 > 0.0))
  {
    // Surfaces hold a point on a cell; volumes with tol2 take the closest cell within sqrt(tol2).
    double p[3];
    in.ToLocal(x, p);
    Vec3 closest;
    double dist2;
    const vtkIdType q = in.Closest(p, std::max(tol2, 0.0), closest, dist2);
    found = q >= 0 ? in.PrimitiveCell[q] : -1;
  }
  if (found >= 0)
  {
    this->DataSet->GetCell(found, cell);
    double closest[3], dist2;
    int subId;
    cell->EvaluatePosition(x, closest, subId, pcoords, dist2, weights);
  }
  return found;
}

#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
//------------------------------------------------------------------------------
vtkIdType vtkMatrixTreeLocator::FindCell(
  double x[3], double tol2, vtkGenericCell* cell, int& subId, double pcoords[3], double* weights)
{
  subId = 0; // linear cells have one sub-cell (VTK's EvaluatePosition gives them subId 0)
  return this->FindCell(x, tol2, cell, pcoords, weights);
}
#endif

vtkIdType vtkMatrixTreeLocator::FindCell(double x[3])
{
  double pcoords[3], weights[VTK_CELL_SIZE];
  return this->FindCell(x, 0.0, this->GenericCell, pcoords, weights);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindClosestPoint(const double x[3], double closestPoint[3],
  vtkGenericCell* cell, vtkIdType& cellId, int& subId, double& dist2)
{
  int inside;
  if (!this->FindClosestPointWithinRadius(
        const_cast<double*>(x), VTK_DOUBLE_MAX, closestPoint, cell, cellId, subId, dist2, inside))
  {
    cellId = -1;
    dist2 = -1.0;
  }
}

vtkIdType vtkMatrixTreeLocator::FindClosestPointWithinRadius(double x[3], double radius,
  double closestPoint[3], vtkGenericCell* cell, vtkIdType& cellId, int& subId, double& dist2,
  int& inside)
{
  cellId = -1;
  inside = 0;
  subId = 0;
  if (!AllFinite(x, 3) || std::isnan(radius) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  double p[3];
  in.ToLocal(x, p);
  Vec3 closest;
  const double bound2 = radius >= std::sqrt(VTK_DOUBLE_MAX) ? VTK_DOUBLE_MAX : radius * radius;
  const vtkIdType q = in.Closest(p, bound2, closest, dist2);
  if (q < 0)
  {
    return 0;
  }
  cellId = in.PrimitiveCell[q];
  // The answer in VTK's terms: the data set's own cell evaluates the position (the closest
  // point, its squared distance, inside or not).
  this->DataSet->GetCell(cellId, cell);
  double pcoords[3], weights[VTK_CELL_SIZE];
  inside = cell->EvaluatePosition(x, closestPoint, subId, pcoords, dist2, weights) == 1;
  return 1;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeLocator::IntersectWithLine(const double p1[3], const double p2[3], double tol,
  double& t, double x[3], double pcoords[3], int& subId, vtkIdType& cellId, vtkGenericCell* cell)
{
  cellId = -1;
  subId = 0;
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !std::isfinite(tol) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  if (in.N == 3)
  {
    // Traced from where the segment enters the domain, as the batches trace their rays.
    double r[mt::locator::RayValues], t0;
    in.ToLocal(p1, r);
    for (int a = 0; a < 3; ++a)
    {
      r[3 + a] = p2[a] - p1[a];
      r[6 + a] = r[3 + a] != 0.0 ? 1.0 / r[3 + a] : 0.0;
    }
    mt::locator::EnterDomain(p1, in.Tree, 1.0, r, t0);
    const mt::f64::mtTreeView view = in.Tree.View();
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt::f64::mtRayHit hit;
    mt::f64::mtRayCast(&view, nullptr, in.Local.data(), r, r + 3, r + 6, 0.0, r[9], 0, &hit, &c);
    if (hit.Primitive >= 0)
    {
      const double* dir = r + 3;
      cellId = in.PrimitiveCell[hit.Primitive];
      t = t0 + hit.T;
      for (int a = 0; a < 3; ++a)
      {
        x[a] = p1[a] + t * dir[a];
      }
      this->DataSet->GetCell(cellId, cell);
      double closest[3], dist2, weights[VTK_CELL_SIZE];
      cell->EvaluatePosition(x, closest, subId, pcoords, dist2, weights);
      return 1;
    }
    if (tol <= 0.0)
    {
      return 0;
    }
  }
  // Tetrahedra (and triangles missed by less than tol): the cells' own test, over the leaves
  // along the segment.
  vtkNew<vtkIdList> candidates;
  this->FindCellsAlongLine(p1, p2, tol, candidates);
  double best = VTK_DOUBLE_MAX;
  vtkNew<vtkGenericCell> work;
  for (vtkIdType k = 0; k < candidates->GetNumberOfIds(); ++k)
  {
    const vtkIdType id = candidates->GetId(k);
    this->DataSet->GetCell(id, work);
    double tk, xk[3], pk[3];
    int sk;
    if (work->IntersectWithLine(p1, p2, tol, tk, xk, pk, sk) && tk < best)
    {
      best = tk;
      cellId = id;
      t = tk;
      std::copy(xk, xk + 3, x);
      std::copy(pk, pk + 3, pcoords);
      subId = sk;
    }
  }
  if (cellId >= 0)
  {
    this->DataSet->GetCell(cellId, cell);
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeLocator::IntersectWithLine(
  const double p1[3], const double p2[3], vtkPoints* points, vtkIdList* cellIds)
{
  if (points)
  {
    points->Reset();
  }
  if (cellIds)
  {
    cellIds->Reset();
  }
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  double org[3], dir[3];
  in.ToLocal(p1, org);
  for (int a = 0; a < 3; ++a)
  {
    dir[a] = p2[a] - p1[a];
  }
  std::vector<std::pair<double, vtkIdType>> hits; // (t, cell)
  std::vector<char> tested(in.PrimitiveCell.size(), 0);
  if (in.N == 3)
  {
    mt::f64::mtWatertightRay ray;
    mt::f64::mtWatertightSetup(org, dir, &ray);
    in.VisitLeaves([&](const mt::f64::mtBounds& box)
      { return SegmentMeetsBox(org, dir, box.Min, box.Max, 0.0); },
      [&](mt_i32 q)
      {
        if (tested[q])
        {
          return;
        }
        tested[q] = 1;
        double v[4][3];
        mt::f64::mtLoadPrimitive(in.Local.data(), 3, q, v);
        double t, u, w;
        if (mt::f64::mtIntersectTriangle(&ray, v[0], v[1], v[2], 0.0, 1.0, &t, &u, &w))
        {
          hits.emplace_back(t, in.PrimitiveCell[q]);
        }
      });
  }
  else
  {
    vtkNew<vtkIdList> candidates;
    this->FindCellsAlongLine(p1, p2, 0.0, candidates);
    vtkNew<vtkGenericCell> work;
    for (vtkIdType k = 0; k < candidates->GetNumberOfIds(); ++k)
    {
      this->DataSet->GetCell(candidates->GetId(k), work);
      double t, x[3], pc[3];
      int sub;
      if (work->IntersectWithLine(p1, p2, 0.0, t, x, pc, sub))
      {
        hits.emplace_back(t, candidates->GetId(k));
      }
    }
  }
  std::sort(hits.begin(), hits.end());
  for (const auto& hit : hits)
  {
    if (points)
    {
      points->InsertNextPoint(
        p1[0] + hit.first * dir[0], p1[1] + hit.first * dir[1], p1[2] + hit.first * dir[2]);
    }
    if (cellIds)
    {
      cellIds->InsertNextId(hit.second);
    }
  }
  return static_cast<int>(hits.size());
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindCellsWithinBounds(double* bbox, vtkIdList* cells)
{
  cells->Reset();
  if (std::any_of(bbox, bbox + 6, [](double v) { return std::isnan(v); }) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double lo[3], hi[3];
  const double glo[3] = { bbox[0], bbox[2], bbox[4] }, ghi[3] = { bbox[1], bbox[3], bbox[5] };
  in.ToLocal(glo, lo);
  in.ToLocal(ghi, hi);
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box)
    {
      for (int a = 0; a < 3; ++a)
      {
        if (box.Max[a] < lo[a] || box.Min[a] > hi[a])
        {
          return false;
        }
      }
      return true;
    },
    [&](mt_i32 q)
    {
      for (int a = 0; a < 3; ++a)
      {
        double mn = VTK_DOUBLE_MAX, mx = -VTK_DOUBLE_MAX;
        for (int k = 0; k < in.N; ++k)
        {
          mn = std::min(mn, in.GlobalPoint(q, k)[a]);
          mx = std::max(mx, in.GlobalPoint(q, k)[a]);
        }
        if (mx < glo[a] || mn > ghi[a])
        {
          return false;
        }
      }
      return true;
    },
    cells);
}

void vtkMatrixTreeLocator::FindCellsAlongLine(
  const double p1[3], const double p2[3], double tolerance, vtkIdList* cells)
{
  // VTK's meaning (vtkCellLocator): the cells whose bounds the segment meets, here grown by the
  // tolerance. Candidates come from the leaves along the segment.
  cells->Reset();
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !std::isfinite(tolerance) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double a[3], b[3];
  in.ToLocal(p1, a);
  in.ToLocal(p2, b);
  const double dir[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double tol = std::max(0.0, tolerance);
  const double dg[3] = { p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2] };
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box) { return SegmentMeetsBox(a, dir, box.Min, box.Max, tol); },
    [&](mt_i32 q)
    {
      double bounds[6];
      this->DataSet->GetCellBounds(in.PrimitiveCell[q], bounds);
      const double lo[3] = { bounds[0], bounds[2], bounds[4] };
      const double hi[3] = { bounds[1], bounds[3], bounds[5] };
      return SegmentMeetsBox(p1, dg, lo, hi, tol);
    },
    cells);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindCellsAlongPlane(
  const double o[3], const double n[3], double tolerance, vtkIdList* cells)
{
  cells->Reset();
  if (!AllFinite(o, 3) || !AllFinite(n, 3) || !std::isfinite(tolerance) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double origin[3];
  in.ToLocal(o, origin);
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(length > 0.0))
  {
    vtkErrorMacro("FindCellsAlongPlane needs a nonzero normal.");
    return;
  }
  const double normal[3] = { n[0] / length, n[1] / length, n[2] / length };
  const double tol = std::max(0.0, tolerance);
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box)
    {
      double center = 0.0, radius = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        center += normal[a] * (0.5 * (box.Min[a] + box.Max[a]) - origin[a]);
        radius += 0.5 * (box.Max[a] - box.Min[a]) * std::abs(normal[a]);
      }
      return std::abs(center) <= radius + tol;
    },
    [&](mt_i32 q)
    {
      double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
      for (int k = 0; k < in.N; ++k)
      {
        const Vec3 p = in.LocalPoint(q, k);
        const double d = normal[0] * (p[0] - origin[0]) + normal[1] * (p[1] - origin[1]) +
          normal[2] * (p[2] - origin[2]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      return lo <= tol && hi >= -tol;
    },
    cells);
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeLocator::InsideCellBounds(double x[3], vtkIdType cellId)
{
  if (this->CellBounds)
  {
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
    // VTK 9.2: one flat array of 6 doubles per cell (double*, owned by CellBoundsSharedPtr).
    const double* b = this->CellBounds + 6 * cellId;
#else
    // VTK 9.1: double (*CellBounds)[6].
    const double* b = this->CellBounds[cellId];
#endif
    return x[0] >= b[0] && x[0] <= b[1] && x[1] >= b[2] && x[1] <= b[3] && x[2] >= b[4] &&
      x[2] <= b[5];
  }
  return this->Superclass::InsideCellBounds(x, cellId);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::GenerateRepresentation(int level, vtkPolyData* pd)
{
  if (!pd)
  {
    return;
  }
  pd->Initialize();
  if (!this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  const mtMatrixTree& tree = in.Tree;
  const int levels = tree.GetNumberOfLevels();

  // Primitive references per node: a leaf's own, an inner node's the sum over its children
  // (deepest level first, each node adding its count to its parent).
  auto key = [](const mt_i32 ijk[3])
  {
    return (static_cast<std::uint64_t>(ijk[0]) << 42) ^ (static_cast<std::uint64_t>(ijk[1]) << 21) ^
      static_cast<std::uint64_t>(ijk[2]);
  };
  struct Node
  {
    mt_i32 Index[3];
    mt_i32 Entry;
    long long Count;
  };
  std::vector<std::unordered_map<std::uint64_t, Node>> nodes(levels);
  for (int l = 0; l < levels; ++l)
  {
    tree.VisitNodes(l,
      [&](int, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        Node n{ { ijk[0], ijk[1], ijk[2] }, entry,
          entry >= 0 ? tree.LeafStart[entry + 1] - tree.LeafStart[entry] : 0 };
        nodes[l][key(ijk)] = n;
      });
  }
  for (int l = levels - 1; l > 0; --l)
  {
    const mt::f64::mtLevel child = tree.Levels[l].Grid;
    const mt::f64::mtLevel parent = tree.Levels[l - 1].Grid;
    for (const auto& entry : nodes[l])
    {
      mt_i32 up[3];
      mt::f64::mtLevelAncestorIndex(&child, &parent, entry.second.Index, up);
      auto at = nodes[l - 1].find(key(up));
      if (at != nodes[l - 1].end())
      {
        at->second.Count += entry.second.Count;
      }
    }
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkIntArray> levelArray, leafArray;
  vtkNew<vtkIdTypeArray> countArray;
  levelArray->SetName("Level");
  leafArray->SetName("IsLeaf");
  countArray->SetName("PrimitiveCount");
  auto addBox = [&](const mt::f64::mtBounds& box, int lv, const Node& node)
  {
    const vtkIdType base = points->GetNumberOfPoints();
    for (int c = 0; c < 8; ++c)
    {
      points->InsertNextPoint((c & 1 ? box.Max[0] : box.Min[0]) + tree.Origin[0],
        (c & 2 ? box.Max[1] : box.Min[1]) + tree.Origin[1],
        (c & 4 ? box.Max[2] : box.Min[2]) + tree.Origin[2]);
    }
    static const vtkIdType faces[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 },
      { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
    for (const auto& f : faces)
    {
      const vtkIdType ids[4] = { base + f[0], base + f[1], base + f[2], base + f[3] };
      quads->InsertNextCell(4, ids);
      levelArray->InsertNextValue(lv);
      leafArray->InsertNextValue(node.Entry >= 0);
      countArray->InsertNextValue(node.Count);
    }
  };
  for (int l = 0; l < levels; ++l)
  {
    if (level >= 0 && l != level)
    {
      continue;
    }
    // In a fixed order (the directory's), not the hash map's.
    tree.VisitNodes(l,
      [&](int lv, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        if (level >= 0 || entry >= 0)
        {
          addBox(tree.NodeBounds(lv, ijk), lv, nodes[lv][key(ijk)]);
        }
      });
  }
  pd->SetPoints(points);
  pd->SetPolys(quads);
  pd->GetCellData()->AddArray(levelArray);
  pd->GetCellData()->AddArray(leafArray);
  pd->GetCellData()->SetScalars(countArray);
}
