#include "mtOpenCLPrimitives.h"

#include "mtHostPrimitives.h"

#include "mtRadixSortSource.h"
#include "mtScanSource.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace
{
// Indices, counts and scatter positions are cl_uint on the device.
constexpr std::size_t MaxElements = std::numeric_limits<cl_uint>::max();
constexpr int DeviceRadixBits = 4; // must match mtRadixSort.cl (16 buckets)
constexpr std::size_t DeviceRadix = std::size_t(1) << DeviceRadixBits;

// Defaults by device type; see BenchPrimitives and the header for the measurements.
constexpr std::size_t DefaultCPUWorkGroupSize = 8;
constexpr int DefaultCPUItems = 128;
constexpr std::size_t DefaultOtherWorkGroupSize = 256;
constexpr int DefaultOtherItems = 8;

std::size_t DivUp(std::size_t a, std::size_t b)
{
  return (a + b - 1) / b;
}

std::size_t FloorPowerOfTwo(std::size_t v)
{
  std::size_t p = 1;
  while (p <= v / 2)
  {
    p *= 2;
  }
  return p;
}

// Local memory of the kernels for a work-group size (mtScan.cl, mtRadixSort.cl).
std::size_t LocalBytes(std::size_t workGroupSize)
{
  const std::size_t scan = sizeof(cl_ulong) * workGroupSize;
  const std::size_t sort = 4 * sizeof(cl_ulong) * workGroupSize + sizeof(cl_uint) * DeviceRadix;
  return std::max(scan, sort);
}

// mtRadixSort.cl counts a digit of a block in 16 bits.
constexpr std::size_t MaxBlock = 65535;
constexpr int MaxItems = 256; // the scan keeps a work-item's run in registers

[[noreturn]] void Fail(const std::string& what, const cl::Error& e)
{
  throw mtOpenCLError("mtOpenCLPrimitives::" + what + ": " + e.what() + " failed", e.err());
}

void RequireBytes(const cl::Buffer& buffer, std::size_t bytes, const std::string& what)
{
  if (buffer() == nullptr)
  {
    throw mtOpenCLError("mtOpenCLPrimitives::" + what + " is a null buffer", CL_INVALID_MEM_OBJECT);
  }
  const std::size_t size = buffer.getInfo<CL_MEM_SIZE>();
  if (size < bytes)
  {
    throw mtOpenCLError("mtOpenCLPrimitives::" + what + " holds " + std::to_string(size) +
        " bytes, " + std::to_string(bytes) + " needed",
      CL_INVALID_BUFFER_SIZE);
  }
}

void RequireCount(std::size_t n, const std::string& what)
{
  if (n > MaxElements)
  {
    throw mtOpenCLError("mtOpenCLPrimitives::" + what + " of " + std::to_string(n) +
        " elements: at most 2^32 - 1 are supported",
      CL_INVALID_VALUE);
  }
}

// Sets LastSeconds when a call ends, by return or by exception.
class CallTimer
{
public:
  explicit CallTimer(double& seconds)
    : Seconds(seconds)
    , Start(std::chrono::steady_clock::now())
  {
  }
  ~CallTimer()
  {
    this->Seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
  }

private:
  double& Seconds;
  std::chrono::steady_clock::time_point Start;
};

// A buffer mapped into host memory. Unmap() reports errors; the destructor only cleans up after
// an exception.
template <typename T>
class Mapped
{
public:
  Mapped(
    const cl::CommandQueue& queue, const cl::Buffer& buffer, cl_map_flags flags, std::size_t count)
    : Queue(queue)
    , Buffer(buffer)
  {
    this->Data = static_cast<T*>(
      this->Queue.enqueueMapBuffer(this->Buffer, CL_TRUE, flags, 0, sizeof(T) * count));
  }
  ~Mapped()
  {
    if (this->Data)
    {
      try
      {
        this->Queue.enqueueUnmapMemObject(this->Buffer, this->Data);
      }
      catch (const cl::Error&)
      {
      }
    }
  }
  Mapped(const Mapped&) = delete;
  Mapped& operator=(const Mapped&) = delete;
  T* Get() const { return this->Data; }
  void Unmap()
  {
    T* data = this->Data;
    this->Data = nullptr;
    this->Queue.enqueueUnmapMemObject(this->Buffer, data);
  }

private:
  cl::CommandQueue Queue;
  cl::Buffer Buffer;
  T* Data = nullptr;
};

// The compiled kernels of one program (one key width) and the tunables they were built with.
struct ProgramSet
{
  bool Built = false;
  std::size_t WorkGroupSize = 0;
  int Items = 0;
  cl::Kernel ScanBlocks;
  cl::Kernel ScanAddOffsets;
  cl::Kernel CompactCount;
  cl::Kernel CompactScatter;
  cl::Kernel RadixHistogram;
  cl::Kernel RadixScatter;
  std::size_t Block() const { return this->WorkGroupSize * static_cast<std::size_t>(this->Items); }
};

// A device buffer that grows on demand and is kept.
struct Scratch
{
  cl::Buffer Buffer;
  std::size_t Bytes = 0;
  const cl::Buffer& Ensure(const cl::Context& context, std::size_t bytes)
  {
    if (this->Bytes < bytes)
    {
      this->Buffer = cl::Buffer();
      this->Buffer = cl::Buffer(context, CL_MEM_READ_WRITE, bytes);
      this->Bytes = bytes;
    }
    return this->Buffer;
  }
  void Release()
  {
    this->Buffer = cl::Buffer();
    this->Bytes = 0;
  }
};

template <typename T>
void ReleaseVector(std::vector<T>& v)
{
  std::vector<T>().swap(v);
}
} // namespace

