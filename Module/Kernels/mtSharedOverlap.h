/*
 * mtSharedOverlap.h — box/triangle and box/tetrahedron overlap by separating axes.
 *
 * Precision-dependent shared code (see mtSharedLevel.h for how it is included).
 *
 * Two convex bodies are disjoint iff some axis separates their projections; for a box and a
 * triangle (Akenine-Moeller 2001) the candidates are the 3 box normals, the triangle's normal
 * and the 9 cross products of box and triangle edges; for a box and a tetrahedron, the 3 box
 * normals, the 4 face normals and the 18 cross products of box and tetrahedron edges. The box is
 * closed: touching counts as overlap. Work is done relative to the box center, which keeps the
 * numbers small; the rounding that is left is covered by the caller, who enlarges the box
 * (mtLevelNodeBoundsConservative), so the test as used by the build never misses an overlap.
 * Degenerate primitives (zero area or volume) are handled: a zero axis never separates.
 */

/* Whether `axis` separates the points v[0..n) from the box of half-size h centered at 0. */
MT_FN int mtSeparatedOnAxis(const mt_real axis[3], const mt_real (*v)[3], int n, const mt_real h[3])
{
  const mt_real r = h[0] * MT_FABS(axis[0]) + h[1] * MT_FABS(axis[1]) + h[2] * MT_FABS(axis[2]);
  mt_real lo = axis[0] * v[0][0] + axis[1] * v[0][1] + axis[2] * v[0][2];
  mt_real hi = lo;
  for (int k = 1; k < n; ++k)
  {
    const mt_real d = axis[0] * v[k][0] + axis[1] * v[k][1] + axis[2] * v[k][2];
    lo = MT_MIN(lo, d);
    hi = MT_MAX(hi, d);
  }
  return lo > r || hi < -r;
}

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

/* Moves the n points into the frame of the box (center at 0) and gives its half-size; returns
 * whether the box axes already separate (the points' bounds miss the box). */
MT_FN int mtBoxFrame(
  const mtBounds* box, const mt_real (*in)[3], int n, mt_real (*v)[3], mt_real h[3])
{
  int separated = 0;
  for (int a = 0; a < 3; ++a)
  {
    const mt_real c = (box->Min[a] + box->Max[a]) * (mt_real)0.5;
    h[a] = (box->Max[a] - box->Min[a]) * (mt_real)0.5;
    mt_real lo = in[0][a];
    mt_real hi = lo;
    for (int k = 0; k < n; ++k)
    {
      v[k][a] = in[k][a] - c;
      lo = MT_MIN(lo, in[k][a]);
      hi = MT_MAX(hi, in[k][a]);
    }
    /* Compared in the input frame: exact, and the box is closed. */
    separated |= lo > box->Max[a] || hi < box->Min[a];
  }
  return separated;
}

/* Whether the axes e_a x edge (a = x, y, z) separate the points from the box. */
MT_FN int mtEdgeAxesSeparate(
  const mt_real edge[3], const mt_real (*v)[3], int n, const mt_real h[3])
{
  mt_real axis[3];
  axis[0] = (mt_real)0; /* e_x x edge */
  axis[1] = -edge[2];
  axis[2] = edge[1];
  if (mtSeparatedOnAxis(axis, v, n, h))
  {
    return 1;
  }
  axis[0] = edge[2]; /* e_y x edge */
  axis[1] = (mt_real)0;
  axis[2] = -edge[0];
  if (mtSeparatedOnAxis(axis, v, n, h))
  {
    return 1;
  }
  axis[0] = -edge[1]; /* e_z x edge */
  axis[1] = edge[0];
  axis[2] = (mt_real)0;
  return mtSeparatedOnAxis(axis, v, n, h);
}

/* Whether the closed box and the triangle (v0, v1, v2) intersect. */
MT_FN int mtBoxTriangleOverlap(
  const mtBounds* box, const mt_real v0[3], const mt_real v1[3], const mt_real v2[3])
{
  mt_real in[3][3];
  mt_real v[3][3];
  mt_real h[3];
  for (int a = 0; a < 3; ++a)
  {
    in[0][a] = v0[a];
    in[1][a] = v1[a];
    in[2][a] = v2[a];
  }
  if (mtBoxFrame(box, (const mt_real(*)[3])in, 3, v, h))
  {
    return 0;
  }
  const mt_real(*cv)[3] = (const mt_real(*)[3])v;
  mt_real e[3][3];
  mtSub(v[1], v[0], e[0]);
  mtSub(v[2], v[1], e[1]);
  mtSub(v[0], v[2], e[2]);
  for (int k = 0; k < 3; ++k)
  {
    if (mtEdgeAxesSeparate(e[k], cv, 3, h))
    {
      return 0;
    }
  }
  mt_real normal[3];
  mtCross(e[0], e[1], normal);
  return !mtSeparatedOnAxis(normal, cv, 3, h);
}

/* Whether the closed box and the tetrahedron (v0, v1, v2, v3) intersect. */
MT_FN int mtBoxTetrahedronOverlap(const mtBounds* box, const mt_real v0[3], const mt_real v1[3],
  const mt_real v2[3], const mt_real v3[3])
{
  mt_real in[4][3];
  mt_real v[4][3];
  mt_real h[3];
  for (int a = 0; a < 3; ++a)
  {
    in[0][a] = v0[a];
    in[1][a] = v1[a];
    in[2][a] = v2[a];
    in[3][a] = v3[a];
  }
  if (mtBoxFrame(box, (const mt_real(*)[3])in, 4, v, h))
  {
    return 0;
  }
  const mt_real(*cv)[3] = (const mt_real(*)[3])v;
  /* The six edges: 01 02 03 12 13 23. */
  mt_real e[6][3];
  mtSub(v[1], v[0], e[0]);
  mtSub(v[2], v[0], e[1]);
  mtSub(v[3], v[0], e[2]);
  mtSub(v[2], v[1], e[3]);
  mtSub(v[3], v[1], e[4]);
  mtSub(v[3], v[2], e[5]);
  for (int k = 0; k < 6; ++k)
  {
    if (mtEdgeAxesSeparate(e[k], cv, 4, h))
    {
      return 0;
    }
  }
  /* The four face normals: faces 012, 013, 023 (edges from v0) and 123. */
  mt_real normal[3];
  mtCross(e[0], e[1], normal);
  if (mtSeparatedOnAxis(normal, cv, 4, h))
  {
    return 0;
  }
  mtCross(e[0], e[2], normal);
  if (mtSeparatedOnAxis(normal, cv, 4, h))
  {
    return 0;
  }
  mtCross(e[1], e[2], normal);
  if (mtSeparatedOnAxis(normal, cv, 4, h))
  {
    return 0;
  }
  mtCross(e[3], e[4], normal);
  return !mtSeparatedOnAxis(normal, cv, 4, h);
}
