/**
 * @file mtMatrixTree.h
 * @brief A built matrix tree on the host: the flat buffers of mtSharedTree.h and what they mean.
 *
 * The tree lives in a handful of flat arrays (levels, directory, directory tables, node blocks,
 * split positions, leaf offsets, leaf items) that host code reads through mtTreeView and that
 * are copied as they are into OpenCL buffers for kernels. Geometry is not part of the tree: the
 * tree names primitives by their index.
 *
 * Coordinates are local: a point x of the input is x - Origin (computed in double), so that a
 * mesh far from the origin keeps its digits. The domain is [0, Extent] with Extent =
 * RootDims * RootCellSize, and RootCellSize is a power of two (see mtSharedLevel.h).
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtMatrixTree_h
#define mtMatrixTree_h

#include "mtShared.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <array>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

class mtMatrixTreeDevice;

/** How a tree is built. Zero for LeafBudget, MaxHeight or Margin means "choose from the input". */
struct mtMatrixTreeSettings
{
  int Kind = MT_OCTREE;              // MT_OCTREE, MT_KD_TREE or MT_GENERAL_KD_TREE
  int LeafBudget = 0;                // a node is split while it holds more primitives than this
  int MaxHeight = 0;                 // levels below the root, at most
  int BlockBits = 3;                 // blocks of (1 << BlockBits)^3 entries (8^3)
  int SuperBits = 3;                 // directory tables of (1 << SuperBits)^3 slots
  int MaxTopDirectoryEntries = 4096; // a larger top directory becomes sparse in turn
  double Margin = 0.0;      // triangles: node boxes are enlarged by this many cells (0: automatic)
  bool FloatQueries = true; // triangles: the margin also covers float local coordinates of rays
  // An OpenCL build leaves the tree on the device (no download; mtMatrixTree::GetDeviceCopy).
  // Its buffers are the builder's working memory: the builder's next build reuses them.
  bool LeaveOnDevice = false;
};

/** Seconds per build step (the poster's breakdown), summed over levels. */
struct mtBuildTimes
{
  static constexpr int NumberOfSteps = 9;
  static const char* StepName(int step);
  double Step[NumberOfSteps] = {};
  double Total = 0.0;
  double Upload = 0.0;   // geometry to the device (part of Total)
  double Download = 0.0; // the finished tree back to the host (part of Total)
};

class VTKMATRIXTREECORE_EXPORT mtMatrixTree
{
public:
  using Level = mt::f64::mtTreeLevel;

  //@{
  /** What was built: kind, domain and the settings actually used (automatic ones resolved). */
  int Kind = MT_OCTREE;
  int BlockBits = 3;
  int SuperBits = 3;
  int LeafBudget = 0;
  int MaxHeight = 0;
  double Margin = 0.0;
  double Origin[3] = { 0.0, 0.0, 0.0 };
  double Extent[3] = { 0.0, 0.0, 0.0 };
  int VerticesPerPrimitive = 0; // 3 triangles, 4 tetrahedra
  std::size_t NumberOfPrimitives = 0;
  //@}

  //@{
  /** The buffers, one std::vector per entry of MT_TREE_BUFFERS (mtSharedTree.h): Levels,
   * Directory, Tables, Nodes, Splits (general kd-trees: parallel to Nodes), LeafStart,
   * LeafItems. Levels is always on the host; the others may be on the device only (after an
   * OpenCL build with LeaveOnDevice) until EnsureOnHost() brings them here. */
  using mtTreeLevel = Level;
#define MT_HOST_BUFFER(Name, Type, argument) std::vector<Type> Name;
  MT_TREE_BUFFERS(MT_HOST_BUFFER, MT_HOST_BUFFER)
#undef MT_HOST_BUFFER
  //@}

  mtBuildTimes Times;

  /** The host view of the buffers, in double or in float (levels and splits converted by
   * UpdateFloatCopies, which the builder calls; views are read-only and thread safe). Both make
   * sure the buffers are on the host first. */
  mt::f64::mtTreeView View() const;
  mt::f32::mtTreeView ViewFloat() const;
  void UpdateFloatCopies();
  const std::vector<mt::f32::mtTreeLevel>& GetFloatLevels() const
  {
    return this->FloatLevels;
  }

  //@{
  /** The copy of the tree on an OpenCL device, if there is one: left there by an OpenCL build
   * (then the host arrays stay empty until EnsureOnHost), or uploaded for device queries
   * (SetDeviceCopy). Cleared with the tree. */
  const std::shared_ptr<mtMatrixTreeDevice>& GetDeviceCopy() const
  {
    return this->DeviceCopy;
  }
  void SetDeviceCopy(std::shared_ptr<mtMatrixTreeDevice> copy, bool hostIsCurrent);
  /** Downloads the buffers from the device copy if the host has not got them yet (once; thread
   * safe). Every host reader of the buffers calls it, through View() or directly. */
  void EnsureOnHost() const;
  /** Whole-tree copies between host and device since the tree was built (or cleared): uploads
   * for device queries and downloads for host ones. */
  int GetNumberOfTransfers() const
  {
    return this->Sync.Transfers.load();
  }
  void CountTransfer()
  {
    ++this->Sync.Transfers;
  }
  //@}

