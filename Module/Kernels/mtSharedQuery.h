/*
 * mtSharedQuery.h — the locator's per-query work: point in tetrahedron, ray against triangle.
 *
 * Precision-dependent shared code (see mtSharedLevel.h for how it is included).
 *
 * Certified predicates (docs/design.md section 5). Inputs are local coordinates, themselves rounded
 * from the global ones by at most `inputError` per coordinate. An orientation determinant is
 * computed the plain way together with a bound on its error: Shewchuk's first-stage bound for
 * the rounding of the computation, (7 + 56 u) u * permanent, plus the effect of the input
 * rounding, 40 M^2 inputError (M the largest coordinate difference: every one of the 6 triple
 * products moves by at most 3 M^2 times twice the error of a difference). A sign beyond the bound
 * is certain; otherwise the caller decides again: in double, then with exact predicates on the
 * global coordinates (mtExactPredicates, host only).
 *
 * Tetrahedra are stored positively oriented (VTK's convention: Shewchuk's orient3d(v0, v1, v2, v3)
 * is negative). The closed tetrahedron holds p iff each of the four determinants with one vertex
 * replaced by p is negative or zero.
 *
 * Ties: a point on a face shared by several cells belongs to the one of smallest id. Leaves list
 * their primitives in increasing id order (whatever order the geometry is stored in), so the
 * first cell of a leaf that holds the point, with no undecided cell before it, is the answer.
 */

#define MT_INSIDE 1
#define MT_OUTSIDE_CELL 0
#define MT_UNCERTAIN (-1)

#define MT_LOCATE_NONE (-1)      /* no cell holds the point (certified) */
#define MT_LOCATE_UNCERTAIN (-2) /* decide again at a higher precision */

/* mtRayCast flags. */
#define MT_RAY_NEAR_MISSES 1 /* track near misses (hit->NearMiss) */
#define MT_RAY_ANY_HIT 2     /* stop at the first hit found, in any order (occlusion) */

/* The unit roundoff of mt_real (the host constants are mt::UnitDouble and mt::UnitFloat,
 * mtPrecision.h). */
MT_FN mt_real mtUnitRoundoff(void)
{
  return sizeof(mt_real) == 8 ? (mt_real)1.1102230246251565e-16 : (mt_real)5.9604644775390625e-8;
}

/* Machine epsilon of mt_real: the gap from 1 to the next number, twice the unit roundoff. */
MT_FN mt_real mtMachineEpsilon(void)
{
  return (mt_real)2 * mtUnitRoundoff();
}

/* orient3d(a, b, c, d) as computed, without a certificate (the plain tests). The same
 * arithmetic, in the same order, as mtOrient3dCertified's determinant. */
MT_FN mt_real mtOrient3dPlain(
  const mt_real a[3], const mt_real b[3], const mt_real c[3], const mt_real d[3])
{
  const mt_real adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const mt_real ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const mt_real adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  return adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) +
    cdz * (adx * bdy - bdx * ady);
}

/* Shewchuk's orient3d(a, b, c, d) with a certificate: +1 or -1 when the sign is certain, 0 when
 * it is not (including an exact zero). */
MT_FN int mtOrient3dCertified(const mt_real a[3], const mt_real b[3], const mt_real c[3],
  const mt_real d[3], mt_real inputError, mt_real* value)
{
  const mt_real adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const mt_real ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const mt_real adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  const mt_real bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const mt_real cdxady = cdx * ady, adxcdy = adx * cdy;
  const mt_real adxbdy = adx * bdy, bdxady = bdx * ady;
  const mt_real det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const mt_real permanent = (MT_FABS(bdxcdy) + MT_FABS(cdxbdy)) * MT_FABS(adz) +
    (MT_FABS(cdxady) + MT_FABS(adxcdy)) * MT_FABS(bdz) +
    (MT_FABS(adxbdy) + MT_FABS(bdxady)) * MT_FABS(cdz);
  mt_real m = MT_MAX(MT_MAX(MT_FABS(adx), MT_FABS(bdx)), MT_FABS(cdx));
  m = MT_MAX(m, MT_MAX(MT_MAX(MT_FABS(ady), MT_FABS(bdy)), MT_FABS(cdy)));
  m = MT_MAX(m, MT_MAX(MT_MAX(MT_FABS(adz), MT_FABS(bdz)), MT_FABS(cdz)));
  const mt_real u = mtUnitRoundoff();
  /* The bound is itself computed in floating point: a few ulps of slack. */
  const mt_real bound =
    ((mt_real)7 + (mt_real)64 * u) * u * permanent * ((mt_real)1 + (mt_real)8 * u) +
    (mt_real)40 * m * m * inputError * ((mt_real)1 + (mt_real)8 * u);
  *value = det;
  if (det > bound)
  {
    return 1;
  }
  if (-det > bound)
  {
    return -1;
  }
  return 0;
}

/* Whether the closed, positively oriented tetrahedron v holds p: MT_INSIDE, MT_OUTSIDE_CELL or
 * MT_UNCERTAIN (some determinant too close to zero to tell, none certainly positive). */
MT_FN int mtTetrahedronContainsCertified(
  const mt_real v[4][3], const mt_real p[3], mt_real inputError)
{
  mt_real value;
  int strictlyInside = 1;
  const int s0 = mtOrient3dCertified(p, v[1], v[2], v[3], inputError, &value);
  if (s0 > 0)
  {
    return MT_OUTSIDE_CELL;
  }
  strictlyInside &= s0 < 0;
  const int s1 = mtOrient3dCertified(v[0], p, v[2], v[3], inputError, &value);
  if (s1 > 0)
  {
    return MT_OUTSIDE_CELL;
  }
  strictlyInside &= s1 < 0;
  const int s2 = mtOrient3dCertified(v[0], v[1], p, v[3], inputError, &value);
  if (s2 > 0)
  {
    return MT_OUTSIDE_CELL;
  }
  strictlyInside &= s2 < 0;
  const int s3 = mtOrient3dCertified(v[0], v[1], v[2], p, inputError, &value);
  if (s3 > 0)
  {
    return MT_OUTSIDE_CELL;
  }
  strictlyInside &= s3 < 0;
  return strictlyInside ? MT_INSIDE : MT_UNCERTAIN;
}

/* The same test without a certificate: the signs as computed (FLOAT32 and FLOAT64 modes). */
MT_FN int mtTetrahedronContainsPlain(const mt_real v[4][3], const mt_real p[3])
{
  /* Not through mtOrient3dCertified: where it is not inlined its bound costs as much again. */
  if (mtOrient3dPlain(p, v[1], v[2], v[3]) > (mt_real)0 ||
    mtOrient3dPlain(v[0], p, v[2], v[3]) > (mt_real)0 ||
    mtOrient3dPlain(v[0], v[1], p, v[3]) > (mt_real)0)
  {
    return MT_OUTSIDE_CELL;
  }
  return mtOrient3dPlain(v[0], v[1], v[2], p) > (mt_real)0 ? MT_OUTSIDE_CELL : MT_INSIDE;
}

