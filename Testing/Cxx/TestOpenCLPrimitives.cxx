// The OpenCL primitives (mtOpenCLPrimitives.h), on the device and on the host: exclusive scan
// equals std::exclusive_scan and reports a 32-bit overflow, compaction equals a serial loop,
// and the radix sort equals std::stable_sort on (key, original index) pairs compared by key
// only, so stability is checked too; at sizes from 0 to 16M, duplicate-heavy and full-range
// keys, every key-bit count. Every output buffer carries a guard zone past n that must come back
// untouched: PoCL does not catch out-of-bounds writes. Without a usable OpenCL device every
// test fails (the primitives' buffers are OpenCL buffers, even for the host backend).
#include "mtOpenCL.h"
#include "mtOpenCLPrimitives.h"
#include "mtTestSupport.h"

#include "vtkMatrixTreeOpenCLContext.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace
{
using Backend = mtOpenCLPrimitives::Backend;

constexpr std::size_t Mi = std::size_t(1) << 20;
constexpr std::size_t Large = Mi + 3;       // not a multiple of any block size
constexpr std::size_t Largest = 16 * Mi;    // the largest size the tree build sorts
constexpr std::size_t Guard = 8192;         // elements past n that must stay untouched
constexpr cl_uint Sentinel32 = 0xDEADBEEFu; // guard value
constexpr cl_ulong Sentinel64 = 0xDEADBEEFCAFEF00Dull;

template <typename T>
T Sentinel();
template <>
cl_uint Sentinel<cl_uint>()
{
  return Sentinel32;
}
template <>
cl_ulong Sentinel<cl_ulong>()
{
  return Sentinel64;
}

mtOpenCLDevice& Device()
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    throw std::runtime_error("OpenCL is not usable: " + context->GetErrorMessage());
  }
  return *context->GetDevice();
}

// A device buffer holding `data` followed by Guard sentinels.
template <typename T>
cl::Buffer Upload(const std::vector<T>& data)
{
  std::vector<T> padded(data);
  padded.resize(data.size() + Guard, Sentinel<T>());
  return cl::Buffer(Device().Context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
    sizeof(T) * padded.size(), padded.data());
}

// The first `count` elements and, separately, whether the guard zone after `n` is intact.
template <typename T>
std::vector<T> Download(const cl::Buffer& buffer, std::size_t n, bool* guardIntact = nullptr)
{
  std::vector<T> all(n + Guard);
  Device().Queue().enqueueReadBuffer(buffer, CL_TRUE, 0, sizeof(T) * all.size(), all.data());
  if (guardIntact)
  {
    *guardIntact = std::all_of(all.begin() + n, all.end(), [](T v) { return v == Sentinel<T>(); });
  }
  all.resize(n);
  return all;
}

// The first index where a and b differ, with both values, or "" when they are equal.
template <typename T>
std::string FirstDifference(const std::vector<T>& a, const std::vector<T>& b)
{
  if (a.size() != b.size())
  {
    return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  }
  const auto where = std::mismatch(a.begin(), a.end(), b.begin());
  if (where.first == a.end())
  {
    return "";
  }
  std::ostringstream os;
  os << "index " << (where.first - a.begin()) << ": " << *where.first << " vs " << *where.second;
  return os.str();
}

std::vector<cl_uint> RandomValues(std::size_t n, cl_uint low, cl_uint high, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<cl_uint> pick(low, high);
  std::vector<cl_uint> values(n);
  for (cl_uint& v : values)
  {
    v = pick(rng);
  }
  return values;
}

template <typename Key>
std::vector<Key> RandomKeys(std::size_t n, int keyBits, unsigned seed)
{
  std::mt19937_64 rng(seed);
  const Key mask = keyBits >= static_cast<int>(8 * sizeof(Key))
    ? std::numeric_limits<Key>::max()
    : static_cast<Key>((Key(1) << keyBits) - 1);
  std::vector<Key> keys(n);
  for (Key& k : keys)
  {
    k = static_cast<Key>(rng()) & mask;
  }
  return keys;
}

