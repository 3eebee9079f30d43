/*
 * mtSharedBuild.h — the per-item work of the matrix tree build (docs/design.md section 3, "Build").
 *
 * Precision-dependent shared code (see mtSharedLevel.h for how it is included). Every function
 * here does the work of one item (a primitive, a pair, a node) of one build pass, so that the
 * host executor (a vtkSMPTools loop) and the OpenCL executor (a one-line kernel per pass,
 * Kernels/mtBuild.cl) run the very same code; mtMatrixTreeBuilder.cxx says how the passes fit
 * together.
 *
 * Membership (mtMembership). A tetrahedron is listed in a node when it reaches into the node's
 * open box: one that only touches a face, edge or corner of the box is not, since every point it
 * holds there lies in the closure of a neighbouring node that lists it (point location looks at
 * those neighbours for a point on a node's face, mtTreeLeavesAround). The box's own axes compare
 * the input's coordinates exactly; the other separating axes compare against the box enlarged by
 * a pad that covers rounding. Triangles (ray tracing) are listed in every node whose closed box,
 * enlarged by a margin of a fraction of a cell, they meet: that margin covers float rays.
 *
 * Pairs. A level's (node, primitive) pairs are grouped by node, and within a node the primitives
 * are in leaf order (increasing id, or the order given to the build when the geometry is stored
 * in another order), so a leaf lists its primitives in that order. The first level
 * built (the start level, chosen from the density of the input) gets its pairs by a stable sort
 * of (node key, primitive); every later level gets them from its parents in order, a node's
 * children one after the other, so no further sort is needed.
 *
 * Node keys. Within a level a node is named by a 64-bit key that lists, from the most to the
 * least significant bits: its entry in the level's top directory, the slot in each directory
 * table below it (3 * SuperBits bits each), and its place in its block (3 * BlockBits bits). So
 * sorting by key groups the nodes by block and every block's directory path is a prefix of its
 * keys: blocks and tables are allocated by scanning where those prefixes change (the encoder).
 */

/* The primitive's n (3 or 4) vertices, local coordinates, from a flat array of n*3 per item. */
MT_FN void mtLoadPrimitive(
  MT_GLOBAL const mt_real* geometry, int n, mt_i64 primitive, mt_real v[4][3])
{
  MT_GLOBAL const mt_real* g = geometry + (mt_i64)(3 * n) * primitive;
  for (int k = 0; k < n; ++k)
  {
    v[k][0] = g[3 * k];
    v[k][1] = g[3 * k + 1];
    v[k][2] = g[3 * k + 2];
  }
}

MT_FN void mtPrimitiveBounds(const mt_real v[4][3], int n, mtBounds* box)
{
  for (int a = 0; a < 3; ++a)
  {
    box->Min[a] = v[0][a];
    box->Max[a] = v[0][a];
    for (int k = 1; k < n; ++k)
    {
      box->Min[a] = MT_MIN(box->Min[a], v[k][a]);
      box->Max[a] = MT_MAX(box->Max[a], v[k][a]);
    }
  }
}

/* mtMembership Definition: which nodes list a primitive (see the top of the file). */
typedef struct mtMembership
{
  mt_real Margin; /* cells of the level every box is enlarged by (triangles) */
  mt_real Pad;    /* absolute enlargement on the axes that are not the box's own */
  mt_i32 Open;    /* tetrahedra: a primitive must reach into the open box */
  mt_i32 Pad0;
} mtMembership;

/* The box that a node of `grid` whose exact box is `exact` tests primitives against: enlarged
 * by the margin (the pad applies to the other axes only, inside mtSeparatingAxesOverlap). */
MT_FN void mtMembershipBox(
  const mtLevel* grid, const mtBounds* exact, const mtMembership* m, mtBounds* box)
{
  for (int a = 0; a < 3; ++a)
  {
    const mt_real grow = m->Margin * grid->CellSize[a];
    box->Min[a] = exact->Min[a] - grow;
    box->Max[a] = exact->Max[a] + grow;
  }
}

/* Whether the primitive whose axes are `s` is listed in the node of `grid` whose exact box is
 * `exact`. */
MT_FN int mtSeparatingAxesMeetNode(
  mtSeparatingAxes* s, const mtLevel* grid, const mtBounds* exact, const mtMembership* m)
{
  mtBounds box;
  mtMembershipBox(grid, exact, m, &box);
  return mtSeparatingAxesOverlap(s, &box, m->Pad, m->Open);
}

/* The range [lo, hi] of cells of `grid` that may list a primitive of bounds `b` (a superset). */
MT_FN void mtLevelCellRange(
  const mtLevel* grid, const mtBounds* b, const mtMembership* m, mt_i32 lo[3], mt_i32 hi[3])
{
  for (int a = 0; a < 3; ++a)
  {
    const mt_real grow = m->Margin * grid->CellSize[a] + m->Pad;
    mtLevelAxisIndex(grid, a, b->Min[a] - grow, 0, &lo[a]);
    mtLevelAxisIndex(grid, a, b->Max[a] + grow, 0, &hi[a]);
  }
}

/* The exact box of the child `which` of a node whose box is `parent` (the level's regular box
 * for octrees and kd-trees; derived from the split for general kd-trees). */
MT_FN void mtChildBounds(const mtTreeLevel* level, const mtTreeLevel* child, int kind,
  const mt_i32 parentIndex[3], const mtBounds* parent, mt_real split, int which,
  mt_i32 childIndex[3], mtBounds* box)
{
  mtLevelChildIndex(&level->Grid, &child->Grid, parentIndex, which, childIndex);
  if (kind == MT_GENERAL_KD_TREE)
  {
    const int a = level->SplitAxis;
    *box = *parent;
    if (which & 1)
    {
      box->Min[a] = split;
    }
    else
    {
      box->Max[a] = split;
    }
  }
  else
  {
    mtLevelNodeBounds(&child->Grid, childIndex, box);
  }
}

/* mtNodeKey Inline Functions */