//------------------------------------------------------------------------------
struct mtOpenCLPrimitives::Internals
{
  explicit Internals(mtOpenCLDevice& device)
    : Device(device)
  {
  }

  mtOpenCLDevice& Device;
  Backend Requested = Backend::Auto;
  std::size_t RequestedWorkGroupSize = 0;
  int RequestedItems = 0;
  double LastSeconds = 0.0;

  ProgramSet Programs[2]; // [0]: cl_uint keys (also scan, compaction), [1]: cl_ulong keys

  Scratch Status; // [0]: overflow flag, [1]: total of the last scan
  std::vector<Scratch> Levels;
  Scratch BlockCounts;
  Scratch Histogram;
  Scratch SortKeys;
  Scratch SortValues;

  std::vector<cl_uint> HostKeys32;
  std::vector<cl_ulong> HostKeys64;
  std::vector<cl_uint> HostValues;

  bool IsCPU() const { return this->Device.Info().Type == "CPU"; }

  int Items() const
  {
    const int items = this->RequestedItems > 0 ? this->RequestedItems
      : this->IsCPU()                          ? DefaultCPUItems
                                               : DefaultOtherItems;
    return std::min(items, MaxItems);
  }

  // The work-group size the device and the kernels' local memory allow (before the per-kernel
  // limits, known once built).
  std::size_t WorkGroupSize() const
  {
    std::size_t size = this->RequestedWorkGroupSize > 0 ? this->RequestedWorkGroupSize
      : this->IsCPU()                                   ? DefaultCPUWorkGroupSize
                                                        : DefaultOtherWorkGroupSize;
    size = std::min(size, this->Device.Info().MaxWorkGroupSize);
    try
    {
      const auto itemSizes = this->Device.Device().getInfo<CL_DEVICE_MAX_WORK_ITEM_SIZES>();
      if (!itemSizes.empty())
      {
        size = std::min(size, itemSizes[0]);
      }
    }
    catch (const cl::Error& e)
    {
      Fail("querying CL_DEVICE_MAX_WORK_ITEM_SIZES", e);
    }
    size = FloorPowerOfTwo(std::max<std::size_t>(1, std::min(size, MaxBlock / 2)));
    while (size > 1 && LocalBytes(size) > this->Device.Info().LocalMemorySize)
    {
      size /= 2;
    }
    return size;
  }