std::vector<cl_ulong> ReferenceScan(const std::vector<cl_uint>& in)
{
  std::vector<cl_ulong> out(in.size());
  std::exclusive_scan(in.begin(), in.end(), out.begin(), cl_ulong(0));
  return out;
}

std::vector<cl_uint> ReferenceCompact(const std::vector<cl_uint>& flags)
{
  std::vector<cl_uint> indices;
  for (std::size_t i = 0; i < flags.size(); ++i)
  {
    if (flags[i] != 0)
    {
      indices.push_back(static_cast<cl_uint>(i));
    }
  }
  return indices;
}

// Input keys with values = original index, and std::stable_sort's answer, by key only.
template <typename Key>
struct SortCase
{
  std::vector<Key> Keys;
  std::vector<cl_uint> Values;
  std::vector<Key> SortedKeys;
  std::vector<cl_uint> SortedValues;
};

template <typename Key>
std::shared_ptr<const SortCase<Key>> MakeSortCase(std::vector<Key> keys)
{
  auto result = std::make_shared<SortCase<Key>>();
  const std::size_t n = keys.size();
  std::vector<std::pair<Key, cl_uint>> pairs(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    pairs[i] = { keys[i], static_cast<cl_uint>(i) };
  }
  std::stable_sort(pairs.begin(), pairs.end(),
    [](const std::pair<Key, cl_uint>& a, const std::pair<Key, cl_uint>& b)
    { return a.first < b.first; });
  result->Values.resize(n);
  std::iota(result->Values.begin(), result->Values.end(), cl_uint(0));
  result->SortedKeys.resize(n);
  result->SortedValues.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    result->SortedKeys[i] = pairs[i].first;
    result->SortedValues[i] = pairs[i].second;
  }
  result->Keys = std::move(keys);
  return result;
}

// Reference answers of the big cases are shared by the two backends (std::stable_sort of 16M
// pairs takes seconds).
template <typename Key>
std::shared_ptr<const SortCase<Key>> CachedSortCase(
  const std::string& name, std::vector<Key> (*generate)())
{
  static std::map<std::string, std::shared_ptr<const SortCase<Key>>> cache;
  auto it = cache.find(name);
  if (it == cache.end())
  {
    it = cache.emplace(name, MakeSortCase<Key>(generate())).first;
  }
  return it->second;
}

class OpenCLPrimitives : public ::testing::TestWithParam<Backend>
{
protected:
  void SetUp() override
  {
    this->Primitives.reset(new mtOpenCLPrimitives(Device()));
    this->Primitives->SetBackend(this->GetParam());
  }

  void CheckScan(const std::vector<cl_uint>& in, bool inPlace)
  {
    const std::size_t n = in.size();
    const std::vector<cl_ulong> expected = ReferenceScan(in);
    const cl_ulong expectedTotal = n ? expected.back() + in.back() : 0;
    cl::Buffer input = Upload(in);
    cl::Buffer output = inPlace ? input : Upload(std::vector<cl_uint>(n, 7u));
    const cl_ulong total = this->Primitives->ExclusiveScan(input, output, n);
    EXPECT_EQ(expectedTotal, total) << "n = " << n;
    bool guardIntact = false;
    const std::vector<cl_uint> out = Download<cl_uint>(output, n, &guardIntact);
    const std::vector<cl_uint> expected32(expected.begin(), expected.end());
    EXPECT_EQ("", FirstDifference(out, expected32)) << "n = " << n;
    EXPECT_TRUE(guardIntact) << "n = " << n << ": a write past the end";
    if (!inPlace)
    {
      EXPECT_EQ("", FirstDifference(Download<cl_uint>(input, n), in)) << "input changed";
    }
  }