/* The key of node ijk of a level (see the top of the file). */
MT_FN mt_u64 mtNodeKey(const mtTreeLevel* level, const mt_i32 ijk[3], int blockBits, int superBits)
{
  const mt_i32 bmask = (1 << blockBits) - 1;
  const mt_i32 smask = (1 << superBits) - 1;
  const mt_i32 bx = ijk[0] >> blockBits, by = ijk[1] >> blockBits, bz = ijk[2] >> blockBits;
  int shift = superBits * (level->DirectoryDepth - 1);
  mt_u64 key =
    (mt_u64)((bz >> shift) * level->TopDims[1] + (by >> shift)) * (mt_u64)level->TopDims[0] +
    (mt_u64)(bx >> shift);
  for (int j = level->DirectoryDepth - 1; j >= 1; --j)
  {
    shift -= superBits;
    key = (key << (3 * superBits)) |
      (mt_u64)((((((bz >> shift) & smask) << superBits) | ((by >> shift) & smask)) << superBits) |
        ((bx >> shift) & smask));
  }
  return (key << (3 * blockBits)) |
    (mt_u64)(((((ijk[2] & bmask) << blockBits) | (ijk[1] & bmask)) << blockBits) |
      (ijk[0] & bmask));
}

/* The node index ijk of a key (the inverse of mtNodeKey). */
MT_FN void mtNodeKeyIndex(
  const mtTreeLevel* level, mt_u64 key, int blockBits, int superBits, mt_i32 ijk[3])
{
  const mt_u64 bmask = ((mt_u64)1 << blockBits) - 1;
  const mt_u64 smask = ((mt_u64)1 << superBits) - 1;
  mt_i32 inBlock[3];
  inBlock[0] = (mt_i32)(key & bmask);
  inBlock[1] = (mt_i32)((key >> blockBits) & bmask);
  inBlock[2] = (mt_i32)((key >> (2 * blockBits)) & bmask);
  key >>= 3 * blockBits;
  mt_i32 block[3] = { 0, 0, 0 };
  int shift = 0;
  for (int j = 1; j < level->DirectoryDepth; ++j)
  {
    block[0] |= (mt_i32)(key & smask) << shift;
    block[1] |= (mt_i32)((key >> superBits) & smask) << shift;
    block[2] |= (mt_i32)((key >> (2 * superBits)) & smask) << shift;
    key >>= 3 * superBits;
    shift += superBits;
  }
  const mt_u64 top = key;
  block[0] |= (mt_i32)(top % (mt_u64)level->TopDims[0]) << shift;
  block[1] |= (mt_i32)((top / (mt_u64)level->TopDims[0]) % (mt_u64)level->TopDims[1]) << shift;
  block[2] |= (mt_i32)(top / ((mt_u64)level->TopDims[0] * (mt_u64)level->TopDims[1])) << shift;
  for (int a = 0; a < 3; ++a)
  {
    ijk[a] = (block[a] << blockBits) | inBlock[a];
  }
}

/* The key prefix that names a node's unit at directory depth `depth`: 0 is its block, 1 the
 * table above it, ..., DirectoryDepth - 1 the unit the top directory points to; that prefix is
 * also the unit's index in the top directory. */
MT_FN mt_u64 mtNodeKeyPrefix(mt_u64 key, int depth, int blockBits, int superBits)
{
  return key >> (3 * blockBits + 3 * superBits * depth);
}

/* The digit of a key that a unit at depth `depth` (>= 1, below the top) uses to find the unit at
 * depth - 1 beneath it. */
MT_FN mt_i32 mtNodeKeyDigit(mt_u64 key, int depth, int blockBits, int superBits)
{
  if (depth == 0)
  {
    return (mt_i32)(key & (((mt_u64)1 << (3 * blockBits)) - 1));
  }
  return (mt_i32)((key >> (3 * blockBits + 3 * superBits * (depth - 1))) &
    (((mt_u64)1 << (3 * superBits)) - 1));
}

/* Subdivision rule: whether a node of `count` primitives at level `level` is split. It is while
 * it holds more than the budget, the tree may grow, and splitting still reduces the count: the
 * node holds fewer primitives than its ancestor `window` levels up (one level for octrees, which
 * halve every axis per level; three for kd-trees, one split per axis), so that a point shared
 * by many primitives (a vertex of valence 60) does not drive the tree to its maximum height. The
 * nodes of the start level have no history (MT_NO_HISTORY). */
#define MT_NO_HISTORY 0xffffffffu
MT_FN int mtShouldSplit(
  mt_u32 count, const mt_u32 history[3], int level, int window, mt_u32 budget, int maxLevel)
{
  if (count <= budget || level >= maxLevel)
  {
    return 0;
  }
  return level < window || count < history[window - 1];
}

MT_FN mt_u32 mtPopCount8(mt_u32 mask)
{
  mt_u32 count = 0;
  for (int c = 0; c < 8; ++c)
  {
    count += (mask >> c) & 1u;
  }
  return count;
}

/* General kd-trees: the split position of a node on the level's split axis, from its
 * primitives' bounds clipped to the node. Triangles (ray tracing): the surface area heuristic
 * over `MT_SPLIT_BINS` candidate planes; tetrahedra (point location): the median of the
 * primitives' clipped centers, to the resolution of the bins. The split stays strictly inside
 * the node (between 1/16 and 15/16 of its width). */
