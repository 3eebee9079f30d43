/*
 * mtSharedTree.h — the matrix tree as host code and kernels read it (docs/design.md section 3).
 *
 * Precision-dependent shared code (see mtSharedLevel.h for how it is included).
 *
 * Storage. Level l is a regular grid of cells (mtLevel), tiled into blocks of B^3 entries
 * (B = 1 << BlockBits, 8 by default). An entry is MT_NODE_ABSENT, MT_NODE_INNER, or the index of
 * a leaf, whose primitives are LeafItems[LeafStart[leaf] .. LeafStart[leaf + 1]). Only blocks
 * that hold an existing node are allocated (Nodes holds them one after the other, all levels
 * together). A dense directory over the level's blocks gives each block's index, or -1: two
 * reads find any entry. Where that directory would be large and mostly empty (deep levels of a
 * thin shell) it becomes block-sparse in turn: the top directory covers groups of S^3 blocks
 * (S = 1 << SuperBits) and points to a table of S^3 slots, which point to blocks (or, for very
 * deep levels, to further tables): DirectoryDepth + 1 reads, each table allocated only where a
 * node exists below it, so memory grows with the occupied nodes, not with the grid.
 *
 * Invariant: a node exists iff it overlaps a primitive (conservatively), and then all its
 * ancestors exist; a leaf is an existing node without existing children. So along the chain of
 * ancestors of any cell, existence is monotone, and the deepest existing node is found by a
 * binary search over the levels: O(log h) lookups (mtTreeLocateCell).
 *
 * General kd-trees keep the index structure of the regular kd-tree (one axis split per level)
 * but each inner node stores its split position (Splits, parallel to Nodes); node bounds then
 * come from descending the splits, and leaf finding is a descent, O(h).
 */

#define MT_NODE_ABSENT (-1)
#define MT_NODE_INNER (-2)

#define MT_OCTREE 0
#define MT_KD_TREE 1
#define MT_GENERAL_KD_TREE 2

/* What a search found. */
#define MT_FOUND_LEAF 0
#define MT_FOUND_EMPTY 1   /* the largest empty node containing the cell or point */
#define MT_FOUND_INNER 2   /* an existing inner node (neighbor queries at a coarse level) */
#define MT_FOUND_OUTSIDE 3 /* outside the domain */
#define MT_FOUND_NONE 4    /* a ray's traversal has ended */

/* mtTreeLevel Definition: one level as stored in the Levels buffer. */
typedef struct mtTreeLevel
{
  mtLevel Grid;
  mt_i32 BlockDims[3];   /* blocks per axis: ceil(Dims / B) */
  mt_i32 TopDims[3];     /* top directory entries per axis: ceil(BlockDims / S^(Depth - 1)) */
  mt_i32 TopOffset;      /* first entry of this level's top directory in Directory */
  mt_i32 DirectoryDepth; /* 1: top entries are blocks; d: d - 1 tables between top and block */
  mt_i32 SplitAxis;      /* kd trees: the axis split between this level and the next; else -1 */
  mt_i32 Pad0;
} mtTreeLevel;

/*
 * The tree's buffers, declared once: everything that lists them (mtTreeView, the kernel
 * arguments, the host arrays of mtMatrixTree and its views, the device copies of
 * mtMatrixTreeDevice, memory sizes) expands this list. LEVEL(Name, Type, argument) is the level
 * table, whose type depends on the precision (mt_real cell sizes); BUFFER(...) the others, which
 * are the same bytes in every precision. Order matters: it is the kernels' argument order.
 */
#define MT_TREE_BUFFERS(LEVEL, BUFFER)                                                             \
  LEVEL(Levels, mtTreeLevel, levels)                                                               \
  BUFFER(Directory, mt_i32, directory)                                                             \
  BUFFER(Tables, mt_i32, tables) /* directory tables of S^3 slots each */                          \
  BUFFER(Nodes, mt_i32, nodes)                                                                     \
  BUFFER(Splits, float, splits) /* general kd-trees only (float in every precision) */             \
  BUFFER(LeafStart, mt_i32, leafStart)                                                             \
  BUFFER(LeafItems, mt_i32, leafItems)

