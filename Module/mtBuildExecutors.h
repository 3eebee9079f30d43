/**
 * @file mtBuildExecutors.h
 * @brief What runs the passes of the matrix tree build (mtBuildPipeline.h): HostExecutor in
 *        vtkSMPTools loops over the per-item functions of mtSharedBuild.h (scans, compaction and
 *        sort from mtHostPrimitives), DeviceExecutor as the matching kernels of Kernels/mtBuild.cl
 *        (mtOpenCLPrimitives). Both keep their working arrays by name from build to build.
 *
 * Internal to mtMatrixTreeBuilder.cxx.
 */
#ifndef mtBuildExecutors_h
#define mtBuildExecutors_h

#include "mtBuildSource.h"
#include "mtHostPrimitives.h"
#include "mtMatrixTree.h"
#include "mtMatrixTreeBuilder.h"
#include "mtOpenCL.h"
#include "mtOpenCLPrimitives.h"

#include "vtkSMPTools.h"

#include <chrono>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace mt
{
namespace build
{
//==============================================================================
// The passes: the name of the kernel and the host's per-item function.
#define MT_PASS(NAME)                                                                              \
  struct NAME                                                                                      \
  {                                                                                                \
    static constexpr const char* Kernel = "mt" #NAME "Kernel";                                     \
    template <typename... A>                                                                       \
    static void Host(mt_i64 i, A... a)                                                             \
    {                                                                                              \
      mt::f64::mt##NAME(i, a...);                                                                  \
    }                                                                                              \
  }
MT_PASS(PassCountStart);
MT_PASS(PassEmitStart);
MT_PASS(PassSegmentFlags);
MT_PASS(PassSegmentIndex);
MT_PASS(PassSegmentStarts);
MT_PASS(PassNodeCounts);
MT_PASS(PassKeyNodes);
MT_PASS(PassAncestorKeys);
MT_PASS(PassUniqueKeys);
MT_PASS(PassNodeKeys);
MT_PASS(PassScatterSlots);
MT_PASS(PassWriteInner);
MT_PASS(PassClassify);
MT_PASS(PassSlots);
MT_PASS(PassWriteDirectory);
MT_PASS(PassWriteNodes);
MT_PASS(PassChooseSplit);
MT_PASS(PassChildMasks);
MT_PASS(PassEmitChildren);
#undef MT_PASS

// The shared types of one precision.
template <typename Real>
struct Types;
template <>
struct Types<double>
{
  using Level = mt::f64::mtTreeLevel;
  using Membership = mt::f64::mtMembership;
};
template <>
struct Types<float>
{
  using Level = mt::f32::mtTreeLevel;
  using Membership = mt::f32::mtMembership;
};

template <typename Real>
typename Types<Real>::Level ConvertLevel(const mtMatrixTree::Level& in)
{
  return mtConvertTreeLevel<typename Types<Real>::Level>(in);
}

using Clock = std::chrono::steady_clock;

//==============================================================================
// Host executor: std::vector arrays, vtkSMPTools loops, the host primitives (mtHostPrimitives).
class HostExecutor
{
public:
  template <typename T>
  using Array = std::vector<T>;

  template <typename T>
  Array<T>& Get(const std::string& name, std::size_t n)
  {
    auto& slot = this->Pool<T>()[name];
    this->Allocations += mtMatrixTreeBuilder::Fit(slot, n);
    return slot;
  }

  template <typename T>
  Array<T>& Existing(const std::string& name)
  {
    return this->Pool<T>()[name];
  }

  template <typename T>
  void Fill(Array<T>& a, T value, std::size_t n)
  {
    std::fill(a.begin(), a.begin() + n, value);
  }

  template <typename T>
  void Upload(Array<T>& a, const std::vector<T>& data)
  {
    std::copy(data.begin(), data.end(), a.begin());
  }

  // The geometry as the passes read it: the host reads the caller's array itself.
  template <typename T>
  Array<T>& Geometry(std::vector<T>& data)
  {
    return data;
  }

  template <typename T>
  void Download(const Array<T>& a, std::size_t n, std::vector<T>& out)
  {
    out.assign(a.begin(), a.begin() + n);
  }

  template <typename T>
  T Read(const Array<T>& a, std::size_t i)
  {
    return a[i];
  }

  template <typename Pass, typename... Args>
  void Run(std::size_t n, Args&... args)
  {
    if (n == 0)
    {
      return;
    }
    vtkSMPTools::For(0, static_cast<vtkIdType>(n),
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          Pass::Host(static_cast<mt_i64>(i), HostArgument(args)...);
        }
      });
  }

  mt_u64 Scan(Array<mt_u32>& in, Array<mt_u32>& out, std::size_t n)
  {
    const mt_u64 total = mtHostExclusiveScan(in.data(), out.data(), n);
    if (total > std::numeric_limits<mt_u32>::max())
    {
      throw std::runtime_error("the matrix tree build counts more than 2^32 - 1 items at once");
    }
    return total;
  }

  std::size_t Compact(Array<mt_u32>& flags, Array<mt_u32>& out, std::size_t n)
  {
    return mtHostCompact(flags.data(), out.data(), n);
  }

  void Sort(Array<mt_u64>& keys, Array<mt_u32>& values, std::size_t n, int bits)
  {
    if (this->ScratchKeys.size() < n)
    {
      ++this->Allocations;
      const std::size_t size = mtMatrixTreeBuilder::GrownCapacity(n);
      this->ScratchKeys = Array<mt_u64>();
      this->ScratchKeys.reserve(size);
      mtMatrixTreeBuilder::TouchInParallel(this->ScratchKeys.data(), sizeof(mt_u64) * size);
      this->ScratchKeys.resize(size);
      this->ScratchValues = Array<mt_u32>();
      this->ScratchValues.reserve(size);
      mtMatrixTreeBuilder::TouchInParallel(this->ScratchValues.data(), sizeof(mt_u32) * size);
      this->ScratchValues.resize(size);
    }
    mtHostRadixSort(
      keys.data(), values.data(), this->ScratchKeys.data(), this->ScratchValues.data(), n, bits);
  }

  void Finish() {}

  int Allocations = 0;

private:
  std::vector<mt_u64> ScratchKeys;
  std::vector<mt_u32> ScratchValues;

  template <typename T>
  static T* HostArgument(Array<T>& a)
  {
    return a.data();
  }
  template <typename T,
    typename = std::enable_if_t<!std::is_class<T>::value ||
      std::is_same<std::remove_const_t<T>, mt::f64::mtTreeLevel>::value ||
      std::is_same<std::remove_const_t<T>, mt::f64::mtMembership>::value>>
  static T HostArgument(T& value)
  {
    return value;
  }

  template <typename T>
  std::map<std::string, std::vector<T>>& Pool()
  {
    return std::get<std::map<std::string, std::vector<T>>>(this->Pools);
  }
  // The working arrays by name, one map per item type.
  std::tuple<std::map<std::string, std::vector<mt_u8>>, std::map<std::string, std::vector<mt_u32>>,
    std::map<std::string, std::vector<mt_i32>>, std::map<std::string, std::vector<mt_u64>>,
    std::map<std::string, std::vector<double>>, std::map<std::string, std::vector<float>>>
    Pools;
};