#define MT_SPLIT_BINS 16
MT_FN mt_real mtChooseSplit(MT_GLOBAL const mt_real* geometry, int n,
  MT_GLOBAL const mt_u32* primitives, mt_u32 count, const mtBounds* box, int axis)
{
  mt_u32 starts[MT_SPLIT_BINS];
  mt_u32 ends[MT_SPLIT_BINS];
  mt_u32 centers[MT_SPLIT_BINS];
  for (int k = 0; k < MT_SPLIT_BINS; ++k)
  {
    starts[k] = 0;
    ends[k] = 0;
    centers[k] = 0;
  }
  const mt_real lo = box->Min[axis];
  const mt_real width = box->Max[axis] - lo;
  const mt_real scale = (mt_real)MT_SPLIT_BINS / width;
  for (mt_u32 i = 0; i < count; ++i)
  {
    mt_real v[4][3];
    mtLoadPrimitive(geometry, n, primitives[i], v);
    mtBounds b;
    mtPrimitiveBounds(v, n, &b);
    const mt_real a = MT_MAX(b.Min[axis], lo);
    const mt_real z = MT_MIN(b.Max[axis], box->Max[axis]);
    const int s = (int)MT_MIN(MT_MAX((a - lo) * scale, (mt_real)0), (mt_real)(MT_SPLIT_BINS - 1));
    const int e = (int)MT_MIN(MT_MAX((z - lo) * scale, (mt_real)0), (mt_real)(MT_SPLIT_BINS - 1));
    const int m = (int)MT_MIN(
      MT_MAX(((a + z) * (mt_real)0.5 - lo) * scale, (mt_real)0), (mt_real)(MT_SPLIT_BINS - 1));
    starts[s] += 1;
    ends[e] += 1;
    centers[m] += 1;
  }
  int best = MT_SPLIT_BINS / 2;
  if (n == 3)
  {
    /* Cost of plane k (between bins k-1 and k): A_left N_left + A_right N_right, where a
     * primitive is on the left when it starts below the plane, on the right when it ends above. */
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const mt_real du = box->Max[u] - box->Min[u], dw = box->Max[w] - box->Min[w];
    mt_u32 left = 0;
    mt_real bestCost = (mt_real)-1;
    mt_u32 right = count;
    for (int k = 1; k < MT_SPLIT_BINS; ++k)
    {
      left += starts[k - 1];
      right -= ends[k - 1];
      const mt_real wl = width * (mt_real)k / (mt_real)MT_SPLIT_BINS;
      const mt_real wr = width - wl;
      const mt_real cost =
        (du * dw + (du + dw) * wl) * (mt_real)left + (du * dw + (du + dw) * wr) * (mt_real)right;
      if (bestCost < (mt_real)0 || cost < bestCost)
      {
        bestCost = cost;
        best = k;
      }
    }
  }
  else
  {
    mt_u32 below = 0;
    for (int k = 1; k < MT_SPLIT_BINS; ++k)
    {
      below += centers[k - 1];
      if (2 * below >= count)
      {
        best = k;
        break;
      }
    }
  }
  best = best < 1 ? 1 : (best > MT_SPLIT_BINS - 1 ? MT_SPLIT_BINS - 1 : best);
  /* Rounded to float: the tree stores split positions as floats for every precision, and the
   * build must use the very value queries will read. */
  return (mt_real)(float)(lo + width * (mt_real)best / (mt_real)MT_SPLIT_BINS);
}

/* Whether a primitive of bounds `b` passes the node's own axes (the first test of
 * mtSeparatingAxesOverlap, on the box as mtSeparatingAxesMeetNode enlarges it): a node it fails
 * does not list the primitive. When the candidates tile a box that holds the primitive (the
 * domain's cells, a parent's children), the only one it passes lists it (the primitive lies in
 * that node's closed box, and reaches into its open box when it has volume), so no other axis
 * need be looked at. */
MT_FN int mtBoundsMeetNode(
  const mtBounds* b, const mtLevel* grid, const mtBounds* exact, const mtMembership* m)
{
  mtBounds box;
  mtMembershipBox(grid, exact, m, &box);
  return !mtBoxAxesSeparate(b->Min, b->Max, &box, m->Open);
}

/* Whether coordinate x lies in [lo, hi] (in (lo, hi) for a membership of open boxes): on each
 * of a node's own axes, compared exactly, whether a vertex lies in the node's box. A primitive
 * with a vertex in the box meets it, and the separating axes, which never separate what meets,
 * would find the same at many times the cost (most straddling triangles have a vertex in each
 * node they meet). */
MT_FN int mtMembershipWithin(mt_real lo, mt_real hi, mt_real x, const mtMembership* m)
{
  return m->Open ? (lo < x && x < hi) : (lo <= x && x <= hi);
}

/* Whether one of the primitive's n vertices lies in `box`, a node's membership box
 * (mtMembershipBox; see mtMembershipWithin). */
MT_FN int mtVertexInBox(const mt_real v[4][3], int n, const mtBounds* box, const mtMembership* m)
{
  int any = 0;
  for (int k = 0; k < n; ++k)
  {
    int in = 1;
    for (int a = 0; a < 3; ++a)
    {
      in &= mtMembershipWithin(box->Min[a], box->Max[a], v[k][a], m);
    }
    any |= in;
  }
  return any;
}

/* The cells a primitive's bounds meet at the start level, in the order mtVisitStartCells visits
 * them (x fastest), recorded by the count pass for the emit pass: bit c says whether the c-th
 * cell lists the primitive, for ranges of at most 31 cells; larger ranges are not recorded and
 * the emit pass visits them again. */
#define MT_START_CELLS_UNRECORDED 0x80000000u

/* A primitive's vertices and bounds, and the range of cells of `level` its bounds meet. */
MT_FN void mtStartCellRange(const mtTreeLevel* level, MT_GLOBAL const mt_real* geometry, int n,
  mt_i64 primitive, const mtMembership* m, mt_real v[4][3], mtBounds* b, mt_i32 lo[3], mt_i32 hi[3])
{
  mtLoadPrimitive(geometry, n, primitive, v);
  mtPrimitiveBounds(v, n, b);
  mtLevelCellRange(&level->Grid, b, m, lo, hi);
}

/* The start level, per primitive: visits the cells of `level` that list it: counts them, or,
 * when `keys` is not null, writes their (key, primitive) pairs from `offset` on. The separating
 * axes are set up only when the bounds meet several cells. `record` (may be null): where the
 * listed cells are recorded (see MT_START_CELLS_UNRECORDED). */
