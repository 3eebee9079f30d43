/*=============================================================================
  The matrix tree build

  The poster builds a tree in nine data-parallel steps at a target level. We run them once at a
  start level chosen from the input's density (ChooseStartLevel), then level by level below it,
  each level only over the nodes still being split, which gives adaptive depth:

   1. Level properties: the grids of all levels (host, mtMatrixTreeLayout); per node its index,
      the counts of its ancestors and its box (mtPassKeyNodes at the start level; the parents
      write them for their children, mtPassEmitChildren).
   2. Start level, per primitive: the cells that list it (mtPassCountStart: its bounds' cells,
      separating axes where they straddle cells; membership: mtMembership). Below it, per node
      being split: the children that list each of its pairs' primitive (mtPassChildMasks).
   3. Scan the counts: where each primitive, or each node's children, write their pairs.
   6. Emit the pairs: start level (key, primitive), mtPassEmitStart; below it each node writes
      its children's pairs child after child, its primitives in order (mtPassEmitChildren).
   7. Start level only: sort the pairs by key, a stable radix sort over the significant bits,
      so a leaf lists its primitives in leaf order. Below it the pairs come out grouped by
      node already: no sort.
   8. Start level: where the key changes a node begins (keys, first pair, count); the levels
      above it are the ancestors of its nodes (mtPassAncestorKeys, sorted and made unique), all
      inner nodes.
   4. The encoder, per level: the nodes' keys (mtPassNodeKeys) sorted, blocks and directory
      tables marked where the key prefixes that name them change and the marks scanned (every
      allocated block or table gets its index; with directories that are themselves sparse the
      prefixes of the sorted keys give the poster's marks without a dense mark array).
   5. Write the indirection: each block's and table's index into the directory entry or table
      slot above it (mtPassWriteDirectory), each node's slot in its block (mtPassSlots), back to
      the node's own order (mtPassScatterSlots).
   9. Decide, per node, leaf or split (mtShouldSplit: over the budget, below the maximum
      height, and still reducing the count), and write the entries: a leaf's index and its
      items, or MT_NODE_INNER ("mark parents as non-null"); general kd-trees choose the split
      position of every node being split (mtPassChooseSplit).

  The subdivision (steps 1-3, 6-9) knows nodes by index and never the block-sparse layout; the
  encoder (steps 4-5) is the only code that does. The step numbers in mtBuildTimes are the
  poster's. Every pass is a per-item function of mtSharedBuild.h run by an executor:
  HostExecutor runs it in a vtkSMPTools loop (its scans, compaction and sort are
  mtHostPrimitives), DeviceExecutor as the matching kernel of Kernels/mtBuild.cl. The pipeline
  below is written once for both.

  Sizes: pairs and primitives are 32-bit (a build of more than 2^32 pairs reports an error);
  keys are 64-bit and sorted over their significant bits only.
=============================================================================*/
#include "mtMatrixTreeBuilder.h"

#include "mtBuildSource.h"
#include "mtHostPrimitives.h"
#include "mtMatrixTreeDevice.h"
#include "mtOpenCL.h"
#include "mtOpenCLPrimitives.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace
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
  typename Types<Real>::Level out;
  std::memset(&out, 0, sizeof(out));
  for (int a = 0; a < 3; ++a)
  {
    out.Grid.CellSize[a] = static_cast<Real>(in.Grid.CellSize[a]);
    out.Grid.InvCellSize[a] = static_cast<Real>(in.Grid.InvCellSize[a]);
    out.Grid.Dims[a] = in.Grid.Dims[a];
    out.Grid.Depth[a] = in.Grid.Depth[a];
    out.BlockDims[a] = in.BlockDims[a];
    out.TopDims[a] = in.TopDims[a];
  }
  out.TopOffset = in.TopOffset;
  out.DirectoryDepth = in.DirectoryDepth;
  out.SplitAxis = in.SplitAxis;
  return out;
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
    if (slot.capacity() < n)
    {
      ++this->Allocations;
      slot.reserve(mtMatrixTreeBuilder::GrownCapacity(n));
    }
    slot.resize(n);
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
      this->ScratchKeys.resize(mtMatrixTreeBuilder::GrownCapacity(n));
      this->ScratchValues.resize(mtMatrixTreeBuilder::GrownCapacity(n));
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
  std::map<std::string, std::vector<T>>& Pool();
  std::map<std::string, std::vector<mt_u8>> PoolU8;
  std::map<std::string, std::vector<mt_u32>> PoolU32;
  std::map<std::string, std::vector<mt_i32>> PoolI32;
  std::map<std::string, std::vector<mt_u64>> PoolU64;
  std::map<std::string, std::vector<double>> PoolReal;
  std::map<std::string, std::vector<float>> PoolFloat;
};

template <>
std::map<std::string, std::vector<mt_u8>>& HostExecutor::Pool<mt_u8>()
{
  return this->PoolU8;
}
template <>
std::map<std::string, std::vector<mt_u32>>& HostExecutor::Pool<mt_u32>()
{
  return this->PoolU32;
}
template <>
std::map<std::string, std::vector<mt_i32>>& HostExecutor::Pool<mt_i32>()
{
  return this->PoolI32;
}
template <>
std::map<std::string, std::vector<mt_u64>>& HostExecutor::Pool<mt_u64>()
{
  return this->PoolU64;
}
template <>
std::map<std::string, std::vector<double>>& HostExecutor::Pool<double>()
{
  return this->PoolReal;
}
template <>
std::map<std::string, std::vector<float>>& HostExecutor::Pool<float>()
{
  return this->PoolFloat;
}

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
    int unused[] = { (this->SetArgument(kernel, index++, args), 0)... };
    (void)unused;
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
  std::map<std::string, DeviceArray<T>>& Pool();

  mtOpenCLDevice& Device;
  mtOpenCLPrimitives Primitives;
  cl::Program Program;
  std::map<std::string, cl::Kernel> Kernels;
  std::map<std::string, DeviceArray<mt_u8>> PoolU8;
  std::map<std::string, DeviceArray<mt_u32>> PoolU32;
  std::map<std::string, DeviceArray<mt_i32>> PoolI32;
  std::map<std::string, DeviceArray<mt_u64>> PoolU64;
  std::map<std::string, DeviceArray<double>> PoolDouble;
  std::map<std::string, DeviceArray<float>> PoolFloat;
};

