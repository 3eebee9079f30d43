/**
 * @class   vtkMatrixTreeLocator
 * @brief   A cell locator over a matrix tree, with batch queries in OpenCL and exact answers.
 *
 * vtkMatrixTreeLocator is a vtkAbstractCellLocator for triangle meshes (vtkPolyData) and
 * tetrahedral meshes (vtkUnstructuredGrid). Its search structure is a matrix tree (Andrysco and
 * Tricoche, EuroVis 2010): a pointerless octree or kd-tree stored as one block-sparse matrix per
 * level, built in OpenCL (or on the host). Single queries run on the host through the usual
 * locator interface; batches of points (FindCellsForPoints) or rays (IntersectRays) run as
 * OpenCL kernels, in chunks of ChunkSize so that device memory stays bounded.
 *
 * Exactness (docs/design.md section 5). In ADAPTIVE precision (the default) a point in the closure of
 * the mesh is never reported outside, and every returned cell contains its point: the fast path
 * (float in OpenCL, double on the host) only accepts answers it can certify; the others are
 * decided again in double, and exact ties with exact predicates (Shewchuk's orient3d, from
 * libtet) on the input's own coordinates. A point on a face, edge or vertex shared by several
 * cells gets the cell of smallest id, on every run, thread count and backend. Rays against
 * triangles are watertight. How often each path was taken is reported after every batch.
 *
 * Input: vtkPolyData of triangles, polygons and triangle strips (polygons and strips are
 * triangulated internally; answers name the original cell), or vtkUnstructuredGrid of
 * tetrahedra. Degenerate cells (no volume or no area, exactly) are skipped with one warning and
 * never returned (GetNumberOfSkippedCells). Any other cell type, non-finite coordinates, only
 * degenerate cells or an empty data set give an error naming the first offending cell or point,
 * and no structure is built.
 *
 * @warning Of vtkLocator's and vtkAbstractCellLocator's parameters, Tolerance (the tol2 of the
 * FindCell(x) form), Automatic and MaxLevel (MaxLevel bounds the height when Automatic is off),
 * UseExistingSearchStructure and CacheCellBounds are honoured; NumberOfCellsPerNode,
 * RetainCellLists and LazyEvaluation are not used (see LeafBudget). FindCell honours tol2: with
 * no cell containing the point, the closest cell within sqrt(tol2) is returned (VTK's own
 * locators ignore tol2 in 9.1).
 *
 * @warning Queries that take a vtkGenericCell* are thread safe on a built locator. The others
 * use an internal cell, as in VTK.
 *
 * @sa vtkStaticCellLocator vtkCellTreeLocator vtkMatrixTreeOpenCLContext
 */
#ifndef vtkMatrixTreeLocator_h
#define vtkMatrixTreeLocator_h

#include "vtkAbstractCellLocator.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro
#include "vtkVersion.h"              // for VTK_VERSION_NUMBER

#include <array>  // for std::array
#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkDataArray;
class vtkDoubleArray;
class vtkIdTypeArray;
struct vtkMatrixTreeLocatorInternals;
struct mtBatchSettings;

class VTKMATRIXTREECORE_EXPORT vtkMatrixTreeLocator : public vtkAbstractCellLocator
{
public:
  static vtkMatrixTreeLocator* New();
  // NewInstance copies the settings (NewInstanceInternal, below): not vtkTypeMacro's plain New().
  vtkAbstractTypeMacro(vtkMatrixTreeLocator, vtkAbstractCellLocator);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum TreeTypes
  {
    OCTREE = 0,
    KD_TREE = 1,
    GENERAL_KD_TREE = 2
  };
  enum Precisions
  {
    FLOAT32 = 0,
    FLOAT64 = 1,
    ADAPTIVE = 2
  };
  enum Backends
  {
    AUTO = 0,
    OPENCL = 1,
    HOST = 2
  };

  ///@{
  /** The kind of tree: OCTREE (default), KD_TREE (midpoint splits of the widest axis), or
   * GENERAL_KD_TREE (split positions stored per node: SAH for triangles, median for tets). */
  vtkSetClampMacro(TreeType, int, OCTREE, GENERAL_KD_TREE);
  vtkGetMacro(TreeType, int);
  void SetTreeTypeToOctree() { this->SetTreeType(OCTREE); }
  void SetTreeTypeToKdTree() { this->SetTreeType(KD_TREE); }
  void SetTreeTypeToGeneralKdTree() { this->SetTreeType(GENERAL_KD_TREE); }
  ///@}