  ProgramSet& Program(bool keys64)
  {
    ProgramSet& set = this->Programs[keys64 ? 1 : 0];
    if (set.Built)
    {
      return set;
    }
    std::size_t size = this->WorkGroupSize();
    int items = this->Items();
    const std::string name = keys64 ? "mtRadixSort64" : "mtRadixSort32";
    for (;;)
    {
      if (size * items == 1)
      {
        items = 2; // a block of one element would never reduce the scan's levels
      }
      items = std::min<int>(items, static_cast<int>(MaxBlock / size));
      const std::string options = "-cl-std=CL1.2 -DMT_WG=" + std::to_string(size) +
        " -DMT_ITEMS=" + std::to_string(items) + " -DMT_KEY=" + (keys64 ? "ulong" : "uint");
      cl::Program program = this->Device.GetProgram(name,
        { "#line 1 \"mtScan.cl\"", mtScanSource, "#line 1 \"mtRadixSort.cl\"", mtRadixSortSource },
        options);
      std::size_t kernelLimit = size;
      try
      {
        set.ScanBlocks = cl::Kernel(program, "mtScanBlocks");
        set.ScanAddOffsets = cl::Kernel(program, "mtScanAddOffsets");
        set.CompactCount = cl::Kernel(program, "mtCompactCount");
        set.CompactScatter = cl::Kernel(program, "mtCompactScatter");
        set.RadixHistogram = cl::Kernel(program, "mtRadixHistogram");
        set.RadixScatter = cl::Kernel(program, "mtRadixScatter");
        for (const cl::Kernel* kernel : { &set.ScanBlocks, &set.ScanAddOffsets, &set.CompactCount,
               &set.CompactScatter, &set.RadixHistogram, &set.RadixScatter })
        {
          kernelLimit = std::min(kernelLimit,
            kernel->getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(this->Device.Device()));
        }
      }
      catch (const cl::Error& e)
      {
        Fail("creating the kernels of " + name + " (" + options + ")", e);
      }
      if (kernelLimit >= size || size == 1)
      {
        break;
      }
      // A kernel cannot run groups this large here (registers): rebuild smaller.
      size = FloorPowerOfTwo(std::max<std::size_t>(1, kernelLimit));
    }
    set.WorkGroupSize = size;
    set.Items = items;
    set.Built = true;
    return set;
  }

  void Invalidate()
  {
    for (ProgramSet& set : this->Programs)
    {
      set = ProgramSet();
    }
  }

  void Launch(const cl::Kernel& kernel, std::size_t groups, std::size_t groupSize)
  {
    this->Device.Queue().enqueueNDRangeKernel(
      kernel, cl::NullRange, cl::NDRange(groups * groupSize), cl::NDRange(groupSize));
  }

  // Multi-level exclusive scan of n >= 1 elements (see the header); Status[1] gets the total and
  // Status[0] is nonzero if it does not fit 32 bits. Enqueues only.
  void EnqueueScan(ProgramSet& set, const cl::Buffer& in, const cl::Buffer& out, std::size_t n)
  {
    const cl::Context& context = this->Device.Context();
    const cl::CommandQueue& queue = this->Device.Queue();
    const std::size_t block = set.Block();
    std::vector<std::size_t> sizes{ n }; // elements per level
    while (sizes.back() > block)
    {
      sizes.push_back(DivUp(sizes.back(), block));
    }
    if (this->Levels.size() < sizes.size())
    {
      this->Levels.resize(sizes.size());
    }
    for (std::size_t k = 1; k < sizes.size(); ++k)
    {
      this->Levels[k - 1].Ensure(context, sizeof(cl_uint) * sizes[k]);
    }
    const cl::Buffer& status = this->Status.Ensure(context, 2 * sizeof(cl_uint));
    queue.enqueueFillBuffer(status, cl_uint(0), 0, 2 * sizeof(cl_uint));
    for (std::size_t k = 0; k < sizes.size(); ++k)
    {
      const cl::Buffer& levelIn = k == 0 ? in : this->Levels[k - 1].Buffer;
      const cl::Buffer& levelOut = k == 0 ? out : this->Levels[k - 1].Buffer;
      const bool top = k + 1 == sizes.size();
      set.ScanBlocks.setArg(0, levelIn);
      set.ScanBlocks.setArg(1, levelOut);
      set.ScanBlocks.setArg(2, top ? status : this->Levels[k].Buffer);
      set.ScanBlocks.setArg(3, status);
      set.ScanBlocks.setArg(4, static_cast<cl_ulong>(sizes[k]));
      set.ScanBlocks.setArg(5, static_cast<cl_int>(top ? 1 : 0));
      this->Launch(set.ScanBlocks, DivUp(sizes[k], block), set.WorkGroupSize);
    }
    for (std::size_t k = sizes.size() - 1; k-- > 0;)
    {
      set.ScanAddOffsets.setArg(0, k == 0 ? out : this->Levels[k - 1].Buffer);
      set.ScanAddOffsets.setArg(1, this->Levels[k].Buffer);
      set.ScanAddOffsets.setArg(2, static_cast<cl_ulong>(sizes[k]));
      this->Launch(set.ScanAddOffsets, DivUp(sizes[k], block), set.WorkGroupSize);
    }
  }