/* The fast path of point location: a tetrahedron as its four face planes (unit outward
 * normal n, offset d: n.x + d <= 0 inside), 16 reals per tetrahedron, computed once on the host
 * in double. One plane test is a dot product; `bound` bounds its error over the whole domain
 * (the rounding of the stored coefficients, of the query's local coordinates and of the
 * evaluation), so a value beyond it is certain. Returns MT_INSIDE, MT_OUTSIDE_CELL or
 * MT_UNCERTAIN (with bound 0: the plain signs, never uncertain). */
MT_FN int mtTetrahedronContainsPlanes(
  MT_GLOBAL const mt_real* planes, const mt_real p[3], mt_real bound)
{
  int strictlyInside = 1;
  for (int f = 0; f < 4; ++f)
  {
    MT_GLOBAL const mt_real* q = planes + 4 * f;
    const mt_real value = q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3];
    if (value > bound)
    {
      return MT_OUTSIDE_CELL;
    }
    strictlyInside &= value < -bound || (bound == (mt_real)0 && value <= (mt_real)0);
  }
  return strictlyInside ? MT_INSIDE : MT_UNCERTAIN;
}

/* Whether tetrahedron `cell` holds local point p: from its vertices (`data`: 12 reals per
 * tetrahedron, positively oriented), certified against `error` (the input's rounding) or with
 * the plain signs; or from its face planes (`usePlanes`; `data`: 16 reals per tetrahedron),
 * certified against the bound `error` (0: plain signs). */
MT_FN int mtTetrahedronHolds(MT_GLOBAL const mt_real* data, int usePlanes, mt_i32 cell,
  const mt_real p[3], mt_real error, int certify)
{
  if (usePlanes)
  {
    return mtTetrahedronContainsPlanes(data + (mt_i64)16 * cell, p, certify ? error : (mt_real)0);
  }
  mt_real v[4][3];
  mtLoadPrimitive(data, 4, cell, v);
  return certify ? mtTetrahedronContainsCertified((const mt_real(*)[3])v, p, error)
                 : mtTetrahedronContainsPlain((const mt_real(*)[3])v, p);
}

/* The cell that holds p among the cells of `count` leaves, each scanned in its own order (the
 * tie order: increasing cell id) up to the first cell that holds p or cannot be decided.
 * MT_LOCATE_NONE when none holds it; MT_LOCATE_UNCERTAIN (certified) when a cell cannot be
 * decided, or when two leaves name different cells (only the caller knows their tie order). */
MT_FN mt_i32 mtLocateInLeaves(const mtTreeView* tree, const mt_i32* leaves, int count,
  MT_GLOBAL const mt_real* data, int usePlanes, const mt_real p[3], mt_real error, int certify,
  mtTraversalCounters* c)
{
  mt_i32 found = MT_LOCATE_NONE;
  for (int l = 0; l < count; ++l)
  {
    const mt_i32 begin = tree->LeafStart[leaves[l]];
    const mt_i32 end = tree->LeafStart[leaves[l] + 1];
    for (mt_i32 k = begin; k < end; ++k)
    {
      const mt_i32 cell = tree->LeafItems[k];
      c->PrimitiveTests += 1;
      const int holds = mtTetrahedronHolds(data, usePlanes, cell, p, error, certify);
      if (holds == MT_UNCERTAIN)
      {
        return MT_LOCATE_UNCERTAIN; /* a cell before the answer may hold p: decide again */
      }
      if (holds == MT_INSIDE)
      {
        if (found >= 0 && found != cell && certify)
        {
          return MT_LOCATE_UNCERTAIN;
        }
        found = found >= 0 ? found : cell;
        break;
      }
    }
  }
  return found;
}

/* Point location in a tree of tetrahedra: the cell holding local point p (ties: smallest id),
 * MT_LOCATE_NONE, or MT_LOCATE_UNCERTAIN. `geometry` holds 12 reals per tetrahedron (positively
 * oriented, local coordinates). The leaf of p and, where p lies on faces of it, the leaves beyond
 * are searched (mtTreeLeavesAround). With certify 0 the plain signs decide and nothing is
 * uncertain. */
MT_FN mt_i32 mtLocatePoint(const mtTreeView* tree, MT_GLOBAL const mt_real* geometry,
  const mt_real p[3], mt_real inputError, int certify, mtTraversalCounters* c)
{
  mt_i32 leaves[8];
  const int count = mtTreeLeavesAround(tree, p, leaves, c);
  if (count <= 0)
  {
    return MT_LOCATE_NONE; /* outside the domain or in empty space: outside every cell */
  }
  return mtLocateInLeaves(tree, leaves, count, geometry, 0, p, inputError, certify, c);
}

/* Point location with the plane test (see mtTetrahedronContainsPlanes and mtLocatePoint).
 * Certified (bound > 0), p is a float query whose coordinates are within `queryError` of the
 * exact ones: only p's own leaf is searched, and p must lie farther than that from its faces (or
 * the answer is uncertain: the exact point may lie in a neighbour). Plain (bound 0), p's
 * neighbours are searched where it lies on a face, as mtLocatePoint does. */
MT_FN mt_i32 mtLocatePointPlanes(const mtTreeView* tree, MT_GLOBAL const mt_real* planes,
  const mt_real p[3], mt_real bound, mt_real queryError, mtTraversalCounters* c)
{
  mt_i32 leaves[8];
  int count;
  if (bound > (mt_real)0)
  {
    const mt_real zero[3] = { (mt_real)0, (mt_real)0, (mt_real)0 };
    mtNodeRef node;
    mtBounds box;
    const int found = mtTreeFindLeaf(tree, p, zero, &node, &box, c);
    if (found == MT_FOUND_OUTSIDE)
    {
      return MT_LOCATE_NONE;
    }
    if (mtTreeNearNodeFace(tree, &box, p, queryError))
    {
      return MT_LOCATE_UNCERTAIN;
    }
    if (found != MT_FOUND_LEAF)
    {
      return MT_LOCATE_NONE;
    }
    leaves[0] = node.Entry;
    count = 1;
  }
  else
  {
    count = mtTreeLeavesAround(tree, p, leaves, c);
  }
  if (count <= 0)
  {
    return MT_LOCATE_NONE;
  }
  return mtLocateInLeaves(tree, leaves, count, planes, 1, p, bound, bound > (mt_real)0, c);
}