  ///@{
  /** Arithmetic of batch queries: FLOAT32, FLOAT64 (plain, uncertified), or ADAPTIVE (default:
   * float with certified fallback to double and exact predicates). Single queries are always
   * certified the same way. Where float arithmetic would over- or underflow over the mesh
   * (extents outside 2^-30 to 2^40, about 1e-9 to 1e12), the float path is not used at all:
   * certified double answers, whatever the precision. Meshes with extents outside 2^-250 to
   * 2^300 (about 5e-76 to 2e90) are refused with an error. */
  void SetPrecision(int value); // clamped to [FLOAT32, ADAPTIVE]; a query setting: no rebuild
  vtkGetMacro(Precision, int);
  void SetPrecisionToFloat32() { this->SetPrecision(FLOAT32); }
  void SetPrecisionToFloat64() { this->SetPrecision(FLOAT64); }
  void SetPrecisionToAdaptive() { this->SetPrecision(ADAPTIVE); }
  ///@}

  ///@{
  /** Where the tree is built and batches run: AUTO (default: OpenCL on a usable GPU or other
   * accelerator; the host when the only device is a CPU, where the host runs the same code
   * faster than an OpenCL CPU driver, as measured, or when no device is usable), OPENCL (an
   * error when no device is usable), HOST. */
  void SetBackend(int value); // clamped to [AUTO, HOST]; a query setting: no rebuild
  vtkGetMacro(Backend, int);
  void SetBackendToAuto() { this->SetBackend(AUTO); }
  void SetBackendToOpenCL() { this->SetBackend(OPENCL); }
  void SetBackendToHost() { this->SetBackend(HOST); }
  ///@}

  ///@{
  /** A node is split while it holds more cells than this (0, the default: chosen from the
   * input, 64 for tetrahedra, 128 for triangles). */
  vtkSetClampMacro(LeafBudget, int, 0, VTK_INT_MAX);
  vtkGetMacro(LeafBudget, int);
  ///@}

  ///@{
  /** The largest height of the tree (0, the default: chosen from the input). */
  vtkSetClampMacro(MaxHeight, int, 0, 48);
  vtkGetMacro(MaxHeight, int);
  ///@}

  ///@{
  /** Edge of the matrix blocks as a power of two: 1 << BlockBits (default 3: 8^3 blocks). */
  vtkSetClampMacro(BlockBits, int, 1, 4);
  vtkGetMacro(BlockBits, int);
  ///@}

  ///@{
  /** Points or rays per OpenCL chunk of a batch (default 1M): device memory stays bounded;
   * results do not depend on it. */
  void SetChunkSize(vtkIdType value); // clamped to [256, VTK_ID_MAX]; a query setting: no rebuild
  vtkGetMacro(ChunkSize, vtkIdType);
  ///@}

  ///@{
  /** The settings' names, as PrintSelf shows them: "octree", "kd-tree", "general kd-tree";
   * "float32", "float64", "adaptive"; "auto", "opencl", "host" ("?" for a value out of range). */
  static const char* GetTreeTypeAsString(int type);
  static const char* GetPrecisionAsString(int precision);
  static const char* GetBackendAsString(int backend);
  const char* GetTreeTypeAsString() { return GetTreeTypeAsString(this->TreeType); }
  const char* GetPrecisionAsString() { return GetPrecisionAsString(this->Precision); }
  const char* GetBackendAsString() { return GetBackendAsString(this->Backend); }
  ///@}

  /** Every setting of `other` (tree type, leaf budget, height, blocks, precision, backend, chunk
   * size, and vtkLocator's Automatic, MaxLevel, Tolerance, CacheCellBounds), not its data set:
   * how the filters and mappers that build locators of their own take a prototype's settings.
   * A setting that is already equal is not set again, so a built structure stays. */
  void CopySettings(vtkMatrixTreeLocator* other);

  /* Prototypes. VTK's filters clone a locator prototype with NewInstance() (vtkProbeFilter's
   * SetCellLocatorPrototype, vtkCellLocatorInterpolatedVelocityField's, vtkCellLocatorStrategy
   * copies): NewInstance() of a vtkMatrixTreeLocator is a new locator with this one's settings
   * (CopySettings, and the Debug flag), with no data set and no structure, so the settings set
   * on a prototype reach the locator VTK builds. New() gives the defaults, as always. */

  using vtkAbstractCellLocator::FindCell;
  using vtkAbstractCellLocator::FindClosestPoint;
  using vtkAbstractCellLocator::FindClosestPointWithinRadius;
  using vtkAbstractCellLocator::IntersectWithLine;

