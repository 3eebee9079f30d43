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
   6. Emit the pairs: start level (key, primitive), mtPassEmitStart, from the cells the count
      pass recorded per primitive (mtEmitStartCells); below it each node writes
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

#include "mtBuildPipeline.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mt::build;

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
  // 3.0 M/s for 128; 2 cores). Triangles: 128. A ray tests a leaf's triangles behind a 4-wide
  // tree of boxes over them (mtRayGroups), so a larger leaf costs it few more tests, while a
  // shallower tree saves it steps and the build levels: on the 1M-triangle sphere (octree, 2
  // cores) 128 builds in 0.133 s with 1.7 leaf items per triangle and 8.7 MB, against 0.286 s,
  // 2.8 and 22 MB for 32, and host primary rays gain 5-12% (tests per ray 9.8 -> 10.3). Above
  // 128 the trees barely change (the height ends them). (BenchRays --leaf-budget sweeps it.)
  return verticesPerPrimitive == 4 ? 64 : 128;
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
  const double rootCell = mtMatrixTreeCubicRootCell(bounds);
  const double finest = std::max(median, 1e-12 * rootCell) / 4.0;
  const int octreeHeight = std::max(1, static_cast<int>(std::ceil(std::log2(rootCell / finest))));
  const int height = kind == MT_OCTREE ? octreeHeight : 3 * octreeHeight;
  return std::min(height, mtMatrixTreeMaxHeight(kind));
}

//------------------------------------------------------------------------------
mtMatrixTreeShape mtMatrixTreeBuilder::ChooseShape(const double* vertices,
  std::size_t numberOfPrimitives, int verticesPerPrimitive, int kind, const double bounds[6],
  int& height)
{
  const bool automatic = height <= 0;
  if (automatic)
  {
    height = AutomaticHeight(vertices, numberOfPrimitives, verticesPerPrimitive, kind, bounds);
  }
  mtMatrixTreeShape shape;
  if (kind == MT_OCTREE || verticesPerPrimitive != 3 || numberOfPrimitives == 0)
  {
    return shape;
  }
  // Root cells per axis, no smaller than 1/256 of the cubic ones (a flat surface's thin axis
  // keeps a cell the rounding of local coordinates cannot blur).
  const double cubic = mtMatrixTreeCubicRootCell(bounds);
  double cell[3];
  mtMatrixTreeAxisRootCells(bounds, cell);
  for (int a = 0; a < 3; ++a)
  {
    shape.RootCell[a] = cell[a] = std::max(cell[a], cubic / 256.0);
  }
  // The sampled primitives' extents.
  std::vector<double> extents;
  const std::size_t stride = std::max<std::size_t>(1, numberOfPrimitives / 16384);
  for (std::size_t p = 0; p < numberOfPrimitives; p += stride)
  {
    for (int a = 0; a < 3; ++a)
    {
      double lo = vertices[9 * p + a], hi = lo;
      for (int k = 1; k < 3; ++k)
      {
        lo = std::min(lo, vertices[9 * p + 3 * k + a]);
        hi = std::max(hi, vertices[9 * p + 3 * k + a]);
      }
      extents.push_back(hi - lo);
    }
  }
  const auto cost = [&](const double c[3])
  {
    double sum = 0.0;
    for (std::size_t i = 0; i < extents.size(); i += 3)
    {
      sum += (c[0] + extents[i]) * (c[1] + extents[i + 1]) * (c[2] + extents[i + 2]);
    }
    return sum * (1.0 / c[0] + 1.0 / c[1] + 1.0 / c[2]);
  };
  // Keys hold the same bits per axis as an octree's deepest level (mtMatrixTreeMaxHeight).
  const int maxDepth = mtMatrixTreeMaxHeight(MT_OCTREE);
  int depth[3] = { 0, 0, 0 };
  double current = cost(cell);
  bool paying = true;
  const int limit = mtMatrixTreeMaxHeight(kind);
  for (int l = 0; l < limit; ++l)
  {
    int best = -1;
    double bestCost = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      if (depth[a] >= maxDepth)
      {
        continue;
      }
      double split[3] = { cell[0], cell[1], cell[2] };
      split[a] *= 0.5;
      const double c = cost(split);
      if (best < 0 || c < bestCost * (1.0 - 1e-9))
      {
        best = a;
        bestCost = c;
      }
    }
    if (best < 0)
    {
      break;
    }
    paying = paying && bestCost < 0.9 * current;
    if (!paying && l >= height)
    {
      break;
    }
    if (paying && automatic)
    {
      height = std::max(height, l + 1);
    }
    shape.SplitAxes.push_back(best);
    cell[best] *= 0.5;
    depth[best] += 1;
    current = bestCost;
  }
  height = std::min(height, static_cast<int>(shape.SplitAxes.size()));
  return shape;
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

  int height =
    settings.MaxHeight > 0 ? std::min(settings.MaxHeight, mtMatrixTreeMaxHeight(settings.Kind)) : 0;
  const mtMatrixTreeShape shape =
    ChooseShape(vertices, numberOfPrimitives, verticesPerPrimitive, settings.Kind, bounds, height);
  mtMatrixTreeLayout(bounds, settings.Kind, height, settings.BlockBits, settings.SuperBits,
    settings.MaxTopDirectoryEntries, tree, &shape);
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
  Fit(local, 3 * points);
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
void mtMatrixTreeBuilder::TouchInParallel(void* data, std::size_t bytes)
{
  constexpr std::size_t page = 4096;
  constexpr std::size_t chunk = 256 * page; // a thread's share at least: 1 MiB
  if (bytes < 8 * chunk)
  {
    return;
  }
  char* begin = static_cast<char*>(data);
  const vtkIdType chunks = static_cast<vtkIdType>((bytes + chunk - 1) / chunk);
  vtkSMPTools::For(0, chunks,
    [&](vtkIdType first, vtkIdType last)
    {
      char* from = begin + static_cast<std::size_t>(first) * chunk;
      char* to = begin + std::min(bytes, static_cast<std::size_t>(last) * chunk);
      std::memset(from, 0, static_cast<std::size_t>(to - from));
    });
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTreeBuilder::GrownCapacity(std::size_t n)
{
  // Room for half as many items more (a deforming mesh rebuilt per frame then allocates nothing:
  // its levels change size from frame to frame, and a level's arrays alternate between two
  // sets), and a few thousand for the small arrays, whose sizes jump by whole blocks and tables.
  return n + n / 2 + 4096;
}
