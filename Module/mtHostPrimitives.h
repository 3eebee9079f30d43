/**
 * @file mtHostPrimitives.h
 * @brief Exclusive scan, stream compaction and a stable radix sort of (key, value) pairs on the
 * host, in parallel through vtkSMPTools: the one set of host primitives that the host build, the
 * locator (queries in Morton order) and mtOpenCLPrimitives' host backend use.
 *
 * Each splits its input into contiguous chunks, a few per thread (at least 64K elements each:
 * below that, threads cost more than they save), and runs the chunks in parallel: a scan is a
 * sum per chunk, a scan of the sums and a write-out per chunk; a compaction counts per chunk and
 * writes branch-free; the sort is LSD with 8-bit digits over the significant key bits only, a
 * histogram per chunk scanned bucket-major (digit d of chunk c goes after every smaller digit and
 * after digit d of the chunks before c, hence stable), and a pass whose digits are all equal is
 * skipped. Measured against the OpenCL kernels on PoCL in BenchPrimitives (see
 * mtOpenCLPrimitives.h). Not wrapped; include it only from C++ sources.
 */
#ifndef mtHostPrimitives_h
#define mtHostPrimitives_h

#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <cstdint>

/** Exclusive scan of in[0..n) into out (which may be in): returns the total; out is written only
 * when the total fits 32 bits (the caller checks the total). */
VTKMATRIXTREECORE_EXPORT std::uint64_t mtHostExclusiveScan(
  const std::uint32_t* in, std::uint32_t* out, std::size_t n);

/** The indices of the nonzero flags, in increasing order, into outIndices (entries past the
 * count are left alone); returns the count. flags and outIndices must not overlap. */
VTKMATRIXTREECORE_EXPORT std::size_t mtHostCompact(
  const std::uint32_t* flags, std::uint32_t* outIndices, std::size_t n);

/** Sorts keys[0..n) and values[0..n) by the low `keyBits` bits of the keys, stably;
 * tmpKeys and tmpValues hold n elements each (scratch). Key is std::uint32_t or std::uint64_t. */
template <typename Key>
void mtHostRadixSort(Key* keys, std::uint32_t* values, Key* tmpKeys, std::uint32_t* tmpValues,
  std::size_t n, int keyBits);

extern template VTKMATRIXTREECORE_EXPORT void mtHostRadixSort<std::uint32_t>(
  std::uint32_t*, std::uint32_t*, std::uint32_t*, std::uint32_t*, std::size_t, int);
extern template VTKMATRIXTREECORE_EXPORT void mtHostRadixSort<std::uint64_t>(
  std::uint64_t*, std::uint32_t*, std::uint64_t*, std::uint32_t*, std::size_t, int);

#endif