//==============================================================================
// Device executor: cl::Buffer arrays, one kernel per pass, mtOpenCLPrimitives.
template <typename T>
struct DeviceArray
{
  cl::Buffer Buffer;
  std::size_t Capacity = 0;
  std::size_t Size = 0;
};

class DeviceExecutor
{
public:
  template <typename T>
  using Array = DeviceArray<T>;

  DeviceExecutor(mtOpenCLDevice& device, bool useFloat64)
    : Device(device)
    , Primitives(device)
    , Program(device.GetSharedProgram("mtBuild", mtBuildSource, useFloat64))
  {
  }

  template <typename T>
  Array<T>& Get(const std::string& name, std::size_t n)
  {
    auto& slot = this->Pool<T>()[name];
    if (slot.Capacity < n || slot.Capacity == 0)
    {
      ++this->Allocations;
      slot.Capacity = mtMatrixTreeBuilder::GrownCapacity(n);
      slot.Buffer =
        cl::Buffer(this->Device.Context(), CL_MEM_READ_WRITE, sizeof(T) * slot.Capacity);
    }
    slot.Size = n;
    return slot;
  }

  template <typename T>
  Array<T>& Existing(const std::string& name)
  {
    return this->Pool<T>()[name];
  }

  template <typename T>
  void Fill(Array<T>& a, T value, std::size_t n)
  {
    if (n > 0)
    {
      this->Device.Queue().enqueueFillBuffer(a.Buffer, value, 0, sizeof(T) * n);
    }
  }

