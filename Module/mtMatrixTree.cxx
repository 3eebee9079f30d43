#include "mtMatrixTree.h"

#include "mtMatrixTreeDevice.h"

#include <algorithm>
#include <cmath>
#include <sstream>

//------------------------------------------------------------------------------
const char* mtBuildTimes::StepName(int step)
{
  static const char* names[NumberOfSteps] = {
    "1 level properties",
    "2 count overlaps",
    "3 scan counts",
    "4 allocate blocks",
    "5 write indirection",
    "6 emit pairs",
    "7 sort pairs",
    "8 node offsets, leaves",
    "9 mark inner nodes",
  };
  return step >= 0 && step < NumberOfSteps ? names[step] : "?";
}

//------------------------------------------------------------------------------
const char* mtTreeKindName(int kind)
{
  static const char* names[] = { "octree", "kd-tree", "general kd-tree" };
  return kind >= MT_OCTREE && kind <= MT_GENERAL_KD_TREE ? names[kind] : "?";
}

//------------------------------------------------------------------------------
int mtMatrixTreeMaxHeight(int kind)
{
  // Keys hold about 3 * (3 + depth + 1) bits for a root grid of up to 8 cells per axis.
  return kind == MT_OCTREE ? 16 : 48;
}

//------------------------------------------------------------------------------
namespace
{
// The padded extent of the domain over `bounds` per axis, and its largest.
double PaddedExtent(const double bounds[6], double extent[3])
{
  double largest = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    extent[a] = std::max(0.0, bounds[2 * a + 1] - bounds[2 * a]);
    largest = std::max(largest, extent[a]);
  }
  if (!(largest > 0.0))
  {
    largest = 1.0;
  }
  const double pad = 1e-6 * largest;
  for (int a = 0; a < 3; ++a)
  {
    extent[a] += 2.0 * pad;
  }
  return largest + 2.0 * pad;
}

// The smallest power of two that covers `extent` in at most 8 cells.
double RootCellFor(double extent)
{
  double cell = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(extent / 8.0))));
  while (std::ceil(extent / cell) > 8.0) // log2 rounding at the edge of a power of two
  {
    cell *= 2.0;
  }
  return cell;
}
} // namespace

double mtMatrixTreeCubicRootCell(const double bounds[6])
{
  double extent[3];
  return RootCellFor(PaddedExtent(bounds, extent));
}

void mtMatrixTreeAxisRootCells(const double bounds[6], double cells[3])
{
  double extent[3];
  PaddedExtent(bounds, extent);
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = RootCellFor(extent[a]);
  }
}

