#include "mtHostSort.h"

#include <algorithm>
#include <utility>

void mtHostRadixSort(std::uint64_t* keys, std::uint32_t* values, std::size_t n, int bits,
  std::vector<std::uint64_t>& scratchKeys, std::vector<std::uint32_t>& scratchValues)
{
  if (scratchKeys.size() < n)
  {
    scratchKeys.resize(n);
    scratchValues.resize(n);
  }
  std::uint64_t* srcK = keys;
  std::uint32_t* srcV = values;
  std::uint64_t* dstK = scratchKeys.data();
  std::uint32_t* dstV = scratchValues.data();
  int passes = 0;
  for (int shift = 0; shift < bits; shift += 8, ++passes)
  {
    std::size_t histogram[257] = {};
    for (std::size_t i = 0; i < n; ++i)
    {
      ++histogram[((srcK[i] >> shift) & 0xff) + 1];
    }
    for (int d = 0; d < 256; ++d)
    {
      histogram[d + 1] += histogram[d];
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t at = histogram[(srcK[i] >> shift) & 0xff]++;
      dstK[at] = srcK[i];
      dstV[at] = srcV[i];
    }
    std::swap(srcK, dstK);
    std::swap(srcV, dstV);
  }
  if (passes % 2 == 1)
  {
    std::copy(srcK, srcK + n, keys);
    std::copy(srcV, srcV + n, values);
  }
}
