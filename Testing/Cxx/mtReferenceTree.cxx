#include "mtReferenceTree.h"

#include "mtExactPredicates.h"
#include "mtMatrixTreeBuilder.h"

#include <algorithm>

namespace mt
{
namespace test
{
namespace
{
// The 8 corners of a box.
void Corners(const double lo[3], const double hi[3], double corners[8][3])
{
  for (int c = 0; c < 8; ++c)
  {
    corners[c][0] = (c & 1) ? hi[0] : lo[0];
    corners[c][1] = (c & 2) ? hi[1] : lo[1];
    corners[c][2] = (c & 4) ? hi[2] : lo[2];
  }
}

// Whether all corners are strictly on the side `side` (+1 or -1) of the plane (a, b, c), or,
// with `weakly`, on that side or on the plane.
bool CornersOnSide(
  const double* a, const double* b, const double* c, double corners[8][3], int side, bool weakly)
{
  for (int k = 0; k < 8; ++k)
  {
    const double o = mtOrient3d(a, b, c, corners[k]);
    if (!(side > 0 ? (o > 0.0 || (weakly && o == 0.0)) : (o < 0.0 || (weakly && o == 0.0))))
    {
      return false;
    }
  }
  return true;
}

// The projection along `axis` (dropping that coordinate).
void Project(const double* p, int axis, double out[2])
{
  out[0] = p[(axis + 1) % 3];
  out[1] = p[(axis + 2) % 3];
}

// Supporting line of projected edge (a, b) along `axis`: separates when the other vertices are
// on one side (or on the line) and all four corners of the projected box strictly on the other.
bool EdgeLineSeparates(const double* a, const double* b, const double* const* others, int count,
  int axis, double corners[8][3], bool weakly)
{
  double pa[2], pb[2];
  Project(a, axis, pa);
  Project(b, axis, pb);
  bool anyPositive = false, anyNegative = false;
  for (int k = 0; k < count; ++k)
  {
    double p[2];
    Project(others[k], axis, p);
    const double o = mtOrient2d(pa, pb, p);
    anyPositive |= o > 0.0;
    anyNegative |= o < 0.0;
  }
  if (anyPositive && anyNegative)
  {
    return false; // the edge is not on the boundary of the projection
  }
  bool allPositive = true, allNegative = true;
  for (int k = 0; k < 8; ++k)
  {
    double p[2];
    Project(corners[k], axis, p);
    const double o = mtOrient2d(pa, pb, p);
    allPositive &= o > 0.0 || (weakly && o == 0.0);
    allNegative &= o < 0.0 || (weakly && o == 0.0);
  }
  return (!anyPositive && allPositive) || (!anyNegative && allNegative);
}

bool BoxAxesSeparate(
  const double lo[3], const double hi[3], const double* const* v, int n, bool weakly)
{
  for (int a = 0; a < 3; ++a)
  {
    double mn = v[0][a], mx = v[0][a];
    for (int k = 1; k < n; ++k)
    {
      mn = std::min(mn, v[k][a]);
      mx = std::max(mx, v[k][a]);
    }
    if (mx < lo[a] || mn > hi[a] || (weakly && (mx == lo[a] || mn == hi[a])))
    {
      return true;
    }
  }
  return false;
}
} // namespace

//------------------------------------------------------------------------------
bool ExactBoxTriangleOverlap(
  const double lo[3], const double hi[3], const double* v0, const double* v1, const double* v2)
{
  const double* v[3] = { v0, v1, v2 };
  if (BoxAxesSeparate(lo, hi, v, 3, false))
  {
    return false;
  }
  double corners[8][3];
  Corners(lo, hi, corners);
  if (CornersOnSide(v0, v1, v2, corners, 1, false) || CornersOnSide(v0, v1, v2, corners, -1, false))
  {
    return false;
  }
  for (int e = 0; e < 3; ++e)
  {
    const double* other[1] = { v[(e + 2) % 3] };
    for (int axis = 0; axis < 3; ++axis)
    {
      if (EdgeLineSeparates(v[e], v[(e + 1) % 3], other, 1, axis, corners, false))
      {
        return false;
      }
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool ExactBoxTetrahedronOverlap(const double lo[3], const double hi[3], const double* v0,
  const double* v1, const double* v2, const double* v3, bool open)
{
  const double* v[4] = { v0, v1, v2, v3 };
  if (BoxAxesSeparate(lo, hi, v, 4, open))
  {
    return false;
  }
  double corners[8][3];
  Corners(lo, hi, corners);
  static const int faces[4][4] = { { 0, 1, 2, 3 }, { 0, 1, 3, 2 }, { 0, 2, 3, 1 }, { 1, 2, 3, 0 } };
  for (const auto& f : faces)
  {
    // The box strictly on the side of the face away from the fourth vertex.
    const double side = mtOrient3d(v[f[0]], v[f[1]], v[f[2]], v[f[3]]);
    if ((side >= 0.0 && CornersOnSide(v[f[0]], v[f[1]], v[f[2]], corners, -1, open)) ||
      (side <= 0.0 && CornersOnSide(v[f[0]], v[f[1]], v[f[2]], corners, 1, open)))
    {
      return false;
    }
  }
  static const int edges[6][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 }, { 1, 2, 0, 3 },
    { 1, 3, 0, 2 }, { 2, 3, 0, 1 } };
  for (const auto& e : edges)
  {
    const double* other[2] = { v[e[2]], v[e[3]] };
    for (int axis = 0; axis < 3; ++axis)
    {
      if (EdgeLineSeparates(v[e[0]], v[e[1]], other, 2, axis, corners, open))
      {
        return false;
      }
    }
  }
  return true;
}

bool ExactBoxPrimitiveOverlap(
  const double lo[3], const double hi[3], const double* vertices, int verticesPerPrimitive)
{
  return verticesPerPrimitive == 3
    ? ExactBoxTriangleOverlap(lo, hi, vertices, vertices + 3, vertices + 6)
    : ExactBoxTetrahedronOverlap(lo, hi, vertices, vertices + 3, vertices + 6, vertices + 9, true);
}

//------------------------------------------------------------------------------
namespace
{
struct Recursion
{
  const std::vector<double>& Local; // local coordinates
  int N;
  const mtMatrixTree& Tree;
  const mtMatrixTreeSettings& Settings;
  ReferenceTree Result;

  void Visit(int level, const mt_i32 ijk[3], const mt::f64::mtBounds& box,
    std::vector<mt_i32> items, const mt_u32 history[3])
  {
    ReferenceNode& node = this->Result[{ level, ijk[0], ijk[1], ijk[2] }];
    const int window = this->Tree.Kind == MT_OCTREE ? 1 : 3;
    const mt_u32 count = static_cast<mt_u32>(items.size());
    if (!mt::f64::mtShouldSplit(count, history, level, window,
          static_cast<mt_u32>(this->Tree.LeafBudget), this->Tree.GetHeight()))
    {
      node.Leaf = true;
      std::sort(items.begin(), items.end());
      node.Items = items;
      return;
    }
    const auto& parent = this->Tree.Levels[level];
    const auto& child = this->Tree.Levels[level + 1];
    double split = 0.0;
    if (this->Tree.Kind == MT_GENERAL_KD_TREE)
    {
      std::vector<mt_u32> ids(items.begin(), items.end());
      split = mt::f64::mtChooseSplit(
        this->Local.data(), this->N, ids.data(), count, &box, parent.SplitAxis);
      node.Split = split;
    }
    const auto rule =
      mtMatrixTreeBuilder::LevelMembership(this->Tree, level + 1, this->Settings, false);
    const mt::f64::mtMembership m = { rule.Margin, rule.Pad, rule.Open ? 1 : 0, 0 };
    const mt_u32 next[3] = { count, history[0], history[1] };
    const int children = mt::f64::mtLevelNumberOfChildren(&parent.Grid, &child.Grid);
    // Each child by its own separating-axes test (mtSeparatingAxesMeetNode), from the parent's
    // center as the build: the build's mtChildOverlapMask tests all children at once.
    double origin[3];
    mt::f64::mtBoundsCenter(&box, origin);
    std::vector<mt_u32> masks;
    for (mt_i32 p : items)
    {
      double v[4][3];
      mt::f64::mtLoadPrimitive(this->Local.data(), this->N, p, v);
      mt::f64::mtSeparatingAxes axes;
      mt::f64::mtSeparatingAxesInit(v, this->N, origin, &axes);
      mt_u32 mask = 0;
      for (int c = 0; c < children; ++c)
      {
        mt_i32 childIndex[3];
        mt::f64::mtBounds exact;
        mt::f64::mtChildBounds(
          &parent, &child, this->Tree.Kind, ijk, &box, split, c, childIndex, &exact);
        mask |=
          static_cast<mt_u32>(mt::f64::mtSeparatingAxesMeetNode(&axes, &child.Grid, &exact, &m))
          << c;
      }
      masks.push_back(mask);
    }
    for (int c = 0; c < children; ++c)
    {
      std::vector<mt_i32> inside;
      for (std::size_t k = 0; k < items.size(); ++k)
      {
        if ((masks[k] >> c) & 1u)
        {
          inside.push_back(items[k]);
        }
      }
      if (!inside.empty())
      {
        mt_i32 childIndex[3];
        mt::f64::mtBounds exact;
        mt::f64::mtChildBounds(
          &parent, &child, this->Tree.Kind, ijk, &box, split, c, childIndex, &exact);
        this->Visit(level + 1, childIndex, exact, inside, next);
      }
    }
  }
};
} // namespace

ReferenceTree BuildReferenceTree(const std::vector<double>& vertices, int verticesPerPrimitive,
  const mtMatrixTree& built, const mtMatrixTreeSettings& settings)
{
  std::vector<double> local(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
  {
    local[i] = vertices[i] - built.Origin[i % 3];
  }
  Recursion recursion{ local, verticesPerPrimitive, built, settings, {} };
  const std::size_t primitives = vertices.size() / (3 * verticesPerPrimitive);
  // The start level's cells and what they list; their ancestors are inner nodes.
  const int start =
    mtMatrixTreeBuilder::ChooseStartLevel(vertices.data(), primitives, verticesPerPrimitive, built);
  const auto& level = built.Levels[start];
  const auto rule = mtMatrixTreeBuilder::LevelMembership(built, start, settings, false);
  const mt::f64::mtMembership m = { rule.Margin, rule.Pad, rule.Open ? 1 : 0, 0 };
  std::map<std::array<mt_i32, 3>, std::vector<mt_i32>> cells;
  for (std::size_t p = 0; p < primitives; ++p)
  {
    std::vector<mt_u64> keys(mt::f64::mtVisitStartCells(&level, local.data(), verticesPerPrimitive,
      static_cast<mt_i64>(p), m, 0, 0, 0, nullptr, nullptr, nullptr));
    std::vector<mt_u32> values(keys.size());
    mt::f64::mtVisitStartCells(&level, local.data(), verticesPerPrimitive, static_cast<mt_i64>(p),
      m, built.BlockBits, built.SuperBits, 0, keys.data(), values.data(), nullptr);
    for (mt_u64 key : keys)
    {
      std::array<mt_i32, 3> ijk;
      mt::f64::mtNodeKeyIndex(&level, key, built.BlockBits, built.SuperBits, ijk.data());
      cells[ijk].push_back(static_cast<mt_i32>(p));
    }
  }
  for (const auto& cell : cells)
  {
    for (int l = 0; l < start; ++l)
    {
      mt_i32 up[3];
      mt::f64::mtLevelAncestorIndex(&level.Grid, &built.Levels[l].Grid, cell.first.data(), up);
      recursion.Result[{ l, up[0], up[1], up[2] }].Leaf = false;
    }
    mt::f64::mtBounds exact;
    mt::f64::mtLevelNodeBounds(&level.Grid, cell.first.data(), &exact);
    const mt_u32 history[3] = { MT_NO_HISTORY, MT_NO_HISTORY, MT_NO_HISTORY };
    recursion.Visit(start, cell.first.data(), exact, cell.second, history);
  }
  return recursion.Result;
}

//------------------------------------------------------------------------------
ReferenceTree ReadTree(const mtMatrixTree& tree)
{
  ReferenceTree result;
  for (int level = 0; level < tree.GetNumberOfLevels(); ++level)
  {
    tree.VisitNodes(level,
      [&](int l, const mt_i32 ijk[3], mt_i32 entry, mt_i32 slot)
      {
        ReferenceNode& node = result[{ l, ijk[0], ijk[1], ijk[2] }];
        node.Leaf = entry >= 0;
        if (node.Leaf)
        {
          node.Items.assign(tree.LeafItems.begin() + tree.LeafStart[entry],
            tree.LeafItems.begin() + tree.LeafStart[entry + 1]);
          std::sort(node.Items.begin(), node.Items.end());
        }
        else if (tree.Kind == MT_GENERAL_KD_TREE)
        {
          node.Split = tree.Splits[slot];
        }
      });
  }
  return result;
}
} // namespace test
} // namespace mt
