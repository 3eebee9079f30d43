/**
 * @file mtHostSort.h
 * @brief A stable LSD radix sort of (key, value) pairs on the host, over the significant bits
 * only (8 bits per pass): the builder's host executor sorts its pairs with it, the locator its
 * queries in Morton order. Not wrapped; include it only from C++ sources.
 */
#ifndef mtHostSort_h
#define mtHostSort_h

#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <cstdint>
#include <vector>

/** Sorts keys[0..n) and values[0..n) by the low `bits` bits of the keys, stably; `scratch` is
 * reused between calls (it grows to n). */
VTKMATRIXTREECORE_EXPORT void mtHostRadixSort(std::uint64_t* keys, std::uint32_t* values,
  std::size_t n, int bits, std::vector<std::uint64_t>& scratchKeys,
  std::vector<std::uint32_t>& scratchValues);

#endif
