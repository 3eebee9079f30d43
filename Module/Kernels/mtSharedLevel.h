/*
 * mtSharedLevel.h — index arithmetic of one level of a matrix tree (docs/design.md section 3).
 *
 * Precision-dependent shared code: included once per precision by mtShared.h on the host
 * (inside mt::f32 and mt::f64) and concatenated after mtSharedReal.h in OpenCL programs. It
 * therefore has no include guard of its own and includes nothing.
 *
 * Coordinates are local: relative to the domain's min corner, so that a mesh at 1e6 with cells
 * of 1e-3 keeps its digits (the host subtracts the origin in double). The root cell size is a
 * power of two and every level halves it on its split axes, so cell sizes, their reciprocals
 * and node bounds (i * CellSize, i < 2^24) are exact in float and in double, and
 * floor(p * InvCellSize) is the exact cell of a local point p: a point always lies in the
 * closed box of the cell it is sent to, on both sides, bit for bit.
 */

/* mtBounds Definition: an axis-aligned box, Min <= Max on every axis when not empty. */
typedef struct mtBounds
{
  mt_real Min[3];
  mt_real Max[3];
} mtBounds;

/* mtLevel Definition: level l is a regular grid of Dims cells over the domain. */
typedef struct mtLevel
{
  mt_real CellSize[3];    /* root cell size * 2^-Depth: exact */
  mt_real InvCellSize[3]; /* 2^Depth / root cell size: exact */
  mt_i32 Dims[3];         /* cells per axis: RootDims << Depth */
  mt_i32 Depth[3];        /* splits along each axis between the root and this level */
} mtLevel;

/* mtLevel Inline Functions */

/* The cell of coordinate p (local) along axis a; clamped into the grid. A coordinate exactly on
 * a cell face belongs to the cell above it, or to the one below when `below` is set (a ray going
 * down the axis enters that one). Returns MT_OUTSIDE when p is outside the closed domain on this
 * axis (NaN included); the far face of the domain belongs to the last cell. */
MT_FN int mtLevelAxisIndex(const mtLevel* level, int a, mt_real p, int below, mt_i32* index)
{
  const mt_real s = p * level->InvCellSize[a]; /* exact: the factor is a power of two */
  const mt_real cells = (mt_real)level->Dims[a];
  if (!(s >= (mt_real)0)) /* negative or NaN */
  {
    *index = 0;
    return MT_OUTSIDE;
  }
  if (s >= cells)
  {
    *index = level->Dims[a] - 1;
    return s > cells ? MT_OUTSIDE : MT_OK;
  }
  /* 0 <= s < cells: truncation is the floor (one instruction, where floor is a call without
   * SSE4.1). */
  *index = (mt_i32)s;
  if (below && (mt_real)*index == s && *index > 0)
  {
    *index -= 1;
  }
  return MT_OK;
}

/* The cell of local point p; clamped into the grid. Returns MT_OK when p lies in the closed
 * domain [0, Dims * CellSize] on every axis, MT_OUTSIDE otherwise (NaN included). A point on
 * the far face of the domain belongs to the last cell. */
MT_FN int mtLevelCellIndex(const mtLevel* level, const mt_real p[3], mt_i32 ijk[3])
{
  int status = MT_OK;
  for (int a = 0; a < 3; ++a)
  {
    status |= mtLevelAxisIndex(level, a, p[a], 0, &ijk[a]);
  }
  return status;
}

/* The cell that a ray with direction `dir` enters at local point p: as mtLevelCellIndex, but on
 * a cell face it takes the cell on the side the ray goes to. */
MT_FN int mtLevelCellIndexToward(
  const mtLevel* level, const mt_real p[3], const mt_real dir[3], mt_i32 ijk[3])
{
  int status = MT_OK;
  for (int a = 0; a < 3; ++a)
  {
    status |= mtLevelAxisIndex(level, a, p[a], dir[a] < (mt_real)0, &ijk[a]);
  }
  return status;
}

/* The closed box of node ijk. */
MT_FN void mtLevelNodeBounds(const mtLevel* level, const mt_i32 ijk[3], mtBounds* box)
{
  for (int a = 0; a < 3; ++a)
  {
    box->Min[a] = (mt_real)ijk[a] * level->CellSize[a];
    box->Max[a] = (mt_real)(ijk[a] + 1) * level->CellSize[a];
  }
}

/* The box of node ijk enlarged by `margin` cells on every side: the conservative box that the
 * build tests primitives against (the margin covers the rounding of the overlap test and of a
 * float query's local coordinates). */
MT_FN void mtLevelNodeBoundsConservative(
  const mtLevel* level, const mt_i32 ijk[3], mt_real margin, mtBounds* box)
{
  for (int a = 0; a < 3; ++a)
  {
    const mt_real pad = margin * level->CellSize[a];
    box->Min[a] = (mt_real)ijk[a] * level->CellSize[a] - pad;
    box->Max[a] = (mt_real)(ijk[a] + 1) * level->CellSize[a] + pad;
  }
}

/* Whether ijk is a node index of the level. */
MT_FN int mtLevelContainsIndex(const mtLevel* level, const mt_i32 ijk[3])
{
  return ijk[0] >= 0 && ijk[1] >= 0 && ijk[2] >= 0 && ijk[0] < level->Dims[0] &&
    ijk[1] < level->Dims[1] && ijk[2] < level->Dims[2];
}

/* Row-major linear index of node ijk within its level (x fastest). */
MT_FN mt_i64 mtLevelLinearIndex(const mtLevel* level, const mt_i32 ijk[3])
{
  return ((mt_i64)ijk[2] * (mt_i64)level->Dims[1] + (mt_i64)ijk[1]) * (mt_i64)level->Dims[0] +
    (mt_i64)ijk[0];
}

/* The ancestor at level `ancestor` of node ijk at level `level` (ancestor->Depth <= Depth):
 * one right shift per axis, by the number of splits of that axis in between. */
MT_FN void mtLevelAncestorIndex(
  const mtLevel* level, const mtLevel* ancestor, const mt_i32 ijk[3], mt_i32 out[3])
{
  for (int a = 0; a < 3; ++a)
  {
    out[a] = ijk[a] >> (level->Depth[a] - ancestor->Depth[a]);
  }
}

/* The number of children of a node of `level` in the next level `child` (1, 2, 4 or 8). */
MT_FN int mtLevelNumberOfChildren(const mtLevel* level, const mtLevel* child)
{
  return 1 << ((child->Depth[0] - level->Depth[0]) + (child->Depth[1] - level->Depth[1]) +
           (child->Depth[2] - level->Depth[2]));
}

/* Child number `which` of node ijk of `level`, in the next level `child`: the bits of `which`
 * go to the split axes in x, y, z order. */
MT_FN void mtLevelChildIndex(
  const mtLevel* level, const mtLevel* child, const mt_i32 ijk[3], int which, mt_i32 out[3])
{
  int bit = 0;
  for (int a = 0; a < 3; ++a)
  {
    const int split = child->Depth[a] - level->Depth[a];
    out[a] = ijk[a] * (1 << split); /* not ijk << split: undefined for a negative index */
    if (split)
    {
      out[a] |= (which >> bit) & 1;
      ++bit;
    }
  }
}