/* mtWatertightRay Definition: the per-ray setup of the watertight ray/triangle test (Woop,
 * Benthin and Wald, JCGT 2013): the axis kz of the largest direction component, kx and ky the
 * next two (swapped when dir[kz] < 0 to keep the winding), and the shear that maps the ray onto
 * the z axis. */
typedef struct mtWatertightRay
{
  mt_real Org[3];
  mt_real Sx, Sy, Sz;
  mt_real InputError; /* a bound on the error of each sheared coordinate from rounded inputs */
  int Kx, Ky, Kz;
  int Pad0;
} mtWatertightRay;

MT_FN void mtWatertightSetup(const mt_real org[3], const mt_real dir[3], mtWatertightRay* r)
{
  const mt_real ax = MT_FABS(dir[0]), ay = MT_FABS(dir[1]), az = MT_FABS(dir[2]);
  int kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
  int kx = (kz + 1) % 3;
  int ky = (kx + 1) % 3;
  if (dir[kz] < (mt_real)0)
  {
    const int swap = kx;
    kx = ky;
    ky = swap;
  }
  r->Kx = kx;
  r->Ky = ky;
  r->Kz = kz;
  r->Pad0 = 0;
  r->Org[0] = org[0];
  r->Org[1] = org[1];
  r->Org[2] = org[2];
  /* Division once per ray; the result need not be the same on host and device bit for bit,
   * only consistent for all triangles of one ray (watertightness). */
  r->Sz = (mt_real)1 / dir[kz];
  r->Sx = dir[kx] * r->Sz;
  r->Sy = dir[ky] * r->Sz;
  r->InputError = (mt_real)0;
}

/* The certified tests' bound on the rounding of their inputs: the ray's origin and the vertices
 * (coordinates of magnitude up to `scale`) rounded to this precision, the subtraction of the
 * origin and the shear. Each sheared coordinate is then off by at most a few units of roundoff
 * of `scale`, however small it is itself (a long thin triangle seen from close by). */
MT_FN void mtWatertightSetInputScale(mtWatertightRay* r, mt_real scale)
{
  const mt_real epsilon = mtMachineEpsilon();
  r->InputError = (mt_real)4 * epsilon * scale;
}

/* A vertex relative to the ray's origin, permuted to (kx, ky, kz): what the tests below take. */
MT_FN void mtWatertightRelative(
  const mtWatertightRay* r, const mt_real p[3], mt_real* x, mt_real* y, mt_real* z)
{
  *x = p[r->Kx] - r->Org[r->Kx];
  *y = p[r->Ky] - r->Org[r->Ky];
  *z = p[r->Kz] - r->Org[r->Kz];
}

/* The sheared vertices (x, y; the vertices relative to the ray's origin, permuted to (kx, ky,
 * kz)) and the edge functions U, V, W of one triangle; returns whether their signs differ (the
 * ray misses it), which ends most tests. */
MT_FN int mtWatertightEdgeFunctions(const mtWatertightRay* r, mt_real Ax, mt_real Ay, mt_real Az,
  mt_real Bx, mt_real By, mt_real Bz, mt_real Cx, mt_real Cy, mt_real Cz, mt_real* ax, mt_real* ay,
  mt_real* bx, mt_real* by, mt_real* cx, mt_real* cy, mt_real* U, mt_real* V, mt_real* W)
{
  const mt_real zero = (mt_real)0;
  *ax = Ax - r->Sx * Az;
  *ay = Ay - r->Sy * Az;
  *bx = Bx - r->Sx * Bz;
  *by = By - r->Sy * Bz;
  *cx = Cx - r->Sx * Cz;
  *cy = Cy - r->Sy * Cz;
  *U = *cx * *by - *cy * *bx;
  *V = *ax * *cy - *ay * *cx;
  *W = *bx * *ay - *by * *ax;
  /* Bitwise & and | throughout: every comparison is made in every lane (short-circuit
   * operators would leave branches, and no vector instructions). */
  return ((*U < zero) | (*V < zero) | (*W < zero)) & ((*U > zero) | (*V > zero) | (*W > zero));
}

/* The edge functions of one triangle (mtWatertightEdgeFunctions) with bounds on their rounding
 * (errorU, errorV, errorW): the products and the difference (a few ulps of the operands'
 * magnitudes), and each sheared coordinate's input error times the other factors. nearPositive
 * (nearNegative): every edge function is positive (negative) or within its error of zero.
 * Returns whether their signs differ. A triangle whose edge functions differ in sign and are
 * neither near positive nor near negative is missed in exact arithmetic too (no near miss). */
MT_FN int mtWatertightEdgeBounds(const mtWatertightRay* r, mt_real Ax, mt_real Ay, mt_real Az,
  mt_real Bx, mt_real By, mt_real Bz, mt_real Cx, mt_real Cy, mt_real Cz, mt_real* U, mt_real* V,
  mt_real* W, mt_real* errorU, mt_real* errorV, mt_real* errorW, int* nearPositive,
  int* nearNegative)
{
  mt_real ax, ay, bx, by, cx, cy;
  const int mixed = mtWatertightEdgeFunctions(
    r, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, &ax, &ay, &bx, &by, &cx, &cy, U, V, W);
  const mt_real epsilon = mtMachineEpsilon();
  const mt_real na = MT_FABS(ax) + MT_FABS(ay), nb = MT_FABS(bx) + MT_FABS(by),
                nc = MT_FABS(cx) + MT_FABS(cy);
  const mt_real k = (mt_real)16 * epsilon;
  const mt_real e = (mt_real)2 * r->InputError;
  *errorU = k * nc * nb + e * (nb + nc);
  *errorV = k * na * nc + e * (na + nc);
  *errorW = k * nb * na + e * (nb + na);
  *nearPositive = (*U >= -*errorU) & (*V >= -*errorV) & (*W >= -*errorW);
  *nearNegative = (*U <= *errorU) & (*V <= *errorV) & (*W <= *errorW);
  return mixed;
}

/* Whether the ray misses the triangle in exact arithmetic too, and nearly misses it in no
 * precision: its edge functions (mtWatertightEdgeFunctions) differ in sign, one of them more
 * negative and one more positive than a bound on every edge function's rounding. That bound is
 * mtWatertightEdgeBounds' bound with the largest sheared vertex magnitude in every product,
 * raised by 2^-10 to cover its own rounding, so a triangle that passes this test is one the
 * certified test (mtWatertightLane) finds missed, and not nearly missed, too; it costs the
 * uncertified test and a few operations. */