void mtMatrixTreeLayout(const double bounds[6], int kind, int height, int blockBits, int superBits,
  int maxTopEntries, mtMatrixTree& tree, const mtMatrixTreeShape* shape)
{
  tree.Clear();
  tree.Kind = kind;
  tree.BlockBits = blockBits;
  tree.SuperBits = superBits;
  height = std::max(0, std::min(height, mtMatrixTreeMaxHeight(kind)));

  // Domain: the bounds, padded; a zero-extent axis gets a width too.
  double extent[3];
  const double largest = PaddedExtent(bounds, extent);
  // Root cells: cubes of a power-of-two size, at most 8 of them along the longest axis (or, for
  // a kd-tree given a shape, a power of two per axis).
  double cell[3];
  cell[0] = cell[1] = cell[2] = RootCellFor(largest);
  const bool shaped = shape && kind != MT_OCTREE;
  int root[3];
  for (int a = 0; a < 3; ++a)
  {
    if (shaped && shape->RootCell[a] > 0.0)
    {
      cell[a] = shape->RootCell[a];
    }
    root[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell[a])));
  }
  // The domain starts at the bounds' low corner: a mesh made from a grid (an image split into
  // tetrahedra) then has its faces on node planes wherever the grid's spacing and the cell size
  // are multiples of each other, and a cell that only touches a node's face is not listed there
  // (the padding goes to the high side, which stays clear of the mesh). An axis of zero extent
  // (a planar mesh) is centered in its width.
  for (int a = 0; a < 3; ++a)
  {
    tree.Extent[a] = root[a] * cell[a];
    tree.Origin[a] = bounds[2 * a + 1] > bounds[2 * a]
      ? bounds[2 * a]
      : 0.5 * (bounds[2 * a] + bounds[2 * a + 1]) - 0.5 * tree.Extent[a];
  }

  // Levels.
  int depth[3] = { 0, 0, 0 };
  for (int l = 0; l <= height; ++l)
  {
    mtMatrixTree::Level level = {};
    for (int a = 0; a < 3; ++a)
    {
      level.Grid.Depth[a] = depth[a];
      level.Grid.Dims[a] = root[a] << depth[a];
      level.Grid.CellSize[a] = std::ldexp(cell[a], -depth[a]);
      level.Grid.InvCellSize[a] = std::ldexp(1.0 / cell[a], depth[a]); // exact: cell is 2^e
      level.BlockDims[a] = (level.Grid.Dims[a] + (1 << blockBits) - 1) >> blockBits;
    }
    // The directory becomes sparse in turn until its top fits.
    int directoryDepth = 1;
    for (;;)
    {
      const int shift = superBits * (directoryDepth - 1);
      double entries = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        level.TopDims[a] = (level.BlockDims[a] + (1 << shift) - 1) >> shift;
        entries *= level.TopDims[a];
      }
      if (entries <= maxTopEntries ||
        (level.TopDims[0] == 1 && level.TopDims[1] == 1 && level.TopDims[2] == 1))
      {
        break;
      }
      ++directoryDepth;
    }
    level.DirectoryDepth = directoryDepth;
    level.TopOffset = 0; // set by the builder
    level.SplitAxis = -1;
    if (l < height)
    {
      if (kind == MT_OCTREE)
      {
        depth[0] += 1;
        depth[1] += 1;
        depth[2] += 1;
      }
      else
      {
        // The shape's axis, else the one whose cells are the largest (lowest axis on ties).
        int axis = 0;
        for (int a = 1; a < 3; ++a)
        {
          if (level.Grid.CellSize[a] > level.Grid.CellSize[axis])
          {
            axis = a;
          }
        }
        if (shaped && l < static_cast<int>(shape->SplitAxes.size()))
        {
          axis = shape->SplitAxes[l];
        }
        level.SplitAxis = axis;
        depth[axis] += 1;
      }
    }
    tree.Levels.push_back(level);
  }
}

//------------------------------------------------------------------------------
template <class View, class LevelTable>
View mtMatrixTree::MakeView(const LevelTable* levels) const
{
  this->EnsureOnHost();
  View view;
#define MT_VIEW_OF_HOST_LEVELS(Name, Type, argument) view.Name = levels;
#define MT_VIEW_OF_HOST_BUFFER(Name, Type, argument) view.Name = this->Name.data();
  MT_TREE_BUFFERS(MT_VIEW_OF_HOST_LEVELS, MT_VIEW_OF_HOST_BUFFER)
#undef MT_VIEW_OF_HOST_LEVELS
#undef MT_VIEW_OF_HOST_BUFFER
  view.NumberOfLevels = this->GetNumberOfLevels();
  view.Kind = this->Kind;
  view.BlockBits = this->BlockBits;
  view.SuperBits = this->SuperBits;
  return view;
}

mt::f64::mtTreeView mtMatrixTree::View() const
{
  return this->MakeView<mt::f64::mtTreeView>(this->Levels.data());
}

mt::f32::mtTreeView mtMatrixTree::ViewFloat() const
{
  return this->MakeView<mt::f32::mtTreeView>(this->FloatLevels.data());
}

//------------------------------------------------------------------------------
void mtMatrixTree::SetDeviceCopy(std::shared_ptr<mtMatrixTreeDevice> copy, bool hostIsCurrent)
{
  std::lock_guard<std::mutex> lock(this->Sync.Mutex);
  this->DeviceCopy = std::move(copy);
  this->Sync.HostIsCurrent = hostIsCurrent || !this->DeviceCopy;
}

