#include "mtExactReference.h"

#include "mtCellSplit.h"
#include "mtExactPredicates.h"
#include "mtShared.h"

#include "vtkCellArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <gmp.h>

#include <algorithm>
#include <cmath>

namespace mt
{
namespace test
{
//------------------------------------------------------------------------------
ExactPointReference::ExactPointReference(vtkUnstructuredGrid* mesh)
{
  const vtkIdType n = mesh->GetNumberOfCells();
  double bounds[6];
  mesh->GetBounds(bounds);
  this->Grid = std::max(1, std::min(256, static_cast<int>(std::cbrt(n / 4.0))));
  for (int a = 0; a < 3; ++a)
  {
    this->Lo[a] = bounds[2 * a];
    this->Size[a] = std::max(1e-300, (bounds[2 * a + 1] - bounds[2 * a]) / this->Grid);
  }
  this->Bins.resize(static_cast<std::size_t>(this->Grid) * this->Grid * this->Grid);
  this->FirstTet.reserve(n + 1);
  vtkNew<vtkIdList> ids;
  vtkIdType split[4 * 6];
  for (vtkIdType c = 0; c < n; ++c)
  {
    this->FirstTet.push_back(static_cast<vtkIdType>(this->Tets.size()));
    mesh->GetCellPoints(c, ids);
    const int type = mesh->GetCellType(c);
    // Cells that are not tetrahedra cover the tetrahedra of the locator's conforming split (the
    // rule that defines a cell with twisted faces); cells without volume cover nothing.
    mtSplitCell(type, ids->GetPointer(0), split);
    for (int s = 0; s < mtTetrahedraPerCell(type); ++s)
    {
      std::array<std::array<double, 3>, 4> t;
      double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
      for (int k = 0; k < 4; ++k)
      {
        mesh->GetPoint(split[4 * s + k], t[k].data());
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::min(lo[a], t[k][a]);
          hi[a] = std::max(hi[a], t[k][a]);
        }
      }
      const vtkIdType tet = static_cast<vtkIdType>(this->Tets.size());
      this->Tets.push_back(t);
      this->CellOf.push_back(c);
      int b0[3], b1[3];
      this->Range(lo, b0);
      this->Range(hi, b1);
      for (int z = b0[2]; z <= b1[2]; ++z)
        for (int y = b0[1]; y <= b1[1]; ++y)
          for (int x = b0[0]; x <= b1[0]; ++x)
            this->Bins[(static_cast<std::size_t>(z) * this->Grid + y) * this->Grid + x].push_back(
              tet);
    }
  }
  this->FirstTet.push_back(static_cast<vtkIdType>(this->Tets.size()));
}

void ExactPointReference::Range(const double p[3], int b[3]) const
{
  for (int a = 0; a < 3; ++a)
  {
    b[a] = std::max(0,
      std::min(this->Grid - 1, static_cast<int>(std::floor((p[a] - this->Lo[a]) / this->Size[a]))));
  }
}

bool ExactPointReference::Contains(vtkIdType c, const double p[3]) const
{
  for (vtkIdType tet = this->FirstTet[c]; tet < this->FirstTet[c + 1]; ++tet)
  {
    if (this->TetContains(tet, p))
    {
      return true;
    }
  }
  return false;
}

bool ExactPointReference::TetContains(vtkIdType tet, const double p[3]) const
{
  const auto& t = this->Tets[tet];
  const double* v[4] = { t[0].data(), t[1].data(), t[2].data(), t[3].data() };
  return mtTetrahedronContains(v, p);
}

vtkIdType ExactPointReference::Locate(const double p[3]) const
{
  int b[3];
  this->Range(p, b);
  // Bins hold cells by their bounds; a point on a bin face may also sit in the neighbours'.
  vtkIdType best = -1;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int x = b[0] + dx, y = b[1] + dy, z = b[2] + dz;
        if (x < 0 || y < 0 || z < 0 || x >= this->Grid || y >= this->Grid || z >= this->Grid)
        {
          continue;
        }
        for (vtkIdType tet :
          this->Bins[(static_cast<std::size_t>(z) * this->Grid + y) * this->Grid + x])
        {
          const vtkIdType c = this->CellOf[tet];
          if ((best < 0 || c < best) && this->TetContains(tet, p))
          {
            best = c;
          }
        }
      }
  return best;
}