/* A hook that expands to nothing, for lists that skip the level table or the other buffers. */
#define MT_TREE_SKIP(Name, Type, argument)

/* The tree's scalars, declared once as well: SCALAR(Name). */
#define MT_TREE_SCALARS(SCALAR)                                                                    \
  SCALAR(NumberOfLevels) SCALAR(Kind) SCALAR(BlockBits) SCALAR(SuperBits)

#define MT_TREE_VIEW_POINTER(Name, Type, argument) MT_GLOBAL const Type* Name;
#define MT_TREE_INT_FIELD(Name) mt_i32 Name;

/* mtTreeView Definition: the flat buffers of a tree (host arrays or kernel arguments). */
typedef struct mtTreeView
{
  MT_TREE_BUFFERS(MT_TREE_VIEW_POINTER, MT_TREE_VIEW_POINTER)
  MT_TREE_SCALARS(MT_TREE_INT_FIELD)
} mtTreeView;

/* mtTreeShape Definition: the scalars, as one kernel argument (the same layout on host and
 * device: four 32-bit integers). */
typedef struct mtTreeShape
{
  MT_TREE_SCALARS(MT_TREE_INT_FIELD)
} mtTreeShape;

#if defined(__OPENCL_C_VERSION__)
/* A tree as kernel arguments, and the mtTreeView over them (every kernel that walks a tree):
 * the buffers in MT_TREE_BUFFERS order, then the shape. */
#define MT_TREE_KERNEL_ARGUMENT(Name, Type, argument) __global const Type *argument,
#define MT_TREE_ARGUMENTS                                                                          \
  MT_TREE_BUFFERS(MT_TREE_KERNEL_ARGUMENT, MT_TREE_KERNEL_ARGUMENT) mtTreeShape treeShape

#define MT_TREE_VIEW_FROM_ARGUMENT(Name, Type, argument) tree.Name = argument;
#define MT_TREE_VIEW_FROM_SHAPE(Name) tree.Name = treeShape.Name;
#define MT_TREE_VIEW                                                                               \
  mtTreeView tree;                                                                                 \
  MT_TREE_BUFFERS(MT_TREE_VIEW_FROM_ARGUMENT, MT_TREE_VIEW_FROM_ARGUMENT)                          \
  MT_TREE_SCALARS(MT_TREE_VIEW_FROM_SHAPE)
#endif

/* mtNodeRef Definition: a node found by a search. */
typedef struct mtNodeRef
{
  mt_i32 Level;
  mt_i32 Index[3];
  mt_i32 Entry; /* MT_NODE_ABSENT, MT_NODE_INNER or the leaf index */
  mt_i32 Slot;  /* position in Nodes (and Splits), -1 when its block is not allocated */
} mtNodeRef;

/* mtTraversalCounters Definition: reported figures, not only times. */
typedef struct mtTraversalCounters
{
  mt_i32 Lookups;        /* entries read from the matrices */
  mt_i32 Steps;          /* nodes (leaves and empty nodes) a ray stepped through */
  mt_i32 Leaves;         /* leaves a ray stepped through */
  mt_i32 PrimitiveTests; /* primitives tested against a point or a ray */
} mtTraversalCounters;

/* mtTreeView Inline Functions */