template <>
std::map<std::string, DeviceArray<mt_u8>>& DeviceExecutor::Pool<mt_u8>()
{
  return this->PoolU8;
}
template <>
std::map<std::string, DeviceArray<mt_u32>>& DeviceExecutor::Pool<mt_u32>()
{
  return this->PoolU32;
}
template <>
std::map<std::string, DeviceArray<mt_i32>>& DeviceExecutor::Pool<mt_i32>()
{
  return this->PoolI32;
}
template <>
std::map<std::string, DeviceArray<mt_u64>>& DeviceExecutor::Pool<mt_u64>()
{
  return this->PoolU64;
}
template <>
std::map<std::string, DeviceArray<double>>& DeviceExecutor::Pool<double>()
{
  return this->PoolDouble;
}
template <>
std::map<std::string, DeviceArray<float>>& DeviceExecutor::Pool<float>()
{
  return this->PoolFloat;
}

//==============================================================================
// The pipeline, written once for both executors.
template <typename Executor, typename Real>
class Pipeline
{
public:
  using Level = typename Types<Real>::Level;
  using Membership = typename Types<Real>::Membership;
  template <typename T>
  using Array = typename Executor::template Array<T>;

  Pipeline(
    Executor& executor, mtMatrixTree& tree, const mtMatrixTreeSettings& settings, int startLevel)
    : X(executor)
    , Tree(tree)
    , Settings(settings)
    , StartLevel(startLevel)
  {
  }

