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

__kernel void mtPassCountStartKernel(mtTreeLevel level, __global const mt_real* geometry,
  int vertices, mtMembership m, __global const uint* ranks, int ranked, __global uint* counts,
  __global uint* cells, long n)
{
  MT_ITEM
  mtPassCountStart(i, level, geometry, vertices, m, ranks, ranked, counts, cells);
}

__kernel void mtPassEmitStartKernel(mtTreeLevel level, __global const mt_real* geometry,
  int vertices, mtMembership m, __global const uint* ranks, int ranked, int blockBits,
  int superBits, __global const uint* cells, __global const uint* offsets, __global ulong* keys,
  __global uint* values, long n)
{
  MT_ITEM
  mtPassEmitStart(i, level, geometry, vertices, m, ranks, ranked, blockBits, superBits, cells,
    offsets, keys, values);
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

__kernel void mtPassChooseSplitKernel(mtTreeLevel level, __global const mt_real* geometry,
  int vertices, __global const uint* split, __global const uint* first, __global const uint* counts,
  __global const uint* values, __global const mt_real* boxes, __global const int* slots,
  __global mt_real* nodeSplits, __global float* splits, long n)
{
  MT_ITEM
  mtPassChooseSplit(
    i, level, geometry, vertices, split, first, counts, values, boxes, slots, nodeSplits, splits);
}

__kernel void mtPassKeyNodesKernel(mtTreeLevel level, __global const ulong* nodeKeys,
  int blockBits, int superBits, __global int* index, __global uint* history,
  __global mt_real* boxes, long n)
{
  MT_ITEM
  mtPassKeyNodes(i, level, nodeKeys, blockBits, superBits, index, history, boxes);
}

__kernel void mtPassAncestorKeysKernel(mtTreeLevel level, mtTreeLevel ancestor,
  __global const int* index, int blockBits, int superBits, __global ulong* keys,
  __global uint* values, long n)
{
  MT_ITEM
  mtPassAncestorKeys(i, level, ancestor, index, blockBits, superBits, keys, values);
}

__kernel void mtPassUniqueKeysKernel(__global const ulong* keys, __global const uint* flags,
  __global const uint* scan, __global ulong* unique, long n)
{
  MT_ITEM
  mtPassUniqueKeys(i, keys, flags, scan, unique);
}

__kernel void mtPassNodeKeysKernel(mtTreeLevel level, __global const int* index, int blockBits,
  int superBits, __global ulong* keys, __global uint* order, long n)
{
  MT_ITEM
  mtPassNodeKeys(i, level, index, blockBits, superBits, keys, order);
}

__kernel void mtPassScatterSlotsKernel(
  __global const uint* order, __global const int* sortedSlots, __global int* slots, long n)
{
  MT_ITEM
  mtPassScatterSlots(i, order, sortedSlots, slots);
}

__kernel void mtPassWriteInnerKernel(__global const int* slots, __global int* nodes, long n)
{
  MT_ITEM
  mtPassWriteInner(i, slots, nodes);
}

__kernel void mtPassChildMasksKernel(mtTreeLevel level, mtTreeLevel child, int kind,
  __global const mt_real* geometry, int vertices, mtMembership m, __global const uint* split,
  __global const int* index, __global const mt_real* boxes, __global const mt_real* nodeSplits,
  __global const uint* first, __global const uint* counts, __global const uint* pairs,
  __global uchar* masks, __global uint* childPairs, __global uint* childNodes, long n)
{
  MT_ITEM
  mtPassChildMasks(i, level, child, kind, geometry, vertices, m, split, index, boxes, nodeSplits,
    first, counts, pairs, masks, childPairs, childNodes);
}

__kernel void mtPassEmitChildrenKernel(mtTreeLevel level, mtTreeLevel child, int kind,
  __global const uint* split, __global const int* index, __global const mt_real* boxes,
  __global const mt_real* nodeSplits, __global const uint* first, __global const uint* counts,
  __global const uint* history, __global const uint* pairs, __global const uchar* masks,
  __global const uint* childPairOffsets, __global const uint* childNodeOffsets,
  __global int* outIndex, __global uint* outFirst, __global uint* outCounts,
  __global uint* outHistory, __global mt_real* outBoxes, __global uint* outPairs, long n)
{
  MT_ITEM
  mtPassEmitChildren(i, level, child, kind, split, index, boxes, nodeSplits, first, counts,
    history, pairs, masks, childPairOffsets, childNodeOffsets, outIndex, outFirst, outCounts,
    outHistory, outBoxes, outPairs);
}
