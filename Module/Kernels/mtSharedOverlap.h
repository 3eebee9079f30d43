/*
 * mtSharedOverlap.h — box/triangle and box/tetrahedron overlap by separating axes.
 *
 * Precision-dependent shared code (see mtSharedLevel.h for how it is included).
 *
 * Two convex bodies are disjoint iff some axis separates their projections; for a box and a
 * triangle (Akenine-Moeller 2001) the candidates are the 3 box normals, the triangle's normal
 * and the 9 cross products of box and triangle edges; for a box and a tetrahedron, the 3 box
 * normals, the 4 face normals and the 18 cross products of box and tetrahedron edges. The box is
 * closed (touching counts as overlap) or open (only what reaches inside counts). Degenerate
 * primitives (zero area or volume) are handled: a zero axis never separates.
 *
 * The axes and the primitive's projections on them depend on the primitive only, so they are
 * computed once (mtSeparatingAxesInit) and then tested against many boxes — the 2 or 8 children
 * of a node in the build — at the cost of one dot product per axis and box
 * (mtSeparatingAxesOverlap). Coordinates are taken relative to an origin near the boxes (the
 * parent's center), which keeps the numbers small; the rounding that is left is covered by a pad
 * on the axes that are not the box's own (the box's own axes compare exact coordinates), so the
 * test as used by the build never misses an overlap.
 */

/* mtSeparatingAxes Definition: a primitive's candidate axes and its projections on them. The
 * edge axes e_a x edge are kept as the edges (the products are permutations of their
 * components, with a sign), so the record stays small enough for a GPU's private memory. */
typedef struct mtSeparatingAxes
{
  mt_real Origin[3]; /* the projections below are relative to it */
  mt_real Lo[3];     /* the primitive's bounds (absolute: compared exactly) */
  mt_real Hi[3];
  mt_real Edge[6][3];   /* 3 (triangle) or 6 (tetrahedron) edges */
  mt_real Normal[4][3]; /* 1 or 4 face normals */
  mt_real Min[22]; /* the primitive's projection on each axis: edge axes (3 per edge), normals */
  mt_real Max[22];
  int Edges;
  int Normals;
  int EdgesProjected; /* edge axes are projected when a box first needs them */
  int Pad0;
  mt_real V[4][3]; /* the vertices, relative: for projecting the edge axes later */
} mtSeparatingAxes;