  template <typename T>
  void Upload(Array<T>& a, const std::vector<T>& data)
  {
    if (!data.empty())
    {
      this->Device.Queue().enqueueWriteBuffer(
        a.Buffer, CL_TRUE, 0, sizeof(T) * data.size(), data.data());
    }
  }

  // The geometry as the passes read it: a device copy.
  template <typename T>
  Array<T>& Geometry(std::vector<T>& data)
  {
    Array<T>& a = this->Get<T>("geometry", data.size());
    this->Upload(a, data);
    return a;
  }

  template <typename T>
  void Download(const Array<T>& a, std::size_t n, std::vector<T>& out)
  {
    out.resize(n);
    if (n > 0)
    {
      this->Device.Queue().enqueueReadBuffer(a.Buffer, CL_TRUE, 0, sizeof(T) * n, out.data());
    }
  }

  template <typename T>
  T Read(const Array<T>& a, std::size_t i)
  {
    T value;
    this->Device.Queue().enqueueReadBuffer(a.Buffer, CL_TRUE, sizeof(T) * i, sizeof(T), &value);
    return value;
  }

  template <typename Pass, typename... Args>
  void Run(std::size_t n, Args&... args)
  {
    if (n == 0)
    {
      return;
    }
    auto it = this->Kernels.find(Pass::Kernel);
    if (it == this->Kernels.end())
    {
      it = this->Kernels.emplace(Pass::Kernel, cl::Kernel(this->Program, Pass::Kernel)).first;
    }
    cl::Kernel& kernel = it->second;
    cl_uint index = 0;
    (this->SetArgument(kernel, index++, args), ...);
    kernel.setArg(index, static_cast<cl_long>(n));
    this->Device.Launch(kernel, n);
  }

  mt_u64 Scan(Array<mt_u32>& in, Array<mt_u32>& out, std::size_t n)
  {
    return n == 0 ? 0 : this->Primitives.ExclusiveScan(in.Buffer, out.Buffer, n);
  }

  std::size_t Compact(Array<mt_u32>& flags, Array<mt_u32>& out, std::size_t n)
  {
    return n == 0 ? 0 : this->Primitives.Compact(flags.Buffer, out.Buffer, n);
  }

  void Sort(Array<mt_u64>& keys, Array<mt_u32>& values, std::size_t n, int bits)
  {
    if (n > 1)
    {
      this->Primitives.SortPairs64(keys.Buffer, values.Buffer, n, bits);
    }
  }

  void Finish() { this->Device.Queue().finish(); }

  // The first n items of `from` into `to` from item `offset` on, on the device.
  template <typename T>
  void CopyInto(const Array<T>& from, std::size_t n, const cl::Buffer& to, std::size_t offset)
  {
    if (n > 0)
    {
      this->Device.Queue().enqueueCopyBuffer(from.Buffer, to, 0, sizeof(T) * offset, sizeof(T) * n);
    }
  }

  mtOpenCLDevice& GetDevice() { return this->Device; }

  int Allocations = 0;

private:
  template <typename T>
  void SetArgument(cl::Kernel& kernel, cl_uint index, Array<T>& a)
  {
    kernel.setArg(index, a.Buffer);
  }
  template <typename T>
  void SetArgument(cl::Kernel& kernel, cl_uint index, T& value)
  {
    kernel.setArg(index, sizeof(T), &value);
  }

  template <typename T>
  std::map<std::string, DeviceArray<T>>& Pool()
  {
    return std::get<std::map<std::string, DeviceArray<T>>>(this->Pools);
  }

  mtOpenCLDevice& Device;
  mtOpenCLPrimitives Primitives;
  cl::Program Program;
  std::map<std::string, cl::Kernel> Kernels;
  // The working arrays by name, one map per item type.
  std::tuple<std::map<std::string, DeviceArray<mt_u8>>, std::map<std::string, DeviceArray<mt_u32>>,
    std::map<std::string, DeviceArray<mt_i32>>, std::map<std::string, DeviceArray<mt_u64>>,
    std::map<std::string, DeviceArray<double>>, std::map<std::string, DeviceArray<float>>>
    Pools;
};

} // namespace build
} // namespace mt

#endif