  // Status[0] (overflow flag) and Status[1] (total), after the queue is done.
  std::pair<bool, cl_uint> ReadStatus()
  {
    cl_uint status[2] = { 0, 0 };
    this->Device.Queue().enqueueReadBuffer(this->Status.Buffer, CL_TRUE, 0, sizeof(status), status);
    return { status[0] != 0, status[1] };
  }

  std::size_t DeviceCompact(const cl::Buffer& flags, const cl::Buffer& outIndices, std::size_t n)
  {
    ProgramSet& set = this->Program(false);
    const std::size_t blocks = DivUp(n, set.Block());
    const cl::Buffer& counts =
      this->BlockCounts.Ensure(this->Device.Context(), sizeof(cl_uint) * blocks);
    set.CompactCount.setArg(0, flags);
    set.CompactCount.setArg(1, counts);
    set.CompactCount.setArg(2, static_cast<cl_ulong>(n));
    this->Launch(set.CompactCount, blocks, set.WorkGroupSize);
    this->EnqueueScan(set, counts, counts, blocks);
    set.CompactScatter.setArg(0, flags);
    set.CompactScatter.setArg(1, counts);
    set.CompactScatter.setArg(2, outIndices);
    set.CompactScatter.setArg(3, static_cast<cl_ulong>(n));
    this->Launch(set.CompactScatter, blocks, set.WorkGroupSize);
    return this->ReadStatus().second;
  }

  template <typename Key>
  std::vector<Key>& HostKeys();

  template <typename Key>
  void Sort(cl::Buffer& keys, cl::Buffer& values, std::size_t n, int keyBits, Backend backend);
};

template <>
std::vector<cl_uint>& mtOpenCLPrimitives::Internals::HostKeys<cl_uint>()
{
  return this->HostKeys32;
}

template <>
std::vector<cl_ulong>& mtOpenCLPrimitives::Internals::HostKeys<cl_ulong>()
{
  return this->HostKeys64;
}