  int GetNumberOfLevels() const
  {
    return static_cast<int>(this->Levels.size());
  }
  int GetHeight() const
  {
    return this->GetNumberOfLevels() - 1;
  }
  std::size_t GetNumberOfLeaves() const;
  std::size_t GetNumberOfLeafItems() const;
  /** Existing nodes (inner and leaves), counted from the node blocks. */
  std::size_t GetNumberOfNodes() const;
  std::size_t GetNumberOfBlocks() const;

  /** Bytes of the structure's buffers, exactly. */
  std::size_t GetMemorySize() const;
  /** What dense per-level indirection arrays (one entry per block of every level) would take
   * instead of the directories, plus the same node blocks and leaf arrays. */
  std::size_t GetDenseIndirectionMemorySize() const;
  /** Bytes of a conventional pointer-based tree with the same nodes: per node 8 child pointers
   * (octree) or 2 (kd-trees), a box (6 floats for general kd-trees), a leaf's item offset and
   * count; plus the same leaf items. */
  std::size_t GetPointerTreeMemorySize() const;

  /** Local coordinates of a global point. */
  void ToLocal(const double global[3], double local[3]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      local[a] = global[a] - this->Origin[a];
    }
  }

  /** Calls visit(level, ijk, entry, slot) for every existing node of `level`, block by block. */
  void VisitNodes(
    int level, const std::function<void(int, const mt_i32[3], mt_i32, mt_i32)>& visit) const;

  /** The exact box (local coordinates) of node ijk of `level`; for general kd-trees the box is
   * found by descending the splits from the root. */
  mt::f64::mtBounds NodeBounds(int level, const mt_i32 ijk[3]) const;

  /** Clears everything (FreeSearchStructure). */
  void Clear();

  /** Short description: kind, levels, nodes, leaves, bytes. */
  std::string Describe() const;

private:
  template <class View, class LevelTable>
  View MakeView(const LevelTable* levels) const;

  std::vector<mt::f32::mtTreeLevel> FloatLevels; // for ViewFloat()
  std::shared_ptr<mtMatrixTreeDevice> DeviceCopy;
  // Whether the host arrays hold the tree (else only DeviceCopy does), under its own lock; a
  // copy of the tree gets a lock of its own.
  struct SyncState
  {
    std::mutex Mutex;
    std::atomic<bool> HostIsCurrent{ true };
    std::atomic<int> Transfers{ 0 };
    SyncState() = default;
    SyncState(const SyncState& other)
      : HostIsCurrent(other.HostIsCurrent.load())
      , Transfers(other.Transfers.load())
    {
    }
    SyncState& operator=(const SyncState& other)
    {
      this->HostIsCurrent = other.HostIsCurrent.load();
      this->Transfers = other.Transfers.load();
      return *this;
    }
  };
  mutable SyncState Sync;
};

//------------------------------------------------------------------------------
/**
 * The domain and level table of a tree over `bounds` (global coordinates of the input):
 * the bounds padded by a small relative margin on their high side (the domain starts at their
 * low corner, so that a grid's faces fall on node planes; an axis of zero extent gets a nonzero
 * width, centered),
 * a root grid of cubic cells whose size is a power of two (at most 8 along the longest axis, so
 * that a long thin domain starts from several root cells), and `height` levels below it: every
 * axis halves per level for octrees, one axis per level (the one whose cells are the largest,
 * lowest axis first on ties) for kd-trees. A level's top directory becomes sparse in turn (a
 * table level more) until it has at most `maxTopEntries` entries. Fills Origin, Extent, Levels
 * (with no directories yet) and Kind, BlockBits, SuperBits of `tree`.
 *
 * A kd-tree may be given a shape instead (`shape`, see mtMatrixTreeShape): root cells of a
 * power-of-two size per axis and the axis each level splits.
 */
struct mtMatrixTreeShape
{
  double RootCell[3] = { 0.0, 0.0, 0.0 }; // powers of two; 0: the cubic root cells
  std::vector<int> SplitAxes;             // per level from the root; shorter: largest cells
};
VTKMATRIXTREECORE_EXPORT void mtMatrixTreeLayout(const double bounds[6], int kind, int height,
  int blockBits, int superBits, int maxTopEntries, mtMatrixTree& tree,
  const mtMatrixTreeShape* shape = nullptr);

/** The cubic root cell size of the layout over `bounds` (the default shape). */
VTKMATRIXTREECORE_EXPORT double mtMatrixTreeCubicRootCell(const double bounds[6]);

/** Per axis, the smallest power of two that covers the layout's padded extent in at most 8
 * cells (root cells of a shaped kd-tree). */
VTKMATRIXTREECORE_EXPORT void mtMatrixTreeAxisRootCells(const double bounds[6], double cells[3]);

/** A level of the table in another precision (mt::f32 or mt::f64 mtTreeLevel): cell sizes are
 * powers of two and convert exactly; padding is zero, so the bytes sent to a device are defined. */
template <class Out>
Out mtConvertTreeLevel(const mt::f64::mtTreeLevel& in)
{
  using Real = typename std::remove_reference<decltype(Out().Grid.CellSize[0])>::type;
  Out out;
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

/** The name of a kind of tree (MT_OCTREE "octree", MT_KD_TREE "kd-tree", MT_GENERAL_KD_TREE
 * "general kd-tree"; "?" otherwise): the one place kinds are named. */
VTKMATRIXTREECORE_EXPORT const char* mtTreeKindName(int kind);

/** The largest height a tree may have for `kind` over a root grid (node keys fit 62 bits). */
VTKMATRIXTREECORE_EXPORT int mtMatrixTreeMaxHeight(int kind);

#endif