//------------------------------------------------------------------------------
RayReference::RayReference(vtkPolyData* surface)
{
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> points;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c)
  {
    surface->GetCell(c, cell);
    cell->Triangulate(0, ids, points);
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); k += 3)
    {
      std::array<double, 9> t;
      for (int j = 0; j < 3; ++j)
      {
        surface->GetPoint(ids->GetId(k + j), &t[3 * j]);
      }
      this->Triangles.push_back(t);
      this->CellOf.push_back(c);
    }
  }
  double bounds[6];
  surface->GetBounds(bounds);
  const double cells = std::max(1.0, this->Triangles.size() / 2.0);
  double extent[3], volume = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    extent[a] = std::max(bounds[2 * a + 1] - bounds[2 * a],
      1e-9 * (bounds[1] - bounds[0] + bounds[3] - bounds[2] + bounds[5] - bounds[4]));
    volume *= extent[a];
  }
  const double h = std::cbrt(volume / cells);
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = std::max(1, std::min(512, static_cast<int>(std::ceil(extent[a] / h))));
    this->Lo[a] = bounds[2 * a] - 1e-9 * extent[a];
    this->Size[a] = (extent[a] * (1.0 + 2e-9)) / this->Dims[a];
  }
  this->Bins.resize(static_cast<std::size_t>(this->Dims[0]) * this->Dims[1] * this->Dims[2]);
  for (std::size_t t = 0; t < this->Triangles.size(); ++t)
  {
    int b0[3], b1[3];
    for (int a = 0; a < 3; ++a)
    {
      const double* v = this->Triangles[t].data();
      const double mn = std::min({ v[a], v[3 + a], v[6 + a] }),
                   mx = std::max({ v[a], v[3 + a], v[6 + a] });
      b0[a] = std::max(0,
        std::min(
          this->Dims[a] - 1, static_cast<int>(std::floor((mn - this->Lo[a]) / this->Size[a]))));
      b1[a] = std::max(0,
        std::min(
          this->Dims[a] - 1, static_cast<int>(std::floor((mx - this->Lo[a]) / this->Size[a]))));
    }
    for (int z = b0[2]; z <= b1[2]; ++z)
      for (int y = b0[1]; y <= b1[1]; ++y)
        for (int x = b0[0]; x <= b1[0]; ++x)
          this->Bins[(static_cast<std::size_t>(z) * this->Dims[1] + y) * this->Dims[0] + x]
            .push_back(static_cast<int>(t));
  }
}

vtkIdType RayReference::FirstHit(
  const double org[3], const double dir[3], double tMax, double& t) const
{
  // Clip to the grid's box, then walk its cells in order of t.
  double t0 = 0.0, t1 = tMax;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = this->Lo[a], hi = this->Lo[a] + this->Size[a] * this->Dims[a];
    if (dir[a] == 0.0)
    {
      if (org[a] < lo || org[a] > hi)
      {
        return -1;
      }
      continue;
    }
    double u = (lo - org[a]) / dir[a], v = (hi - org[a]) / dir[a];
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  if (t0 > t1)
  {
    return -1;
  }
  mt::f64::mtWatertightRay ray;
  mt::f64::mtWatertightSetup(org, dir, &ray);
  int cell[3], step[3];
  double next[3], delta[3];
  for (int a = 0; a < 3; ++a)
  {
    const double x = org[a] + t0 * dir[a];
    cell[a] = std::max(0,
      std::min(this->Dims[a] - 1, static_cast<int>(std::floor((x - this->Lo[a]) / this->Size[a]))));
    step[a] = dir[a] > 0 ? 1 : (dir[a] < 0 ? -1 : 0);
    if (step[a] == 0)
    {
      next[a] = 1e300;
      delta[a] = 1e300;
      continue;
    }
    const double face = this->Lo[a] + this->Size[a] * (cell[a] + (step[a] > 0 ? 1 : 0));
    next[a] = (face - org[a]) / dir[a];
    delta[a] = this->Size[a] / std::abs(dir[a]);
  }
  vtkIdType best = -1;
  double bestT = tMax;
  std::size_t bestTriangle = 0;
  for (;;)
  {
    const std::size_t bin =
      (static_cast<std::size_t>(cell[2]) * this->Dims[1] + cell[1]) * this->Dims[0] + cell[0];
    for (int tri : this->Bins[bin])
    {
      const double* v = this->Triangles[tri].data();
      double th, u, w;
      if (mt::f64::mtIntersectTriangle(&ray, v, v + 3, v + 6, 0.0, bestT, &th, &u, &w) &&
        (th < bestT || (th == bestT && (best < 0 || static_cast<std::size_t>(tri) < bestTriangle))))
      {
        bestT = th;
        best = this->CellOf[tri];
        bestTriangle = tri;
      }
    }
    const int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    if (best >= 0 && bestT <= next[a])
    {
      break;
    }
    if (next[a] > t1)
    {
      break;
    }
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= this->Dims[a])
    {
      break;
    }
    next[a] += delta[a];
  }
  t = bestT;
  return best;
}
} // namespace test
} // namespace mt