  // `geometry`: local coordinates; `ranks`: each primitive's place in leaf order (empty: its
  // own index).
  void Run(std::vector<Real>& geometry, const std::vector<mt_u32>& ranks)
  {
    const auto start = Clock::now();
    const int n = this->Tree.VerticesPerPrimitive;
    const std::size_t primitives = this->Tree.NumberOfPrimitives;
    const int b = this->Tree.BlockBits;
    const int s = this->Tree.SuperBits;
    const int height = this->Tree.GetHeight();
    const int window = this->Tree.Kind == MT_OCTREE ? 1 : 3;
    const mt_u32 budget = static_cast<mt_u32>(this->Tree.LeafBudget);
    const int kind = this->Tree.Kind;
    const bool floatBuild = std::is_same<Real, float>::value;

    auto time = [&](int step, auto&& work)
    {
      const auto t0 = Clock::now();
      work();
      this->X.Finish();
      this->Tree.Times.Step[step - 1] += std::chrono::duration<double>(Clock::now() - t0).count();
    };

    Array<mt_u32>& leafRanks =
      this->X.template Get<mt_u32>("ranks", std::max<std::size_t>(1, ranks.size()));
    int ranked = ranks.empty() ? 0 : 1;
    const auto t0 = Clock::now();
    Array<Real>& geo = this->X.Geometry(geometry);
    this->X.Upload(leafRanks, ranks);
    this->Tree.Times.Upload = std::chrono::duration<double>(Clock::now() - t0).count();

    // The start level: the cells each primitive meets, as (key, primitive) pairs sorted by key.
    const int l0 = this->StartLevel;
    Level startLevel;
    Membership m;
    time(1,
      [&]
      {
        this->AssignTopOffsets();
        startLevel = ConvertLevel<Real>(this->Tree.Levels[l0]);
        m = this->LevelMembership(l0, floatBuild);
      });
    int cur = 0; // the arrays of the current level are "<name>.<cur>", of the next "<name>.<1-cur>"
    Array<mt_u32>& counts = this->X.template Get<mt_u32>("counts", primitives);
    Array<mt_u32>& offsets = this->X.template Get<mt_u32>("offsets", primitives);
    time(2,
      [&]
      {
        this->X.template Run<PassCountStart>(
          primitives, startLevel, geo, n, m, leafRanks, ranked, counts);
      });
    mt_u64 pairs = 0;
    time(3, [&] { pairs = this->X.Scan(counts, offsets, primitives); });
    this->CheckPairs(pairs, l0);
    Array<mt_u64>& keys = this->X.template Get<mt_u64>("startKeys", pairs);
    Array<mt_u32>* values = &this->X.template Get<mt_u32>(Name("pairs", cur), pairs);
    time(6,
      [&]
      {
        this->X.template Run<PassEmitStart>(
          primitives, startLevel, geo, n, m, leafRanks, ranked, b, s, offsets, keys, *values);
      });
    time(7, [&] { this->X.Sort(keys, *values, pairs, this->KeyBits(l0)); });
    std::size_t nodes = this->MakeNodes(cur, keys, pairs);

    // The levels above the start level: the ancestors of its nodes, all inner nodes.
    Array<mt_u64>& startNodeKeys = this->X.template Get<mt_u64>("startNodeKeys", nodes);
    {
      Array<mt_i32>& index = this->X.template Get<mt_i32>(Name("index", cur), 3 * nodes);
      Array<mt_u32>& history = this->X.template Get<mt_u32>(Name("history", cur), 3 * nodes);
      Array<Real>& boxes = this->X.template Get<Real>(Name("boxes", cur), 6 * nodes);
      time(1,
        [&]
        {
          this->X.template Run<PassKeyNodes>(
            nodes, startLevel, startNodeKeys, b, s, index, history, boxes);
        });
      for (int l = 0; l < l0; ++l)
      {
        this->EncodeAncestors(l, l0, index, nodes);
      }
      Array<mt_i32>& slots = this->X.template Get<mt_i32>(Name("slots", cur), nodes);
      this->Allocate(l0, startNodeKeys, nodes, slots);
    }

    for (int l = l0;; ++l)
    {
      Level level = ConvertLevel<Real>(this->Tree.Levels[l]);
      Array<mt_u32>& nodeCounts = this->X.template Get<mt_u32>(Name("counts", cur), nodes);
      Array<mt_u32>& history = this->X.template Get<mt_u32>(Name("history", cur), 3 * nodes);
      Array<mt_u32>& first = this->X.template Get<mt_u32>(Name("first", cur), nodes);
      Array<mt_i32>& index = this->X.template Get<mt_i32>(Name("index", cur), 3 * nodes);
      Array<mt_i32>& slots = this->X.template Get<mt_i32>(Name("slots", cur), nodes);
      Array<Real>& boxes = this->X.template Get<Real>(Name("boxes", cur), 6 * nodes);
      Array<mt_u32>& split = this->X.template Get<mt_u32>("split", nodes);
      Array<mt_u32>& leafFlags = this->X.template Get<mt_u32>("leafFlags", nodes);
      Array<mt_u32>& leafSizes = this->X.template Get<mt_u32>("leafSizes", nodes);
      Array<mt_u32>& leafScan = this->X.template Get<mt_u32>("leafScan", nodes);
      Array<mt_u32>& itemScan = this->X.template Get<mt_u32>("itemScan", nodes);
      Array<Real>& nodeSplits = this->X.template Get<Real>("nodeSplits", nodes);

      // Step 9: leaf or split, then the entries.
      mt_u64 leaves = 0, items = 0;
      time(9,
        [&]
        {
          this->X.template Run<PassClassify>(
            nodes, nodeCounts, history, l, window, budget, height, split, leafFlags, leafSizes);
          leaves = this->X.Scan(leafFlags, leafScan, nodes);
          items = this->X.Scan(leafSizes, itemScan, nodes);
        });
      Array<mt_i32>& levelNodes = this->X.template Existing<mt_i32>(Name("out.nodes", l));
      Array<float>& levelSplits = this->X.template Existing<float>(Name("out.splits", l));
      Array<mt_i32>& leafStart = this->X.template Get<mt_i32>(Name("out.leafStart", l), leaves);
      Array<mt_i32>& leafItems = this->X.template Get<mt_i32>(Name("out.leafItems", l), items);
      this->LevelLeaves.push_back(static_cast<std::size_t>(leaves));
      this->LevelItems.push_back(static_cast<std::size_t>(items));
      time(9,
        [&]
        {
          if (kind == MT_GENERAL_KD_TREE)
          {
            this->X.template Run<PassChooseSplit>(nodes, level, geo, n, split, first, nodeCounts,
              *values, boxes, slots, nodeSplits, levelSplits);
          }
          const mt_i32 leafBase = static_cast<mt_i32>(this->TotalLeaves);
          const mt_i32 itemBase = static_cast<mt_i32>(this->TotalItems);
          this->X.template Run<PassWriteNodes>(nodes, split, leafScan, itemScan, first, nodeCounts,
            *values, slots, leafBase, itemBase, levelNodes, leafStart, leafItems);
        });
      this->TotalLeaves += leaves;
      this->TotalItems += items;
      if (leaves == nodes || l == height)
      {
        this->Finalize(l + 1);
        break;
      }

      // Step 2: for the pairs of the nodes being split, the children that list their primitive.
      const int nxt = 1 - cur;
      Level child = ConvertLevel<Real>(this->Tree.Levels[l + 1]);
      const Membership childMembership = this->LevelMembership(l + 1, floatBuild);
      Array<mt_u8>& masks = this->X.template Get<mt_u8>("masks", pairs);
      Array<mt_u32>& childPairs = this->X.template Get<mt_u32>("childPairs", nodes);
      Array<mt_u32>& childNodes = this->X.template Get<mt_u32>("childNodes", nodes);
      Array<mt_u32>& childPairOffsets = this->X.template Get<mt_u32>("childPairOffsets", nodes);
      Array<mt_u32>& childNodeOffsets = this->X.template Get<mt_u32>("childNodeOffsets", nodes);
      time(2,
        [&]
        {
          this->X.template Run<PassChildMasks>(nodes, level, child, kind, geo, n, childMembership,
            split, index, boxes, nodeSplits, first, nodeCounts, *values, masks, childPairs,
            childNodes);
        });
      mt_u64 nextPairs = 0, nextNodes = 0;
      time(3,
        [&]
        {
          nextPairs = this->X.Scan(childPairs, childPairOffsets, nodes);
          nextNodes = this->X.Scan(childNodes, childNodeOffsets, nodes);
        });
      this->CheckPairs(nextPairs, l + 1);
      // Step 6: the children, with their pairs in order (no sort: see mtSharedBuild.h).
      const std::size_t childCount = static_cast<std::size_t>(nextNodes);
      Array<mt_u32>& outPairs = this->X.template Get<mt_u32>(Name("pairs", nxt), nextPairs);
      Array<mt_i32>& outIndex = this->X.template Get<mt_i32>(Name("index", nxt), 3 * childCount);
      Array<mt_u32>& outFirst = this->X.template Get<mt_u32>(Name("first", nxt), childCount);
      Array<mt_u32>& outCounts = this->X.template Get<mt_u32>(Name("counts", nxt), childCount);
      Array<mt_u32>& outHistory =
        this->X.template Get<mt_u32>(Name("history", nxt), 3 * childCount);
      Array<Real>& outBoxes = this->X.template Get<Real>(Name("boxes", nxt), 6 * childCount);
      time(6,
        [&]
        {
          this->X.template Run<PassEmitChildren>(nodes, level, child, kind, split, index, boxes,
            nodeSplits, first, nodeCounts, history, *values, masks, childPairOffsets,
            childNodeOffsets, outIndex, outFirst, outCounts, outHistory, outBoxes, outPairs);
        });
      this->EncodeLevel(
        l + 1, outIndex, childCount, this->X.template Get<mt_i32>(Name("slots", nxt), childCount));
      cur = nxt;
      values = &outPairs;
      pairs = nextPairs;
      nodes = childCount;
    }
    this->Tree.Times.Total = std::chrono::duration<double>(Clock::now() - start).count();
  }

private:
  static std::string Name(const char* base, int index)
  {
    return std::string(base) + "." + std::to_string(index);
  }

