/*
 * mtScan.cl — block-wise exclusive scan and stream compaction (see mtOpenCLPrimitives.h).
 *
 * OpenCL C 1.2. Compile-time constants (build options):
 *   MT_WG     work-group size, a power of two (the group scan below relies on it);
 *   MT_ITEMS  contiguous elements per work-item, with MT_WG * MT_ITEMS < 65536 (mtRadixSort.cl
 *             packs per-block digit counts in 16 bits).
 * A block is the MT_WG * MT_ITEMS consecutive elements of one work-group. Every global index is
 * checked against n: PoCL does not catch out-of-bounds accesses.
 *
 * mtRadixSort.cl is compiled after this file in the same program and reuses its helpers.
 */

#define MT_BLOCK ((size_t)MT_WG * (size_t)MT_ITEMS)

/* Every kernel runs with work-groups of exactly MT_WG: the compiler may specialize for it. */
#define MT_KERNEL __kernel __attribute__((reqd_work_group_size(MT_WG, 1, 1)))

/*
 * Exclusive scan of one value per work-item across the work-group: the work-efficient up-sweep /
 * down-sweep (Blelloch) over MT_WG entries of local memory. Returns the item's prefix and the
 * group's sum in *total. Every work-item must call it (it has barriers); `scratch` holds MT_WG
 * entries and may be reused once it returns. One definition per value type.
 */
#define MT_DEFINE_GROUP_SCAN(NAME, T)                                                              \
  static inline T NAME(T value, __local T* scratch, T* total)                                      \
  {                                                                                                \
    const uint lid = (uint)get_local_id(0);                                                        \
    scratch[lid] = value;                                                                          \
    for (uint offset = 1; offset < MT_WG; offset <<= 1)                                            \
    {                                                                                              \
      barrier(CLK_LOCAL_MEM_FENCE);                                                                \
      const uint i = (lid + 1) * (offset << 1) - 1;                                                \
      if (i < MT_WG)                                                                               \
      {                                                                                            \
        scratch[i] += scratch[i - offset];                                                         \
      }                                                                                            \
    }                                                                                              \
    barrier(CLK_LOCAL_MEM_FENCE);                                                                  \
    *total = scratch[MT_WG - 1];                                                                   \
    barrier(CLK_LOCAL_MEM_FENCE);                                                                  \
    if (lid == 0)                                                                                  \
    {                                                                                              \
      scratch[MT_WG - 1] = 0;                                                                      \
    }                                                                                              \
    for (uint offset = MT_WG >> 1; offset > 0; offset >>= 1)                                       \
    {                                                                                              \
      barrier(CLK_LOCAL_MEM_FENCE);                                                                \
      const uint i = (lid + 1) * (offset << 1) - 1;                                                \
      if (i < MT_WG)                                                                               \
      {                                                                                            \
        const T left = scratch[i - offset];                                                        \
        scratch[i - offset] = scratch[i];                                                          \
        scratch[i] += left;                                                                        \
      }                                                                                            \
    }                                                                                              \
    barrier(CLK_LOCAL_MEM_FENCE);                                                                  \
    const T prefix = scratch[lid];                                                                 \
    barrier(CLK_LOCAL_MEM_FENCE);                                                                  \
    return prefix;                                                                                 \
  }

MT_DEFINE_GROUP_SCAN(mtGroupScanU32, uint)
MT_DEFINE_GROUP_SCAN(mtGroupScanU64, ulong)
MT_DEFINE_GROUP_SCAN(mtGroupScanU64x4, ulong4)

/* First element of this work-item's contiguous run. */
static inline size_t mtItemBegin(void)
{
  return get_group_id(0) * MT_BLOCK + get_local_id(0) * (size_t)MT_ITEMS;
}

/*
 * One level of the scan: each block is scanned independently (out = exclusive prefix within the
 * block) and its sum goes to blockSums[group]. Sums are 64-bit inside the group so that a total
 * that does not fit in 32 bits is seen: status[0] gets 1 then (the partial sums written are then
 * meaningless, and the host throws). The top level (one block) writes the grand total to
 * status[1]. in == out is allowed: a work-item reads its run into registers before writing it.
 */
MT_KERNEL void mtScanBlocks(__global const uint* in, __global uint* out, __global uint* blockSums,
  __global uint* status, const ulong n, const int isTop)
{
  __local ulong scratch[MT_WG];
  const size_t begin = mtItemBegin();
  uint v[MT_ITEMS];
  ulong sum = 0;
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    v[k] = i < n ? in[i] : 0u;
    sum += v[k];
  }
  ulong total;
  const ulong prefix = mtGroupScanU64(sum, scratch, &total);
  uint running = (uint)prefix; /* exact unless status[0] is set */
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    if (i < n)
    {
      out[i] = running;
    }
    running += v[k];
  }
  if (get_local_id(0) == 0)
  {
    if (total > 0xFFFFFFFFul)
    {
      atomic_or(status, 1u);
    }
    if (isTop)
    {
      status[1] = (uint)total;
    }
    else
    {
      blockSums[get_group_id(0)] = (uint)total;
    }
  }
}

/* Adds each block's scanned offset to its elements (the downward half of a multi-level scan). */
MT_KERNEL void mtScanAddOffsets(__global uint* out, __global const uint* offsets, const ulong n)
{
  const uint add = offsets[get_group_id(0)];
  const size_t begin = mtItemBegin();
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    if (i < n)
    {
      out[i] += add;
    }
  }
}

/* This work-item's number of nonzero flags, and their bit mask (bit k: element begin + k). */
static inline uint mtCountFlags(__global const uint* flags, size_t begin, ulong n, uint* mask)
{
  uint count = 0;
  uint bits = 0;
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    if (i < n && flags[i] != 0u)
    {
      ++count;
      if (k < 32)
      {
        bits |= 1u << k;
      }
    }
  }
  *mask = bits;
  return count;
}

/* Compaction, pass 1: the number of nonzero flags of each block. */
MT_KERNEL void mtCompactCount(__global const uint* flags, __global uint* blockCounts, const ulong n)
{
  __local uint scratch[MT_WG];
  uint mask;
  const uint count = mtCountFlags(flags, mtItemBegin(), n, &mask);
  uint total;
  mtGroupScanU32(count, scratch, &total);
  if (get_local_id(0) == 0)
  {
    blockCounts[get_group_id(0)] = total;
  }
}

/* Compaction, pass 2: each block writes its flagged indices from its scanned offset on, in order. */
MT_KERNEL void mtCompactScatter(__global const uint* flags, __global const uint* blockOffsets,
  __global uint* outIndices, const ulong n)
{
  __local uint scratch[MT_WG];
  const size_t begin = mtItemBegin();
  uint mask;
  const uint count = mtCountFlags(flags, begin, n, &mask);
  uint total;
  const uint prefix = mtGroupScanU32(count, scratch, &total);
  ulong position = (ulong)blockOffsets[get_group_id(0)] + prefix;
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    /* The mask spares a second read of the flags for the first 32 items. */
    const int set = k < 32 ? ((mask >> k) & 1u) : (i < n && flags[i] != 0u);
    if (set && position < n)
    {
      outIndices[position++] = (uint)i;
    }
  }
}