/* The slot of node ijk of a level in Nodes, or -1 when its block is not allocated. */
MT_FN mt_i32 mtTreeSlot(const mtTreeView* tree, int level, const mt_i32 ijk[3])
{
  MT_GLOBAL const mtTreeLevel* L = tree->Levels + level;
  const int b = tree->BlockBits;
  const int s = tree->SuperBits;
  const mt_i32 mask = (1 << b) - 1;
  const mt_i32 smask = (1 << s) - 1;
  const mt_i32 bx = ijk[0] >> b, by = ijk[1] >> b, bz = ijk[2] >> b;
  int shift = s * (L->DirectoryDepth - 1);
  mt_i32 unit = tree->Directory[L->TopOffset +
    ((bz >> shift) * L->TopDims[1] + (by >> shift)) * L->TopDims[0] + (bx >> shift)];
  for (int depth = L->DirectoryDepth - 1; depth >= 1 && unit >= 0; --depth)
  {
    shift -= s;
    unit = tree->Tables[((mt_i64)unit << (3 * s)) +
      ((((((bz >> shift) & smask) << s) | ((by >> shift) & smask)) << s) |
        ((bx >> shift) & smask))];
  }
  if (unit < 0)
  {
    return -1;
  }
  return (unit << (3 * b)) | (((((ijk[2] & mask) << b) | (ijk[1] & mask)) << b) | (ijk[0] & mask));
}

/* The entry of node ijk of a level: MT_NODE_ABSENT, MT_NODE_INNER or its leaf index. */
MT_FN mt_i32 mtTreeEntry(
  const mtTreeView* tree, int level, const mt_i32 ijk[3], mt_i32* slot, mtTraversalCounters* c)
{
  c->Lookups += 1;
  *slot = mtTreeSlot(tree, level, ijk);
  return *slot < 0 ? MT_NODE_ABSENT : tree->Nodes[*slot];
}

/* The ancestor at level `to` of node ijk at level `from` (to <= from). */
MT_FN void mtTreeAncestor(
  const mtTreeView* tree, int from, int to, const mt_i32 ijk[3], mt_i32 out[3])
{
  mtLevel a = tree->Levels[from].Grid;
  mtLevel b = tree->Levels[to].Grid;
  mtLevelAncestorIndex(&a, &b, ijk, out);
}

MT_FN void mtSetNodeRef(
  mtNodeRef* node, int level, const mt_i32 index[3], mt_i32 entry, mt_i32 slot)
{
  node->Level = level;
  node->Index[0] = index[0];
  node->Index[1] = index[1];
  node->Index[2] = index[2];
  node->Entry = entry;
  node->Slot = slot;
}

/* Regular trees: the deepest existing node on the chain of ancestors of cell ijk of `level`
 * (the cell itself included), by binary search over the levels. Returns MT_FOUND_LEAF (node is
 * that leaf), MT_FOUND_INNER (the cell itself is an inner node) or MT_FOUND_EMPTY (node is the
 * largest empty node containing the cell: the child, on the chain, of the deepest existing
 * node, or a root cell).
 *
 * The search looks at level `hint` first (-1: none), where a walk from node to node (a ray)
 * usually finds its next leaf: the previous node's level. A leaf ends the search at once (no
 * node lies below a leaf), so such a step costs one lookup instead of about log2 of the height. */
MT_FN int mtTreeLocateCellNear(const mtTreeView* tree, int level, const mt_i32 ijk[3], int hint,
  mtNodeRef* node, mtTraversalCounters* c)
{
  /* Invariant: levels <= lo exist on the chain (lo = -1: none known), levels >= hi do not. */
  int lo = -1;
  int hi = level + 1;
  mt_i32 loIndex[3] = { 0, 0, 0 };
  mt_i32 loEntry = MT_NODE_ABSENT;
  mt_i32 loSlot = -1;
  /* Without a hint, the cell itself first (a point query's finest cell often is a leaf). */
  int probe = hint >= 0 && hint <= level ? hint : level;
  while (hi - lo > 1)
  {
    const int mid = probe >= 0 ? probe : (lo + hi) >> 1;
    probe = -1;
    mt_i32 up[3];
    mt_i32 slot;
    mtTreeAncestor(tree, level, mid, ijk, up);
    const mt_i32 e = mtTreeEntry(tree, mid, up, &slot, c);
    if (e >= 0)
    {
      mtSetNodeRef(node, mid, up, e, slot);
      return MT_FOUND_LEAF;
    }
    if (e != MT_NODE_ABSENT)
    {
      lo = mid;
      loIndex[0] = up[0];
      loIndex[1] = up[1];
      loIndex[2] = up[2];
      loEntry = e;
      loSlot = slot;
    }
    else
    {
      hi = mid;
    }
  }
  if (lo == level)
  {
    mtSetNodeRef(node, level, loIndex, loEntry, loSlot); /* the cell itself is an inner node */
    return MT_FOUND_INNER;
  }
  /* The deepest existing node is inner (or there is none): the empty node is one level below. */
  node->Level = lo + 1;
  mtTreeAncestor(tree, level, lo + 1, ijk, node->Index);
  node->Entry = MT_NODE_ABSENT;
  node->Slot = -1;
  return MT_FOUND_EMPTY;
}