  void CheckPairs(mt_u64 pairs, int level)
  {
    if (pairs >= std::numeric_limits<mt_u32>::max())
    {
      throw std::runtime_error("the matrix tree build needs " + std::to_string(pairs) +
        " (node, primitive) pairs at one level, more than 2^32 - 1; lower MaxHeight or raise "
        "the leaf budget");
    }
    // A leaf budget below the number of cells that meet at a point (around a vertex of the
    // mesh, say) cannot be met by splitting: the nodes there split to the maximum height and
    // the pairs multiply by up to 8 per level until memory runs out. Listing every primitive
    // more than 256 times over is far beyond any useful tree (meshes here: 1 to 9 times).
    const mt_u64 primitives = this->Tree.NumberOfPrimitives;
    if (pairs > 256 * primitives + (mt_u64(1) << 20))
    {
      throw std::runtime_error("the matrix tree would list its " + std::to_string(primitives) +
        " primitives " + std::to_string(pairs / std::max<mt_u64>(primitives, 1)) +
        " times over at level " + std::to_string(level) + " (leaf budget " +
        std::to_string(this->Tree.LeafBudget) + ", maximum height " +
        std::to_string(this->Tree.MaxHeight) +
        "): more cells meet at a point than the leaf budget allows. Raise the leaf budget or "
        "lower the maximum height");
    }
  }

  Membership LevelMembership(int l, bool floatBuild) const
  {
    const mtMatrixTreeBuilder::MembershipRule rule =
      mtMatrixTreeBuilder::LevelMembership(this->Tree, l, this->Settings, floatBuild);
    Membership m;
    m.Margin = static_cast<Real>(rule.Margin);
    m.Pad = static_cast<Real>(rule.Pad);
    m.Open = rule.Open ? 1 : 0;
    m.Pad0 = 0;
    return m;
  }

  // Significant bits of the level's keys.
  int KeyBits(int l) const
  {
    const auto& L = this->Tree.Levels[l];
    const double top = static_cast<double>(L.TopDims[0]) * L.TopDims[1] * L.TopDims[2];
    int bits = 0;
    while (std::ldexp(1.0, bits) < top)
    {
      ++bits;
    }
    return bits + 3 * this->Tree.SuperBits * (L.DirectoryDepth - 1) + 3 * this->Tree.BlockBits;
  }

  void AssignTopOffsets()
  {
    mt_i32 offset = 0;
    for (auto& level : this->Tree.Levels)
    {
      level.TopOffset = offset;
      offset += level.TopDims[0] * level.TopDims[1] * level.TopDims[2];
    }
  }

  // Step 8: the nodes of the start level from its sorted pairs (keys into "startNodeKeys").
  std::size_t MakeNodes(int set, Array<mt_u64>& keys, mt_u64 pairs)
  {
    const auto t0 = Clock::now();
    Array<mt_u32>& flags = this->X.template Get<mt_u32>("pairFlags", pairs);
    Array<mt_u32>& scan = this->X.template Get<mt_u32>("pairScan", pairs);
    int shift = 0;
    this->X.template Run<PassSegmentFlags>(pairs, keys, shift, flags);
    const std::size_t nodes = static_cast<std::size_t>(this->X.Scan(flags, scan, pairs));
    Array<mt_u32>& first = this->X.template Get<mt_u32>(Name("first", set), nodes);
    Array<mt_u64>& nodeKeys = this->X.template Get<mt_u64>("startNodeKeys", nodes);
    Array<mt_u32>& counts = this->X.template Get<mt_u32>(Name("counts", set), nodes);
    this->X.template Run<PassSegmentStarts>(pairs, flags, scan, keys, first, nodeKeys);
    mt_i64 numNodes = static_cast<mt_i64>(nodes);
    mt_u32 numPairs = static_cast<mt_u32>(pairs);
    this->X.template Run<PassNodeCounts>(nodes, first, numNodes, numPairs, counts);
    this->X.Finish();
    this->Tree.Times.Step[7] += std::chrono::duration<double>(Clock::now() - t0).count();
    return nodes;
  }

  // The encoder: the blocks of level l for its nodes (their indices in any order), and each
  // node's slot.
  void EncodeLevel(int l, Array<mt_i32>& index, std::size_t nodes, Array<mt_i32>& slots)
  {
    const int b = this->Tree.BlockBits;
    const int s = this->Tree.SuperBits;
    Level level = ConvertLevel<Real>(this->Tree.Levels[l]);
    Array<mt_u64>& keys = this->X.template Get<mt_u64>("encodeKeys", nodes);
    Array<mt_u32>& order = this->X.template Get<mt_u32>("encodeOrder", nodes);
    Array<mt_i32>& sortedSlots = this->X.template Get<mt_i32>("encodeSlots", nodes);
    const auto t0 = Clock::now();
    this->X.template Run<PassNodeKeys>(nodes, level, index, b, s, keys, order);
    this->X.Sort(keys, order, nodes, this->KeyBits(l));
    this->X.Finish();
    this->Tree.Times.Step[6] += std::chrono::duration<double>(Clock::now() - t0).count();
    this->Allocate(l, keys, nodes, sortedSlots);
    this->X.template Run<PassScatterSlots>(nodes, order, sortedSlots, slots);
  }