MT_FN int mtWatertightClearMiss(const mtWatertightRay* r, mt_real Ax, mt_real Ay, mt_real Az,
  mt_real Bx, mt_real By, mt_real Bz, mt_real Cx, mt_real Cy, mt_real Cz)
{
  mt_real ax, ay, bx, by, cx, cy, U, V, W;
  mtWatertightEdgeFunctions(
    r, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, &ax, &ay, &bx, &by, &cx, &cy, &U, &V, &W);
  const mt_real m =
    MT_MAX(MT_MAX(MT_FABS(ax) + MT_FABS(ay), MT_FABS(bx) + MT_FABS(by)), MT_FABS(cx) + MT_FABS(cy));
  const mt_real bound = m * ((mt_real)16 * mtMachineEpsilon() * m + (mt_real)4 * r->InputError) *
    ((mt_real)1 + (mt_real)0.0009765625);
  return (MT_MIN(MT_MIN(U, V), W) < -bound) & (MT_MAX(MT_MAX(U, V), W) > bound);
}

/* The watertight test of one triangle, branch-free (docs/design.md section 4): every caller
 * (mtIntersectTriangleChecked, the certified casts) expands this one function, so all round
 * alike. The vertices come relative to
 * the ray's origin, permuted to (kx, ky, kz). Returns whether the ray hits the triangle at t in
 * [tMin, tMax]. Out come the numerators of t and of the barycentric weights of b and c (u, v)
 * and their denominator (mtWatertightHitPoint divides, for hits only), and, when `certified`, a
 * bound on t's rounding (tError) and whether the ray may have hit it in exact arithmetic though
 * it does not here (nearMiss); see mtIntersectTriangleChecked. */
MT_FN int mtWatertightLane(const mtWatertightRay* r, mt_real Ax, mt_real Ay, mt_real Az, mt_real Bx,
  mt_real By, mt_real Bz, mt_real Cx, mt_real Cy, mt_real Cz, mt_real tMin, mt_real tMax,
  int certified, mt_real* tNumerator, mt_real* uNumerator, mt_real* vNumerator,
  mt_real* denominator, mt_real* tError, mt_i32* nearMiss)
{
  const mt_real zero = (mt_real)0, one = (mt_real)1;
  mt_real U, V, W, errorU, errorV, errorW;
  int nearPositive, nearNegative;
  const int mixed = mtWatertightEdgeBounds(r, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, &U, &V, &W,
    &errorU, &errorV, &errorW, &nearPositive, &nearNegative);
  const mt_real det = U + V + W;
  const mt_real sum = U * Az + V * Bz + W * Cz;
  const mt_real T = sum * r->Sz;
  /* t = T / det, compared without dividing first. */
  const mt_real sign = det < zero ? -one : one;
  const int inRange =
    (det != zero) & !((T * sign < tMin * det * sign) | (T * sign > tMax * det * sign));
  const mt_real epsilon = mtMachineEpsilon();
  /* A near miss (below) is a miss whose edge functions of the wrong sign all lie within their
   * error of zero: of the sign opposite det's, or when det's own sign is not sure, of either. */
  /* t = Sz (U Az + V Bz + W Cz) / det, to first order: the edge functions' errors move the
   * weights U/det, V/det, W/det, whose sum stays 1, so each error counts times its vertex's
   * distance from the hit along the ray (z - tz), not its magnitude; the z coordinates' input
   * error and the rounding of the sum add; det's own error must stay well below det, or t is
   * unbounded in this precision. */
  const mt_real magnitude = MT_FABS(det);
  const mt_real errorDet = errorU + errorV + errorW + (mt_real)4 * epsilon * magnitude;
  const int bounded = (mt_real)2 * errorDet < magnitude;
  /* One division per lane: the bound's own rounding (a few ulps) is far below its slack. */
  const mt_real inv = one / (det != zero ? det : one);
  const mt_real tz = sum * inv;
  const mt_real error = MT_FABS(r->Sz) *
      ((mt_real)2 *
        (errorU * MT_FABS(Az - tz) + errorV * MT_FABS(Bz - tz) + errorW * MT_FABS(Cz - tz) +
          r->InputError * (MT_FABS(U) + MT_FABS(V) + MT_FABS(W)) +
          (mt_real)8 * epsilon * (MT_FABS(U * Az) + MT_FABS(V * Bz) + MT_FABS(W * Cz))) *
        (bounded ? MT_FABS(inv) : one)) +
    (mt_real)8 * epsilon * MT_FABS(tz * r->Sz);
  const mt_real tHere = tz * r->Sz;
  /* A plane crossing whose t lies within its error outside [tMin, tMax] may lie in it. */
  const int nearRange = !inRange & (tHere >= tMin - error) & (tHere <= tMax + error);
  const int planeChecked = (certified != 0) & !mixed & (det != zero);
  /* A near miss needs a plane crossing that may lie in range: in it, within its error of it, or
   * not bounded at all (det within its error of zero, where the float t says nothing: a needle's
   * side seen from a shadow ray's origin close by got t 12.7 for an exact 4e-4, and passed for a
   * clear miss). */
  const int nearEdges = mixed & (inRange | !bounded | nearRange) &
    ((nearPositive & ((sign > zero) | !bounded)) | (nearNegative & ((sign < zero) | !bounded)));
  /* Edge functions that all came out 0 (det 0, not mixed) say nothing either: rounding can
   * cancel a nearly coplanar ray's small ones (a vertex rounded into the ray's plane), and the
   * exact ones may hit. */
  const int flat = !mixed & (det == zero);
  *nearMiss = ((certified != 0) & (nearEdges | flat)) | (planeChecked & (!bounded | nearRange));
  *tError = planeChecked ? (bounded ? error : tMax - tMin) : zero;
  *tNumerator = T;
  *uNumerator = V;
  *vNumerator = W;
  *denominator = det;
  return !mixed & inRange;
}

/* A hit's t and barycentric weights from mtWatertightLane's numerators and denominator: divided
 * only for a hit (det is then not zero). */
MT_FN void mtWatertightHitPoint(mt_real tNumerator, mt_real uNumerator, mt_real vNumerator,
  mt_real denominator, mt_real* t, mt_real* u, mt_real* v)
{
  const mt_real inv = (mt_real)1 / denominator;
  *t = tNumerator * inv;
  *u = uNumerator * inv;
  *v = vNumerator * inv;
}

/* Whether the ray hits triangle (a, b, c) at t in [tMin, tMax]; t and the barycentric weights
 * of b and c (u, v) come out. Watertight: an edge shared by two triangles has exactly opposite
 * edge functions in both, so a ray through it hits at least one; an edge function of zero counts
 * as a hit (closed triangles). Degenerate triangles (det 0) are never hit.
 *
 * With `nearMiss` non-null (certified tests), the test bounds its rounding: each edge function's
 * error from its products and from the inputs' rounding (r->InputError), and from those t's.
 * A miss whose negative edge functions all lie within their error of zero (and whose plane is
 * crossed in [tMin, tMax]), or a hit whose t lies within its error outside [tMin, tMax], sets
 * *nearMiss: in this precision the ray may have missed a triangle it hits (an open surface's
 * edge, a thin needle). A hit's t error goes to *tError (0 when nearMiss is null); a hit whose
 * t cannot be bounded (det within its error of zero) sets *nearMiss too. */