  ///@{
  /** Satisfy vtkLocator's interface. BuildLocator rebuilds only when the locator (Modified(), or
   * a setting that shapes the structure; Precision, Backend and ChunkSize apply to queries only)
   * or the data set changed since the last build, or UseExistingSearchStructure is on and a
   * structure exists for the same data set (for another one it rebuilds, with a warning);
   * ForceBuildLocator always does. */
  void BuildLocator() override;
  void ForceBuildLocator();
  void FreeSearchStructure() override;
  /** The boxes of the nodes of `level` (leaves and inner nodes), or of all leaves when level is
   * negative, as quads. */
  void GenerateRepresentation(int level, vtkPolyData* pd) override;
  ///@}

  /** The cell holding x (see the class comment for ties and tol2), or -1. */
  vtkIdType FindCell(
    double x[3], double tol2, vtkGenericCell* cell, double pcoords[3], double* weights) override;
  vtkIdType FindCell(double x[3]) override;
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
  /** VTK 9.2 added this overload and calls it (vtkCellLocatorStrategy, so vtkProbeFilter and
   * ParaView's Resample With Dataset); the base class's falls back to vtkDataSet::FindCell. */
  vtkIdType FindCell(double x[3], double tol2, vtkGenericCell* cell, int& subId, double pcoords[3],
    double* weights) override;
#endif

  /** The first cell hit by the segment p1-p2 (t in [0, 1]); triangles are hit watertight, and
   * within tol of an edge when tol > 0. Returns 1 on a hit. */
  int IntersectWithLine(const double p1[3], const double p2[3], double tol, double& t, double x[3],
    double pcoords[3], int& subId, vtkIdType& cellId, vtkGenericCell* cell) override;

  /** Every intersection of the segment p1-p2 with the cells, in order of t (points and cell ids
   * may be null). Returns the number of intersections. */
  int IntersectWithLine(
    const double p1[3], const double p2[3], vtkPoints* points, vtkIdList* cellIds) override;

  void FindClosestPoint(const double x[3], double closestPoint[3], vtkGenericCell* cell,
    vtkIdType& cellId, int& subId, double& dist2) override;
  vtkIdType FindClosestPointWithinRadius(double x[3], double radius, double closestPoint[3],
    vtkGenericCell* cell, vtkIdType& cellId, int& subId, double& dist2, int& inside) override;

  /** The cells whose bounds meet the box, in increasing id order. */
  void FindCellsWithinBounds(double* bbox, vtkIdList* cells) override;

  /** The cells the segment p1-p2 meets (within `tolerance`), in increasing id order. */
  void FindCellsAlongLine(
    const double p1[3], const double p2[3], double tolerance, vtkIdList* cells) override;

  /** The cells the plane (origin o, normal n) meets (within `tolerance`), in increasing id
   * order. */
  void FindCellsAlongPlane(
    const double o[3], const double n[3], double tolerance, vtkIdList* cells);

  bool InsideCellBounds(double x[3], vtkIdType cellId) override;

  ///@{
  /**
   * Batch point location: N x 3 points (any real type) in, N cell ids out (-1 outside);
   * optionally N x 3 parametric coordinates (of the cell found; zeros where none).
   */
  void FindCellsForPoints(
    vtkDataArray* points, vtkIdTypeArray* cellIds, vtkDoubleArray* pcoords = nullptr);
  ///@}

  /**
   * Batch first hits: per ray (origin, direction: N x 3 each) the first cell hit at t in
   * [0, tMax] (t in units of the direction's length), -1 and tMax when none.
   */
  void IntersectRays(vtkDataArray* origins, vtkDataArray* directions, double tMax,
    vtkIdTypeArray* cellIds, vtkDoubleArray* t);

  /**
   * Batch occlusion (shadow and ambient-occlusion rays): per ray a cell it hits at t in
   * [0, tMax], the first one found in any order, or -1 when it hits none. Which cells are hit
   * is decided as certainly as IntersectRays decides first hits; the search stops at the first
   * hit, so it costs less than IntersectRays.
   */
  void IntersectRaysAny(
    vtkDataArray* origins, vtkDataArray* directions, double tMax, vtkIdTypeArray* cellIds);