  void CheckCompact(const std::vector<cl_uint>& flags)
  {
    const std::size_t n = flags.size();
    const std::vector<cl_uint> expected = ReferenceCompact(flags);
    cl::Buffer input = Upload(flags);
    cl::Buffer output = Upload(std::vector<cl_uint>(n, Sentinel32));
    const std::size_t count = this->Primitives->Compact(input, output, n);
    ASSERT_EQ(expected.size(), count) << "n = " << n;
    bool guardIntact = false;
    std::vector<cl_uint> out = Download<cl_uint>(output, n, &guardIntact);
    EXPECT_TRUE(guardIntact) << "n = " << n << ": a write past the end";
    EXPECT_TRUE(
      std::all_of(out.begin() + count, out.end(), [](cl_uint v) { return v == Sentinel32; }))
      << "n = " << n << ": a write past the count";
    out.resize(count);
    EXPECT_EQ("", FirstDifference(out, expected)) << "n = " << n;
  }

  template <typename Key>
  void CheckSort(const SortCase<Key>& c, int keyBits)
  {
    const std::size_t n = c.Keys.size();
    cl::Buffer keys = Upload(c.Keys);
    cl::Buffer values = Upload(c.Values);
    if (sizeof(Key) == 4)
    {
      this->Primitives->SortPairs(keys, values, n, keyBits);
    }
    else
    {
      this->Primitives->SortPairs64(keys, values, n, keyBits);
    }
    bool keysGuard = false;
    bool valuesGuard = false;
    EXPECT_EQ("", FirstDifference(Download<Key>(keys, n, &keysGuard), c.SortedKeys))
      << "keys, n = " << n << ", keyBits = " << keyBits;
    EXPECT_EQ("", FirstDifference(Download<cl_uint>(values, n, &valuesGuard), c.SortedValues))
      << "values (original indices: stability), n = " << n << ", keyBits = " << keyBits;
    EXPECT_TRUE(keysGuard && valuesGuard) << "n = " << n << ": a write past the end";
  }

  template <typename Key>
  void CheckSort(std::vector<Key> keys, int keyBits)
  {
    this->CheckSort(*MakeSortCase(std::move(keys)), keyBits);
  }

  std::unique_ptr<mtOpenCLPrimitives> Primitives;
};

const std::size_t Sizes[] = { 0, 1, 2, 1000, Large };

//------------------------------------------------------------------------------
// Scan.
TEST_P(OpenCLPrimitives, ExclusiveScanMatchesStdExclusiveScan)
{
  unsigned seed = 1;
  for (std::size_t n : Sizes)
  {
    this->CheckScan(RandomValues(n, 0, 1000, seed++), false);
  }
}

TEST_P(OpenCLPrimitives, ExclusiveScanInPlaceMatchesStdExclusiveScan)
{
  for (std::size_t n : { std::size_t(1), std::size_t(4097), Large })
  {
    this->CheckScan(RandomValues(n, 0, 4095, 11), true);
  }
}

TEST_P(OpenCLPrimitives, ExclusiveScanOf16MSmallValuesMatchesStdExclusiveScan)
{
  this->CheckScan(RandomValues(Largest, 0, 15, 12), true);
}

TEST_P(OpenCLPrimitives, ExclusiveScanReturnsATotalOfExactly2To32Minus1)
{
  std::vector<cl_uint> in(Large, 0u);
  in[0] = 0x80000000u;
  in[Large / 2] = 0x7FFFFFFEu;
  in[Large - 1] = 1u;
  this->CheckScan(in, false);
}