MT_FN mt_u32 mtVisitStartCells(const mtTreeLevel* level, MT_GLOBAL const mt_real* geometry, int n,
  mt_i64 primitive, mtMembership m, int blockBits, int superBits, mt_u64 offset,
  MT_GLOBAL mt_u64* keys, MT_GLOBAL mt_u32* values, MT_GLOBAL mt_u32* record)
{
  mt_real v[4][3];
  mtBounds b;
  mt_i32 lo[3], hi[3];
  mtStartCellRange(level, geometry, n, primitive, &m, v, &b, lo, hi);
  int candidates = 0;
  mt_i32 ijk[3];
  for (ijk[2] = lo[2]; ijk[2] <= hi[2] && candidates < 2; ++ijk[2])
  {
    for (ijk[1] = lo[1]; ijk[1] <= hi[1] && candidates < 2; ++ijk[1])
    {
      for (ijk[0] = lo[0]; ijk[0] <= hi[0] && candidates < 2; ++ijk[0])
      {
        mtBounds cell;
        mtLevelNodeBounds(&level->Grid, ijk, &cell);
        candidates += mtBoundsMeetNode(&b, &level->Grid, &cell, &m);
      }
    }
  }
  /* Several cells: a cell is listed when the bounds meet it and a vertex lies in it, or else
   * by the separating axes, set up for the first cell that needs them. */
  const int several = candidates > 1;
  mtSeparatingAxes axes;
  int axesReady = 0;
  mt_u32 count = 0;
  /* At most 31 cells; each axis's count bounded first, so that the product cannot overflow for a
   * primitive spanning much of a fine start level. */
  const mt_i32 nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  const int recordable = nx <= 31 && ny <= 31 && nz <= 31 && nx * ny * nz <= 31;
  mt_u32 listedCells = 0;
  int c = 0; /* the cell's place in the visit */
  for (ijk[2] = lo[2]; ijk[2] <= hi[2]; ++ijk[2])
  {
    for (ijk[1] = lo[1]; ijk[1] <= hi[1]; ++ijk[1])
    {
      for (ijk[0] = lo[0]; ijk[0] <= hi[0]; ++ijk[0])
      {
        mtBounds cell, box;
        mtLevelNodeBounds(&level->Grid, ijk, &cell);
        mtMembershipBox(&level->Grid, &cell, &m, &box);              /* once for the three tests */
        int listed = !mtBoxAxesSeparate(b.Min, b.Max, &box, m.Open); /* mtBoundsMeetNode */
        if (listed && several && !mtVertexInBox((const mt_real(*)[3])v, n, &box, &m))
        {
          if (!axesReady)
          {
            mt_real origin[3];
            mtBoundsCenter(&b, origin);
            mtSeparatingAxesInit((const mt_real(*)[3])v, n, origin, &axes);
            axesReady = 1;
          }
          listed = mtSeparatingAxesOverlap(&axes, &box, m.Pad, m.Open); /* ...MeetNode */
        }
        if (listed)
        {
          if (keys)
          {
            keys[offset + count] = mtNodeKey(level, ijk, blockBits, superBits);
            values[offset + count] = (mt_u32)primitive;
          }
          ++count;
          listedCells |= recordable ? 1u << c : 0u;
        }
        ++c;
      }
    }
  }
  if (record)
  {
    *record = recordable ? listedCells : MT_START_CELLS_UNRECORDED;
  }
  return count;
}

/* The start level, per primitive: writes the (key, primitive) pairs of the cells that list it
 * from `offset` on, from the cells the count pass recorded (`cells`, see
 * MT_START_CELLS_UNRECORDED) without testing them again; the same pairs as mtVisitStartCells. */
MT_FN void mtEmitStartCells(const mtTreeLevel* level, MT_GLOBAL const mt_real* geometry, int n,
  mt_i64 primitive, mtMembership m, int blockBits, int superBits, mt_u64 offset, mt_u32 cells,
  MT_GLOBAL mt_u64* keys, MT_GLOBAL mt_u32* values)
{
  if (cells == MT_START_CELLS_UNRECORDED)
  {
    mtVisitStartCells(
      level, geometry, n, primitive, m, blockBits, superBits, offset, keys, values, 0);
    return;
  }
  mt_real v[4][3];
  mtBounds b;
  mt_i32 lo[3], hi[3];
  mtStartCellRange(level, geometry, n, primitive, &m, v, &b, lo, hi);
  mt_u32 count = 0;
  int c = 0;
  mt_i32 ijk[3];
  for (ijk[2] = lo[2]; ijk[2] <= hi[2]; ++ijk[2])
  {
    for (ijk[1] = lo[1]; ijk[1] <= hi[1]; ++ijk[1])
    {
      for (ijk[0] = lo[0]; ijk[0] <= hi[0]; ++ijk[0], ++c)
      {
        if ((cells >> c) & 1u)
        {
          keys[offset + count] = mtNodeKey(level, ijk, blockBits, superBits);
          values[offset + count] = (mt_u32)primitive;
          ++count;
        }
      }
    }
  }
}

/* mtChildBoxes Definition: the boxes that the children of a node being split test its
 * primitives against, set up once per node. On each axis a child's box is one of two ranges
 * (its side: the lower or upper part where the level splits that axis; the parent's own range,
 * side 0, where it does not), so the boxes' own axes are tested per side and axis, for all
 * children at once, and the other axes an axis at a time for the children still in question
 * (mtChildOverlapMask). The values are the ones mtSeparatingAxesMeetNode would compute for each
 * child, so the answers are the same. */
typedef struct mtChildBoxes
{
  mtBounds Parent;   /* the parent's exact box */
  mt_real Origin[3]; /* its center: the separating axes' origin */
  mt_real Lo[2][3];  /* per side and axis: the membership box (mtMembershipBox) */
  mt_real Hi[2][3];
  mt_real Center[8][3]; /* per child: its membership box grown by the pad, relative to Origin */
  mt_real Half[8][3];
  mt_u32 Side[2][3]; /* the children on each side of each axis, as a bit mask (side 0: all of
                      * them on an axis the level does not split) */
  mt_u32 All;        /* every child */
  mt_i32 Sides[3];   /* 2 where the level splits the axis, else 1 */
} mtChildBoxes;

