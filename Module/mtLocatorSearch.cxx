// Host searches of a vtkMatrixTreeLocator's tree: exact point location, the closest primitive,
// and the geometric helpers of VTK's single queries.
#include "mtExactPredicates.h"
#include "mtLocatorInternals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

using mt::locator::NodeVisit;
using Vec3 = mt::locator::Vec3;

//------------------------------------------------------------------------------
Vec3 mt::locator::ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

bool mt::locator::SegmentMeetsBox(
  const double a[3], const double dir[3], const double lo[3], const double hi[3], double tol)
{
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    const double l = lo[k] - tol, h = hi[k] + tol;
    if (dir[k] == 0.0)
    {
      if (a[k] < l || a[k] > h)
      {
        return false;
      }
      continue;
    }
    double u = (l - a[k]) / dir[k], v = (h - a[k]) / dir[k];
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 <= t1;
}

double mt::locator::BoxDistance2(const mt::f64::mtBounds& box, const double p[3])
{
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    const double d =
      p[a] < box.Min[a] ? box.Min[a] - p[a] : (p[a] > box.Max[a] ? p[a] - box.Max[a] : 0.0);
    d2 += d * d;
  }
  return d2;
}

//------------------------------------------------------------------------------
// Exact: whether the closed tetrahedron (positive) holds global point x.
bool vtkMatrixTreeLocatorInternals::ExactTetContains(vtkIdType t, const double x[3]) const
{
  const double* v[4] = { this->GlobalPoint(t, 0), this->GlobalPoint(t, 1), this->GlobalPoint(t, 2),
    this->GlobalPoint(t, 3) };
  return mtTetrahedronContains(v, x);
}

// Exact point location: the leaves around x (mtTreeLeavesAround), exact predicates; the cell
// of smallest id that holds x.
vtkIdType vtkMatrixTreeLocatorInternals::ExactLocate(const double x[3]) const
{
  double p[3];
  this->ToLocal(x, p);
  const mt::f64::mtTreeView view = this->Tree.View();
  mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
  mt_i32 leaves[8];
  const int count = mt::f64::mtTreeLeavesAround(&view, p, leaves, &c);
  vtkIdType best = -1;
  for (int l = 0; l < count; ++l)
  {
    for (mt_i32 k = this->Tree.LeafStart[leaves[l]]; k < this->Tree.LeafStart[leaves[l] + 1]; ++k)
    {
      const mt_i32 t = this->Tree.LeafItems[k];
      if (best >= 0 && this->PrimitiveCell[t] >= this->PrimitiveCell[best])
      {
        break; // leaves list their cells in increasing order of cell id
      }
      if (this->ExactTetContains(t, x))
      {
        best = t;
        break;
      }
    }
  }
  return best;
}

//------------------------------------------------------------------------------
// Squared distance from local point p to primitive q, and the closest point (local).
double vtkMatrixTreeLocatorInternals::PrimitiveDistance2(
  vtkIdType q, const double p[3], Vec3& closest) const
{
  const Vec3 x(p[0], p[1], p[2]);
  if (this->N == 3)
  {
    closest = mt::locator::ClosestPointOnTriangle(
      x, this->LocalPoint(q, 0), this->LocalPoint(q, 1), this->LocalPoint(q, 2));
    return (closest - x).squaredNorm();
  }
  // Inside (certified, else exact): distance 0.
  mt::f64::mt_real v[4][3];
  mt::f64::mtLoadPrimitive(this->Local.data(), 4, q, v);
  int inside = mt::f64::mtTetrahedronContainsCertified(v, p, this->InputErrorDouble);
  if (inside == MT_UNCERTAIN)
  {
    double global[3] = { p[0] + this->Tree.Origin[0], p[1] + this->Tree.Origin[1],
      p[2] + this->Tree.Origin[2] };
    inside = this->ExactTetContains(q, global) ? MT_INSIDE : MT_OUTSIDE_CELL;
  }
  if (inside == MT_INSIDE)
  {
    closest = x;
    return 0.0;
  }
  static const int faces[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } };
  double best = std::numeric_limits<double>::max();
  for (const auto& f : faces)
  {
    const Vec3 y = mt::locator::ClosestPointOnTriangle(
      x, this->LocalPoint(q, f[0]), this->LocalPoint(q, f[1]), this->LocalPoint(q, f[2]));
    const double d2 = (y - x).squaredNorm();
    if (d2 < best)
    {
      best = d2;
      closest = y;
    }
  }
  return best;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocatorInternals::PushRoots(std::vector<NodeVisit>& out) const
{
  const auto& root = this->Tree.Levels[0].Grid;
  mt_i32 ijk[3];
  for (ijk[2] = 0; ijk[2] < root.Dims[2]; ++ijk[2])
  {
    for (ijk[1] = 0; ijk[1] < root.Dims[1]; ++ijk[1])
    {
      for (ijk[0] = 0; ijk[0] < root.Dims[0]; ++ijk[0])
      {
        NodeVisit n;
        n.Distance2 = 0;
        n.Level = 0;
        std::copy(ijk, ijk + 3, n.Index);
        mt::f64::mtLevelNodeBounds(&root, ijk, &n.Box);
        out.push_back(n);
      }
    }
  }
}

void vtkMatrixTreeLocatorInternals::PushChildren(
  const NodeVisit& n, mt_i32 slot, std::vector<NodeVisit>& out) const
{
  const auto& level = this->Tree.Levels[n.Level];
  const auto& child = this->Tree.Levels[n.Level + 1];
  const int children = mt::f64::mtLevelNumberOfChildren(&level.Grid, &child.Grid);
  const double split = this->Tree.Kind == MT_GENERAL_KD_TREE ? this->Tree.Splits[slot] : 0.0;
  for (int c = 0; c < children; ++c)
  {
    NodeVisit m;
    m.Level = n.Level + 1;
    m.Distance2 = 0;
    mt::f64::mtChildBounds(
      &level, &child, this->Tree.Kind, n.Index, &n.Box, split, c, m.Index, &m.Box);
    out.push_back(m);
  }
}

//------------------------------------------------------------------------------
// Best-first search for the closest primitive to local point p within sqrt(bound2).
vtkIdType vtkMatrixTreeLocatorInternals::Closest(
  const double p[3], double bound2, Vec3& closest, double& dist2) const
{
  const mt::f64::mtTreeView view = this->Tree.View();
  std::priority_queue<NodeVisit, std::vector<NodeVisit>, std::greater<NodeVisit>> queue;
  std::vector<NodeVisit> children;
  this->PushRoots(children);
  for (NodeVisit& n : children)
  {
    n.Distance2 = mt::locator::BoxDistance2(n.Box, p);
    queue.push(n);
  }
  vtkIdType best = -1;
  dist2 = bound2;
  while (!queue.empty())
  {
    const NodeVisit n = queue.top();
    queue.pop();
    if (n.Distance2 > dist2)
    {
      break;
    }
    children.clear();
    this->ExpandNode(view, n, children,
      [&](mt_i32 q)
      {
        Vec3 y;
        const double d2 = this->PrimitiveDistance2(q, p, y);
        // Ties: the smaller cell id, so the answer does not depend on the order of leaves.
        if (d2 < dist2 ||
          (d2 == dist2 && (best < 0 || this->PrimitiveCell[q] < this->PrimitiveCell[best])))
        {
          best = q;
          dist2 = d2;
          closest = y;
        }
      });
    for (NodeVisit& m : children)
    {
      m.Distance2 = mt::locator::BoxDistance2(m.Box, p);
      if (m.Distance2 <= dist2)
      {
        queue.push(m);
      }
    }
  }
  return best;
}
