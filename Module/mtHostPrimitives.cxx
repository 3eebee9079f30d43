#include "mtHostPrimitives.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <limits>

namespace
{
constexpr int HostRadixBits = 8; // fewer passes; 256 counters per chunk stay in L1

std::size_t DivUp(std::size_t a, std::size_t b)
{
  return (a + b - 1) / b;
}

// Contiguous chunks, a few per thread, run in parallel with vtkSMPTools.
class HostChunks
{
public:
  explicit HostChunks(std::size_t n)
    : N(n)
  {
    constexpr std::size_t minimumChunk = std::size_t(1) << 16; // below that, threads cost more
    const std::size_t maximumChunks =
      4 * static_cast<std::size_t>(std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads()));
    const std::size_t chunks =
      std::max<std::size_t>(1, std::min(DivUp(n, minimumChunk), maximumChunks));
    this->ChunkSize = std::max<std::size_t>(1, DivUp(n, chunks));
    this->NumberOfChunks = std::max<std::size_t>(1, DivUp(n, this->ChunkSize));
  }
  std::size_t Count() const { return this->NumberOfChunks; }
  std::size_t Begin(std::size_t c) const { return std::min(this->N, c * this->ChunkSize); }
  std::size_t End(std::size_t c) const { return std::min(this->N, (c + 1) * this->ChunkSize); }

  // Calls f(c) for every chunk c, in parallel when there are several.
  template <typename F>
  void For(F&& f) const
  {
    if (this->NumberOfChunks == 1)
    {
      f(std::size_t(0));
      return;
    }
    vtkSMPTools::For(0, static_cast<vtkIdType>(this->NumberOfChunks), 1,
      [&f](vtkIdType first, vtkIdType last)
      {
        for (vtkIdType c = first; c < last; ++c)
        {
          f(static_cast<std::size_t>(c));
        }
      });
  }

  // Each chunk's sum of term(i) over its elements, scanned: offsets[c] is the sum over the
  // chunks before c, offsets[Count()] the total.
  template <typename F>
  std::vector<std::uint64_t> Offsets(F&& term) const
  {
    std::vector<std::uint64_t> offsets(this->NumberOfChunks + 1, 0);
    this->For(
      [&](std::size_t c)
      {
        std::uint64_t sum = 0;
        for (std::size_t i = this->Begin(c); i < this->End(c); ++i)
        {
          sum += term(i);
        }
        offsets[c + 1] = sum;
      });
    for (std::size_t c = 0; c < this->NumberOfChunks; ++c)
    {
      offsets[c + 1] += offsets[c];
    }
    return offsets;
  }

private:
  std::size_t N;
  std::size_t ChunkSize = 1;
  std::size_t NumberOfChunks = 1;
};

} // namespace

//------------------------------------------------------------------------------
std::uint64_t mtHostExclusiveScan(const std::uint32_t* in, std::uint32_t* out, std::size_t n)
{
  const HostChunks chunks(n);
  const std::vector<std::uint64_t> offsets =
    chunks.Offsets([in](std::size_t i) { return static_cast<std::uint64_t>(in[i]); });
  const std::uint64_t total = offsets.back();
  if (total > std::numeric_limits<std::uint32_t>::max())
  {
    return total;
  }
  chunks.For(
    [&](std::size_t c)
    {
      std::uint32_t running = static_cast<std::uint32_t>(offsets[c]);
      for (std::size_t i = chunks.Begin(c); i < chunks.End(c); ++i)
      {
        const std::uint32_t value = in[i];
        out[i] = running;
        running += value;
      }
    });
  return total;
}