/* mtTreeLocateCellNear without a hint. */
MT_FN int mtTreeLocateCell(
  const mtTreeView* tree, int level, const mt_i32 ijk[3], mtNodeRef* node, mtTraversalCounters* c)
{
  return mtTreeLocateCellNear(tree, level, ijk, -1, node, c);
}

/* The closed box of a node of a regular tree (local coordinates). */
MT_FN void mtTreeNodeBounds(const mtTreeView* tree, const mtNodeRef* node, mtBounds* box)
{
  mtLevel grid = tree->Levels[node->Level].Grid;
  mtLevelNodeBounds(&grid, node->Index, box);
}

/* General kd-trees: descends from the root cell containing p to the leaf or largest empty node
 * containing it, with its box. A point on a split plane goes to the side `dir` points to (the
 * upper side when dir is 0 on that axis). */
MT_FN int mtTreeDescend(const mtTreeView* tree, const mt_real p[3], const mt_real dir[3],
  mtNodeRef* node, mtBounds* box, mtTraversalCounters* c)
{
  mtLevel root = tree->Levels[0].Grid;
  if (mtLevelCellIndexToward(&root, p, dir, node->Index) != MT_OK)
  {
    return MT_FOUND_OUTSIDE;
  }
  mtLevelNodeBounds(&root, node->Index, box);
  for (int level = 0;; ++level)
  {
    mt_i32 slot;
    const mt_i32 entry = mtTreeEntry(tree, level, node->Index, &slot, c);
    node->Level = level;
    node->Entry = entry;
    node->Slot = slot;
    if (entry == MT_NODE_ABSENT)
    {
      return MT_FOUND_EMPTY;
    }
    if (entry >= 0)
    {
      return MT_FOUND_LEAF;
    }
    const int a = tree->Levels[level].SplitAxis;
    const mt_real split = (mt_real)tree->Splits[slot];
    const int upper = p[a] > split || (p[a] == split && !(dir[a] < (mt_real)0));
    node->Index[a] = 2 * node->Index[a] + upper;
    if (upper)
    {
      box->Min[a] = split;
    }
    else
    {
      box->Max[a] = split;
    }
  }
}

/* The leaf (or largest empty node) containing local point p, and its box. On a face between
 * nodes, p goes to the node `dir` points to (pass zeros for "the upper one"). `hint`: the level
 * to look at first (-1: none; see mtTreeLocateCellNear). Returns MT_FOUND_LEAF, MT_FOUND_EMPTY
 * or MT_FOUND_OUTSIDE. */
MT_FN int mtTreeFindLeafNear(const mtTreeView* tree, const mt_real p[3], const mt_real dir[3],
  int hint, mtNodeRef* node, mtBounds* box, mtTraversalCounters* c)
{
  if (tree->Kind == MT_GENERAL_KD_TREE)
  {
    return mtTreeDescend(tree, p, dir, node, box, c);
  }
  const int deepest = tree->NumberOfLevels - 1;
  mtLevel grid = tree->Levels[deepest].Grid;
  mt_i32 ijk[3];
  if (mtLevelCellIndexToward(&grid, p, dir, ijk) != MT_OK)
  {
    return MT_FOUND_OUTSIDE;
  }
  const int found = mtTreeLocateCellNear(tree, deepest, ijk, hint, node, c);
  mtTreeNodeBounds(tree, node, box);
  return found;
}