MT_FN void mtChildBoxesInit(const mtTreeLevel* level, const mtTreeLevel* child, int kind,
  const mt_i32 parentIndex[3], const mtBounds* parentBox, mt_real split, const mtMembership* m,
  mtChildBoxes* out)
{
  out->Parent = *parentBox;
  mtBoundsCenter(parentBox, out->Origin);
  const int children = mtLevelNumberOfChildren(&level->Grid, &child->Grid);
  out->All = ((mt_u32)1 << children) - 1u;
  int bit = 0;
  mt_i32 bits[3];
  for (int a = 0; a < 3; ++a)
  {
    /* the bits of a child's number go to the split axes in x, y, z order (mtLevelChildIndex) */
    const int splits = child->Grid.Depth[a] != level->Grid.Depth[a];
    bits[a] = splits ? bit++ : -1;
    out->Sides[a] = splits ? 2 : 1;
    out->Side[0][a] = 0;
    out->Side[1][a] = 0;
  }
  for (int c = 0; c < children; ++c)
  {
    mt_i32 childIndex[3];
    mtBounds exact, box;
    mtChildBounds(level, child, kind, parentIndex, parentBox, split, c, childIndex, &exact);
    mtMembershipBox(&child->Grid, &exact, m, &box);
    for (int a = 0; a < 3; ++a)
    {
      const int side = bits[a] < 0 ? 0 : (c >> bits[a]) & 1;
      out->Side[side][a] |= (mt_u32)1 << c;
      out->Lo[side][a] = box.Min[a];
      out->Hi[side][a] = box.Max[a];
      /* as mtSeparatingAxesOverlap grows and centres the box */
      const mt_real lo = box.Min[a] - m->Pad - out->Origin[a];
      const mt_real hi = box.Max[a] + m->Pad - out->Origin[a];
      out->Center[c][a] = (lo + hi) * (mt_real)0.5;
      out->Half[c][a] = (hi - lo) * (mt_real)0.5;
    }
  }
}

/* The children of `boxes` among `alive` that axis k (direction `axis`) of the primitive does
 * not separate from their boxes (mtAxisClass for each), and in *inside those whose box's
 * projection lies inside the primitive's. */
MT_FN mt_u32 mtChildBoxesAxis(const mtChildBoxes* boxes, const mtSeparatingAxes* s, int k,
  const mt_real axis[3], mt_u32 alive, mt_u32* inside)
{
  mt_u32 kept = 0, within = 0;
  for (int c = 0; (alive >> c) != 0u; ++c)
  {
    if ((alive >> c) & 1u)
    {
      const int seen = mtAxisClass(s, k, axis, boxes->Center[c], boxes->Half[c]);
      kept |= (mt_u32)(seen != 0) << c;
      within |= (mt_u32)(seen == 2) << c;
    }
  }
  *inside = within;
  return kept;
}

/* Per pair of a node being split: which children list its primitive, as a bit mask (bit c:
 * child c), the answer of mtSeparatingAxesMeetNode for each child. Bounds first: the separating
 * axes are set up only for a primitive whose bounds meet several children or leave the parent's
 * box. */
MT_FN mt_u32 mtChildOverlapMask(const mtChildBoxes* boxes, MT_GLOBAL const mt_real* geometry, int n,
  mt_i64 primitive, const mtMembership* m)
{
  mt_real v[4][3];
  mtLoadPrimitive(geometry, n, primitive, v);
  mtBounds b;
  mtPrimitiveBounds(v, n, &b);
  /* The boxes' own axes, exactly (mtBoxAxesSeparate), per side; and on them whether the bounds
   * lie in the closed box. */
  mt_u32 candidates = boxes->All, contained = boxes->All;
  int inParent = 1;
  for (int a = 0; a < 3; ++a)
  {
    for (int side = 0; side < boxes->Sides[a]; ++side)
    {
      const mt_real lo = boxes->Lo[side][a], hi = boxes->Hi[side][a];
      const mt_u32 these = boxes->Side[side][a];
      candidates &= mtRangesSeparate(b.Min[a], b.Max[a], lo, hi, m->Open) ? ~these : boxes->All;
      contained &= mtRangeWithin(b.Min[a], b.Max[a], lo, hi) ? boxes->All : ~these;
    }
    inParent &= mtRangeWithin(b.Min[a], b.Max[a], boxes->Parent.Min[a], boxes->Parent.Max[a]);
  }
  /* Bounds in the parent's box that meet one child only: the primitive lies in that child. */
  if (candidates == 0 || (inParent && mtPopCount8(candidates) == 1))
  {
    return candidates;
  }
  /* Bounds in a child's closed box: the primitive meets it (see mtSeparatingAxesOverlap). So
   * does a vertex in its box (mtMembershipWithin, per side and axis). */
  mt_u32 vertexIn = 0;
  for (int k = 0; k < n; ++k)
  {
    mt_u32 in = boxes->All;
    for (int a = 0; a < 3; ++a)
    {
      for (int side = 0; side < boxes->Sides[a]; ++side)
      {
        const int within = mtMembershipWithin(boxes->Lo[side][a], boxes->Hi[side][a], v[k][a], m);
        in &= within ? boxes->All : ~boxes->Side[side][a];
      }
    }
    vertexIn |= in;
  }
  const mt_u32 meets = contained | vertexIn;
  mt_u32 mask = candidates & meets;
  mt_u32 alive = candidates & ~meets;
  if (alive == 0)
  {
    return mask;
  }
  mtSeparatingAxes axes;
  mtSeparatingAxesInit((const mt_real(*)[3])v, n, boxes->Origin, &axes);
  const int normals = 3 * axes.Edges;
  mt_u32 inside = axes.Normals == 4 ? alive : 0;
  for (int f = 0; f < axes.Normals && alive; ++f)
  {
    mt_u32 within;
    alive = mtChildBoxesAxis(boxes, &axes, normals + f, axes.Normal[f], alive, &within);
    inside &= within;
  }
  /* A box inside all four faces' slabs of a tetrahedron lies inside it. */
  mask |= alive & inside;
  alive &= ~inside;
  if (alive == 0)
  {
    return mask;
  }
  mtProjectEdgeAxes(&axes);
  for (int e = 0; e < axes.Edges && alive; ++e)
  {
    for (int a = 0; a < 3 && alive; ++a)
    {
      mt_real axis[3];
      mtEdgeAxis(axes.Edge[e], a, axis);
      mt_u32 within;
      alive = mtChildBoxesAxis(boxes, &axes, 3 * e + a, axis, alive, &within);
    }
  }
  return mask | alive;
}