TEST_P(OpenCLPrimitives, ExclusiveScanThrowsWhenTheTotalExceeds32Bits)
{
  // Overflow inside one work-item, across work-items, across blocks and across levels only.
  struct Case
  {
    const char* Name;
    std::vector<cl_uint> In;
  };
  std::vector<Case> cases;
  cases.push_back({ "two elements", { 0xFFFFFFFFu, 1u } });
  cases.push_back({ "adjacent", std::vector<cl_uint>(1000, 0u) });
  cases.back().In[10] = cases.back().In[11] = 0x80000000u;
  cases.push_back({ "far apart", std::vector<cl_uint>(Large, 0u) });
  cases.back().In[0] = 0xFFFFFFFFu;
  cases.back().In[Large - 1] = 1u;
  cases.push_back({ "many small", std::vector<cl_uint>(Large, 4096u) });
  for (const Case& c : cases)
  {
    cl::Buffer input = Upload(c.In);
    cl::Buffer output = Upload(std::vector<cl_uint>(c.In.size(), 0u));
    try
    {
      this->Primitives->ExclusiveScan(input, output, c.In.size());
      ADD_FAILURE() << c.Name << ": no exception";
    }
    catch (const mtOpenCLError& e)
    {
      EXPECT_EQ(CL_INVALID_VALUE, e.Code()) << c.Name;
      EXPECT_NE(std::string::npos, std::string(e.what()).find("does not fit in 32 bits"))
        << c.Name << ": " << e.what();
    }
  }
  // The overflow state does not leak into the next scan.
  this->CheckScan(RandomValues(Large, 0, 1000, 13), false);
}

TEST_P(OpenCLPrimitives, ExclusiveScanOfNothingReturnsZeroAndWritesNothing)
{
  cl::Buffer input = Upload(std::vector<cl_uint>{});
  EXPECT_EQ(0u, this->Primitives->ExclusiveScan(input, input, 0));
  bool guardIntact = false;
  Download<cl_uint>(input, 0, &guardIntact);
  EXPECT_TRUE(guardIntact);
}

//------------------------------------------------------------------------------
// Compaction.
TEST_P(OpenCLPrimitives, CompactMatchesSerialCompaction)
{
  unsigned seed = 21;
  for (std::size_t n : Sizes)
  {
    // Any nonzero value is a set flag, not only 1.
    std::vector<cl_uint> flags = RandomValues(n, 0, 5, seed++);
    for (cl_uint& f : flags)
    {
      f = f < 3 ? 0u : (f == 5 ? 0xFFFFFFFFu : f);
    }
    this->CheckCompact(flags);
  }
}

TEST_P(OpenCLPrimitives, CompactOf16MFlagsMatchesSerialCompaction)
{
  this->CheckCompact(RandomValues(Largest, 0, 3, 22));
}

TEST_P(OpenCLPrimitives, CompactWithNoFlagOrEveryFlagSet)
{
  this->CheckCompact(std::vector<cl_uint>(Large, 0u));
  this->CheckCompact(std::vector<cl_uint>(Large, 1u));
  std::vector<cl_uint> last(Large, 0u);
  last.back() = 1u;
  this->CheckCompact(last);
}

//------------------------------------------------------------------------------
// 32-bit keys.
TEST_P(OpenCLPrimitives, RadixSortMatchesStdStableSortWithDuplicateKeys)
{
  unsigned seed = 31;
  for (std::size_t n : Sizes)
  {
    // Keys in [0, 16): one pass with 4 key bits, and all 8 passes with 32.
    const std::vector<cl_uint> keys = RandomKeys<cl_uint>(n, 4, seed++);
    this->CheckSort(keys, 4);
    this->CheckSort(keys, 32);
  }
}

TEST_P(OpenCLPrimitives, RadixSortOf16MPairsMatchesStdStableSortWithDuplicateKeys)
{
  const auto c = CachedSortCase<cl_uint>(
    "16M keys in [0, 16)", [] { return RandomKeys<cl_uint>(Largest, 4, 32); });
  this->CheckSort(*c, 4);
}

TEST_P(OpenCLPrimitives, RadixSortOf16MPairsWith24BitKeysMatchesStdStableSort)
{
  // 16M keys over 2^24 values: a third of them duplicates.
  const auto c =
    CachedSortCase<cl_uint>("16M 24-bit keys", [] { return RandomKeys<cl_uint>(Largest, 24, 33); });
  this->CheckSort(*c, 24);
}

