#include "mtExactPredicates.h"

#include "mtPrecision.h"

#include <gmp.h>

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

constexpr double Epsilon = mt::UnitDouble; // Shewchuk's epsilon
// Shewchuk's first-stage error bounds for the plain floating-point determinants.
constexpr double Orient3dBound = (7.0 + 56.0 * Epsilon) * Epsilon;
constexpr double Orient2dBound = (3.0 + 16.0 * Epsilon) * Epsilon;

// Shewchuk's bounds and expansions assume that no product over- or underflows. Differences whose
// magnitudes lie in [2^-300, 2^300] (or are zero) keep every product of up to three of them
// normal; the filter below is used only then.
bool DifferencesInRange(const double* d, int count)
{
  for (int k = 0; k < count; ++k)
  {
    const double m = std::fabs(d[k]);
    if (m != 0.0 && !(m >= 0x1p-300 && m <= 0x1p300))
    {
      return false;
    }
  }
  return true;
}

// Scales the points (count of them, `dims` coordinates each) by the power of two that brings
// the largest magnitude into [0.5, 1): exact, and it keeps the sign of a homogeneous
// determinant. Returns false (nothing scaled) when the points span more than 2^200 in magnitude
// (a nonzero coordinate below 2^-200 of the largest): the expansions could underflow then.
bool ScaleIntoRange(double* v, int count)
{
  double largest = 0.0;
  for (int k = 0; k < count; ++k)
  {
    largest = std::max(largest, std::fabs(v[k]));
  }
  if (largest == 0.0)
  {
    return true;
  }
  int exponent;
  std::frexp(largest, &exponent);
  for (int k = 0; k < count; ++k)
  {
    const double scaled = std::ldexp(v[k], -exponent);
    if (v[k] != 0.0 && std::fabs(scaled) < 0x1p-200)
    {
      return false;
    }
    v[k] = scaled;
  }
  return true;
}

// The sign of det[rows] (n x n, n = 2 or 3, entries differences of doubles) in exact rationals
// (GMP): for the inputs no scaling brings into the expansions' range.
double RationalDeterminantSign(const double* const points[], int n)
{
  // rows: points[k] - points[n], k < n
  mpq_t m[3][3], t, u, det;
  for (int r = 0; r < n; ++r)
  {
    for (int c = 0; c < n; ++c)
    {
      mpq_init(m[r][c]);
      mpq_init(t);
      mpq_set_d(m[r][c], points[r][c]);
      mpq_set_d(t, points[n][c]);
      mpq_sub(m[r][c], m[r][c], t);
      mpq_clear(t);
    }
  }
  mpq_inits(t, u, det, nullptr);
  if (n == 2)
  {
    mpq_mul(t, m[0][0], m[1][1]);
    mpq_mul(u, m[0][1], m[1][0]);
    mpq_sub(det, t, u);
  }
  else
  {
    for (int c = 0; c < 3; ++c)
    {
      // det += m[0][c] * (m[1][c+1] m[2][c+2] - m[1][c+2] m[2][c+1])
      mpq_mul(t, m[1][(c + 1) % 3], m[2][(c + 2) % 3]);
      mpq_mul(u, m[1][(c + 2) % 3], m[2][(c + 1) % 3]);
      mpq_sub(t, t, u);
      mpq_mul(t, t, m[0][c]);
      mpq_add(det, det, t);
    }
  }
  const int sign = mpq_sgn(det);
  mpq_clears(t, u, det, nullptr);
  for (int r = 0; r < n; ++r)
  {
    for (int c = 0; c < n; ++c)
    {
      mpq_clear(m[r][c]);
    }
  }
  return static_cast<double>(sign);
}
} // namespace

//------------------------------------------------------------------------------
double mtOrient3d(const double a[3], const double b[3], const double c[3], const double d[3])
{
  const double diff[9] = { a[0] - d[0], b[0] - d[0], c[0] - d[0], a[1] - d[1], b[1] - d[1],
    c[1] - d[1], a[2] - d[2], b[2] - d[2], c[2] - d[2] };
  if (DifferencesInRange(diff, 9))
  {
    const double adx = diff[0], bdx = diff[1], cdx = diff[2];
    const double ady = diff[3], bdy = diff[4], cdy = diff[5];
    const double adz = diff[6], bdz = diff[7], cdz = diff[8];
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
  }
  EnsureExactInit();
  double v[12] = { a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], d[0], d[1], d[2] };
  if (ScaleIntoRange(v, 12))
  {
    return orient3dexact(v, v + 3, v + 6, v + 9);
  }
  const double* const points[4] = { a, b, c, d };
  return RationalDeterminantSign(points, 3);
}

//------------------------------------------------------------------------------
double mtOrient2d(const double a[2], const double b[2], const double c[2])
{
  const double diff[4] = { a[0] - c[0], b[1] - c[1], a[1] - c[1], b[0] - c[0] };
  if (DifferencesInRange(diff, 4))
  {
    const double left = diff[0] * diff[1];
    const double right = diff[2] * diff[3];
    const double det = left - right;
    const double bound = Orient2dBound * (std::fabs(left) + std::fabs(right));
    if (det > bound || -det > bound)
    {
      return det;
    }
  }
  EnsureExactInit();
  double v[6] = { a[0], a[1], b[0], b[1], c[0], c[1] };
  if (ScaleIntoRange(v, 6))
  {
    return orient2dexact(v, v + 2, v + 4);
  }
  const double* const points[3] = { a, b, c };
  return RationalDeterminantSign(points, 2);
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