  // The encoder for a level above the start level: its nodes are the ancestors of the start
  // level's nodes (`index`), all inner.
  void EncodeAncestors(int l, int startLevel, Array<mt_i32>& index, std::size_t startNodes)
  {
    const int b = this->Tree.BlockBits;
    const int s = this->Tree.SuperBits;
    Level level = ConvertLevel<Real>(this->Tree.Levels[startLevel]);
    Level ancestor = ConvertLevel<Real>(this->Tree.Levels[l]);
    Array<mt_u64>& keys = this->X.template Get<mt_u64>("encodeKeys", startNodes);
    Array<mt_u32>& order = this->X.template Get<mt_u32>("encodeOrder", startNodes);
    Array<mt_u32>& flags = this->X.template Get<mt_u32>("pairFlags", startNodes);
    Array<mt_u32>& scan = this->X.template Get<mt_u32>("pairScan", startNodes);
    this->X.template Run<PassAncestorKeys>(startNodes, level, ancestor, index, b, s, keys, order);
    this->X.Sort(keys, order, startNodes, this->KeyBits(l));
    int shift = 0;
    this->X.template Run<PassSegmentFlags>(startNodes, keys, shift, flags);
    const std::size_t nodes = static_cast<std::size_t>(this->X.Scan(flags, scan, startNodes));
    Array<mt_u64>& unique = this->X.template Get<mt_u64>("ancestorKeys", nodes);
    this->X.template Run<PassUniqueKeys>(startNodes, keys, flags, scan, unique);
    Array<mt_i32>& slots = this->X.template Get<mt_i32>("ancestorSlots", nodes);
    this->Allocate(l, unique, nodes, slots);
    Array<mt_i32>& levelNodes = this->X.template Existing<mt_i32>(Name("out.nodes", l));
    this->X.template Run<PassWriteInner>(nodes, slots, levelNodes);
    this->LevelLeaves.push_back(0);
    this->LevelItems.push_back(0);
  }

  // Steps 4 and 5: blocks and directory tables of level l for its nodes' sorted keys, the
  // directory, and the nodes' slots (in the keys' order).
  void Allocate(int l, Array<mt_u64>& nodeKeys, std::size_t nodes, Array<mt_i32>& slots)
  {
    const int b = this->Tree.BlockBits;
    const int s = this->Tree.SuperBits;
    Level level = ConvertLevel<Real>(this->Tree.Levels[l]);
    const int depthCount = level.DirectoryDepth;
    std::vector<Array<mt_u32>*> flags(depthCount), units(depthCount);
    std::vector<std::size_t> counts(depthCount);
    auto t0 = Clock::now();
    for (int depth = 0; depth < depthCount; ++depth)
    {
      flags[depth] = &this->X.template Get<mt_u32>(Name("unitFlags", depth), nodes);
      Array<mt_u32>& scan = this->X.template Get<mt_u32>(Name("unitScan", depth), nodes);
      units[depth] = &this->X.template Get<mt_u32>(Name("unitIndex", depth), nodes);
      int shift = 3 * b + 3 * s * depth;
      this->X.template Run<PassSegmentFlags>(nodes, nodeKeys, shift, *flags[depth]);
      counts[depth] = static_cast<std::size_t>(this->X.Scan(*flags[depth], scan, nodes));
      this->X.template Run<PassSegmentIndex>(nodes, *flags[depth], scan, *units[depth]);
    }
    this->X.Finish();
    this->Tree.Times.Step[3] += std::chrono::duration<double>(Clock::now() - t0).count();

    t0 = Clock::now();
    const std::size_t topEntries =
      static_cast<std::size_t>(level.TopDims[0]) * level.TopDims[1] * level.TopDims[2];
    std::size_t tables = 0;
    std::vector<std::size_t> localBase(depthCount + 1, 0);
    for (int depth = 1; depth < depthCount; ++depth)
    {
      localBase[depth] = tables;
      tables += counts[depth];
    }
    const std::size_t blocks = counts[0];
    if (this->TotalBlocks + blocks >= (std::size_t(1) << (31 - 3 * b)))
    {
      throw std::runtime_error("the matrix tree needs more than 2^31 node entries");
    }
    Array<mt_i32>& directory = this->X.template Get<mt_i32>(Name("out.directory", l), topEntries);
    Array<mt_i32>& levelTables =
      this->X.template Get<mt_i32>(Name("out.tables", l), tables << (3 * s));
    Array<mt_i32>& levelNodes =
      this->X.template Get<mt_i32>(Name("out.nodes", l), blocks << (3 * b));
    Array<float>& levelSplits = this->X.template Get<float>(
      Name("out.splits", l), this->Tree.Kind == MT_GENERAL_KD_TREE ? blocks << (3 * b) : 0);
    this->X.Fill(directory, mt_i32(-1), topEntries);
    this->X.Fill(levelTables, mt_i32(-1), tables << (3 * s));
    this->X.Fill(levelNodes, mt_i32(MT_NODE_ABSENT), blocks << (3 * b));
    if (this->Tree.Kind == MT_GENERAL_KD_TREE)
    {
      this->X.Fill(levelSplits, 0.0f, blocks << (3 * b));
    }
    for (int depth = 0; depth < depthCount; ++depth)
    {
      const mt_i32 unitBase = depth == 0
        ? static_cast<mt_i32>(this->TotalBlocks)
        : static_cast<mt_i32>(this->TotalTables + localBase[depth]);
      const mt_i32 parentLocalBase = static_cast<mt_i32>(localBase[depth + 1]);
      Array<mt_u32>& parentIndex = depth + 1 < depthCount ? *units[depth + 1] : *units[depth];
      int d = depth;
      this->X.template Run<PassWriteDirectory>(nodes, level, nodeKeys, d, *flags[depth],
        *units[depth], parentIndex, unitBase, parentLocalBase, b, s, directory, levelTables);
    }
    int blockBits = b;
    this->X.template Run<PassSlots>(nodes, nodeKeys, *units[0], blockBits, slots);
    this->X.Finish();
    this->Tree.Times.Step[4] += std::chrono::duration<double>(Clock::now() - t0).count();

    this->LevelBlocks.push_back(blocks);
    this->LevelTables.push_back(tables);
    this->LevelTop.push_back(topEntries);
    this->TotalBlocks += blocks;
    this->TotalTables += tables;
  }