MT_FN int mtIntersectTriangleChecked(const mtWatertightRay* r, const mt_real a[3],
  const mt_real b[3], const mt_real c[3], mt_real tMin, mt_real tMax, mt_real* t, mt_real* u,
  mt_real* v, mt_i32* nearMiss, mt_real* tError)
{
  mt_real Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz;
  mtWatertightRelative(r, a, &Ax, &Ay, &Az);
  mtWatertightRelative(r, b, &Bx, &By, &Bz);
  mtWatertightRelative(r, c, &Cx, &Cy, &Cz);
  mt_real th, uh, vh, dh, error;
  if (!nearMiss)
  {
    mt_real sheared[6], edge[3];
    if (mtWatertightEdgeFunctions(r, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, &sheared[0], &sheared[1],
          &sheared[2], &sheared[3], &sheared[4], &sheared[5], &edge[0], &edge[1], &edge[2]))
    {
      return 0; /* most tests end here: the rest only for a hit or a possible near miss */
    }
  }
  mt_i32 near;
  const int hit = mtWatertightLane(r, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, tMin, tMax, nearMiss != 0,
    &th, &uh, &vh, &dh, &error, &near);
  if (nearMiss && near)
  {
    *nearMiss = 1;
  }
  if (tError)
  {
    *tError = hit ? error : (mt_real)0;
  }
  if (hit)
  {
    mtWatertightHitPoint(th, uh, vh, dh, t, u, v);
  }
  return hit;
}

MT_FN int mtIntersectTriangle(const mtWatertightRay* r, const mt_real a[3], const mt_real b[3],
  const mt_real c[3], mt_real tMin, mt_real tMax, mt_real* t, mt_real* u, mt_real* v)
{
  return mtIntersectTriangleChecked(r, a, b, c, tMin, tMax, t, u, v, 0, 0);
}

/* How many candidates (mtRayHit) a certified cast keeps: a ray beside a needle's edges meets a
 * few triangles within the rounding. */
#define MT_RAY_CANDIDATES 8

/* mtRayHit Definition: the first hit of a ray. */
typedef struct mtRayHit
{
  mt_i32 Primitive; /* -1: no hit */
  mt_i32 NearMiss;  /* a triangle before the hit (or anywhere, without one) nearly hit, or
                       another hit within the rounding of T (which comes first is not sure) */
  mt_real T;
  mt_real U, V;   /* barycentric weights of the triangle's second and third points */
  mt_real TError; /* certified casts: a bound on T's rounding */
  /* Certified casts: the triangles found hit in range or nearly hit, the hit among them; the
   * first hit in exact arithmetic is one of them (see mtRayResolveCandidates). More than
   * MT_RAY_CANDIDATES: the list is incomplete. */
  mt_i32 CandidateCount;
  mt_i32 CandidateHits; /* bit k: candidate k was found hit */
  mt_i32 Candidates[MT_RAY_CANDIDATES];
} mtRayHit;

/* No hit yet, in [., tMax]. */
MT_FN void mtRayHitReset(mtRayHit* hit, mt_real tMax)
{
  hit->Primitive = -1;
  hit->NearMiss = 0;
  hit->T = tMax;
  hit->U = (mt_real)0;
  hit->V = (mt_real)0;
  hit->TError = (mt_real)0;
  hit->CandidateCount = 0;
  hit->CandidateHits = 0;
}

/* Adds a triangle to a certified cast's candidates, once; `found`: it was found hit. */
MT_FN void mtRayHitAddCandidate(mtRayHit* hit, mt_i32 primitive, int found)
{
  const int known = MT_MIN(hit->CandidateCount, MT_RAY_CANDIDATES);
  for (int k = 0; k < known; ++k)
  {
    if (hit->Candidates[k] == primitive)
    {
      hit->CandidateHits |= (found != 0) << k;
      return;
    }
  }
  if (hit->CandidateCount < MT_RAY_CANDIDATES)
  {
    hit->Candidates[hit->CandidateCount] = primitive;
    hit->CandidateHits |= (found != 0) << hit->CandidateCount;
  }
  hit->CandidateCount = MT_MIN(hit->CandidateCount + 1, MT_RAY_CANDIDATES + 1);
}

/* Whether a first hit found in this precision must be decided again in double: it lies closer
 * to an edge of its triangle (in barycentric terms) than the rounding of the edge functions can
 * resolve, which grows with the coordinates' magnitude over the triangle's size (a tiny
 * triangle far from the ray's origin), and never less than `floorMargin`. */