MT_FN void mtCross(const mt_real a[3], const mt_real b[3], mt_real out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

MT_FN void mtSub(const mt_real a[3], const mt_real b[3], mt_real out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

/* The interval of the n points projected on `axis`, into Min[k], Max[k]. */
MT_FN void mtProjectPoints(
  mtSeparatingAxes* s, int k, const mt_real axis[3], const mt_real (*v)[3], int n)
{
  mt_real lo = axis[0] * v[0][0] + axis[1] * v[0][1] + axis[2] * v[0][2];
  mt_real hi = lo;
  for (int p = 1; p < n; ++p)
  {
    const mt_real d = axis[0] * v[p][0] + axis[1] * v[p][1] + axis[2] * v[p][2];
    lo = MT_MIN(lo, d);
    hi = MT_MAX(hi, d);
  }
  s->Min[k] = lo;
  s->Max[k] = hi;
}

/* The axis e_a x edge. */
MT_FN void mtEdgeAxis(const mt_real edge[3], int a, mt_real axis[3])
{
  axis[a] = (mt_real)0;
  axis[(a + 1) % 3] = -edge[(a + 2) % 3];
  axis[(a + 2) % 3] = edge[(a + 1) % 3];
}

/* The separating axes of a triangle (n = 3) or tetrahedron (n = 4), relative to `origin`. */
MT_FN void mtSeparatingAxesInit(
  const mt_real (*in)[3], int n, const mt_real origin[3], mtSeparatingAxes* s)
{
  mt_real v[4][3];
  for (int a = 0; a < 3; ++a)
  {
    s->Origin[a] = origin[a];
    for (int k = 0; k < n; ++k)
    {
      v[k][a] = in[k][a] - origin[a];
    }
    s->Lo[a] = in[0][a];
    s->Hi[a] = in[0][a];
    for (int k = 1; k < n; ++k)
    {
      s->Lo[a] = MT_MIN(s->Lo[a], in[k][a]);
      s->Hi[a] = MT_MAX(s->Hi[a], in[k][a]);
    }
  }
  if (n == 3)
  {
    s->Edges = 3;
    s->Normals = 1;
    mtSub(v[1], v[0], s->Edge[0]);
    mtSub(v[2], v[1], s->Edge[1]);
    mtSub(v[0], v[2], s->Edge[2]);
    mtCross(s->Edge[0], s->Edge[1], s->Normal[0]);
  }
  else
  {
    /* The six edges 01 02 03 12 13 23 and the four faces 012, 013, 023, 123. */
    s->Edges = 6;
    s->Normals = 4;
    mtSub(v[1], v[0], s->Edge[0]);
    mtSub(v[2], v[0], s->Edge[1]);
    mtSub(v[3], v[0], s->Edge[2]);
    mtSub(v[2], v[1], s->Edge[3]);
    mtSub(v[3], v[1], s->Edge[4]);
    mtSub(v[3], v[2], s->Edge[5]);
    mtCross(s->Edge[0], s->Edge[1], s->Normal[0]);
    mtCross(s->Edge[0], s->Edge[2], s->Normal[1]);
    mtCross(s->Edge[1], s->Edge[2], s->Normal[2]);
    mtCross(s->Edge[3], s->Edge[4], s->Normal[3]);
  }
  const mt_real(*cv)[3] = (const mt_real(*)[3])v;
  for (int f = 0; f < s->Normals; ++f)
  {
    mtProjectPoints(s, 3 * s->Edges + f, s->Normal[f], cv, n);
  }
  for (int k = 0; k < n; ++k)
  {
    s->V[k][0] = v[k][0];
    s->V[k][1] = v[k][1];
    s->V[k][2] = v[k][2];
  }
  s->EdgesProjected = 0;
  s->Pad0 = 0;
}

/* Projects the primitive on its edge axes (3 per edge). */
MT_FN void mtProjectEdgeAxes(mtSeparatingAxes* s)
{
  const int n = s->Normals == 4 ? 4 : 3;
  const mt_real(*cv)[3] = (const mt_real(*)[3])s->V;
  int k = 0;
  for (int e = 0; e < s->Edges; ++e)
  {
    for (int a = 0; a < 3; ++a)
    {
      mt_real axis[3];
      mtEdgeAxis(s->Edge[e], a, axis);
      mtProjectPoints(s, k++, axis, cv, n);
    }
  }
  s->EdgesProjected = 1;
}

/* How axis k (with direction `axis`) sees the primitive and the box of center c and half-size
 * h (relative to the origin): 0 separated, 1 overlapping, 2 the box's projection inside the
 * primitive's. */
MT_FN int mtAxisClass(
  const mtSeparatingAxes* s, int k, const mt_real axis[3], const mt_real c[3], const mt_real h[3])
{
  const mt_real center = axis[0] * c[0] + axis[1] * c[1] + axis[2] * c[2];
  const mt_real r = h[0] * MT_FABS(axis[0]) + h[1] * MT_FABS(axis[1]) + h[2] * MT_FABS(axis[2]);
  if (s->Min[k] > center + r || s->Max[k] < center - r)
  {
    return 0;
  }
  return s->Min[k] <= center - r && center + r <= s->Max[k] ? 2 : 1;
}

/* Whether, on one of the box's own axes, bounds [lo, hi] are separate from the box's range
 * [boxMin, boxMax], compared exactly: with `open` set touching the box's boundary separates too
 * (only what reaches into the box counts), otherwise the box is closed. */
MT_FN int mtRangesSeparate(mt_real lo, mt_real hi, mt_real boxMin, mt_real boxMax, int open)
{
  return open ? (lo >= boxMax || hi <= boxMin) : (lo > boxMax || hi < boxMin);
}

/* Whether [lo, hi] lies in the closed range [boxMin, boxMax]. */
MT_FN int mtRangeWithin(mt_real lo, mt_real hi, mt_real boxMin, mt_real boxMax)
{
  return boxMin <= lo && hi <= boxMax;
}

/* mtRangesSeparate on any of the box's three axes. */
MT_FN int mtBoxAxesSeparate(const mt_real lo[3], const mt_real hi[3], const mtBounds* box, int open)
{
  int separate = 0;
  for (int a = 0; a < 3; ++a)
  {
    separate |= mtRangesSeparate(lo[a], hi[a], box->Min[a], box->Max[a], open);
  }
  return separate;
}

/* Whether the primitive whose axes are `s` meets the box. On the box's own axes the primitive's
 * bounds are compared with the box exactly: with `open` set, touching the box's boundary does not
 * count (the primitive must reach into the open box), otherwise the box is closed. On the other
 * axes the box is enlarged by `pad` on every side, which covers the rounding of those axes (and of
 * the coordinates a query point gets), so the test never separates what meets. The face normals
 * go first: they separate most often, and when the box lies inside all four faces' slabs of a
 * tetrahedron it lies inside the tetrahedron, and the 18 edge axes need not be looked at (the
 * common case deep in a tetrahedral mesh, where cells are smaller than the tetrahedra). */
MT_FN int mtSeparatingAxesOverlap(mtSeparatingAxes* s, const mtBounds* box, mt_real pad, int open)
{
  mt_real c[3];
  mt_real h[3];
  if (mtBoxAxesSeparate(s->Lo, s->Hi, box, open)) /* the box normals, exactly */
  {
    return 0;
  }
  int contained = 1;
  for (int a = 0; a < 3; ++a)
  {
    contained &= mtRangeWithin(s->Lo[a], s->Hi[a], box->Min[a], box->Max[a]);
    const mt_real lo = box->Min[a] - pad - s->Origin[a];
    const mt_real hi = box->Max[a] + pad - s->Origin[a];
    c[a] = (lo + hi) * (mt_real)0.5;
    h[a] = (hi - lo) * (mt_real)0.5;
  }
  /* A primitive whose bounds lie in the closed box meets it (exact comparisons), and the open
   * box too when it has volume (a tetrahedron; open boxes are used for tetrahedra only): the
   * common case high in the tree, where nodes are larger than the primitives. */
  if (contained)
  {
    return 1;
  }
  const int normals = 3 * s->Edges;
  int inside = s->Normals == 4;
  for (int f = 0; f < s->Normals; ++f)
  {
    const int seen = mtAxisClass(s, normals + f, s->Normal[f], c, h);
    if (seen == 0)
    {
      return 0;
    }
    inside &= seen == 2;
  }
  if (inside)
  {
    return 1;
  }
  if (!s->EdgesProjected)
  {
    mtProjectEdgeAxes(s);
  }
  int k = 0;
  for (int e = 0; e < s->Edges; ++e)
  {
    for (int a = 0; a < 3; ++a)
    {
      mt_real axis[3];
      mtEdgeAxis(s->Edge[e], a, axis);
      if (mtAxisClass(s, k++, axis, c, h) == 0)
      {
        return 0;
      }
    }
  }
  return 1;
}

/* The center of a box: the origin the tests of a primitive against it and its children use. */
MT_FN void mtBoundsCenter(const mtBounds* box, mt_real c[3])
{
  for (int a = 0; a < 3; ++a)
  {
    c[a] = (box->Min[a] + box->Max[a]) * (mt_real)0.5;
  }
}

/* Whether the closed box and the triangle (v0, v1, v2) intersect. */
MT_FN int mtBoxTriangleOverlap(
  const mtBounds* box, const mt_real v0[3], const mt_real v1[3], const mt_real v2[3])
{
  mt_real v[3][3];
  for (int a = 0; a < 3; ++a)
  {
    v[0][a] = v0[a];
    v[1][a] = v1[a];
    v[2][a] = v2[a];
  }
  mt_real origin[3];
  mtBoundsCenter(box, origin);
  mtSeparatingAxes s;
  mtSeparatingAxesInit((const mt_real(*)[3])v, 3, origin, &s);
  return mtSeparatingAxesOverlap(&s, box, (mt_real)0, 0);
}

/* Whether the closed box and the tetrahedron (v0, v1, v2, v3) intersect. */
MT_FN int mtBoxTetrahedronOverlap(const mtBounds* box, const mt_real v0[3], const mt_real v1[3],
  const mt_real v2[3], const mt_real v3[3])
{
  mt_real v[4][3];
  for (int a = 0; a < 3; ++a)
  {
    v[0][a] = v0[a];
    v[1][a] = v1[a];
    v[2][a] = v2[a];
    v[3][a] = v3[a];
  }
  mt_real origin[3];
  mtBoundsCenter(box, origin);
  mtSeparatingAxes s;
  mtSeparatingAxesInit((const mt_real(*)[3])v, 4, origin, &s);
  return mtSeparatingAxesOverlap(&s, box, (mt_real)0, 0);
}