  // How many items of tree buffer `buffer` (its MT_TREE_BUFFERS argument name: the passes write
  // level l's part as "out.<buffer>" l) level l has.
  std::size_t LevelPart(const std::string& buffer, int l) const
  {
    const std::size_t entries = this->LevelBlocks[l] << (3 * this->Tree.BlockBits);
    if (buffer == "directory")
    {
      return this->LevelTop[l];
    }
    if (buffer == "tables")
    {
      return this->LevelTables[l] << (3 * this->Tree.SuperBits);
    }
    if (buffer == "nodes")
    {
      return entries;
    }
    if (buffer == "splits")
    {
      return this->Tree.Kind == MT_GENERAL_KD_TREE ? entries : 0;
    }
    return buffer == "leafStart" ? this->LevelLeaves[l] : this->LevelItems[l];
  }

  // The per-level parts of every tree buffer, one after the other: downloaded into the tree's
  // host arrays, or (LeaveOnDevice) copied on the device into the buffers of a device copy of
  // the tree, which the tree keeps (its host arrays stay empty until a host query needs them:
  // mtMatrixTree::EnsureOnHost). LeafStart ends with the total of leaf items.
  void Finalize(int levels)
  {
    const auto t0 = Clock::now();
    // Levels that were never reached do not exist in the tree.
    this->Tree.Levels.resize(levels);
    if (!this->Tree.Levels.empty())
    {
      this->Tree.Levels.back().SplitAxis = -1;
    }
    this->Tree.UpdateFloatCopies();
    const mt_i32 items = static_cast<mt_i32>(this->TotalItems);
    if constexpr (std::is_same<Executor, DeviceExecutor>::value)
    {
      if (this->Settings.LeaveOnDevice)
      {
        auto copy = std::make_shared<mtMatrixTreeDevice>();
        copy->Device = &this->X.GetDevice();
#define MT_GATHER_ON_DEVICE(Name, Type, argument)                                                  \
  copy->Name = this->GatherOnDevice<Type>(#argument, levels, copy->Name##Count);
        MT_TREE_BUFFERS(MT_TREE_SKIP, MT_GATHER_ON_DEVICE)
#undef MT_GATHER_ON_DEVICE
        this->X.GetDevice().Queue().enqueueWriteBuffer(copy->LeafStart, CL_TRUE,
          sizeof(mt_i32) * (copy->LeafStartCount - 1), sizeof(mt_i32), &items);
        copy->WriteLevels(this->Tree);
        this->Tree.SetDeviceCopy(std::move(copy), false);
        this->Tree.Times.Download = 0.0;
        return;
      }
    }
#define MT_GATHER_ON_HOST(Name, Type, argument)                                                    \
  this->GatherOnHost(#argument, levels, this->Tree.Name);
    MT_TREE_BUFFERS(MT_TREE_SKIP, MT_GATHER_ON_HOST)
#undef MT_GATHER_ON_HOST
    this->Tree.LeafStart.push_back(items);
    this->Tree.Times.Download = std::chrono::duration<double>(Clock::now() - t0).count();
  }

  template <typename T>
  void GatherOnHost(const std::string& buffer, int levels, std::vector<T>& out)
  {
    std::vector<T> part;
    for (int l = 0; l < levels; ++l)
    {
      const std::size_t n = this->LevelPart(buffer, l);
      if (n > 0)
      {
        this->X.Download(this->X.template Get<T>(Name(("out." + buffer).c_str(), l), n), n, part);
        out.insert(out.end(), part.begin(), part.end());
      }
    }
  }

  template <typename T>
  cl::Buffer GatherOnDevice(const std::string& buffer, int levels, std::size_t& count)
  {
    count = buffer == "leafStart" ? 1 : 0;
    for (int l = 0; l < levels; ++l)
    {
      count += this->LevelPart(buffer, l);
    }
    // In the builder's working memory, so that a rebuild (a deforming mesh) allocates nothing.
    const cl::Buffer out =
      this->X.template Get<T>("tree." + buffer, std::max<std::size_t>(count, 1)).Buffer;
    std::size_t at = 0;
    for (int l = 0; l < levels; ++l)
    {
      const std::size_t n = this->LevelPart(buffer, l);
      if (n > 0)
      {
        this->X.CopyInto(
          this->X.template Get<T>(Name(("out." + buffer).c_str(), l), n), n, out, at);
        at += n;
      }
    }
    return out;
  }

  Executor& X;
  mtMatrixTree& Tree;
  const mtMatrixTreeSettings& Settings;
  const int StartLevel;
  std::vector<std::size_t> LevelBlocks, LevelTables, LevelTop, LevelLeaves, LevelItems;
  std::size_t TotalBlocks = 0, TotalTables = 0, TotalLeaves = 0, TotalItems = 0;
};
} // namespace

//==============================================================================
struct mtMatrixTreeBuilder::Internals
{
  mtOpenCLDevice* Device = nullptr;
  std::unique_ptr<HostExecutor> Host;
  std::unique_ptr<DeviceExecutor> DeviceDouble;
  std::unique_ptr<DeviceExecutor> DeviceFloat;
  int Allocations = 0;
};

mtMatrixTreeBuilder::mtMatrixTreeBuilder()
  : Impl(new Internals)
{
}

mtMatrixTreeBuilder::~mtMatrixTreeBuilder() = default;

void mtMatrixTreeBuilder::SetDevice(mtOpenCLDevice* device)
{
  if (device != this->Impl->Device)
  {
    this->Impl->DeviceDouble.reset();
    this->Impl->DeviceFloat.reset();
  }
  this->Impl->Device = device;
}

int mtMatrixTreeBuilder::GetNumberOfAllocations() const
{
  return this->Impl->Allocations;
}

void mtMatrixTreeBuilder::ReleaseWorkingMemory()
{
  this->Impl->Host.reset();
  this->Impl->DeviceDouble.reset();
  this->Impl->DeviceFloat.reset();
}

//------------------------------------------------------------------------------
int mtMatrixTreeBuilder::AutomaticLeafBudget(int verticesPerPrimitive)
{
  // A cell around a vertex of a tetrahedral mesh meets the vertex's whole star (about 26
  // tetrahedra in a Delaunay mesh); a smaller budget only refines around every vertex until the
  // count stops falling, multiplying leaves and items. With tetrahedra stored in Morton order a
  // leaf's cells are close in memory, and 64 measured best on the 1M channel (build 1.6 s,
  // 36 MiB, 5.1 M random points/s against 2.3 s, 56 MiB, 4.7 M/s for 32, and 1.4 s, 20 MiB,
  // 3.0 M/s for 128; 2 cores). Triangles: 32 on the 1M-triangle sphere builds in 0.38 s with
  // 2.8 leaf items per triangle and 21 MiB, against 0.87 s, 6.5 and 116 MiB for 8, at 15% fewer
  // primary rays per second (1.31 against 1.55 M/s). (The benchmark sweeps the budget.)
  return verticesPerPrimitive == 4 ? 64 : 32;
}

//------------------------------------------------------------------------------
int mtMatrixTreeBuilder::AutomaticHeight(const double* vertices, std::size_t numberOfPrimitives,
  int verticesPerPrimitive, int kind, const double bounds[6])
{
  // Deep enough that the finest cells are about a quarter of the median primitive's largest
  // extent; subdivision stops earlier where leaves get small enough or stop shrinking.
  std::vector<double> sizes;
  const std::size_t stride = std::max<std::size_t>(1, numberOfPrimitives / 65536);
  for (std::size_t p = 0; p < numberOfPrimitives; p += stride)
  {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = hi[a] = vertices[3 * verticesPerPrimitive * p + a];
    }
    for (int k = 1; k < verticesPerPrimitive; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        const double x = vertices[3 * (verticesPerPrimitive * p + k) + a];
        lo[a] = std::min(lo[a], x);
        hi[a] = std::max(hi[a], x);
      }
    }
    sizes.push_back(std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] }));
  }
  if (sizes.empty())
  {
    return 1;
  }
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  const double median = sizes[sizes.size() / 2];
  mtMatrixTree layout;
  mtMatrixTreeLayout(bounds, MT_OCTREE, 0, 3, 3, layout);
  const double rootCell = layout.Levels[0].Grid.CellSize[0];
  const double finest = std::max(median, 1e-12 * rootCell) / 4.0;
  const int octreeHeight = std::max(1, static_cast<int>(std::ceil(std::log2(rootCell / finest))));
  const int height = kind == MT_OCTREE ? octreeHeight : 3 * octreeHeight;
  return std::min(height, mtMatrixTreeMaxHeight(kind));
}

