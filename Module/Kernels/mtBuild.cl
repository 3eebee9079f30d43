/*
 * mtBuild.cl — the build passes of the matrix tree as OpenCL kernels: each one runs the shared
 * per-item function of mtSharedBuild.h for its item, exactly as the host executor does.
 * Compiled after the shared headers, for float or double (MT_USE_DOUBLE).
 */

#define MT_ITEM                                                                                    \
  const long i = (long)get_global_id(0);                                                           \
  if (i >= n)                                                                                      \
  {                                                                                                \
    return;                                                                                        \
  }

__kernel void mtPassCountRootsKernel(mtTreeLevel root, __global const mt_real* geometry,
  int vertices, mt_real margin, __global uint* counts, long n)
{
  MT_ITEM
  mtPassCountRoots(i, root, geometry, vertices, margin, counts);
}

__kernel void mtPassEmitRootsKernel(mtTreeLevel root, __global const mt_real* geometry,
  int vertices, mt_real margin, int blockBits, int superBits, __global const uint* offsets,
  __global ulong* keys, __global uint* values, long n)
{
  MT_ITEM
  mtPassEmitRoots(i, root, geometry, vertices, margin, blockBits, superBits, offsets, keys, values);
}

__kernel void mtPassSegmentFlagsKernel(
  __global const ulong* keys, int shift, __global uint* flags, long n)
{
  MT_ITEM
  mtPassSegmentFlags(i, keys, shift, flags);
}

__kernel void mtPassSegmentIndexKernel(
  __global const uint* flags, __global const uint* scan, __global uint* index, long n)
{
  MT_ITEM
  mtPassSegmentIndex(i, flags, scan, index);
}

__kernel void mtPassSegmentStartsKernel(__global const uint* flags, __global const uint* scan,
  __global const ulong* keys, __global uint* first, __global ulong* nodeKeys, long n)
{
  MT_ITEM
  mtPassSegmentStarts(i, flags, scan, keys, first, nodeKeys);
}

__kernel void mtPassNodeCountsKernel(
  __global const uint* first, long nodes, uint pairs, __global uint* counts, long n)
{
  MT_ITEM
  mtPassNodeCounts(i, first, nodes, pairs, counts);
}

__kernel void mtPassClassifyKernel(__global const uint* counts, __global const uint* history,
  int level, int window, uint budget, int maxLevel, __global uint* split, __global uint* leafFlags,
  __global uint* leafSizes, long n)
{
  MT_ITEM
  mtPassClassify(i, counts, history, level, window, budget, maxLevel, split, leafFlags, leafSizes);
}

__kernel void mtPassSlotsKernel(__global const ulong* nodeKeys, __global const uint* blockIndex,
  int blockBits, __global int* slots, long n)
{
  MT_ITEM
  mtPassSlots(i, nodeKeys, blockIndex, blockBits, slots);
}

__kernel void mtPassWriteDirectoryKernel(mtTreeLevel level, __global const ulong* nodeKeys,
  int depth, __global const uint* flags, __global const uint* unitIndex,
  __global const uint* parentIndex, int unitBase, int parentLocalBase, int blockBits, int superBits,
  __global int* directory, __global int* tables, long n)
{
  MT_ITEM
  mtPassWriteDirectory(i, level, nodeKeys, depth, flags, unitIndex, parentIndex, unitBase,
    parentLocalBase, blockBits, superBits, directory, tables);
}

__kernel void mtPassWriteNodesKernel(__global const uint* split, __global const uint* leafScan,
  __global const uint* itemScan, __global const uint* first, __global const uint* counts,
  __global const uint* values, __global const int* slots, int leafBase, int itemBase,
  __global int* nodes, __global int* leafStart, __global int* leafItems, long n)
{
  MT_ITEM
  mtPassWriteNodes(i, split, leafScan, itemScan, first, counts, values, slots, leafBase, itemBase,
    nodes, leafStart, leafItems);
}

__kernel void mtPassCandidateFlagsKernel(
  __global const uint* nodeOf, __global const uint* split, __global uint* flags, long n)
{
  MT_ITEM
  mtPassCandidateFlags(i, nodeOf, split, flags);
}

__kernel void mtPassRootInfoKernel(mtTreeLevel root, __global const ulong* nodeKeys, int blockBits,
  int superBits, __global uint* history, __global mt_real* boxes, long n)
{
  MT_ITEM
  mtPassRootInfo(i, root, nodeKeys, blockBits, superBits, history, boxes);
}

__kernel void mtPassChildInfoKernel(mtTreeLevel level, mtTreeLevel child, int kind,
  __global const ulong* childKeys, __global const ulong* parentKeys, long parents,
  __global const uint* parentCounts, __global const uint* parentHistory,
  __global const mt_real* parentBoxes, __global const mt_real* parentSplits, int blockBits,
  int superBits, __global uint* history, __global mt_real* boxes, long n)
{
  MT_ITEM
  mtPassChildInfo(i, level, child, kind, childKeys, parentKeys, parents, parentCounts,
    parentHistory, parentBoxes, parentSplits, blockBits, superBits, history, boxes);
}

__kernel void mtPassChooseSplitKernel(mtTreeLevel level, __global const mt_real* geometry,
  int vertices, __global const uint* split, __global const uint* first, __global const uint* counts,
  __global const uint* values, __global const mt_real* boxes, __global const int* slots,
  __global mt_real* nodeSplits, __global float* splits, long n)
{
  MT_ITEM
  mtPassChooseSplit(
    i, level, geometry, vertices, split, first, counts, values, boxes, slots, nodeSplits, splits);
}

__kernel void mtPassChildMaskKernel(mtTreeLevel level, mtTreeLevel child, int kind,
  __global const mt_real* geometry, int vertices, mt_real margin, int blockBits, int superBits,
  __global const uint* candidates, __global const uint* nodeOf, __global const uint* values,
  __global const ulong* nodeKeys, __global const mt_real* boxes, __global const mt_real* nodeSplits,
  __global uint* masks, __global uint* counts, long n)
{
  MT_ITEM
  mtPassChildMask(i, level, child, kind, geometry, vertices, margin, blockBits, superBits,
    candidates, nodeOf, values, nodeKeys, boxes, nodeSplits, masks, counts);
}

__kernel void mtPassEmitChildrenKernel(mtTreeLevel level, mtTreeLevel child, int blockBits,
  int superBits, __global const uint* candidates, __global const uint* nodeOf,
  __global const uint* values, __global const ulong* nodeKeys, __global const uint* masks,
  __global const uint* offsets, __global ulong* keys, __global uint* outValues, long n)
{
  MT_ITEM
  mtPassEmitChildren(i, level, child, blockBits, superBits, candidates, nodeOf, values, nodeKeys,
    masks, offsets, keys, outValues);
}