void mtMatrixTree::EnsureOnHost() const
{
  if (this->Sync.HostIsCurrent.load())
  {
    return;
  }
  std::lock_guard<std::mutex> lock(this->Sync.Mutex);
  if (!this->Sync.HostIsCurrent.load())
  {
    // The host arrays are a cache of the device copy: filling them changes no observable state.
    this->DeviceCopy->Download(const_cast<mtMatrixTree&>(*this));
    ++this->Sync.Transfers;
    this->Sync.HostIsCurrent = true;
  }
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTree::GetNumberOfLeaves() const
{
  this->EnsureOnHost();
  return this->LeafStart.empty() ? 0 : this->LeafStart.size() - 1;
}

std::size_t mtMatrixTree::GetNumberOfLeafItems() const
{
  this->EnsureOnHost();
  return this->LeafItems.size();
}

std::size_t mtMatrixTree::GetNumberOfBlocks() const
{
  this->EnsureOnHost();
  return this->Nodes.size() >> (3 * this->BlockBits);
}

//------------------------------------------------------------------------------
void mtMatrixTree::UpdateFloatCopies()
{
  // Splits are floats already.
  this->FloatLevels.resize(this->Levels.size());
  for (std::size_t l = 0; l < this->Levels.size(); ++l)
  {
    this->FloatLevels[l] = mtConvertTreeLevel<mt::f32::mtTreeLevel>(this->Levels[l]);
  }
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTree::GetNumberOfNodes() const
{
  this->EnsureOnHost();
  return static_cast<std::size_t>(std::count_if(
    this->Nodes.begin(), this->Nodes.end(), [](mt_i32 e) { return e != MT_NODE_ABSENT; }));
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTree::GetMemorySize() const
{
  this->EnsureOnHost();
  std::size_t bytes = 0;
#define MT_HOST_BUFFER_BYTES(Name, Type, argument) bytes += sizeof(Type) * this->Name.size();
  MT_TREE_BUFFERS(MT_HOST_BUFFER_BYTES, MT_HOST_BUFFER_BYTES)
#undef MT_HOST_BUFFER_BYTES
  return bytes;
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTree::GetDenseIndirectionMemorySize() const
{
  this->EnsureOnHost();
  std::size_t dense = 0;
  for (const Level& level : this->Levels)
  {
    dense += sizeof(mt_i32) * static_cast<std::size_t>(level.BlockDims[0]) *
      static_cast<std::size_t>(level.BlockDims[1]) * static_cast<std::size_t>(level.BlockDims[2]);
  }
  return this->GetMemorySize() - sizeof(mt_i32) * (this->Directory.size() + this->Tables.size()) +
    dense;
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTree::GetPointerTreeMemorySize() const
{
  // A conventional node: child pointers (8 for octrees, 2 for kd-trees), an item offset and
  // count (two 32-bit ints), a split (one float) for kd-trees; 64-bit pointers.
  const std::size_t node = this->Kind == MT_OCTREE ? 8 * 8 + 8 : 2 * 8 + 8 + 4;
  return node * this->GetNumberOfNodes() + sizeof(mt_i32) * this->GetNumberOfLeafItems();
}

//------------------------------------------------------------------------------
void mtMatrixTree::VisitNodes(
  int level, const std::function<void(int, const mt_i32[3], mt_i32, mt_i32)>& visit) const
{
  this->EnsureOnHost();
  const Level& L = this->Levels[level];
  const int b = this->BlockBits;
  const int s = this->SuperBits;
  const int edge = 1 << b;
  const int superEdge = 1 << s;
  // Walk the directory tree: (unit index, coordinates of its first block, depth).
  struct Unit
  {
    mt_i32 Index;
    mt_i32 Block[3];
    int Depth;
  };
  std::vector<Unit> stack;
  for (mt_i32 z = 0; z < L.TopDims[2]; ++z)
  {
    for (mt_i32 y = 0; y < L.TopDims[1]; ++y)
    {
      for (mt_i32 x = 0; x < L.TopDims[0]; ++x)
      {
        const mt_i32 index =
          this->Directory[L.TopOffset + (z * L.TopDims[1] + y) * L.TopDims[0] + x];
        if (index >= 0)
        {
          const int shift = s * (L.DirectoryDepth - 1);
          stack.push_back({ index, { x << shift, y << shift, z << shift }, L.DirectoryDepth - 1 });
        }
      }
    }
  }
  while (!stack.empty())
  {
    const Unit unit = stack.back();
    stack.pop_back();
    if (unit.Depth > 0)
    {
      const int shift = s * (unit.Depth - 1);
      for (int slot = 0; slot < superEdge * superEdge * superEdge; ++slot)
      {
        const mt_i32 index = this->Tables[(static_cast<std::size_t>(unit.Index) << (3 * s)) + slot];
        if (index >= 0)
        {
          const mt_i32 d[3] = { slot & (superEdge - 1), (slot >> s) & (superEdge - 1),
            slot >> (2 * s) };
          stack.push_back({ index,
            { unit.Block[0] + (d[0] << shift), unit.Block[1] + (d[1] << shift),
              unit.Block[2] + (d[2] << shift) },
            unit.Depth - 1 });
        }
      }
      continue;
    }
    for (int local = 0; local < edge * edge * edge; ++local)
    {
      const mt_i32 slot = (unit.Index << (3 * b)) + local;
      const mt_i32 entry = this->Nodes[slot];
      if (entry == MT_NODE_ABSENT)
      {
        continue;
      }
      const mt_i32 ijk[3] = { (unit.Block[0] << b) + (local & (edge - 1)),
        (unit.Block[1] << b) + ((local >> b) & (edge - 1)),
        (unit.Block[2] << b) + (local >> (2 * b)) };
      visit(level, ijk, entry, slot);
    }
  }
}

//------------------------------------------------------------------------------
mt::f64::mtBounds mtMatrixTree::NodeBounds(int level, const mt_i32 ijk[3]) const
{
  mt::f64::mtBounds box;
  if (this->Kind != MT_GENERAL_KD_TREE)
  {
    mt::f64::mtLevelNodeBounds(&this->Levels[level].Grid, ijk, &box);
    return box;
  }
  // Descend from the root cell along the ancestors of ijk, narrowing by each split.
  mt_i32 root[3];
  mt::f64::mtLevelAncestorIndex(&this->Levels[level].Grid, &this->Levels[0].Grid, ijk, root);
  mt::f64::mtLevelNodeBounds(&this->Levels[0].Grid, root, &box);
  const mt::f64::mtTreeView view = this->View();
  for (int l = 0; l < level; ++l)
  {
    mt_i32 up[3];
    mt::f64::mtLevelAncestorIndex(&this->Levels[level].Grid, &this->Levels[l].Grid, ijk, up);
    mt_i32 down[3];
    mt::f64::mtLevelAncestorIndex(&this->Levels[level].Grid, &this->Levels[l + 1].Grid, ijk, down);
    const int axis = this->Levels[l].SplitAxis;
    const mt_i32 slot = mt::f64::mtTreeSlot(&view, l, up);
    const double split = slot >= 0 ? this->Splits[slot] : 0.5 * (box.Min[axis] + box.Max[axis]);
    if (down[axis] & 1)
    {
      box.Min[axis] = split;
    }
    else
    {
      box.Max[axis] = split;
    }
  }
  return box;
}

//------------------------------------------------------------------------------
void mtMatrixTree::Clear()
{
#define MT_CLEAR_HOST_BUFFER(Name, Type, argument) this->Name.clear();
  MT_TREE_BUFFERS(MT_CLEAR_HOST_BUFFER, MT_CLEAR_HOST_BUFFER)
#undef MT_CLEAR_HOST_BUFFER
  this->FloatLevels.clear();
  this->SetDeviceCopy(nullptr, true);
  this->Sync.Transfers = 0;
  this->NumberOfPrimitives = 0;
  this->Times = mtBuildTimes();
}

//------------------------------------------------------------------------------
std::string mtMatrixTree::Describe() const
{
  std::ostringstream os;
  os << mtTreeKindName(this->Kind) << ", height " << this->GetHeight() << ", "
     << this->GetNumberOfNodes() << " nodes, " << this->GetNumberOfLeaves() << " leaves, "
     << this->GetNumberOfBlocks() << " blocks, " << this->GetNumberOfLeafItems() << " leaf items, "
     << this->GetMemorySize() << " bytes";
  return os.str();
}