//------------------------------------------------------------------------------
mtMatrixTreeBuilder::MembershipRule mtMatrixTreeBuilder::LevelMembership(
  const mtMatrixTree& tree, int level, const mtMatrixTreeSettings& settings, bool floatBuild)
{
  // Local coordinates round by half an ulp of the domain's extent (in double; in float when the
  // build itself runs in float); the overlap tests, computed near the boxes, far less. Eight ulps.
  const double extent = std::max({ tree.Extent[0], tree.Extent[1], tree.Extent[2] });
  const auto& size = tree.Levels[level].Grid.CellSize;
  const double cell = std::min({ size[0], size[1], size[2] });
  const double doublePad = 8.0 * std::ldexp(1.0, -53) * extent;
  const double floatPad = 8.0 * std::ldexp(1.0, -24) * extent;
  MembershipRule rule;
  if (tree.VerticesPerPrimitive == 4 && !floatBuild)
  {
    // Tetrahedra: the open box, exactly on its own axes; float queries are certified instead
    // (mtLocatePointPlanes), so no margin replicates cells.
    rule.Pad = doublePad;
    rule.Open = true;
    return rule;
  }
  if (tree.VerticesPerPrimitive == 4)
  {
    // A float build rounds the coordinates itself: the closed box, enlarged by that rounding.
    rule.Margin = floatPad / cell;
    return rule;
  }
  // Triangles: the closed box, enlarged by a fraction of a cell and the rounding of the rays'
  // float local coordinates (the float traversal may pass a node's corner on the other side).
  const double relative = settings.Margin > 0.0 ? settings.Margin : 1.0 / 1024.0;
  const double absolute = settings.FloatQueries || floatBuild ? floatPad : doublePad;
  rule.Margin = relative + absolute / cell;
  return rule;
}

//------------------------------------------------------------------------------
int mtMatrixTreeBuilder::ChooseStartLevel(const double* vertices, std::size_t numberOfPrimitives,
  int verticesPerPrimitive, const mtMatrixTree& tree)
{
  // General kd-trees choose every split from the primitives below it: they start at the root.
  if (tree.Kind == MT_GENERAL_KD_TREE || numberOfPrimitives == 0)
  {
    return 0;
  }
  // The deepest level whose cells the primitives' bounding boxes meet at most twice per
  // primitive on average, estimated on a sample: the levels above it would be passes over all
  // pairs that split nearly every node (each level is one more pass), and deeper the pairs
  // multiply. Subdivision goes on below it where nodes are still over the budget.
  const int height = tree.GetHeight();
  std::vector<double> cells(height + 1, 0.0);
  const std::size_t stride = std::max<std::size_t>(1, numberOfPrimitives / 16384);
  std::size_t samples = 0;
  const int n = verticesPerPrimitive;
  for (std::size_t p = 0; p < numberOfPrimitives; p += stride, ++samples)
  {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = hi[a] = vertices[3 * n * p + a] - tree.Origin[a];
      for (int k = 1; k < n; ++k)
      {
        const double x = vertices[3 * (n * p + k) + a] - tree.Origin[a];
        lo[a] = std::min(lo[a], x);
        hi[a] = std::max(hi[a], x);
      }
    }
    for (int l = 0; l <= height; ++l)
    {
      const auto& grid = tree.Levels[l].Grid;
      double count = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        const double first = std::floor(lo[a] * grid.InvCellSize[a]);
        const double last = std::min(std::floor(hi[a] * grid.InvCellSize[a]), grid.Dims[a] - 1.0);
        count *= std::max(1.0, last - first + 1.0);
      }
      cells[l] += count;
    }
  }
  int start = 0;
  for (int l = 1; l <= height && cells[l] <= 2.0 * static_cast<double>(samples); ++l)
  {
    start = l;
  }
  return start;
}

