/*
 * mtLocate.cl — the locator's batch queries: point location in tetrahedra, first hits of rays
 * on triangles. Each work-item runs the shared query of mtSharedQuery.h for one point or ray,
 * exactly as the host does; compiled for float and for double (MT_USE_DOUBLE).
 */

/* Adds a work-item's counters to the batch totals (lookups, primitive tests). */
MT_FN void mtAddCounters(__global int* totals, const mtTraversalCounters* c)
{
  atomic_add(totals, c->Lookups);
  atomic_add(totals + 1, c->PrimitiveTests);
}

/* Point location. Point i of the batch is points[3 * index[i]] when `indexed`, else points[3 i];
 * its result (a primitive, MT_LOCATE_NONE or MT_LOCATE_UNCERTAIN) goes to result[i]. */
__kernel void mtLocatePointsKernel(MT_TREE_ARGUMENTS, __global const mt_real* geometry,
  __global const mt_real* points, __global const int* index, int indexed, mt_real inputError,
  int certify, __global int* result, __global int* totals, long n)
{
  const long i = (long)get_global_id(0);
  if (i >= n)
  {
    return;
  }
  MT_TREE_VIEW
  const long at = indexed ? (long)index[i] : i;
  const mt_real p[3] = { points[3 * at], points[3 * at + 1], points[3 * at + 2] };
  mtTraversalCounters c = { 0, 0, 0, 0 };
  result[i] = mtLocatePoint(&tree, geometry, p, inputError, certify, &c);
  mtAddCounters(totals, &c);
}

/* Point location on the fast path: the plane test (`planes`: 16 reals per tetrahedron),
 * certified against `bound` (0: plain signs), the points' coordinates within `queryError` of
 * the exact ones. Results as mtLocatePointsKernel's. */
__kernel void mtLocatePointsPlanesKernel(MT_TREE_ARGUMENTS, __global const mt_real* planes,
  __global const mt_real* points, mt_real bound, mt_real queryError, __global int* result,
  __global int* totals, long n)
{
  const long i = (long)get_global_id(0);
  if (i >= n)
  {
    return;
  }
  MT_TREE_VIEW
  const mt_real p[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
  mtTraversalCounters c = { 0, 0, 0, 0 };
  result[i] = mtLocatePointPlanes(&tree, planes, p, bound, queryError, &c);
  mtAddCounters(totals, &c);
}

/* First hits, or any hits (`flags`: MT_RAY_ANY_HIT). Ray i: origin rays[10 at..], direction
 * [+3], reciprocal direction [+6] (the host computes reciprocals), the end of its range [+9].
 * Outputs: primitive (-1: none) and t; with `certify`, an answer this precision cannot vouch
 * for (mtRayCastUncertain: a near miss, a hit closer to an edge of its triangle than
 * `edgeMargin` in barycentric terms or than rounding resolves) is reported as -2: the caller
 * decides it again in double. */
#if MT_RAY_GROUP_LEVELS != 4
#error "mtIntersectRaysKernel takes four levels of ray groups"
#endif
__kernel void mtIntersectRaysKernel(MT_TREE_ARGUMENTS, __global const mt_real* geometry,
  __global const mt_real* rays, __global const int* index, int indexed, int flags, int certify,
  mt_real edgeMargin, int grouped, __global const int* groupItems, __global const int* start0,
  __global const int* start1, __global const int* start2, __global const int* start3,
  __global const float* boxes0, __global const float* boxes1, __global const float* boxes2,
  __global const float* boxes3, __global int* result, __global mt_real* t, __global int* totals,
  long n)
{
  const long i = (long)get_global_id(0);
  if (i >= n)
  {
    return;
  }
  MT_TREE_VIEW
  const long at = indexed ? (long)index[i] : i;
  __global const mt_real* r = rays + 10 * at;
  const mt_real org[3] = { r[0], r[1], r[2] };
  const mt_real dir[3] = { r[3], r[4], r[5] };
  const mt_real inv[3] = { r[6], r[7], r[8] };
  const int cast = flags | (certify ? MT_RAY_NEAR_MISSES : 0);
  mtTraversalCounters c = { 0, 0, 0, 0 };
  mtRayHit hit;
  /* The boxes over each leaf's triangles (mtRayGroups), when the host made them. */
  mtRayGroups groups;
  groups.Items = groupItems;
  groups.Start[0] = start0;
  groups.Start[1] = start1;
  groups.Start[2] = start2;
  groups.Start[3] = start3;
  groups.Boxes[0] = boxes0;
  groups.Boxes[1] = boxes1;
  groups.Boxes[2] = boxes2;
  groups.Boxes[3] = boxes3;
  mtRayCast(&tree, grouped ? &groups : 0, geometry, org, dir, inv, (mt_real)0, r[9], cast, &hit,
    &c);
  int primitive = hit.Primitive;
  if (certify && mtRayCastUncertain(geometry, org, &hit, cast, edgeMargin))
  {
    primitive = MT_LOCATE_UNCERTAIN;
  }
  result[i] = primitive;
  t[i] = hit.T;
  mtAddCounters(totals, &c);
}