  ///@{
  /** The structure: bytes of the tree's buffers (exact), nodes, leaves, height, seconds of the
   * last build, and the bytes of the geometry kept for queries (not part of the tree).
   * (vtkLocator::GetBuildTime() is the build's time stamp, hence GetLastBuildTime for seconds.)
   * GetPointerTreeMemorySize: what a conventional pointer-based tree with the same nodes and
   * leaf lists would take (64-bit child pointers), for comparison. */
  vtkIdType GetMemorySize();
  vtkIdType GetPointerTreeMemorySize();
  vtkIdType GetNumberOfNodes();
  vtkIdType GetNumberOfLeaves();
  /** The entries of all leaf lists: a cell listed in k leaves counts k times. */
  vtkIdType GetNumberOfLeafItems();
  int GetTreeHeight();
  double GetLastBuildTime();
  /** Bytes of the primitives' copies the queries read (global, local, float), their cells, and
   * for triangles the boxes host rays test before a leaf's triangles (made by the first host
   * ray batch after a build: 6 floats per four items of a leaf, per 16, 64 and 256). */
  vtkIdType GetGeometryMemorySize();
  ///@}

  /** How many working and result arrays had to grow during the last build (of this locator and
   * its tree builder). A rebuild of the same mesh with moved points (a deforming mesh, rebuilt
   * every frame: change the points, Modified(), BuildLocator) reuses what the previous build
   * allocated, and this is 0 then unless the tree grew by more than half. */
  int GetLastBuildAllocations() const;

  /** How many times this locator has built its structure (ForceBuildLocator, or BuildLocator
   * and the queries when it was stale). Queries on several threads that find the mesh modified
   * wait for one rebuild: this grows by one. */
  vtkIdType GetNumberOfBuilds() const;

  /** Cells the last build left out because they are degenerate: tetrahedra of zero volume and
   * triangles (or polygons, strips) of zero area, decided exactly. They are never returned; the
   * build warns once with their number and the first one. A data set of degenerate cells only
   * is an error. */
  vtkIdType GetNumberOfSkippedCells() const;

  ///@{
  /** Figures of the last batch: queries decided by the fast (float) stage, by the double
   * stage, by exact predicates (each query counted once, at the stage that decided it: the three
   * sum to the batch's size; FLOAT64 batches start in double); node lookups and primitive tests;
   * the backend that ran it ("OpenCL" or "host"). */
  vtkIdType GetLastCertifiedFloat() const;
  vtkIdType GetLastRedoneInDouble() const;
  vtkIdType GetLastDecidedExactly() const;
  vtkIdType GetLastNodeLookups() const;
  vtkIdType GetLastPrimitiveTests() const;
  const char* GetLastBackendUsed() const;
  ///@}

  /** Whether the last build ran in OpenCL. */
  bool GetBuiltWithOpenCL() const;

  /** Copies of the whole tree between host and device since the last build. An OpenCL build
   * leaves its tree on the device, where OPENCL batches read it: 0 until a host query (FindCell,
   * say) needs the tree on the host and downloads it, once. A host build is uploaded, once, by
   * the first OPENCL batch. */
  int GetNumberOfTreeTransfers() const;

  /** Why `backend` cannot run here, as an error message; empty when it can (OPENCL needs a
   * usable OpenCL device; AUTO and HOST always run). The locator and the mappers report it. */
  static std::string GetBackendProblem(int backend);

protected:
  vtkMatrixTreeLocator();
  vtkObjectBase* NewInstanceInternal() const override;
  ~vtkMatrixTreeLocator() override;

  int TreeType = OCTREE;
  int Precision = ADAPTIVE;
  int Backend = AUTO;
  int LeafBudget = 0;
  int MaxHeight = 0;
  int BlockBits = 3;
  vtkIdType ChunkSize = 1 << 20;

private:
  vtkMatrixTreeLocator(const vtkMatrixTreeLocator&) = delete;
  void operator=(const vtkMatrixTreeLocator&) = delete;

  // Whether a structure exists that answers queries (building it if needed).
  bool EnsureBuilt();
  // The settings that shape the structure (a change of any other setting needs no rebuild).
  std::array<int, 8> StructureSettings() const;
  // Whether builds and batches run in OpenCL (Backend, and AUTO's choice).
  bool UseOpenCL() const;
  // What a batch takes from the settings (and the structure, built if needed).
  mtBatchSettings GetBatchSettings();
  // Sets a query-only setting (Precision, Backend, ChunkSize): Modified(), but no rebuild.
  template <class T>
  void SetQuerySetting(T& setting, T value);
  bool Build();

  std::unique_ptr<vtkMatrixTreeLocatorInternals> Internals;
};

#endif
