/*
 * Calls every function of the shared host/device headers on arrays of cases, so that
 * TestSharedHeaders can compare the device's results with the host's bit for bit. Built after
 * the shared headers (mtOpenCLDevice::GetSharedProgram), once for float and once for double.
 */

/* Layout check: the host compares these with its own sizeof. */
__kernel void mtTestStructSizes(__global int* out)
{
  out[0] = (int)sizeof(mtLevel);
  out[1] = (int)sizeof(mtBounds);
  out[2] = (int)sizeof(mt_real);
  out[3] = (int)sizeof(mtTreeLevel);
  out[4] = (int)sizeof(mtTreeShape);
}

/*
 * Level arithmetic. Case c uses level `levels[c]`, the coarser level `coarse[c]` (an ancestor
 * level, fewer or equal splits), the next level `fine[c]` (one step finer), the point
 * points[3c..], the node nodes[3c..] of `levels[c]` and child number which[c].
 * Outputs per case: 4 ints of cell index (ijk, status), 12 reals of bounds (exact, then
 * conservative with `margin`), 9 ints (ancestor ijk, child ijk, number of children, contains,
 * contains of the child in `fine`), 1 long (linear index).
 */
__kernel void mtTestLevel(__global const mtLevel* levels, __global const mtLevel* coarse,
  __global const mtLevel* fine, __global const mt_real* points, __global const int* nodes,
  __global const int* which, const mt_real margin, __global int* outIndex,
  __global mt_real* outBounds, __global int* outFamily, __global long* outLinear, const int n)
{
  const int c = get_global_id(0);
  if (c >= n)
  {
    return;
  }
  const mtLevel level = levels[c];
  const mtLevel ancestor = coarse[c];
  const mtLevel child = fine[c];
  mt_real p[3];
  mt_i32 node[3];
  for (int a = 0; a < 3; ++a)
  {
    p[a] = points[3 * c + a];
    node[a] = nodes[3 * c + a];
  }

  mt_i32 ijk[3];
  const int status = mtLevelCellIndex(&level, p, ijk);
  outIndex[4 * c + 0] = ijk[0];
  outIndex[4 * c + 1] = ijk[1];
  outIndex[4 * c + 2] = ijk[2];
  outIndex[4 * c + 3] = status;

  mtBounds exact;
  mtBounds conservative;
  mtLevelNodeBounds(&level, node, &exact);
  mtLevelNodeBoundsConservative(&level, node, margin, &conservative);
  for (int a = 0; a < 3; ++a)
  {
    outBounds[12 * c + a] = exact.Min[a];
    outBounds[12 * c + 3 + a] = exact.Max[a];
    outBounds[12 * c + 6 + a] = conservative.Min[a];
    outBounds[12 * c + 9 + a] = conservative.Max[a];
  }

  mt_i32 up[3];
  mt_i32 down[3];
  mtLevelAncestorIndex(&level, &ancestor, node, up);
  mtLevelChildIndex(&level, &child, node, which[c], down);
  for (int a = 0; a < 3; ++a)
  {
    outFamily[9 * c + a] = up[a];
    outFamily[9 * c + 3 + a] = down[a];
  }
  outFamily[9 * c + 6] = mtLevelNumberOfChildren(&level, &child);
  outFamily[9 * c + 7] = mtLevelContainsIndex(&level, node);
  outFamily[9 * c + 8] = mtLevelContainsIndex(&child, down);
  outLinear[c] = mtLevelLinearIndex(&level, node);
}

/*
 * Overlap tests. Case c: box boxes[6c..] (min xyz, max xyz), triangle triangles[9c..],
 * tetrahedron tets[12c..]. Output: 2 ints (triangle overlap, tetrahedron overlap) and 3 reals
 * (the cross product of the triangle's first two edges: rounding-sensitive, so that a device
 * that contracted a*b - c*d into an fma would show).
 */
__kernel void mtTestOverlap(__global const mt_real* boxes, __global const mt_real* triangles,
  __global const mt_real* tets, __global int* out, __global mt_real* cross, const int n)
{
  const int c = get_global_id(0);
  if (c >= n)
  {
    return;
  }
  mtBounds box;
  mt_real v[4][3];
  for (int a = 0; a < 3; ++a)
  {
    box.Min[a] = boxes[6 * c + a];
    box.Max[a] = boxes[6 * c + 3 + a];
  }
  for (int k = 0; k < 3; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      v[k][a] = triangles[9 * c + 3 * k + a];
    }
  }
  out[2 * c] = mtBoxTriangleOverlap(&box, v[0], v[1], v[2]);
  mt_real e0[3], e1[3], normal[3];
  mtSub(v[1], v[0], e0);
  mtSub(v[2], v[0], e1);
  mtCross(e0, e1, normal);
  cross[3 * c] = normal[0];
  cross[3 * c + 1] = normal[1];
  cross[3 * c + 2] = normal[2];
  for (int k = 0; k < 4; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      v[k][a] = tets[12 * c + 3 * k + a];
    }
  }
  out[2 * c + 1] = mtBoxTetrahedronOverlap(&box, v[0], v[1], v[2], v[3]);
}
