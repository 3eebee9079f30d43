/**
 * @file mtBuildPipeline.h
 * @brief The matrix tree build, written once for both executors (mtBuildExecutors.h); the steps
 *        are described at the top of mtMatrixTreeBuilder.cxx.
 *
 * Internal to mtMatrixTreeBuilder.cxx.
 */
#ifndef mtBuildPipeline_h
#define mtBuildPipeline_h

#include "mtBuildExecutors.h"
#include "mtMatrixTreeDevice.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace mt
{
namespace build
{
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
    Array<mt_u32>& cells = this->X.template Get<mt_u32>("startCells", primitives);
    time(2,
      [&]
      {
        this->X.template Run<PassCountStart>(
          primitives, startLevel, geo, n, m, leafRanks, ranked, counts, cells);
      });
    mt_u64 pairs = 0;
    time(3, [&] { pairs = this->X.Scan(counts, offsets, primitives); });
    this->CheckPairs(pairs, l0);
    Array<mt_u64>& keys = this->X.template Get<mt_u64>("startKeys", pairs);
    Array<mt_u32>* values = &this->X.template Get<mt_u32>(Name("pairs", cur), pairs);
    time(6,
      [&]
      {
        this->X.template Run<PassEmitStart>(primitives, startLevel, geo, n, m, leafRanks, ranked, b,
          s, cells, offsets, keys, *values);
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
} // namespace build
} // namespace mt

#endif