//------------------------------------------------------------------------------
void mtMatrixTreeBuilder::Build(const double* vertices, std::size_t numberOfPrimitives,
  int verticesPerPrimitive, const mtMatrixTreeSettings& settings, Backend backend,
  mtMatrixTree& tree, const std::vector<mt_u32>& leafRanks, std::vector<double>* localOut)
{
  if (!leafRanks.empty() && leafRanks.size() != numberOfPrimitives)
  {
    throw std::invalid_argument("the leaf order ranks " + std::to_string(leafRanks.size()) +
      " primitives, not " + std::to_string(numberOfPrimitives));
  }
  if (verticesPerPrimitive != 3 && verticesPerPrimitive != 4)
  {
    throw std::invalid_argument("matrix trees hold triangles (3 points) or tetrahedra (4 points), "
                                "not primitives of " +
      std::to_string(verticesPerPrimitive) + " points");
  }
  if (numberOfPrimitives == 0)
  {
    throw std::invalid_argument("no primitives to build a matrix tree over");
  }
  if (numberOfPrimitives >= static_cast<std::size_t>(std::numeric_limits<mt_i32>::max()))
  {
    throw std::invalid_argument("too many primitives for 32-bit primitive ids");
  }
  double bounds[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  const std::size_t points = numberOfPrimitives * verticesPerPrimitive;
  for (std::size_t i = 0; i < points; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double x = vertices[3 * i + a];
      if (!std::isfinite(x))
      {
        throw std::invalid_argument(
          "primitive " + std::to_string(i / verticesPerPrimitive) + " has a non-finite coordinate");
      }
      bounds[2 * a] = std::min(bounds[2 * a], x);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], x);
    }
  }

  const int height = settings.MaxHeight > 0
    ? std::min(settings.MaxHeight, mtMatrixTreeMaxHeight(settings.Kind))
    : AutomaticHeight(vertices, numberOfPrimitives, verticesPerPrimitive, settings.Kind, bounds);
  mtMatrixTreeLayout(bounds, settings.Kind, height, settings.BlockBits, settings.SuperBits, tree);
  tree.VerticesPerPrimitive = verticesPerPrimitive;
  tree.NumberOfPrimitives = numberOfPrimitives;
  tree.MaxHeight = height;
  tree.LeafBudget =
    settings.LeafBudget > 0 ? settings.LeafBudget : AutomaticLeafBudget(verticesPerPrimitive);
  tree.Margin = LevelMembership(tree, 0, settings, false).Margin;

  const int start = ChooseStartLevel(vertices, numberOfPrimitives, verticesPerPrimitive, tree);

  // Local coordinates (in double; a float copy for a device without fp64), kept by the caller
  // when it asks for them.
  std::vector<double> ownLocal;
  std::vector<double>& local = localOut ? *localOut : ownLocal;
  local.resize(3 * points);
  vtkSMPTools::For(0, static_cast<vtkIdType>(points),
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType i = begin; i < end; ++i)
      {
        for (int a = 0; a < 3; ++a)
        {
          local[3 * i + a] = vertices[3 * i + a] - tree.Origin[a];
        }
      }
    });

  if (backend == Backend::Host)
  {
    if (!this->Impl->Host)
    {
      this->Impl->Host.reset(new HostExecutor);
    }
    HostExecutor& executor = *this->Impl->Host;
    executor.Allocations = 0;
    Pipeline<HostExecutor, double>(executor, tree, settings, start).Run(local, leafRanks);
    this->Impl->Allocations = executor.Allocations;
    return;
  }

  if (!this->Impl->Device)
  {
    throw mtOpenCLError("the matrix tree build has no OpenCL device", CL_INVALID_DEVICE);
  }
  const bool useFloat64 = this->Impl->Device->Info().SupportsFloat64;
  auto& slot = useFloat64 ? this->Impl->DeviceDouble : this->Impl->DeviceFloat;
  if (!slot)
  {
    slot.reset(new DeviceExecutor(*this->Impl->Device, useFloat64));
  }
  DeviceExecutor& executor = *slot;
  executor.Allocations = 0;
  try
  {
    if (useFloat64)
    {
      Pipeline<DeviceExecutor, double>(executor, tree, settings, start).Run(local, leafRanks);
    }
    else
    {
      std::vector<float> localFloat(local.begin(), local.end());
      Pipeline<DeviceExecutor, float>(executor, tree, settings, start).Run(localFloat, leafRanks);
    }
  }
  catch (const cl::Error& e)
  {
    throw mtOpenCLError(std::string("matrix tree build: ") + e.what() + " failed", e.err());
  }
  this->Impl->Allocations = executor.Allocations;
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTreeBuilder::GrownCapacity(std::size_t n)
{
  // Room for half as many items more (a deforming mesh rebuilt per frame then allocates nothing:
  // its levels change size from frame to frame, and a level's arrays alternate between two
  // sets), and a few thousand for the small arrays, whose sizes jump by whole blocks and tables.
  return n + n / 2 + 4096;
}