TEST_P(OpenCLPrimitives, RadixSortMatchesStdStableSortWithFullRangeKeys)
{
  unsigned seed = 34;
  for (std::size_t n : Sizes)
  {
    this->CheckSort(RandomKeys<cl_uint>(n, 32, seed++), 32);
  }
}

TEST_P(OpenCLPrimitives, RadixSortHandlesEveryKeyBitCountFrom1To32)
{
  for (int keyBits = 1; keyBits <= 32; ++keyBits)
  {
    this->CheckSort(RandomKeys<cl_uint>(5003, keyBits, 100 + keyBits), keyBits);
  }
}

TEST_P(OpenCLPrimitives, RadixSortHandlesSortedReverseSortedEqualAndDistinctKeys)
{
  const std::size_t n = Large;
  std::vector<cl_uint> sorted(n), reverse(n), distinct(n);
  std::iota(sorted.begin(), sorted.end(), cl_uint(0));
  std::reverse_copy(sorted.begin(), sorted.end(), reverse.begin());
  distinct = sorted;
  std::shuffle(distinct.begin(), distinct.end(), std::mt19937(35));
  this->CheckSort(sorted, 21);
  this->CheckSort(reverse, 21);
  this->CheckSort(distinct, 21);
  this->CheckSort(std::vector<cl_uint>(n, 42u), 6);
  this->CheckSort(std::vector<cl_uint>(n, 0xFFFFFFFFu), 32);
}

//------------------------------------------------------------------------------
// 64-bit keys.
TEST_P(OpenCLPrimitives, RadixSort64MatchesStdStableSortWith40BitKeys)
{
  unsigned seed = 41;
  for (std::size_t n : Sizes)
  {
    this->CheckSort(RandomKeys<cl_ulong>(n, 40, seed++), 40);
  }
}

TEST_P(OpenCLPrimitives, RadixSort64Of16MPairsMatchesStdStableSortWithDuplicateKeys)
{
  // 40 significant bits, of which the low 20 are zero: 2^20 distinct keys over 16M pairs.
  const auto c = CachedSortCase<cl_ulong>("16M 40-bit keys, 2^20 distinct",
    []
    {
      std::vector<cl_ulong> keys = RandomKeys<cl_ulong>(Largest, 20, 42);
      for (cl_ulong& k : keys)
      {
        k <<= 20;
      }
      return keys;
    });
  this->CheckSort(*c, 40);
}

TEST_P(OpenCLPrimitives, RadixSort64MatchesStdStableSortWithFullRange64BitKeys)
{
  this->CheckSort(RandomKeys<cl_ulong>(Large, 64, 43), 64);
  // Keys that differ only in the top bits.
  std::vector<cl_ulong> high = RandomKeys<cl_ulong>(Large, 4, 44);
  for (cl_ulong& k : high)
  {
    k <<= 60;
  }
  this->CheckSort(high, 64);
}

TEST_P(OpenCLPrimitives, RadixSort64HandlesEveryKeyBitCountFrom1To64)
{
  for (int keyBits = 1; keyBits <= 64; ++keyBits)
  {
    this->CheckSort(RandomKeys<cl_ulong>(5003, keyBits, 200 + keyBits), keyBits);
  }
}

//------------------------------------------------------------------------------
// Scratch reuse and arguments.
TEST_P(OpenCLPrimitives, ScratchIsReusedAcrossSizesKeyWidthsAndRelease)
{
  this->CheckSort(RandomKeys<cl_uint>(Large, 32, 51), 32);
  this->CheckSort(RandomKeys<cl_uint>(1000, 12, 52), 12);
  this->CheckSort(RandomKeys<cl_ulong>(Large, 36, 53), 36);
  this->CheckScan(RandomValues(Large, 0, 100, 54), false);
  this->Primitives->Release();
  this->CheckSort(RandomKeys<cl_uint>(Large, 17, 55), 17);
  this->CheckCompact(RandomValues(Large, 0, 1, 56));
  this->Primitives->Release();
  this->CheckSort(RandomKeys<cl_ulong>(3000, 64, 57), 64);
}