/* mtRayPath Definition: the nodes the previous ray of a coherent sequence (a camera's rays in
 * order) stepped through, and those of the current ray so far. A step of the next ray looks
 * there first: in a regular tree a node holds a point exactly when the point's cell index at the
 * node's level (mtLevelCellIndexToward, the arithmetic the lookup starts from) is the node's
 * index, and the lookup's answer depends only on that chain of ancestors, so a node found on the
 * path is the one the lookup would find, without its lookups. The host's batches keep one per
 * thread; the kernels pass none. */
#define MT_RAY_PATH 32
typedef struct mtRayPathNode
{
  mtNodeRef Node;
  mt_i32 Found; /* MT_FOUND_LEAF or MT_FOUND_EMPTY */
  mtBounds Box; /* the node's closed box */
  /* Box with its faces on the domain's boundary moved to infinity: a point of the closed domain
   * lies in the node exactly when it lies in this box, the face the ray goes away from
   * included and the one it goes to excluded (see mtRayPathNodeHolds). */
  mtBounds Holds;
} mtRayPathNode;

typedef struct mtRayPath
{
  mtRayPathNode Nodes[2][MT_RAY_PATH];
  mt_i32 Count[2];
  mt_i32 Previous;   /* which Nodes row holds the previous ray's path; the other is the current */
  mt_i32 Cursor;     /* where in the previous path the next step looks first */
  mt_real Extent[3]; /* the domain's far corner (local coordinates) */
} mtRayPath;

MT_FN void mtRayPathReset(mtRayPath* path)
{
  path->Count[0] = 0;
  path->Count[1] = 0;
  path->Previous = 0;
  path->Cursor = 0;
}

/* A new ray: the path recorded so far becomes the previous one. */
MT_FN void mtRayPathBeginRay(const mtTreeView* tree, mtRayPath* path)
{
  path->Previous = 1 - path->Previous;
  path->Count[1 - path->Previous] = 0;
  path->Cursor = 0;
  MT_GLOBAL const mtTreeLevel* root = tree->Levels;
  for (int a = 0; a < 3; ++a)
  {
    path->Extent[a] = (mt_real)root->Grid.Dims[a] * root->Grid.CellSize[a];
  }
}

/* Whether node `record` holds local point p (in the closed domain) for a ray with direction
 * dir: what mtLevelCellIndexToward at the node's level would say, without its arithmetic. The
 * cell index of p is floor(p / CellSize) exactly, so p lies in cell i when i CellSize <= p <
 * (i + 1) CellSize; on a face, the cell the ray goes to (below it when dir < 0); on the domain's
 * boundary, the cell inside (there Holds is unbounded). */
MT_FN int mtRayPathNodeHolds(const mtRayPathNode* record, const mt_real p[3], const mt_real dir[3])
{
  int holds = 1;
  for (int a = 0; a < 3; ++a)
  {
    const mt_real lo = record->Holds.Min[a], hi = record->Holds.Max[a];
    holds &= dir[a] < (mt_real)0 ? (lo < p[a]) & (p[a] <= hi) : (lo <= p[a]) & (p[a] < hi);
  }
  return holds;
}

/* mtTreeFindLeafNear, looking first at the next two nodes of the previous ray's path (path may
 * be null: no path), and recording the node found on the current ray's. */