/* mtPass Functions: item i of each build pass (mtMatrixTreeBuilder.cxx runs them in order).
 * Arrays are per level unless said otherwise; a node's index is 3 ints (ijk), its box 6 reals. */

/* Start level, per primitive (of the geometry): how many cells list it, at its place in leaf
 * order (ranks[i] when `ranked`: the geometry may be stored in another order than the one
 * leaves list it in, e.g. spatially sorted; reading it in its own order keeps the reads close). */
MT_FN void mtPassCountStart(mt_i64 i, mtTreeLevel level, MT_GLOBAL const mt_real* geometry, int n,
  mtMembership m, MT_GLOBAL const mt_u32* ranks, int ranked, MT_GLOBAL mt_u32* counts,
  MT_GLOBAL mt_u32* cells)
{
  counts[ranked ? (mt_i64)ranks[i] : i] =
    mtVisitStartCells(&level, geometry, n, i, m, 0, 0, 0, 0, 0, cells + i);
}

/* Start level, per primitive: its (key, primitive) pairs at the offset of its place in leaf
 * order, from the cells the count pass recorded (`cells`, per primitive). */
MT_FN void mtPassEmitStart(mt_i64 i, mtTreeLevel level, MT_GLOBAL const mt_real* geometry, int n,
  mtMembership m, MT_GLOBAL const mt_u32* ranks, int ranked, int blockBits, int superBits,
  MT_GLOBAL const mt_u32* cells, MT_GLOBAL const mt_u32* offsets, MT_GLOBAL mt_u64* keys,
  MT_GLOBAL mt_u32* values)
{
  const mt_u32 at = offsets[ranked ? (mt_i64)ranks[i] : i];
  mtEmitStartCells(&level, geometry, n, i, m, blockBits, superBits, at, cells[i], keys, values);
}

/* Sorted keys: 1 where key >> shift differs from the previous key's (the start of a node when
 * shift is 0, of a block or directory table for larger shifts). */
MT_FN void mtPassSegmentFlags(
  mt_i64 i, MT_GLOBAL const mt_u64* keys, int shift, MT_GLOBAL mt_u32* flags)
{
  flags[i] = i == 0 || (keys[i] >> shift) != (keys[i - 1] >> shift);
}

/* The index of the segment item i is in, from the flags and their exclusive scan. */
MT_FN void mtPassSegmentIndex(
  mt_i64 i, MT_GLOBAL const mt_u32* flags, MT_GLOBAL const mt_u32* scan, MT_GLOBAL mt_u32* index)
{
  index[i] = scan[i] + flags[i] - 1u;
}

/* Step 8, per pair: where a node's segment starts, its first pair and its key. */
MT_FN void mtPassSegmentStarts(mt_i64 i, MT_GLOBAL const mt_u32* flags,
  MT_GLOBAL const mt_u32* scan, MT_GLOBAL const mt_u64* keys, MT_GLOBAL mt_u32* first,
  MT_GLOBAL mt_u64* nodeKeys)
{
  if (flags[i])
  {
    first[scan[i]] = (mt_u32)i;
    nodeKeys[scan[i]] = keys[i];
  }
}

/* Per node: its primitive count, from the first pairs of consecutive nodes. */
MT_FN void mtPassNodeCounts(
  mt_i64 j, MT_GLOBAL const mt_u32* first, mt_i64 nodes, mt_u32 pairs, MT_GLOBAL mt_u32* counts)
{
  counts[j] = (j + 1 < nodes ? first[j + 1] : pairs) - first[j];
}

/* Per node: split it or make it a leaf (mtShouldSplit); a leaf's size for the item offsets. */
MT_FN void mtPassClassify(mt_i64 j, MT_GLOBAL const mt_u32* counts, MT_GLOBAL const mt_u32* history,
  int level, int window, mt_u32 budget, int maxLevel, MT_GLOBAL mt_u32* split,
  MT_GLOBAL mt_u32* leafFlags, MT_GLOBAL mt_u32* leafSizes)
{
  mt_u32 h[3];
  h[0] = history[3 * j];
  h[1] = history[3 * j + 1];
  h[2] = history[3 * j + 2];
  const int s = mtShouldSplit(counts[j], h, level, window, budget, maxLevel);
  split[j] = (mt_u32)s;
  leafFlags[j] = (mt_u32)!s;
  leafSizes[j] = s ? 0u : counts[j];
}

/* Per node: where its entry lives in the level's node blocks (level-local block index). */
MT_FN void mtPassSlots(mt_i64 j, MT_GLOBAL const mt_u64* nodeKeys,
  MT_GLOBAL const mt_u32* blockIndex, int blockBits, MT_GLOBAL mt_i32* slots)
{
  slots[j] = (mt_i32)((blockIndex[j] << (3 * blockBits)) |
    (mt_u32)(nodeKeys[j] & (((mt_u64)1 << (3 * blockBits)) - 1)));
}

/* Steps 5, per node that starts a unit (block or table) at directory depth `depth`: write the
 * unit's global index into the unit above it (the top directory, or a table of this level). */