//------------------------------------------------------------------------------
std::size_t mtHostCompact(const std::uint32_t* flags, std::uint32_t* outIndices, std::size_t n)
{
  const HostChunks chunks(n);
  const std::vector<std::uint64_t> offsets =
    chunks.Offsets([flags](std::size_t i) { return static_cast<std::uint64_t>(flags[i] != 0); });
  chunks.For(
    [&](std::size_t c)
    {
      // Branch-free (random flags mispredict): every index is written at the next free slot
      // and kept only if flagged; stopping at the chunk's end leaves later slots alone.
      std::size_t position = offsets[c];
      const std::size_t end = offsets[c + 1];
      for (std::size_t i = chunks.Begin(c); i < chunks.End(c) && position < end; ++i)
      {
        outIndices[position] = static_cast<std::uint32_t>(i);
        position += flags[i] != 0;
      }
    });
  return offsets.back();
}

//------------------------------------------------------------------------------
template <typename Key>
void mtHostRadixSort(Key* keys, std::uint32_t* values, Key* tmpKeys, std::uint32_t* tmpValues,
  std::size_t n, int keyBits)
{
  constexpr std::size_t radix = std::size_t(1) << HostRadixBits;
  const HostChunks chunks(n);
  // offsets[c * radix + d]: chunk c's count, then output position, of digit d.
  std::vector<std::size_t> offsets(chunks.Count() * radix);
  Key* srcKeys = keys;
  std::uint32_t* srcValues = values;
  Key* dstKeys = tmpKeys;
  std::uint32_t* dstValues = tmpValues;
  for (int shift = 0; shift < keyBits; shift += HostRadixBits)
  {
    const int bits = std::min(HostRadixBits, keyBits - shift);
    const Key mask = static_cast<Key>((Key(1) << bits) - 1);
    chunks.For(
      [&](std::size_t c)
      {
        std::size_t* count = offsets.data() + c * radix;
        std::fill(count, count + radix, std::size_t(0));
        for (std::size_t i = chunks.Begin(c); i < chunks.End(c); ++i)
        {
          ++count[(srcKeys[i] >> shift) & mask];
        }
      });
    // Bucket-major scan: digit d of chunk c goes after every smaller digit and after digit d of
    // the chunks before c (stability). A digit that holds every element makes the pass a no-op.
    bool identity = false;
    std::size_t running = 0;
    for (std::size_t d = 0; d < radix && !identity; ++d)
    {
      const std::size_t start = running;
      for (std::size_t c = 0; c < chunks.Count(); ++c)
      {
        const std::size_t count = offsets[c * radix + d];
        offsets[c * radix + d] = running;
        running += count;
      }
      identity = running - start == n;
    }
    if (identity)
    {
      continue;
    }
    chunks.For(
      [&](std::size_t c)
      {
        // A local copy: the compiler need not reload it after every store through dst.
        std::size_t position[radix];
        std::copy(offsets.data() + c * radix, offsets.data() + (c + 1) * radix, position);
        for (std::size_t i = chunks.Begin(c); i < chunks.End(c); ++i)
        {
          const Key key = srcKeys[i];
          const std::size_t p = position[(key >> shift) & mask]++;
          dstKeys[p] = key;
          dstValues[p] = srcValues[i];
        }
      });
    std::swap(srcKeys, dstKeys);
    std::swap(srcValues, dstValues);
  }
  if (srcKeys != keys)
  {
    chunks.For(
      [&](std::size_t c)
      {
        std::copy(srcKeys + chunks.Begin(c), srcKeys + chunks.End(c), keys + chunks.Begin(c));
        std::copy(srcValues + chunks.Begin(c), srcValues + chunks.End(c), values + chunks.Begin(c));
      });
  }
}

template VTKMATRIXTREECORE_EXPORT void mtHostRadixSort<std::uint32_t>(
  std::uint32_t*, std::uint32_t*, std::uint32_t*, std::uint32_t*, std::size_t, int);
template VTKMATRIXTREECORE_EXPORT void mtHostRadixSort<std::uint64_t>(
  std::uint64_t*, std::uint32_t*, std::uint64_t*, std::uint32_t*, std::size_t, int);