MT_FN int mtTreeFindLeafOnPath(const mtTreeView* tree, mtRayPath* path, const mt_real p[3],
  const mt_real dir[3], int hint, mtNodeRef* node, mtBounds* box, mtTraversalCounters* c)
{
  if (!path)
  {
    return mtTreeFindLeafNear(tree, p, dir, hint, node, box, c);
  }
  const int previous = path->Previous;
  int found = MT_FOUND_NONE;
  if (tree->Kind != MT_GENERAL_KD_TREE)
  {
    const int last = MT_MIN(path->Cursor + 2, path->Count[previous]);
    for (int k = path->Cursor; k < last && found == MT_FOUND_NONE; ++k)
    {
      const mtRayPathNode* candidate = &path->Nodes[previous][k];
      if (mtRayPathNodeHolds(candidate, p, dir))
      {
        *node = candidate->Node;
        *box = candidate->Box;
        found = candidate->Found;
        path->Cursor = k + 1;
      }
    }
  }
  if (found == MT_FOUND_NONE)
  {
    found = mtTreeFindLeafNear(tree, p, dir, hint, node, box, c);
  }
  const int current = 1 - previous;
  if (found != MT_FOUND_OUTSIDE && path->Count[current] < MT_RAY_PATH)
  {
    mtRayPathNode* record = &path->Nodes[current][path->Count[current]++];
    record->Node = *node;
    record->Found = found;
    record->Box = *box;
    for (int a = 0; a < 3; ++a)
    {
      record->Holds.Min[a] = box->Min[a] > (mt_real)0 ? box->Min[a] : -MT_INFINITY;
      record->Holds.Max[a] = box->Max[a] < path->Extent[a] ? box->Max[a] : MT_INFINITY;
    }
  }
  return found;
}

/* mtTreeFindLeafNear without a hint. */
MT_FN int mtTreeFindLeaf(const mtTreeView* tree, const mt_real p[3], const mt_real dir[3],
  mtNodeRef* node, mtBounds* box, mtTraversalCounters* c)
{
  return mtTreeFindLeafNear(tree, p, dir, -1, node, box, c);
}

/* Whether a node face at coordinate `face` of axis a lies inside the domain (not on its
 * boundary): there is a node beyond it. */
MT_FN int mtTreeInteriorFace(const mtTreeView* tree, int a, mt_real face)
{
  MT_GLOBAL const mtTreeLevel* root = tree->Levels;
  return face > (mt_real)0 && face < (mt_real)root->Grid.Dims[a] * root->Grid.CellSize[a];
}

/* The leaves whose closed boxes hold local point p: the leaf of p (node boxes are half-open),
 * and where p lies on faces of it, the leaves beyond them, one per orthant around p (at most 8).
 * Their entries go to leaves[0 .. count); empty nodes count for nothing. A tetrahedron that holds
 * p reaches into the open box of one of them (it is the closure of its interior), so it is listed
 * there (see mtMembership). Returns the count, or -1 when p is outside the domain. */
MT_FN int mtTreeLeavesAround(
  const mtTreeView* tree, const mt_real p[3], mt_i32 leaves[8], mtTraversalCounters* c)
{
  int count = 0;
  int axes = 0;    /* axes on which p lies on a face of a node found so far */
  int visited = 0; /* orthants looked at: bit s for the directions -(s & 1), -(s & 2), ... */
  int grown = 1;
  while (grown)
  {
    grown = 0;
    for (int s = 0; s < 8; ++s)
    {
      if ((s & ~axes) != 0 || ((visited >> s) & 1))
      {
        continue;
      }
      visited |= 1 << s;
      const mt_real dir[3] = { (s & 1) ? (mt_real)-1 : (mt_real)0,
        (s & 2) ? (mt_real)-1 : (mt_real)0, (s & 4) ? (mt_real)-1 : (mt_real)0 };
      mtNodeRef node;
      mtBounds box;
      const int found = mtTreeFindLeaf(tree, p, dir, &node, &box, c);
      if (found == MT_FOUND_OUTSIDE)
      {
        return -1;
      }
      for (int a = 0; a < 3; ++a)
      {
        const int onFace = (p[a] == box.Min[a] && mtTreeInteriorFace(tree, a, box.Min[a])) ||
          (p[a] == box.Max[a] && mtTreeInteriorFace(tree, a, box.Max[a]));
        if (onFace && !((axes >> a) & 1))
        {
          axes |= 1 << a;
          grown = 1;
        }
      }
      if (found == MT_FOUND_LEAF)
      {
        int seen = 0;
        for (int k = 0; k < count; ++k)
        {
          seen |= leaves[k] == node.Entry;
        }
        if (!seen)
        {
          leaves[count++] = node.Entry;
        }
      }
    }
  }
  return count;
}