TEST_P(OpenCLPrimitives, BadArgumentsThrowMtOpenCLError)
{
  const std::size_t n = 1000;
  cl::Buffer keys = Upload(RandomKeys<cl_uint>(n, 8, 61));
  cl::Buffer values = Upload(std::vector<cl_uint>(n, 0u));
  // Room for n 32-bit keys, not for n 64-bit ones.
  cl::Buffer keys32(Device().Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * n);
  cl::Buffer small(Device().Context(), CL_MEM_READ_WRITE, sizeof(cl_uint) * 10);
  auto code = [](auto&& f)
  {
    try
    {
      f();
    }
    catch (const mtOpenCLError& e)
    {
      return e.Code();
    }
    return cl_int(CL_SUCCESS);
  };
  mtOpenCLPrimitives& p = *this->Primitives;
  EXPECT_EQ(CL_INVALID_VALUE, code([&] { p.SortPairs(keys, values, n, 33); }));
  EXPECT_EQ(CL_INVALID_VALUE, code([&] { p.SortPairs(keys, values, n, -1); }));
  EXPECT_EQ(CL_INVALID_VALUE, code([&] { p.SortPairs(keys, keys, n, 8); }));
  EXPECT_EQ(CL_INVALID_BUFFER_SIZE, code([&] { p.SortPairs64(keys32, values, n, 8); }));
  EXPECT_EQ(CL_INVALID_BUFFER_SIZE, code([&] { p.SortPairs(keys, small, n, 8); }));
  EXPECT_EQ(CL_INVALID_BUFFER_SIZE, code([&] { p.ExclusiveScan(keys, small, n); }));
  EXPECT_EQ(CL_INVALID_BUFFER_SIZE, code([&] { p.Compact(small, values, n); }));
  EXPECT_EQ(CL_INVALID_MEM_OBJECT, code([&] { p.ExclusiveScan(cl::Buffer(), values, n); }));
  EXPECT_EQ(CL_INVALID_VALUE, code([&] { p.Compact(values, values, n); }));
  // Nothing to do is not an error, even without buffers.
  cl::Buffer none;
  EXPECT_EQ(CL_SUCCESS, code([&] { p.SortPairs(none, none, 0, 32); }));
  EXPECT_EQ(CL_SUCCESS, code([&] { p.Compact(none, none, 0); }));
}

TEST_P(OpenCLPrimitives, LastSecondsIsMeasured)
{
  this->CheckSort(RandomKeys<cl_uint>(Large, 32, 71), 32);
  EXPECT_GT(this->Primitives->GetLastSeconds(), 0.0);
  EXPECT_LT(this->Primitives->GetLastSeconds(), 60.0);
}

INSTANTIATE_TEST_SUITE_P(Backends, OpenCLPrimitives,
  ::testing::Values(Backend::Device, Backend::Host),
  [](const ::testing::TestParamInfo<Backend>& info)
  { return std::string(mtOpenCLPrimitives::GetBackendName(info.param)); });

//------------------------------------------------------------------------------
// Device-only properties.
TEST(OpenCLPrimitivesDevice, AutoIsHostOnACPUDeviceAndDeviceOtherwise)
{
  mtOpenCLPrimitives p(Device());
  EXPECT_EQ(Backend::Auto, p.GetBackend());
  EXPECT_EQ(Device().Info().Type == "CPU" ? Backend::Host : Backend::Device, p.Resolve());
  p.SetBackend(Backend::Device);
  EXPECT_EQ(Backend::Device, p.Resolve());
  p.SetBackend(Backend::Host);
  EXPECT_EQ(Backend::Host, p.Resolve());
}