MT_FN void mtPassWriteDirectory(mt_i64 j, mtTreeLevel level, MT_GLOBAL const mt_u64* nodeKeys,
  int depth, MT_GLOBAL const mt_u32* flags, MT_GLOBAL const mt_u32* unitIndex,
  MT_GLOBAL const mt_u32* parentIndex, mt_i32 unitBase, mt_i32 parentLocalBase, int blockBits,
  int superBits, MT_GLOBAL mt_i32* directory, MT_GLOBAL mt_i32* tables)
{
  if (!flags[j])
  {
    return;
  }
  const mt_u64 key = nodeKeys[j];
  const mt_i32 value = unitBase + (mt_i32)unitIndex[j];
  if (depth == level.DirectoryDepth - 1)
  {
    directory[mtNodeKeyPrefix(key, depth, blockBits, superBits)] = value;
  }
  else
  {
    const mt_i64 table = (mt_i64)parentLocalBase + (mt_i64)parentIndex[j];
    tables[(table << (3 * superBits)) + mtNodeKeyDigit(key, depth + 1, blockBits, superBits)] =
      value;
  }
}

/* Steps 8-9, per node: its entry (a leaf's index, or MT_NODE_INNER for a node being split) and,
 * for a leaf, its items: the primitives of its pairs, in pair order. */
MT_FN void mtPassWriteNodes(mt_i64 j, MT_GLOBAL const mt_u32* split,
  MT_GLOBAL const mt_u32* leafScan, MT_GLOBAL const mt_u32* itemScan, MT_GLOBAL const mt_u32* first,
  MT_GLOBAL const mt_u32* counts, MT_GLOBAL const mt_u32* values, MT_GLOBAL const mt_i32* slots,
  mt_i32 leafBase, mt_i32 itemBase, MT_GLOBAL mt_i32* nodes, MT_GLOBAL mt_i32* leafStart,
  MT_GLOBAL mt_i32* leafItems)
{
  if (split[j])
  {
    nodes[slots[j]] = MT_NODE_INNER;
    return;
  }
  const mt_u32 leaf = leafScan[j];
  nodes[slots[j]] = leafBase + (mt_i32)leaf;
  leafStart[leaf] = itemBase + (mt_i32)itemScan[j];
  for (mt_u32 k = 0; k < counts[j]; ++k)
  {
    leafItems[itemScan[j] + k] = (mt_i32)values[first[j] + k];
  }
}

/* Per node of a level whose nodes are named by sorted keys (the start level and the levels
 * above it): its index, no history, and its box. */
MT_FN void mtPassKeyNodes(mt_i64 j, mtTreeLevel level, MT_GLOBAL const mt_u64* nodeKeys,
  int blockBits, int superBits, MT_GLOBAL mt_i32* index, MT_GLOBAL mt_u32* history,
  MT_GLOBAL mt_real* boxes)
{
  mt_i32 ijk[3];
  mtNodeKeyIndex(&level, nodeKeys[j], blockBits, superBits, ijk);
  mtBounds box;
  mtLevelNodeBounds(&level.Grid, ijk, &box);
  for (int a = 0; a < 3; ++a)
  {
    index[3 * j + a] = ijk[a];
    history[3 * j + a] = MT_NO_HISTORY;
    boxes[6 * j + a] = box.Min[a];
    boxes[6 * j + 3 + a] = box.Max[a];
  }
}

/* Per node of a deeper level (the start level): the key of its ancestor at level `ancestor`. */
MT_FN void mtPassAncestorKeys(mt_i64 j, mtTreeLevel level, mtTreeLevel ancestor,
  MT_GLOBAL const mt_i32* index, int blockBits, int superBits, MT_GLOBAL mt_u64* keys,
  MT_GLOBAL mt_u32* values)
{
  const mt_i32 ijk[3] = { index[3 * j], index[3 * j + 1], index[3 * j + 2] };
  mt_i32 up[3];
  mtLevelAncestorIndex(&level.Grid, &ancestor.Grid, ijk, up);
  keys[j] = mtNodeKey(&ancestor, up, blockBits, superBits);
  values[j] = (mt_u32)j;
}

/* Per sorted key: the key itself where a run of equal keys starts (the unique keys, compacted
 * by the flags' scan). */
MT_FN void mtPassUniqueKeys(mt_i64 i, MT_GLOBAL const mt_u64* keys, MT_GLOBAL const mt_u32* flags,
  MT_GLOBAL const mt_u32* scan, MT_GLOBAL mt_u64* unique)
{
  if (flags[i])
  {
    unique[scan[i]] = keys[i];
  }
}

/* Per node (the encoder): its key, and its own index to follow it through the sort. */
MT_FN void mtPassNodeKeys(mt_i64 j, mtTreeLevel level, MT_GLOBAL const mt_i32* index, int blockBits,
  int superBits, MT_GLOBAL mt_u64* keys, MT_GLOBAL mt_u32* order)
{
  const mt_i32 ijk[3] = { index[3 * j], index[3 * j + 1], index[3 * j + 2] };
  keys[j] = mtNodeKey(&level, ijk, blockBits, superBits);
  order[j] = (mt_u32)j;
}

/* Per sorted node (the encoder): its slot, back to the node's own place. */
MT_FN void mtPassScatterSlots(mt_i64 k, MT_GLOBAL const mt_u32* order,
  MT_GLOBAL const mt_i32* sortedSlots, MT_GLOBAL mt_i32* slots)
{
  slots[order[k]] = sortedSlots[k];
}

/* Per node of a level above the start level: an inner node. */
MT_FN void mtPassWriteInner(mt_i64 j, MT_GLOBAL const mt_i32* slots, MT_GLOBAL mt_i32* nodes)
{
  nodes[slots[j]] = MT_NODE_INNER;
}

/* General kd-trees, per node being split: its split position, kept for the children's boxes and
 * stored in the level's split matrix beside its entry. */