namespace
{
// Three rational 3-vectors, each entry a double minus an origin, exactly.
struct RationalRows
{
  mpq_t M[3][3];
  RationalRows(const double* const rows[3], const double* origin)
  {
    mpq_t o;
    mpq_init(o);
    for (int r = 0; r < 3; ++r)
    {
      for (int k = 0; k < 3; ++k)
      {
        mpq_init(this->M[r][k]);
        mpq_set_d(this->M[r][k], rows[r][k]);
        if (origin)
        {
          mpq_set_d(o, origin[k]);
          mpq_sub(this->M[r][k], this->M[r][k], o);
        }
      }
    }
    mpq_clear(o);
  }
  ~RationalRows()
  {
    for (auto& row : this->M)
    {
      for (auto& entry : row)
      {
        mpq_clear(entry);
      }
    }
  }
  RationalRows(const RationalRows&) = delete;
  RationalRows& operator=(const RationalRows&) = delete;
};

// det[x; y; z] of three rows of rational 3-vectors (rule of Sarrus), into det.
void RationalDet3(const mpq_t* x, const mpq_t* y, const mpq_t* z, mpq_t det)
{
  mpq_t t;
  mpq_init(t);
  mpq_set_ui(det, 0, 1);
  for (int k = 0; k < 3; ++k)
  {
    mpq_mul(t, x[k], y[(k + 1) % 3]);
    mpq_mul(t, t, z[(k + 2) % 3]);
    mpq_add(det, det, t);
    mpq_mul(t, x[(k + 2) % 3], y[(k + 1) % 3]);
    mpq_mul(t, t, z[k]);
    mpq_sub(det, det, t);
  }
  mpq_clear(t);
}

// The sign of det[a-d; b-d; c-d], in exact rationals.
int RationalOrient3d(const double* a, const double* b, const double* c, const double* d)
{
  const double* rows[3] = { a, b, c };
  RationalRows m(rows, d);
  mpq_t det;
  mpq_init(det);
  RationalDet3(m.M[0], m.M[1], m.M[2], det);
  const int sign = mpq_sgn(det);
  mpq_clear(det);
  return sign;
}
} // namespace

namespace mt
{
namespace test
{
bool RationalRayCrossesTriangleInterior(const double org[3], const double dir[3], const double a[3],
  const double b[3], const double c[3], double tMax)
{
  // Vertices relative to the origin (p = a, b, c), and the direction as a row of its own.
  const double* vertices[3] = { a, b, c };
  RationalRows p(vertices, org);
  const double* directionRow[3] = { dir, dir, dir };
  RationalRows d(directionRow, nullptr);
  // The line passes strictly inside the three edges pq when det[p; q; dir] has one strict sign
  // over them.
  mpq_t side[3], numerator, t, limit;
  mpq_inits(side[0], side[1], side[2], numerator, t, limit, nullptr);
  for (int e = 0; e < 3; ++e)
  {
    RationalDet3(p.M[e], p.M[(e + 1) % 3], d.M[0], side[e]);
  }
  const int s = mpq_sgn(side[0]);
  bool crosses = s != 0 && mpq_sgn(side[1]) == s && mpq_sgn(side[2]) == s;
  if (crosses)
  {
    // It meets the plane at t = det[a - o; b - o; c - o] / (dir . the area vector), the
    // denominator being the sum of the three edge determinants.
    RationalDet3(p.M[0], p.M[1], p.M[2], numerator);
    mpq_add(side[0], side[0], side[1]);
    mpq_add(side[0], side[0], side[2]);
    mpq_div(t, numerator, side[0]);
    mpq_set_d(limit, tMax);
    crosses = mpq_sgn(t) > 0 && mpq_cmp(t, limit) < 0;
  }
  mpq_clears(side[0], side[1], side[2], numerator, t, limit, nullptr);
  return crosses;
}
} // namespace test
} // namespace mt

namespace mt
{
namespace test
{
RationalPointReference::RationalPointReference(vtkUnstructuredGrid* mesh)
{
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    mesh->GetCellPoints(c, ids);
    std::array<std::array<double, 3>, 4> tet;
    for (int k = 0; k < 4; ++k)
    {
      mesh->GetPoint(ids->GetId(k), tet[k].data());
    }
    this->Tets.push_back(tet);
  }
}

vtkIdType RationalPointReference::Locate(const double p[3]) const
{
  for (std::size_t c = 0; c < this->Tets.size(); ++c)
  {
    const auto& v = this->Tets[c];
    bool inBox = true; // exact comparisons: a cheap, exact prefilter
    for (int a = 0; a < 3 && inBox; ++a)
    {
      inBox = p[a] >= std::min({ v[0][a], v[1][a], v[2][a], v[3][a] }) &&
        p[a] <= std::max({ v[0][a], v[1][a], v[2][a], v[3][a] });
    }
    if (!inBox)
    {
      continue;
    }
    const int orientation = RationalOrient3d(v[0].data(), v[1].data(), v[2].data(), v[3].data());
    bool inside = orientation != 0;
    for (int k = 0; k < 4 && inside; ++k)
    {
      const double* w[4] = { v[0].data(), v[1].data(), v[2].data(), v[3].data() };
      w[k] = p;
      const int o = RationalOrient3d(w[0], w[1], w[2], w[3]);
      inside = o == 0 || o == orientation;
    }
    if (inside)
    {
      return static_cast<vtkIdType>(c);
    }
  }
  return -1;
}
} // namespace test
} // namespace mt