TEST(OpenCLPrimitivesDevice, ResultsDoNotDependOnWorkGroupSizeOrItemsPerWorkItem)
{
  const std::size_t n = 100003;
  const std::vector<cl_uint> scanIn = RandomValues(n, 0, 1000, 81);
  const std::vector<cl_ulong> scanExpected = ReferenceScan(scanIn);
  const std::vector<cl_uint> flags = RandomValues(n, 0, 1, 82);
  const std::vector<cl_uint> compactExpected = ReferenceCompact(flags);
  const auto sort32 = MakeSortCase(RandomKeys<cl_uint>(n, 19, 83));
  const auto sort64 = MakeSortCase(RandomKeys<cl_ulong>(n, 45, 84));
  // Extremes included: blocks of two elements; the most the device allows; 255 items.
  const std::pair<std::size_t, int> tunables[] = { { 1, 2 }, { 2, 1 }, { 16, 3 }, { 64, 255 },
    { 1 << 20, 16 } };
  for (const auto& t : tunables)
  {
    mtOpenCLPrimitives p(Device());
    p.SetBackend(Backend::Device);
    p.SetWorkGroupSize(t.first);
    p.SetItemsPerWorkItem(t.second);
    p.Prepare();
    const std::size_t size = p.GetWorkGroupSize();
    const std::string label = "asked " + std::to_string(t.first) + " x " +
      std::to_string(t.second) + ", got " + std::to_string(size) + " x " +
      std::to_string(p.GetItemsPerWorkItem());
    EXPECT_LE(size, Device().Info().MaxWorkGroupSize) << label;
    EXPECT_LE(size, t.first) << label;
    EXPECT_EQ(0u, size & (size - 1)) << label << ": not a power of two";
    EXPECT_LT(size * p.GetItemsPerWorkItem(), 65536u) << label;
    EXPECT_LE(p.GetItemsPerWorkItem(), t.second) << label;
    if (size * t.second < 65536)
    {
      EXPECT_EQ(t.second, p.GetItemsPerWorkItem()) << label;
    }

    cl::Buffer scanBuffer = Upload(scanIn);
    EXPECT_EQ(scanExpected.back() + scanIn.back(), p.ExclusiveScan(scanBuffer, scanBuffer, n));
    const std::vector<cl_uint> scanOut = Download<cl_uint>(scanBuffer, n);
    EXPECT_EQ(
      "", FirstDifference(scanOut, std::vector<cl_uint>(scanExpected.begin(), scanExpected.end())))
      << label;

    cl::Buffer flagBuffer = Upload(flags);
    cl::Buffer indexBuffer = Upload(std::vector<cl_uint>(n, 0u));
    const std::size_t count = p.Compact(flagBuffer, indexBuffer, n);
    EXPECT_EQ(compactExpected.size(), count) << label;
    std::vector<cl_uint> indices = Download<cl_uint>(indexBuffer, n);
    indices.resize(std::min(count, n));
    EXPECT_EQ("", FirstDifference(indices, compactExpected)) << label;

    cl::Buffer keys32 = Upload(sort32->Keys);
    cl::Buffer values32 = Upload(sort32->Values);
    p.SortPairs(keys32, values32, n, 19);
    EXPECT_EQ("", FirstDifference(Download<cl_uint>(keys32, n), sort32->SortedKeys)) << label;
    EXPECT_EQ("", FirstDifference(Download<cl_uint>(values32, n), sort32->SortedValues)) << label;

    cl::Buffer keys64 = Upload(sort64->Keys);
    cl::Buffer values64 = Upload(sort64->Values);
    p.SortPairs64(keys64, values64, n, 45);
    EXPECT_EQ("", FirstDifference(Download<cl_ulong>(keys64, n), sort64->SortedKeys)) << label;
    EXPECT_EQ("", FirstDifference(Download<cl_uint>(values64, n), sort64->SortedValues)) << label;
  }
}
} // namespace