//------------------------------------------------------------------------------
template <typename Key>
void mtOpenCLPrimitives::Internals::Sort(
  cl::Buffer& keys, cl::Buffer& values, std::size_t n, int keyBits, Backend backend)
{
  const cl::CommandQueue& queue = this->Device.Queue();
#ifndef NDEBUG
  if (keyBits < static_cast<int>(8 * sizeof(Key)))
  {
    Mapped<Key> mapped(queue, keys, CL_MAP_READ, n);
    const Key* k = mapped.Get();
    const bool clean = std::all_of(k, k + n, [keyBits](Key key) { return (key >> keyBits) == 0; });
    mapped.Unmap();
    if (!clean)
    {
      throw mtOpenCLError("mtOpenCLPrimitives::SortPairs: a key has a bit set above the " +
          std::to_string(keyBits) + " key bits",
        CL_INVALID_VALUE);
    }
  }
#endif
  if (backend == Backend::Host)
  {
    std::vector<Key>& tmpKeys = this->HostKeys<Key>();
    tmpKeys.resize(std::max(tmpKeys.size(), n));
    this->HostValues.resize(std::max(this->HostValues.size(), n));
    Mapped<Key> mappedKeys(queue, keys, CL_MAP_READ | CL_MAP_WRITE, n);
    Mapped<cl_uint> mappedValues(queue, values, CL_MAP_READ | CL_MAP_WRITE, n);
    mtHostRadixSort(
      mappedKeys.Get(), mappedValues.Get(), tmpKeys.data(), this->HostValues.data(), n, keyBits);
    mappedKeys.Unmap();
    mappedValues.Unmap();
    queue.finish();
    return;
  }

  const bool keys64 = sizeof(Key) == 8;
  ProgramSet& set = this->Program(keys64);
  const cl::Context& context = this->Device.Context();
  const std::size_t blocks = DivUp(n, set.Block());
  if (DeviceRadix * blocks > MaxElements)
  {
    throw mtOpenCLError("mtOpenCLPrimitives::SortPairs: " + std::to_string(blocks) +
        " blocks make a histogram too large to scan; raise the work-group size or items",
      CL_INVALID_VALUE);
  }
  const cl::Buffer& histogram =
    this->Histogram.Ensure(context, sizeof(cl_uint) * DeviceRadix * blocks);
  const cl::Buffer* src[2] = { &keys, &values };
  const cl::Buffer* dst[2] = { &this->SortKeys.Ensure(context, sizeof(Key) * n),
    &this->SortValues.Ensure(context, sizeof(cl_uint) * n) };
  for (int shift = 0; shift < keyBits; shift += DeviceRadixBits)
  {
    const int bits = std::min(DeviceRadixBits, keyBits - shift);
    const cl_uint mask = (cl_uint(1) << bits) - 1;
    set.RadixHistogram.setArg(0, *src[0]);
    set.RadixHistogram.setArg(1, histogram);
    set.RadixHistogram.setArg(2, static_cast<cl_ulong>(n));
    set.RadixHistogram.setArg(3, static_cast<cl_uint>(shift));
    set.RadixHistogram.setArg(4, mask);
    set.RadixHistogram.setArg(5, static_cast<cl_uint>(blocks));
    this->Launch(set.RadixHistogram, blocks, set.WorkGroupSize);
    this->EnqueueScan(set, histogram, histogram, DeviceRadix * blocks);
    set.RadixScatter.setArg(0, *src[0]);
    set.RadixScatter.setArg(1, *src[1]);
    set.RadixScatter.setArg(2, *dst[0]);
    set.RadixScatter.setArg(3, *dst[1]);
    set.RadixScatter.setArg(4, histogram);
    set.RadixScatter.setArg(5, static_cast<cl_ulong>(n));
    set.RadixScatter.setArg(6, static_cast<cl_uint>(shift));
    set.RadixScatter.setArg(7, mask);
    set.RadixScatter.setArg(8, static_cast<cl_uint>(blocks));
    this->Launch(set.RadixScatter, blocks, set.WorkGroupSize);
    std::swap(src, dst);
  }
  if (src[0] != &keys)
  {
    queue.enqueueCopyBuffer(*src[0], keys, 0, 0, sizeof(Key) * n);
    queue.enqueueCopyBuffer(*src[1], values, 0, 0, sizeof(cl_uint) * n);
  }
  queue.finish();
}

//------------------------------------------------------------------------------
mtOpenCLPrimitives::mtOpenCLPrimitives(mtOpenCLDevice& device)
  : Impl(new Internals(device))
{
}

//------------------------------------------------------------------------------
mtOpenCLPrimitives::~mtOpenCLPrimitives() = default;

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::SetBackend(Backend b)
{
  this->Impl->Requested = b;
}

//------------------------------------------------------------------------------
mtOpenCLPrimitives::Backend mtOpenCLPrimitives::GetBackend() const
{
  return this->Impl->Requested;
}

//------------------------------------------------------------------------------
mtOpenCLPrimitives::Backend mtOpenCLPrimitives::Resolve() const
{
  if (this->Impl->Requested != Backend::Auto)
  {
    return this->Impl->Requested;
  }
  // Measured (see the header): on a CPU device the host beats the kernels, elsewhere mapping
  // means transfers.
  return this->Impl->IsCPU() ? Backend::Host : Backend::Device;
}

//------------------------------------------------------------------------------
const char* mtOpenCLPrimitives::GetBackendName(Backend b)
{
  switch (b)
  {
    case Backend::Device:
      return "Device";
    case Backend::Host:
      return "Host";
    case Backend::Auto:
    default:
      return "Auto";
  }
}

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::SetWorkGroupSize(std::size_t size)
{
  if (size != this->Impl->RequestedWorkGroupSize)
  {
    this->Impl->RequestedWorkGroupSize = size;
    this->Impl->Invalidate();
  }
}

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::SetItemsPerWorkItem(int items)
{
  items = std::max(0, items);
  if (items != this->Impl->RequestedItems)
  {
    this->Impl->RequestedItems = items;
    this->Impl->Invalidate();
  }
}