MT_FN void mtPassChooseSplit(mt_i64 j, mtTreeLevel level, MT_GLOBAL const mt_real* geometry, int n,
  MT_GLOBAL const mt_u32* split, MT_GLOBAL const mt_u32* first, MT_GLOBAL const mt_u32* counts,
  MT_GLOBAL const mt_u32* values, MT_GLOBAL const mt_real* boxes, MT_GLOBAL const mt_i32* slots,
  MT_GLOBAL mt_real* nodeSplits, MT_GLOBAL float* splits)
{
  if (!split[j])
  {
    nodeSplits[j] = (mt_real)0;
    return;
  }
  mtBounds box;
  for (int a = 0; a < 3; ++a)
  {
    box.Min[a] = boxes[6 * j + a];
    box.Max[a] = boxes[6 * j + 3 + a];
  }
  const mt_real s = mtChooseSplit(geometry, n, values + first[j], counts[j], &box, level.SplitAxis);
  nodeSplits[j] = s;
  splits[slots[j]] = (float)s; /* exact: mtChooseSplit returns floats */
}

/* Node j of a level's node arrays: its index (3 ints per node) and box (6 reals per node). */
MT_FN void mtLoadNode(mt_i64 j, MT_GLOBAL const mt_i32* index, MT_GLOBAL const mt_real* boxes,
  mt_i32 ijk[3], mtBounds* box)
{
  for (int a = 0; a < 3; ++a)
  {
    ijk[a] = index[3 * j + a];
    box->Min[a] = boxes[6 * j + a];
    box->Max[a] = boxes[6 * j + 3 + a];
  }
}

/* Per node being split: the children that list each of its pairs' primitive (masks, per pair),
 * and how many child pairs and child nodes that makes. Other nodes: none. */
MT_FN void mtPassChildMasks(mt_i64 j, mtTreeLevel level, mtTreeLevel child, int kind,
  MT_GLOBAL const mt_real* geometry, int n, mtMembership m, MT_GLOBAL const mt_u32* split,
  MT_GLOBAL const mt_i32* index, MT_GLOBAL const mt_real* boxes,
  MT_GLOBAL const mt_real* nodeSplits, MT_GLOBAL const mt_u32* first,
  MT_GLOBAL const mt_u32* counts, MT_GLOBAL const mt_u32* pairs, MT_GLOBAL mt_u8* masks,
  MT_GLOBAL mt_u32* childPairs, MT_GLOBAL mt_u32* childNodes)
{
  if (!split[j])
  {
    childPairs[j] = 0;
    childNodes[j] = 0;
    return;
  }
  mt_i32 ijk[3];
  mtBounds box;
  mtLoadNode(j, index, boxes, ijk, &box);
  const mt_real s = kind == MT_GENERAL_KD_TREE ? nodeSplits[j] : (mt_real)0;
  mtChildBoxes childBoxes;
  mtChildBoxesInit(&level, &child, kind, ijk, &box, s, &m, &childBoxes);
  mt_u32 any = 0, total = 0;
  const mt_u32 begin = first[j], end = first[j] + counts[j];
  for (mt_u32 k = begin; k < end; ++k)
  {
    if (k + 8 < end)
    {
      MT_PREFETCH(geometry + (mt_i64)(3 * n) * pairs[k + 8]);
    }
    const mt_u32 mask = mtChildOverlapMask(&childBoxes, geometry, n, pairs[k], &m);
    masks[k] = (mt_u8)mask;
    any |= mask;
    total += mtPopCount8(mask);
  }
  childPairs[j] = total;
  childNodes[j] = mtPopCount8(any);
}

/* Per node being split: its children, as the nodes of the next level from childNodeOffsets[j]
 * on (index, first pair, count, history, box), and their pairs from childPairOffsets[j] on,
 * child after child, each child's primitives in the parent's (increasing) order. */
MT_FN void mtPassEmitChildren(mt_i64 j, mtTreeLevel level, mtTreeLevel child, int kind,
  MT_GLOBAL const mt_u32* split, MT_GLOBAL const mt_i32* index, MT_GLOBAL const mt_real* boxes,
  MT_GLOBAL const mt_real* nodeSplits, MT_GLOBAL const mt_u32* first,
  MT_GLOBAL const mt_u32* counts, MT_GLOBAL const mt_u32* history, MT_GLOBAL const mt_u32* pairs,
  MT_GLOBAL const mt_u8* masks, MT_GLOBAL const mt_u32* childPairOffsets,
  MT_GLOBAL const mt_u32* childNodeOffsets, MT_GLOBAL mt_i32* outIndex, MT_GLOBAL mt_u32* outFirst,
  MT_GLOBAL mt_u32* outCounts, MT_GLOBAL mt_u32* outHistory, MT_GLOBAL mt_real* outBoxes,
  MT_GLOBAL mt_u32* outPairs)
{
  if (!split[j])
  {
    return;
  }
  const mt_u32 begin = first[j], end = first[j] + counts[j];
  mt_u32 perChild[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
  for (mt_u32 k = begin; k < end; ++k)
  {
    for (int c = 0; c < 8; ++c)
    {
      perChild[c] += ((mt_u32)masks[k] >> c) & 1u;
    }
  }
  mt_i32 ijk[3];
  mtBounds box;
  mtLoadNode(j, index, boxes, ijk, &box);
  const mt_real s = kind == MT_GENERAL_KD_TREE ? nodeSplits[j] : (mt_real)0;
  mt_u32 at = childPairOffsets[j];
  mt_u32 node = childNodeOffsets[j];
  for (int c = 0; c < 8; ++c)
  {
    if (perChild[c] == 0)
    {
      continue;
    }
    mt_i32 childIndex[3];
    mtBounds childBox;
    mtChildBounds(&level, &child, kind, ijk, &box, s, c, childIndex, &childBox);
    for (int a = 0; a < 3; ++a)
    {
      outIndex[3 * node + a] = childIndex[a];
      outBoxes[6 * node + a] = childBox.Min[a];
      outBoxes[6 * node + 3 + a] = childBox.Max[a];
    }
    outFirst[node] = at;
    outCounts[node] = perChild[c];
    outHistory[3 * node] = counts[j];
    outHistory[3 * node + 1] = history[3 * j];
    outHistory[3 * node + 2] = history[3 * j + 1];
    for (mt_u32 k = begin; k < end; ++k)
    {
      if (((mt_u32)masks[k] >> c) & 1u)
      {
        outPairs[at++] = pairs[k];
      }
    }
    ++node;
  }
}