/* Whether local point p lies within `error` of a face of `box` that is not on the domain's
 * boundary: a point moved by up to `error` (the rounding of a float query) may then belong to
 * another node. */
MT_FN int mtTreeNearNodeFace(
  const mtTreeView* tree, const mtBounds* box, const mt_real p[3], mt_real error)
{
  int near = 0;
  for (int a = 0; a < 3; ++a)
  {
    near |= (mtTreeInteriorFace(tree, a, box->Min[a]) && p[a] - box->Min[a] <= error) ||
      (mtTreeInteriorFace(tree, a, box->Max[a]) && box->Max[a] - p[a] <= error);
  }
  return near;
}

/* Regular trees: the node covering neighbor `offset` (each component -1, 0 or 1) of node ijk of
 * `level`: that node itself when it exists at the same level, else the coarser leaf or the
 * largest empty node that covers it (MT_FOUND_OUTSIDE past the domain). */
MT_FN int mtTreeNeighbor(const mtTreeView* tree, int level, const mt_i32 ijk[3],
  const mt_i32 offset[3], mtNodeRef* node, mtTraversalCounters* c)
{
  mtLevel grid = tree->Levels[level].Grid;
  mt_i32 n[3];
  n[0] = ijk[0] + offset[0];
  n[1] = ijk[1] + offset[1];
  n[2] = ijk[2] + offset[2];
  if (!mtLevelContainsIndex(&grid, n))
  {
    return MT_FOUND_OUTSIDE;
  }
  return mtTreeLocateCell(tree, level, n, node, c);
}

/* mtRayTraversal Definition: a ray stepping through the tree's nodes in order of t. */
typedef struct mtRayTraversal
{
  mt_real Org[3]; /* local coordinates */
  mt_real Dir[3];
  mt_real InvDir[3];
  mt_real T;         /* where the next node begins */
  mt_real TEnd;      /* where the ray leaves the domain (or its tMax) */
  mt_real Next[3];   /* the point where the next node begins */
  mt_real Extent[3]; /* the domain: [0, Extent] */
  mt_i32 Done;
  mt_i32 StepsLeft; /* a safety net: no ray takes more steps than this */
  mt_i32 Hint;      /* the level of the last node found: the next one is often at it */
} mtRayTraversal;

/* More steps than any ray needs (each step crosses at least one face of the finest grid); a ray
 * that exhausts it stops, so a traversal always ends. */
#define MT_RAY_MAX_STEPS (1 << 20)

/* Clips the ray [tMin, tMax] to the domain box and prepares the traversal. invDir is 1/dir per
 * axis (any value where dir is 0). Returns 0 when the ray misses the domain. */
MT_FN int mtRayTraversalBegin(const mtTreeView* tree, const mt_real org[3], const mt_real dir[3],
  const mt_real invDir[3], mt_real tMin, mt_real tMax, mtRayTraversal* ray)
{
  mtLevel root = tree->Levels[0].Grid;
  mt_real t0 = tMin;
  mt_real t1 = tMax;
  ray->Hint = -1;
  for (int a = 0; a < 3; ++a)
  {
    ray->Org[a] = org[a];
    ray->Dir[a] = dir[a];
    ray->InvDir[a] = invDir[a];
    ray->Extent[a] = (mt_real)root.Dims[a] * root.CellSize[a];
    if (dir[a] == (mt_real)0)
    {
      if (org[a] < (mt_real)0 || org[a] > ray->Extent[a])
      {
        ray->Done = 1;
        return 0;
      }
      continue;
    }
    mt_real tNear = ((dir[a] > (mt_real)0 ? (mt_real)0 : ray->Extent[a]) - org[a]) * invDir[a];
    mt_real tFar = ((dir[a] > (mt_real)0 ? ray->Extent[a] : (mt_real)0) - org[a]) * invDir[a];
    t0 = MT_MAX(t0, tNear);
    t1 = MT_MIN(t1, tFar);
  }
  ray->T = t0;
  ray->TEnd = t1;
  ray->Done = !(t0 <= t1);
  for (int a = 0; a < 3; ++a)
  {
    /* Start inside the domain box even when rounding puts the entry point a hair outside. */
    const mt_real x = org[a] + t0 * dir[a];
    ray->Next[a] = MT_MIN(MT_MAX(x, (mt_real)0), ray->Extent[a]);
  }
  ray->StepsLeft = MT_RAY_MAX_STEPS;
  return !ray->Done;
}

