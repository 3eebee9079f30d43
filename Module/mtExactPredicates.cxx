#include "mtExactPredicates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

// Exported by libtet (TetGen 1.5's copy of Shewchuk's predicates.cxx); tetgen.h declares only
// exactinit and orient3d.
void exactinit(int verbose, int noexact, int nofilter, double maxx, double maxy, double maxz);
double orient3dexact(double* pa, double* pb, double* pc, double* pd);
double orient2dexact(double* pa, double* pb, double* pc);

namespace
{
// exactinit sets the splitter and error-bound constants the exact routines need. They depend
// only on the machine epsilon, so any later exactinit (TetGen calls it on every run) writes the
// same values.
void EnsureExactInit()
{
  static std::once_flag once;
  std::call_once(once, [] { exactinit(0, 0, 1, 1.0, 1.0, 1.0); });
}

constexpr double Epsilon = std::numeric_limits<double>::epsilon() * 0.5; // 2^-53
// Shewchuk's first-stage error bounds for the plain floating-point determinants.
constexpr double Orient3dBound = (7.0 + 56.0 * Epsilon) * Epsilon;
constexpr double Orient2dBound = (3.0 + 16.0 * Epsilon) * Epsilon;
} // namespace

//------------------------------------------------------------------------------
double mtOrient3d(const double a[3], const double b[3], const double c[3], const double d[3])
{
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
    (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
    (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double bound = Orient3dBound * permanent;
  if (det > bound || -det > bound)
  {
    return det;
  }
  EnsureExactInit();
  double pa[3] = { a[0], a[1], a[2] }, pb[3] = { b[0], b[1], b[2] };
  double pc[3] = { c[0], c[1], c[2] }, pd[3] = { d[0], d[1], d[2] };
  return orient3dexact(pa, pb, pc, pd);
}

//------------------------------------------------------------------------------
double mtOrient2d(const double a[2], const double b[2], const double c[2])
{
  const double left = (a[0] - c[0]) * (b[1] - c[1]);
  const double right = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = left - right;
  const double bound = Orient2dBound * (std::fabs(left) + std::fabs(right));
  if (det > bound || -det > bound)
  {
    return det;
  }
  EnsureExactInit();
  double pa[2] = { a[0], a[1] }, pb[2] = { b[0], b[1] }, pc[2] = { c[0], c[1] };
  return orient2dexact(pa, pb, pc);
}

//------------------------------------------------------------------------------
int mtTetrahedronOrientation(
  const double p0[3], const double p1[3], const double p2[3], const double p3[3])
{
  // det[p1-p0, p2-p0, p3-p0] = -orient3d(p0, p1, p2, p3).
  const double o = mtOrient3d(p0, p1, p2, p3);
  return o < 0.0 ? 1 : (o > 0.0 ? -1 : 0);
}

//------------------------------------------------------------------------------
bool mtTetrahedronContains(const double* const v[4], const double p[3])
{
  for (int a = 0; a < 3; ++a)
  {
    const double lo = std::min(std::min(v[0][a], v[1][a]), std::min(v[2][a], v[3][a]));
    const double hi = std::max(std::max(v[0][a], v[1][a]), std::max(v[2][a], v[3][a]));
    if (p[a] < lo || p[a] > hi)
    {
      return false;
    }
  }
  const int sign = mtTetrahedronOrientation(v[0], v[1], v[2], v[3]);
  for (int k = 0; k < 4; ++k)
  {
    const double* w[4] = { v[0], v[1], v[2], v[3] };
    w[k] = p;
    const int o = mtTetrahedronOrientation(w[0], w[1], w[2], w[3]);
    if (o != 0 && o != sign)
    {
      return false;
    }
  }
  return true;
}