//------------------------------------------------------------------------------
std::size_t mtOpenCLPrimitives::GetWorkGroupSize() const
{
  const ProgramSet& set = this->Impl->Programs[0];
  return set.Built ? set.WorkGroupSize : this->Impl->WorkGroupSize();
}

//------------------------------------------------------------------------------
int mtOpenCLPrimitives::GetItemsPerWorkItem() const
{
  const ProgramSet& set = this->Impl->Programs[0];
  return set.Built ? set.Items : this->Impl->Items();
}

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::Prepare()
{
  CallTimer timer(this->Impl->LastSeconds);
  Internals& impl = *this->Impl;
  impl.Program(false);
  impl.Program(true);
  // PoCL finishes compiling a kernel for its work-group size when it is first enqueued (about
  // as long as the build): launch every kernel once, on a few elements.
  try
  {
    constexpr std::size_t n = 2;
    const cl_ulong zeros[n] = { 0, 0 };
    cl::Buffer keys(impl.Device.Context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, sizeof(zeros),
      const_cast<cl_ulong*>(zeros));
    cl::Buffer values(impl.Device.Context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
      sizeof(zeros), const_cast<cl_ulong*>(zeros));
    impl.EnqueueScan(impl.Programs[0], values, values, n);
    impl.DeviceCompact(keys, values, n);
    impl.Sort<cl_uint>(keys, values, n, 1, Backend::Device);
    impl.Sort<cl_ulong>(keys, values, n, 1, Backend::Device);
  }
  catch (const cl::Error& e)
  {
    Fail("Prepare (first launch of the kernels)", e);
  }
}

//------------------------------------------------------------------------------
cl_ulong mtOpenCLPrimitives::ExclusiveScan(
  const cl::Buffer& in, const cl::Buffer& out, std::size_t n)
{
  CallTimer timer(this->Impl->LastSeconds);
  if (n == 0)
  {
    return 0;
  }
  const std::string what = "ExclusiveScan of " + std::to_string(n) + " elements";
  RequireCount(n, what);
  RequireBytes(in, sizeof(cl_uint) * n, what + ": the input");
  RequireBytes(out, sizeof(cl_uint) * n, what + ": the output");
  const Backend backend = this->Resolve();
  std::uint64_t total = 0;
  bool overflow = false;
  try
  {
    const cl::CommandQueue& queue = this->Impl->Device.Queue();
    if (backend == Backend::Host)
    {
      if (in() == out())
      {
        Mapped<cl_uint> data(queue, in, CL_MAP_READ | CL_MAP_WRITE, n);
        total = mtHostExclusiveScan(data.Get(), data.Get(), n);
        data.Unmap();
      }
      else
      {
        Mapped<cl_uint> input(queue, in, CL_MAP_READ, n);
        Mapped<cl_uint> output(queue, out, CL_MAP_WRITE, n);
        total = mtHostExclusiveScan(input.Get(), output.Get(), n);
        input.Unmap();
        output.Unmap();
      }
      queue.finish();
      overflow = total > std::numeric_limits<cl_uint>::max();
    }
    else
    {
      ProgramSet& set = this->Impl->Program(false);
      this->Impl->EnqueueScan(set, in, out, n);
      const auto status = this->Impl->ReadStatus();
      overflow = status.first;
      total = status.second;
    }
  }
  catch (const cl::Error& e)
  {
    Fail(what + " (" + GetBackendName(backend) + ")", e);
  }
  if (overflow)
  {
    throw mtOpenCLError("mtOpenCLPrimitives::" + what + ": the total " +
        (backend == Backend::Host ? std::to_string(total) + " " : std::string()) +
        "does not fit in 32 bits",
      CL_INVALID_VALUE);
  }
  return total;
}

