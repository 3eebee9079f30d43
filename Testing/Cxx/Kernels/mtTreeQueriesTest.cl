/*
 * Runs the tree queries of mtSharedTree.h in OpenCL so TestMatrixTree can compare them with the
 * host's, bit for bit: leaf finding for points, and the sequence of nodes a ray steps through.
 */

/* Per point: found, level, i, j, k, entry, lookups. */
__kernel void mtTestFindLeaf(
  MT_TREE_ARGUMENTS, __global const mt_real* points, __global int* out, int n)
{
  const int p = get_global_id(0);
  if (p >= n)
  {
    return;
  }
  MT_TREE_VIEW
  mt_real x[3] = { points[3 * p], points[3 * p + 1], points[3 * p + 2] };
  const mt_real zero[3] = { 0, 0, 0 };
  mtNodeRef node;
  mtBounds box;
  mtTraversalCounters c = { 0, 0, 0, 0 };
  const int found = mtTreeFindLeaf(&tree, x, zero, &node, &box, &c);
  __global int* o = out + 7 * p;
  o[0] = found;
  o[1] = found == MT_FOUND_OUTSIDE ? -1 : node.Level;
  o[2] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[0];
  o[3] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[1];
  o[4] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[2];
  o[5] = found == MT_FOUND_OUTSIDE ? 0 : node.Entry;
  o[6] = c.Lookups;
}

/* Per ray (origin, direction, 1/direction: the host computes the reciprocal, as a locator does,
 * so float devices need no correctly rounded division): up to `capacity` steps of (found,
 * level, i, j, k, entry); then the step count. */
__kernel void mtTestTraverse(MT_TREE_ARGUMENTS, __global const mt_real* rays, int capacity,
  __global int* out, __global int* steps, int n)
{
  const int r = get_global_id(0);
  if (r >= n)
  {
    return;
  }
  MT_TREE_VIEW
  mt_real org[3], dir[3], inv[3];
  for (int a = 0; a < 3; ++a)
  {
    org[a] = rays[9 * r + a];
    dir[a] = rays[9 * r + 3 + a];
    inv[a] = rays[9 * r + 6 + a];
  }
  mtRayTraversal ray;
  mtTraversalCounters c = { 0, 0, 0, 0 };
  int count = 0;
  if (mtRayTraversalBegin(&tree, org, dir, inv, (mt_real)0, (mt_real)1e30, &ray))
  {
    mtNodeRef node;
    mtBounds box;
    mt_real t0, t1;
    int found;
    while ((found = mtRayTraversalNext(&tree, &ray, &node, &box, &t0, &t1, &c)) != MT_FOUND_NONE)
    {
      if (count < capacity)
      {
        __global int* o = out + 6 * ((long)r * capacity + count);
        o[0] = found;
        o[1] = node.Level;
        o[2] = node.Index[0];
        o[3] = node.Index[1];
        o[4] = node.Index[2];
        o[5] = node.Entry;
      }
      ++count;
    }
  }
  steps[r] = count;
}
