/*
 * mtRadixSort.cl — one pass of a stable LSD radix sort of (key, value) pairs, 4 bits per pass
 * (see mtOpenCLPrimitives.h for the algorithm).
 *
 * OpenCL C 1.2, compiled after mtScan.cl (MT_WG, MT_ITEMS, MT_BLOCK, mtGroupScanU64x4,
 * mtItemBegin) with -DMT_KEY=uint or -DMT_KEY=ulong: one source, one program per key width.
 *
 * A pass is: mtRadixHistogram (16 counts per block, stored bucket-major: hist[d * blocks + b]),
 * an exclusive scan of that matrix (mtScan.cl), then mtRadixScatter. Bucket-major order makes the
 * scanned matrix the global output position of (digit d, block b), so the scatter is stable
 * across blocks; within a block it is stable because work-item t handles the contiguous run
 * [t * MT_ITEMS, (t + 1) * MT_ITEMS) and is placed after the runs of t' < t.
 *
 * A work-item counts its run's digits in a private array; the 16 counts, packed 16 bits each
 * into a ulong4, go through one group scan, which ranks all digits at once (local atomics, a
 * 16 x MT_WG rank matrix in local memory and counts packed in registers were tried and measured
 * slower on PoCL). A block's count of one digit must then fit in 16 bits: MT_BLOCK < 65536 (the
 * host ensures it).
 */

#define MT_RADIX 16

/* The pass's digit of a key: `mask` is 0xF except on a last pass of fewer than four bits. */
static inline uint mtDigit(MT_KEY key, uint shift, uint mask)
{
  return (uint)(key >> shift) & mask;
}

/* This work-item's digit counts, in a private array (fast on a CPU; a GPU keeps it in L1). */
static inline void mtCountRun(
  __global const MT_KEY* keys, size_t begin, ulong n, uint shift, uint mask, uint counts[MT_RADIX])
{
  for (uint d = 0; d < MT_RADIX; ++d)
  {
    counts[d] = 0u;
  }
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    if (i < n)
    {
      ++counts[mtDigit(keys[i], shift, mask)];
    }
  }
}

/* Packs 16 counts below 2^16 into a ulong4 (digits 4w..4w+3 in component w), and back. */
static inline ulong4 mtPack(const uint counts[MT_RADIX])
{
  ulong w[4];
  for (uint j = 0; j < 4; ++j)
  {
    w[j] = (ulong)counts[4 * j] | ((ulong)counts[4 * j + 1] << 16) |
      ((ulong)counts[4 * j + 2] << 32) | ((ulong)counts[4 * j + 3] << 48);
  }
  return (ulong4)(w[0], w[1], w[2], w[3]);
}

static inline void mtUnpack(ulong4 packed, uint counts[MT_RADIX])
{
  const ulong w[4] = { packed.s0, packed.s1, packed.s2, packed.s3 };
  for (uint d = 0; d < MT_RADIX; ++d)
  {
    counts[d] = (uint)(w[d >> 2] >> ((d & 3u) * 16u)) & 0xFFFFu;
  }
}

/* The 16 digit counts of each block, bucket-major. */
MT_KERNEL void mtRadixHistogram(__global const MT_KEY* keys, __global uint* hist, const ulong n,
  const uint shift, const uint mask, const uint blocks)
{
  __local ulong4 scratch[MT_WG];
  uint counts[MT_RADIX];
  mtCountRun(keys, mtItemBegin(), n, shift, mask, counts);
  ulong4 total;
  mtGroupScanU64x4(mtPack(counts), scratch, &total);
  mtUnpack(total, counts);
  for (uint d = (uint)get_local_id(0); d < MT_RADIX; d += MT_WG)
  {
    hist[(size_t)d * blocks + get_group_id(0)] = counts[d];
  }
}

/*
 * Stable scatter of one block: an element of digit d goes to the scanned histogram's position
 * of (d, block), plus the elements of digit d in the runs of earlier work-items (the group scan
 * of the packed counts), plus those before it in its own run.
 */
MT_KERNEL void mtRadixScatter(__global const MT_KEY* keysIn, __global const uint* valuesIn,
  __global MT_KEY* keysOut, __global uint* valuesOut, __global const uint* offsets, const ulong n,
  const uint shift, const uint mask, const uint blocks)
{
  __local ulong4 scratch[MT_WG];
  __local uint base[MT_RADIX];
  const size_t begin = mtItemBegin();
  for (uint d = (uint)get_local_id(0); d < MT_RADIX; d += MT_WG)
  {
    base[d] = offsets[(size_t)d * blocks + get_group_id(0)];
  }
  uint next[MT_RADIX]; /* the output position of this work-item's next element of each digit */
  mtCountRun(keysIn, begin, n, shift, mask, next);
  ulong4 total;
  mtUnpack(mtGroupScanU64x4(mtPack(next), scratch, &total), next);
  /* The group scan ends with a barrier: base[] is visible. */
  for (uint d = 0; d < MT_RADIX; ++d)
  {
    next[d] += base[d];
  }
  for (int k = 0; k < MT_ITEMS; ++k)
  {
    const size_t i = begin + k;
    if (i < n)
    {
      const MT_KEY key = keysIn[i];
      const uint position = next[mtDigit(key, shift, mask)]++;
      if (position < n)
      {
        keysOut[position] = key;
        valuesOut[position] = valuesIn[i];
      }
    }
  }
}