MT_FN int mtRayHitNeedsDouble(
  MT_GLOBAL const mt_real* geometry, const mt_real org[3], const mtRayHit* hit, mt_real floorMargin)
{
  mt_real v[4][3];
  mtLoadPrimitive(geometry, 3, hit->Primitive, v);
  mt_real scale = MT_MAX(MT_MAX(MT_FABS(org[0]), MT_FABS(org[1])), MT_FABS(org[2]));
  for (int k = 0; k < 3; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      scale = MT_MAX(scale, MT_FABS(v[k][a]));
    }
  }
  const mt_real e1[3] = { v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2] };
  const mt_real e2[3] = { v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2] };
  const mt_real n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
    e1[0] * e2[1] - e1[1] * e2[0] };
  const mt_real size = MT_SQRT(MT_SQRT(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
  const mt_real epsilon = mtMachineEpsilon();
  mt_real margin = floorMargin;
  if (size > (mt_real)0)
  {
    margin = MT_MAX(margin, (mt_real)32 * epsilon * scale / size);
  }
  else
  {
    return 1;
  }
  const mt_real w = (mt_real)1 - hit->U - hit->V;
  return hit->U < margin || hit->V < margin || w < margin;
}

/* Whether a certified mtRayCast answer (flags with MT_RAY_NEAR_MISSES) must be decided again in
 * a higher precision: a first hit after a near miss, any miss after one, or a hit too close to
 * an edge of its triangle (mtRayHitNeedsDouble). An any-hit answer's hit stands whatever was
 * nearly missed before it. */
MT_FN int mtRayCastUncertain(MT_GLOBAL const mt_real* geometry, const mt_real org[3],
  const mtRayHit* hit, int flags, mt_real edgeMargin)
{
  if (hit->Primitive < 0)
  {
    return hit->NearMiss;
  }
  return (hit->NearMiss && !(flags & MT_RAY_ANY_HIT)) ||
    mtRayHitNeedsDouble(geometry, org, hit, edgeMargin);
}

/* A triangle found hit at t (its rounding tError) offered to the best hit so far: it becomes
 * the best if closer (equal t: smaller id); returns whether it did. Certified
 * (`trackNearMisses`): a hit within the rounding of the best one, either side, may come first,
 * and says so (NearMiss); a hit beyond the best one and its rounding counts for nothing, as a set
 * of lanes is tested against the range as it stood before the set. */
MT_FN int mtRayHitOffer(mtRayHit* hit, mt_i32 primitive, mt_real t, mt_real u, mt_real v,
  mt_real tError, int trackNearMisses)
{
  if (trackNearMisses && hit->Primitive >= 0 && primitive != hit->Primitive &&
    MT_FABS(t - hit->T) <= tError + hit->TError)
  {
    hit->NearMiss = 1;
  }
  if (t < hit->T || (t == hit->T && (hit->Primitive < 0 || primitive < hit->Primitive)))
  {
    hit->Primitive = primitive;
    hit->T = t;
    hit->U = u;
    hit->V = v;
    hit->TError = tError;
    return 1;
  }
  return 0;
}

/* The mailbox of tested triangles, a power of two: triangle p goes to slot p % MT_MAILBOX (a
 * leaf's ids are mostly close together, as meshes number neighbouring cells closely, so they
 * rarely collide); one compare tells whether p was tested. A collision only costs a test. */
#define MT_MAILBOX 32

/* Whether the ray has tested `primitive` already; if not, it is marked tested. */
MT_FN int mtMailboxTested(mt_i32 mailbox[MT_MAILBOX], mt_i32 primitive)
{
  const int slot = primitive & (MT_MAILBOX - 1);
  if (mailbox[slot] == primitive)
  {
    return 1;
  }
  mailbox[slot] = primitive;
  return 0;
}

/* mtRayGroups Definition: boxes over the triangles of each leaf, in leaf order, which a ray
 * tests before the triangles (host rays and kernels alike), on MT_RAY_GROUP_LEVELS levels: a
 * box over each MT_RAY_GROUP items, one over each MT_RAY_GROUP of those, and so on (an octree's
 * leaf on a needle holds thousands of triangles): a fixed 4-wide tree over the leaf's items. At
 * level l a group holds S = MT_RAY_GROUP^(l+1) items: group g of leaf L holds items
 * LeafStart[L] + S (g - Start[l][L]) on, up to S of them. Above the first level a leaf has
 * groups only where it holds more than S items (more than one group there; mtRayGroupsSkip tests
 * them). A box (min, max per axis, float in every precision) contains its triangles' exact local
 * vertices. The boxes are stored MT_RAY_GROUP at a time, coordinate by coordinate (the four min
 * x, then the four min y, ..., max z: a quad, tested at once by mtRayMeetsQuad), each leaf's
 * padded to whole quads with boxes of +infinity, which every ray misses. */
#define MT_RAY_GROUP_BITS 2
#define MT_RAY_GROUP (1 << MT_RAY_GROUP_BITS)
#define MT_RAY_GROUP_LEVELS 4 /* groups of 4, 16, 64 and 256 items */
typedef struct mtRayGroups
{
  MT_GLOBAL const mt_i32* Items; /* the leaves' items, each leaf's in the groups' order */
  MT_GLOBAL const mt_i32* Start[MT_RAY_GROUP_LEVELS]; /* per leaf, its first group; one more */
  MT_GLOBAL const float* Boxes[MT_RAY_GROUP_LEVELS];
} mtRayGroups;

/* mt_realv (mtShared.h, mtSharedReal.h): SIMD lanes of mt_real, 16 bytes (4 floats or 2 doubles,
 * what SSE2 holds): a row of a quad's lanes loaded from floats, and a value in every lane.
 * MT_LANE(v, l): lane l of a comparison's result. */
MT_FN mt_realv mtLoadLanes(MT_GLOBAL const float* p)
{
#if defined(__OPENCL_C_VERSION__)
  return MT_LOAD_REALV(p);
#else
  typedef float Floats
    __attribute__((vector_size(sizeof(mt_realv) / sizeof(mt_real) * sizeof(float))));
  Floats row;
  __builtin_memcpy(&row, p, sizeof(row));
  return __builtin_convertvector(row, mt_realv);
#endif
}

MT_FN mt_realv mtSplat(mt_real x)
{
#if defined(__OPENCL_C_VERSION__)
  return (mt_realv)(x);
#else
  const mt_realv zero = {};
  return zero + x;
#endif
}

/* Which of the MT_RAY_GROUP boxes of a quad (see mtRayGroups) the ray org + t dir, t in [tMin,
 * tMax], may meet, each grown by `pad` on every side, as a bit mask (bit l: box l), tested in
 * SIMD lanes (mt_realv, as many boxes at a time as it holds): a bit is 0 only if the ray misses
 * that box in exact arithmetic. The ray's slab distances carry a relative rounding of a few ulps
 * (the difference, the product, invDir's own rounding), so the exit is stretched by it before
 * comparing (Ize, "Robust BVH Ray Traversal", JCGT 2013); `pad` covers the rounding of the ray
 * given in this precision, of the boxes' sides grown by it, and of the vertices. A ray parallel
 * to an axis misses a box whose slab there does not hold its origin: its range is emptied (exit
 * -infinity, below any entry, as tMin is not negative). invDir must be finite where dir is not 0
 * (mtRayCastOnPath tests no boxes for a ray where it is not). */
MT_FN mt_u32 mtRayMeetsQuad(const mt_real org[3], const mt_real dir[3], const mt_real invDir[3],
  MT_GLOBAL const float* quad, mt_real pad, mt_real tMin, mt_real tMax)
{
  const int lanes = (int)(sizeof(mt_realv) / sizeof(mt_real));
  const mt_real stretch = (mt_real)1 + (mt_real)16 * mtMachineEpsilon();
  mt_u32 mask = 0;
  for (int first = 0; first < MT_RAY_GROUP; first += lanes)
  {
    mt_realv t0 = mtSplat(tMin), t1 = mtSplat(tMax);
    for (int a = 0; a < 3; ++a)
    {
      const mt_realv lo = (mtLoadLanes(quad + MT_RAY_GROUP * a + first) - pad) - org[a];
      const mt_realv hi = (mtLoadLanes(quad + MT_RAY_GROUP * (3 + a) + first) + pad) - org[a];
      if (dir[a] == (mt_real)0)
      {
        t1 = ((lo > (mt_real)0) | (hi < (mt_real)0)) ? mtSplat(-MT_INFINITY) : t1;
        continue;
      }
      const mt_realv ta = lo * invDir[a], tb = hi * invDir[a];
      t0 = MT_MAX(t0, MT_MIN(ta, tb));
      t1 = MT_MIN(t1, MT_MAX(ta, tb));
    }
    for (int l = 0; l < lanes; ++l)
    {
      mask |= (mt_u32)(MT_LANE(t0 <= t1 * stretch, l) != 0) << (first + l);
    }
  }
  return mask;
}

/* mtRayLeafGroups Definition: one leaf's group boxes, per level from the leaf's first group
 * there, and the highest level with groups in it (made once per leaf a ray enters); Quad: per
 * level, which boxes of the current quad there the ray may meet (mtRayGroupsSkip). */
typedef struct mtRayLeafGroups
{
  MT_GLOBAL const float* Boxes[MT_RAY_GROUP_LEVELS];
  mt_u32 Quad[MT_RAY_GROUP_LEVELS];
  mt_i32 Top;
} mtRayLeafGroups;

/* Whether a leaf of `items` items has groups at `level` (see mtRayGroups). */
MT_FN int mtRayGroupsAtLevel(mt_i32 items, int level)
{
  return level == 0 || items > (1 << (MT_RAY_GROUP_BITS * (level + 1)));
}

MT_FN void mtRayLeafGroupsInit(
  const mtRayGroups* groups, mt_i32 leaf, mt_i32 items, mtRayLeafGroups* out)
{
  out->Top = 0;
  for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
  {
    out->Quad[level] = 0;
    if (mtRayGroupsAtLevel(items, level))
    {
      out->Boxes[level] = groups->Boxes[level] + 6 * groups->Start[level][leaf];
      out->Top = level;
    }
  }
}

/* How many of a leaf's items from `offset` on (offset: from the leaf's first, a multiple of
 * MT_RAY_GROUP) the ray may skip: those of the largest groups that begin there, one after the
 * other in their quad, whose boxes the ray misses, or 0. A level's quad is tested when the ray
 * reaches its first item (mtRayMeetsQuad), against the range as it stood then. */
MT_FN mt_i32 mtRayGroupsSkip(mtRayLeafGroups* leaf, mt_i32 offset, const mt_real org[3],
  const mt_real dir[3], const mt_real invDir[3], mt_real pad, mt_real tMin, mt_real tMax)
{
  for (int level = leaf->Top; level >= 0; --level)
  {
    /* shifts, not divisions: the group sizes are powers of two */
    const int bits = MT_RAY_GROUP_BITS * (level + 1); /* a group's items */
    if ((offset & ((1 << bits) - 1)) != 0)
    {
      continue;
    }
    const int group = offset >> bits;
    if ((group & (MT_RAY_GROUP - 1)) == 0)
    {
      leaf->Quad[level] =
        mtRayMeetsQuad(org, dir, invDir, leaf->Boxes[level] + 6 * group, pad, tMin, tMax);
    }
    const int lane = group & (MT_RAY_GROUP - 1);
    const mt_u32 ahead = leaf->Quad[level] >> lane;
    if (ahead == 0u)
    {
      return (MT_RAY_GROUP - lane) << bits; /* the rest of the quad */
    }
    if ((ahead & 1u) == 0u)
    {
      return 1 << bits;
    }
  }
  return 0;
}

/* The triangles items[begin, end) of a leaf, for mtRayCastOnPath: 1 when an any-hit cast has
 * its hit. Each on its own, against the range up to the best hit and its rounding (TError: 0 in
 * a plain cast). A plain test mostly ends at the edge functions. A certified one first asks
 * whether the ray misses by more than a bound on the rounding (mtWatertightClearMiss), as most
 * do; only the rest take the certified test, where a triangle hit within the rounding of the
 * best one, either side, may come first, and says so (NearMiss). The caller passes
 * trackNearMisses as a constant on each side of one branch, so that each cast gets a loop of its
 * own. */
MT_FN int mtRayLeafTriangles(MT_GLOBAL const mt_i32* items, mt_i32 begin, mt_i32 end,
  int testGroups, mtRayLeafGroups* leafGroups, MT_GLOBAL const mt_real* geometry,
  const mtWatertightRay* w, const mt_real org[3], const mt_real dir[3], const mt_real invDir[3],
  mt_real pad, mt_real tMin, const int trackNearMisses, int anyHit, mt_i32 mailbox[MT_MAILBOX],
  mtRayHit* hit, mtTraversalCounters* c)
{
  for (mt_i32 k = begin; k < end; ++k)
  {
    const mt_real tEnd = trackNearMisses ? hit->T + hit->TError : hit->T;
    const mt_i32 skip = testGroups && ((k - begin) & (MT_RAY_GROUP - 1)) == 0
      ? mtRayGroupsSkip(leafGroups, k - begin, org, dir, invDir, pad, tMin, tEnd)
      : 0;
    if (skip)
    {
      k = MT_MIN(k + skip, end) - 1; /* the ray misses their box */
      continue;
    }
    const mt_i32 primitive = items[k];
    if (mtMailboxTested(mailbox, primitive))
    {
      continue;
    }
    c->PrimitiveTests += 1;
    mt_real v[4][3];
    mtLoadPrimitive(geometry, 3, primitive, v);
    mt_real t, u, vv;
    if (!trackNearMisses)
    {
      if (mtIntersectTriangle(w, v[0], v[1], v[2], tMin, tEnd, &t, &u, &vv) &&
        mtRayHitOffer(hit, primitive, t, u, vv, (mt_real)0, 0) && anyHit)
      {
        return 1;
      }
      continue;
    }
    mt_real Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz;
    mtWatertightRelative(w, v[0], &Ax, &Ay, &Az);
    mtWatertightRelative(w, v[1], &Bx, &By, &Bz);
    mtWatertightRelative(w, v[2], &Cx, &Cy, &Cz);
    if (mtWatertightClearMiss(w, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz))
    {
      continue;
    }
    mt_real T, U, V, det, tError;
    mt_i32 nearMiss;
    const int found = mtWatertightLane(
      w, Ax, Ay, Az, Bx, By, Bz, Cx, Cy, Cz, tMin, tEnd, 1, &T, &U, &V, &det, &tError, &nearMiss);
    if (nearMiss | found)
    {
      mtRayHitAddCandidate(hit, primitive, found);
    }
    if (nearMiss)
    {
      hit->NearMiss = 1;
    }
    if (found)
    {
      mtWatertightHitPoint(T, U, V, det, &t, &u, &vv);
      if (mtRayHitOffer(hit, primitive, t, u, vv, tError, 1) && anyHit)
      {
        return 1;
      }
    }
  }
  return 0;
}

/* The first triangle the ray (local coordinates; invDir per axis, any value where dir is 0)
 * hits in [tMin, tMax]: leaves in order of t, each triangle tested once per ray (a small hashed
 * mailbox of tested ids; a straddling triangle found again later is skipped), the
 * search ends when the best hit lies before the current leaf's exit. Equal t: smaller id.
 * With MT_RAY_NEAR_MISSES in `flags`, hit->NearMiss says a triangle before the hit was missed by
 * no more than the rounding of this precision (see mtIntersectTriangleChecked). With
 * MT_RAY_ANY_HIT, the first triangle found hit in [tMin, tMax] ends the search: some hit, not
 * necessarily the first (shadow and occlusion rays). `path` (may be null): the previous ray's
 * nodes, looked at first (see mtRayPath); `groups` (may be null): boxes over a leaf's
 * triangles, tested before them (see mtRayGroups). The answer is the same with or without
 * either. */
MT_FN void mtRayCastOnPath(const mtTreeView* tree, const mtRayGroups* groups,
  MT_GLOBAL const mt_real* geometry, const mt_real org[3], const mt_real dir[3],
  const mt_real invDir[3], mt_real tMin, mt_real tMax, int flags, mtRayPath* path, mtRayHit* hit,
  mtTraversalCounters* c)
{
  const int trackNearMisses = flags & MT_RAY_NEAR_MISSES;
  const int anyHit = flags & MT_RAY_ANY_HIT;
  mtRayHitReset(hit, tMax);
  mtRayTraversal ray;
  if (!mtRayTraversalBegin(tree, org, dir, invDir, tMin, tMax, &ray))
  {
    return; /* the path stays the previous ray's */
  }
  if (path)
  {
    mtRayPathBeginRay(tree, path);
  }
  mtWatertightRay w;
  mtWatertightSetup(org, dir, &w);
  /* Local coordinates: the vertices lie in [0, Extent]. */
  mt_real scale = (mt_real)0;
  int testGroups = groups != 0;
  for (int a = 0; a < 3; ++a)
  {
    scale = MT_MAX(scale, MT_FABS(org[a]) + ray.Extent[a]);
    /* no group boxes for a ray whose reciprocal direction overflowed (a subnormal component) */
    testGroups &= dir[a] == (mt_real)0 || invDir[a] - invDir[a] == (mt_real)0;
  }
  if (trackNearMisses)
  {
    mtWatertightSetInputScale(&w, scale);
  }
  /* The group boxes grow by twice the bound on the rounding of a coordinate of this magnitude
   * (the ray's origin and direction given in this precision): a box the ray misses by more holds
   * no triangle it hits in exact arithmetic, nor one that a certified test would find nearly hit
   * and that could be hit. */
  const mt_real epsilon = mtMachineEpsilon();
  const mt_real pad = (mt_real)8 * epsilon * scale;
  mt_i32 mailbox[MT_MAILBOX];
  for (int k = 0; k < MT_MAILBOX; ++k)
  {
    mailbox[k] = -1;
  }
  MT_GLOBAL const mt_i32* items = groups ? groups->Items : tree->LeafItems;
  mtNodeRef node;
  mtBounds box;
  mt_real t0, t1;
  int found;
  while (
    (found = mtRayTraversalNextOnPath(tree, &ray, path, &node, &box, &t0, &t1, c)) != MT_FOUND_NONE)
  {
    if (found != MT_FOUND_LEAF)
    {
      continue;
    }
    const mt_i32 begin = tree->LeafStart[node.Entry];
    const mt_i32 end = tree->LeafStart[node.Entry + 1];
    mtRayLeafGroups leafGroups;
    if (testGroups)
    {
      mtRayLeafGroupsInit(groups, node.Entry, end - begin, &leafGroups);
    }
    const int anyHitDone = trackNearMisses
      ? mtRayLeafTriangles(items, begin, end, testGroups, &leafGroups, geometry, &w, org, dir,
          invDir, pad, tMin, 1, anyHit, mailbox, hit, c)
      : mtRayLeafTriangles(items, begin, end, testGroups, &leafGroups, geometry, &w, org, dir,
          invDir, pad, tMin, 0, anyHit, mailbox, hit, c);
    if (anyHitDone)
    {
      return;
    }
    if (hit->Primitive >= 0 && hit->T + hit->TError <= t1)
    {
      return; /* no later leaf can hold a closer hit */
    }
  }
}

/* The first hit of a ray among a certified cast's candidates (hit->Candidates, complete), by
 * the certified test in this precision: 1 and the answer in *out (a miss: Primitive -1) when
 * that test is sure of every candidate and of which hit comes first, else 0 (the ray must be
 * traced again). The cast (in any precision; this ray is the same one, given in this one) says
 * that every triangle it did not keep is missed, or lies behind a kept one that it found hit,
 * in exact arithmetic; so if each of those is found hit here too, the first hit in exact
 * arithmetic is the first of the candidates. A candidate found hit there and missed here
 * leaves the ray undecided: what lay behind it was not kept. `scale` bounds the magnitude of the
 * coordinates (see mtWatertightSetInputScale). */
MT_FN int mtRayResolveCandidates(MT_GLOBAL const mt_real* geometry, const mt_real org[3],
  const mt_real dir[3], mt_real scale, mt_real tMin, mt_real tMax, const mtRayHit* cast,
  mtRayHit* out)
{
  if (cast->CandidateCount > MT_RAY_CANDIDATES)
  {
    return 0;
  }
  mtWatertightRay w;
  mtWatertightSetup(org, dir, &w);
  mtWatertightSetInputScale(&w, scale);
  mtRayHitReset(out, tMax);
  for (int k = 0; k < cast->CandidateCount; ++k)
  {
    const mt_i32 primitive = cast->Candidates[k];
    mt_real v[4][3];
    mtLoadPrimitive(geometry, 3, primitive, v);
    mt_real t, u, vv, tError;
    mt_i32 nearMiss = 0;
    const int hit =
      mtIntersectTriangleChecked(&w, v[0], v[1], v[2], tMin, tMax, &t, &u, &vv, &nearMiss, &tError);
    if (nearMiss || (((cast->CandidateHits >> k) & 1) && !hit))
    {
      return 0;
    }
    if (hit)
    {
      mtRayHitOffer(out, primitive, t, u, vv, tError, 1);
    }
  }
  return !out->NearMiss;
}

/* mtRayCastOnPath without a path (one ray alone, a kernel's work-item). */
MT_FN void mtRayCast(const mtTreeView* tree, const mtRayGroups* groups,
  MT_GLOBAL const mt_real* geometry, const mt_real org[3], const mt_real dir[3],
  const mt_real invDir[3], mt_real tMin, mt_real tMax, int flags, mtRayHit* hit,
  mtTraversalCounters* c)
{
  mtRayCastOnPath(tree, groups, geometry, org, dir, invDir, tMin, tMax, flags, 0, hit, c);
}