//------------------------------------------------------------------------------
std::size_t mtOpenCLPrimitives::Compact(
  const cl::Buffer& flags, const cl::Buffer& outIndices, std::size_t n)
{
  CallTimer timer(this->Impl->LastSeconds);
  if (n == 0)
  {
    return 0;
  }
  const std::string what = "Compact of " + std::to_string(n) + " flags";
  RequireCount(n, what);
  RequireBytes(flags, sizeof(cl_uint) * n, what + ": the flags");
  RequireBytes(outIndices, sizeof(cl_uint) * n, what + ": the output");
  if (flags() == outIndices())
  {
    throw mtOpenCLError(
      "mtOpenCLPrimitives::" + what + ": flags and outIndices are one buffer", CL_INVALID_VALUE);
  }
  const Backend backend = this->Resolve();
  try
  {
    const cl::CommandQueue& queue = this->Impl->Device.Queue();
    if (backend == Backend::Host)
    {
      Mapped<cl_uint> input(queue, flags, CL_MAP_READ, n);
      // CL_MAP_WRITE, not WRITE_INVALIDATE: entries past the count must survive.
      Mapped<cl_uint> output(queue, outIndices, CL_MAP_READ | CL_MAP_WRITE, n);
      const std::size_t count = mtHostCompact(input.Get(), output.Get(), n);
      input.Unmap();
      output.Unmap();
      queue.finish();
      return count;
    }
    return this->Impl->DeviceCompact(flags, outIndices, n);
  }
  catch (const cl::Error& e)
  {
    Fail(what + " (" + GetBackendName(backend) + ")", e);
  }
}

//------------------------------------------------------------------------------
namespace
{
template <typename Key>
void CheckSortArguments(const cl::Buffer& keys, const cl::Buffer& values, std::size_t n,
  int keyBits, const std::string& what)
{
  if (keyBits < 0 || keyBits > static_cast<int>(8 * sizeof(Key)))
  {
    throw mtOpenCLError("mtOpenCLPrimitives::" + what + ": keyBits must be in [0, " +
        std::to_string(8 * sizeof(Key)) + "]",
      CL_INVALID_VALUE);
  }
  RequireCount(n, what);
  RequireBytes(keys, sizeof(Key) * n, what + ": the keys");
  RequireBytes(values, sizeof(cl_uint) * n, what + ": the values");
  if (keys() == values())
  {
    throw mtOpenCLError(
      "mtOpenCLPrimitives::" + what + ": keys and values are one buffer", CL_INVALID_VALUE);
  }
}
} // namespace

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::SortPairs(
  cl::Buffer& keys32, cl::Buffer& values, std::size_t n, int keyBits)
{
  CallTimer timer(this->Impl->LastSeconds);
  const std::string what = "SortPairs of " + std::to_string(n) + " pairs by " +
    std::to_string(keyBits) + " bits of 32-bit keys";
  if (n > 0)
  {
    CheckSortArguments<cl_uint>(keys32, values, n, keyBits, what);
  }
  if (n <= 1 || keyBits == 0)
  {
    return;
  }
  const Backend backend = this->Resolve();
  try
  {
    this->Impl->Sort<cl_uint>(keys32, values, n, keyBits, backend);
  }
  catch (const cl::Error& e)
  {
    Fail(what + " (" + GetBackendName(backend) + ")", e);
  }
}

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::SortPairs64(
  cl::Buffer& keys64, cl::Buffer& values, std::size_t n, int keyBits)
{
  CallTimer timer(this->Impl->LastSeconds);
  const std::string what = "SortPairs64 of " + std::to_string(n) + " pairs by " +
    std::to_string(keyBits) + " bits of 64-bit keys";
  if (n > 0)
  {
    CheckSortArguments<cl_ulong>(keys64, values, n, keyBits, what);
  }
  if (n <= 1 || keyBits == 0)
  {
    return;
  }
  const Backend backend = this->Resolve();
  try
  {
    this->Impl->Sort<cl_ulong>(keys64, values, n, keyBits, backend);
  }
  catch (const cl::Error& e)
  {
    Fail(what + " (" + GetBackendName(backend) + ")", e);
  }
}

//------------------------------------------------------------------------------
void mtOpenCLPrimitives::Release()
{
  Internals& impl = *this->Impl;
  impl.Status.Release();
  impl.Levels.clear();
  impl.BlockCounts.Release();
  impl.Histogram.Release();
  impl.SortKeys.Release();
  impl.SortValues.Release();
  ReleaseVector(impl.HostKeys32);
  ReleaseVector(impl.HostKeys64);
  ReleaseVector(impl.HostValues);
}

//------------------------------------------------------------------------------
double mtOpenCLPrimitives::GetLastSeconds() const
{
  return this->Impl->LastSeconds;
}