/* The next node along the ray, with the ray's parameter range [t0, t1] inside it. Returns
 * MT_FOUND_LEAF or MT_FOUND_EMPTY, or MT_FOUND_NONE when the ray has left the domain.
 *
 * Progress is exact: the next node begins where this one ends, and on the axes through whose
 * faces the ray leaves, the next point is put exactly on the face and the node beyond it is
 * taken (mtLevelCellIndexToward), so every step moves at least one cell forward along one axis.
 */
MT_FN int mtRayTraversalNextOnPath(const mtTreeView* tree, mtRayTraversal* ray, mtRayPath* path,
  mtNodeRef* node, mtBounds* box, mt_real* t0, mt_real* t1, mtTraversalCounters* c)
{
  if (ray->Done || ray->T > ray->TEnd || --ray->StepsLeft < 0)
  {
    ray->Done = 1;
    return MT_FOUND_NONE;
  }
  const int found = mtTreeFindLeafOnPath(tree, path, ray->Next, ray->Dir, ray->Hint, node, box, c);
  if (found == MT_FOUND_OUTSIDE)
  {
    ray->Done = 1;
    return MT_FOUND_NONE;
  }
  ray->Hint = node->Level;
  c->Steps += 1;
  c->Leaves += found == MT_FOUND_LEAF;

  /* Where the ray leaves the node's box, and through which faces (each face's t once). */
  mt_real exit = ray->TEnd;
  mt_real face[3], tFace[3];
  for (int a = 0; a < 3; ++a)
  {
    face[a] = ray->Dir[a] > (mt_real)0 ? box->Max[a] : box->Min[a];
    tFace[a] = (face[a] - ray->Org[a]) * ray->InvDir[a];
    if (ray->Dir[a] != (mt_real)0)
    {
      exit = MT_MIN(exit, tFace[a]);
    }
  }
  exit = MT_MAX(exit, ray->T);
  *t0 = ray->T;
  *t1 = exit;

  int leaves = 0;
  for (int a = 0; a < 3; ++a)
  {
    /* The exit point lies on the box: on the other axes the rounded ray may stray a hair
     * outside it near an edge or corner, and a point outside would find a node behind this
     * one (the ray would step back and forth forever). */
    mt_real x = MT_MIN(MT_MAX(ray->Org[a] + exit * ray->Dir[a], box->Min[a]), box->Max[a]);
    if (ray->Dir[a] != (mt_real)0)
    {
      if (tFace[a] <= exit)
      {
        x = face[a]; /* leaves through this face: exactly on it */
        leaves |= ray->Dir[a] > (mt_real)0 ? face[a] >= ray->Extent[a] : face[a] <= (mt_real)0;
      }
    }
    ray->Next[a] = x; /* in the domain: node boxes lie in it */
  }
  ray->T = exit;
  if (leaves || exit >= ray->TEnd)
  {
    ray->Done = 1; /* the next node would be outside the domain or past tMax */
  }
  return found;
}

/* mtRayTraversalNextOnPath without a path. */
MT_FN int mtRayTraversalNext(const mtTreeView* tree, mtRayTraversal* ray, mtNodeRef* node,
  mtBounds* box, mt_real* t0, mt_real* t1, mtTraversalCounters* c)
{
  return mtRayTraversalNextOnPath(tree, ray, 0, node, box, t0, t1, c);
}
