/**
 * @file mtLocatorInternals.h
 * @brief The state of a vtkMatrixTreeLocator and the parts that work on it.
 *
 * vtkMatrixTreeLocator.cxx is the VTK class (settings, build orchestration, VTK's single
 * queries); the parts are
 * - mtLocatorGeometry.cxx: the primitives of a data set (extraction and checks, in parallel),
 * - mtLocatorSearch.cxx: host searches of the tree (exact location, closest primitive, leaves),
 * - mtLocatorLadder.h / mtLocatorBatch.cxx: the one certification ladder (fast, double, exact;
 *   each stage on the device or the host) that single queries and batches of points and rays
 *   go up.
 *
 * Not wrapped for Python; include it only from the locator's sources.
 */
#ifndef mtLocatorInternals_h
#define mtLocatorInternals_h

#include "mtMatrixTree.h"
#include "mtMatrixTreeBuilder.h"
#include "mtMatrixTreeDevice.h"
#include "mtOpenCL.h"
#include "mtPrecision.h"

#include "vtkIdList.h"
#include "vtkType.h"

#include <Eigen/Dense>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

class vtkDataSet;

namespace mt
{
namespace locator
{
using Vec3 = Eigen::Vector3d;

/** Whether every one of n values is finite: a single query with NaN or infinite input finds
 * nothing (NaN compares false everywhere, and the traversal took that for "inside everything"). */
inline bool AllFinite(const double* v, int n)
{
  for (int k = 0; k < n; ++k)
  {
    if (!std::isfinite(v[k]))
    {
      return false;
    }
  }
  return true;
}

/** Closest point of a triangle (Ericson, Real-Time Collision Detection, 5.1.5). */
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/** Whether the segment a + t dir, t in [0, 1], meets the closed box [lo - tol, hi + tol]. */
bool SegmentMeetsBox(
  const double a[3], const double dir[3], const double lo[3], const double hi[3], double tol);

/** Squared distance from p to a box (0 inside). */
double BoxDistance2(const mt::f64::mtBounds& box, const double p[3]);

/** The Morton code (10 bits per axis) of a point at fractions f of a box along each axis
 * (clamped to [0, 1]): sorting by it puts points that are close in space close in memory. */
inline std::uint64_t MortonCode(const double f[3])
{
  std::uint64_t code = 0;
  for (int a = 0; a < 3; ++a)
  {
    const std::uint64_t q = f[a] >= 0.0 && f[a] < 1.0 ? static_cast<std::uint64_t>(f[a] * 1024.0)
                                                      : (f[a] >= 1.0 ? 1023 : 0);
    for (int bit = 0; bit < 10; ++bit)
    {
      code |= ((q >> bit) & 1u) << (3 * bit + a);
    }
  }
  return code;
}

/** A node of the tree while searching it from the root. */
struct NodeVisit
{
  double Distance2;
  int Level;
  mt_i32 Index[3];
  mt::f64::mtBounds Box;
  bool operator>(const NodeVisit& other) const { return this->Distance2 > other.Distance2; }
};

/** What a batch counts (batches may run on several threads: each counts its own). Every query
 * is counted once, at the stage that decided it. */
struct BatchCounts
{
  vtkIdType CertifiedFloat = 0, RedoneInDouble = 0, DecidedExactly = 0;
  vtkIdType Lookups = 0, PrimitiveTests = 0;
  const char* Backend = "none";
};
} // namespace locator
} // namespace mt

//==============================================================================
struct vtkMatrixTreeLocatorInternals
{
  using Vec3 = mt::locator::Vec3;
  using BatchCounts = mt::locator::BatchCounts;

  int N = 0;                            // points per primitive: 3 triangles, 4 tetrahedra
  std::vector<vtkIdType> PrimitiveCell; // the data set's cell of each primitive
  std::vector<mt_u32> LeafRank; // tetrahedra: each primitive's place in leaf order (its cell)
  // Working arrays of the extraction, kept for the next build (a deforming mesh).
  struct
  {
    std::vector<std::uint64_t> Codes, Keys;
    std::vector<std::uint32_t> Order, Values;
    std::vector<signed char> Flags; // per cell: orientation, or what is wrong with it
    std::vector<signed char> Skip;  // per cell: 2 where it is left out (degenerate)
    // Volume meshes: each cell's first tetrahedron, the tetrahedra's point ids and cells, and
    // the sort's working values.
    std::vector<vtkIdType> FirstTetrahedron, TetrahedronIds, CellOf;
    std::vector<std::uint32_t> SortValues;
  } Scratch;
  int Allocations = 0; // arrays (of this object and the builder) that grew in the last build
  // Cells with no volume (tetrahedra) or no area (triangles), exactly: left out of the tree, so
  // never returned. Their number and the first one, of the last build.
  vtkIdType SkippedCells = 0;
  vtkIdType FirstSkippedCell = -1;
  // Cells of a volume mesh with no volume by type (vertices, lines, polygons): ignored.
  vtkIdType IgnoredCells = 0;

  // Resizes a kept array, counting the times it must grow (rebuilds of a deforming mesh reuse
  // every array: see GetLastBuildAllocations).
  template <typename T>
  std::vector<T>& Fit(std::vector<T>& v, std::size_t n)
  {
    this->Allocations += mtMatrixTreeBuilder::Fit(v, n);
    return v;
  }
  std::vector<double> Global; // primitive points, global, tetrahedra positive
  std::vector<double> Local;  // the same, local (x - Origin)
  std::vector<float> LocalFloat;
  std::vector<float> Planes; // tetrahedra: 4 face planes (unit outward normal, offset) each
  double PlaneBound = 0.0;   // bound on the error of a float plane test anywhere in the domain
  mtMatrixTree Tree;
  mtMatrixTreeBuilder Builder;
  std::atomic<bool> Built{ false };
  vtkDataSet* BuiltFor = nullptr;     // the data set of the build (not owned)
  std::array<int, 8> BuiltSettings{}; // vtkMatrixTreeLocator::StructureSettings() at the build
  bool BuiltWithOpenCL = false;
  double BuildSeconds = 0.0;
  double InputErrorDouble = 0.0; // bound on the rounding of a local coordinate
  double InputErrorFloat = 0.0;
  bool FloatCertifies = true; // by the domain's extent (Build)
  bool WarnedOpenCL = false;

  // What batches read on the device besides the tree (Tree.GetDeviceCopy(): left there by an
  // OpenCL build, or uploaded by the first batch after a host build): the geometry and the
  // programs, made on the first batch after a build (PrepareDevice).
  struct Device
  {
    mtOpenCLDevice* CL = nullptr;
    bool HasDouble = false;
    std::shared_ptr<mtMatrixTreeDevice> Tree;
    cl::Buffer Geometry[2];
    cl::Buffer Planes; // float face planes of tetrahedra
    cl::Program Programs[2];
    // The ray groups (RayGroups), uploaded by the first ray batch on the device that tests them
    // (UseRayGroups false: none, the domain's coordinates do not fit float).
    std::mutex RayGroupsMutex;
    bool RayGroupsReady = false;
    bool UseRayGroups = false;
    cl::Buffer RayGroupItems;
    std::array<cl::Buffer, MT_RAY_GROUP_LEVELS> RayGroupStart, RayGroupBoxes;
  };
  std::unique_ptr<Device> OnDevice;
  std::mutex DeviceMutex; // the first batches on several threads fill OnDevice once

  // Host rays: boxes over each leaf's triangles, MT_RAY_GROUP at a time (mtRayGroups), made by
  // the first host ray batch after a build (PrepareRayGroups; point queries never need them).
  mutable struct
  {
    std::vector<mt_i32> Items; // LeafItems, each leaf's in the groups' order
    std::array<std::vector<mt_i32>, MT_RAY_GROUP_LEVELS> Start;
    std::array<std::vector<float>, MT_RAY_GROUP_LEVELS> Boxes;
    std::atomic<bool> Ready{ false };
    std::mutex Mutex;
  } RayGroups;
  /** The ray groups of the current tree, made once (thread safe). */
  void PrepareRayGroups() const;
  template <class Groups>
  Groups RayGroupsView() const
  {
    Groups groups;
    groups.Items = this->RayGroups.Items.data();
    for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
    {
      groups.Start[level] = this->RayGroups.Start[level].data();
      groups.Boxes[level] = this->RayGroups.Boxes[level].data();
    }
    return groups;
  }
  std::size_t RayGroupsMemorySize() const;

  // Queries on several threads may each find the structure stale: one builds under BuildMutex,
  // the others wait. VerifiedAt is the locator's and the data set's latest MTime when the
  // structure was last found fresh or (re)built, successfully or not, for VerifiedFor: a query
  // that sees both unchanged needs no lock, and a refused mesh is not checked again per query.
  std::mutex BuildMutex;
  std::atomic<vtkMTimeType> VerifiedAt{ 0 };
  std::atomic<vtkIdType> Builds{ 0 };
  // The locator's MTime right after a query setting changed (Precision, Backend, ChunkSize):
  // if it is still the MTime, only query settings changed since the build (or the structure's
  // settings compare equal), and no rebuild is needed; Modified() after it means rebuild.
  vtkMTimeType QueryChangeMTime = 0;
  bool WarnedExistingStructure = false;
  std::atomic<vtkDataSet*> VerifiedFor{ nullptr };

  // The last batch's counts, published when it ends.
  mutable std::mutex LastBatchMutex;
  BatchCounts LastBatch;
  BatchCounts GetLastBatch() const
  {
    std::lock_guard<std::mutex> lock(this->LastBatchMutex);
    return this->LastBatch;
  }
  // Publishes a batch's counts when the batch returns, whichever way.
  struct BatchScope
  {
    vtkMatrixTreeLocatorInternals& In;
    BatchCounts Counts;
    explicit BatchScope(vtkMatrixTreeLocatorInternals& in)
      : In(in)
    {
    }
    ~BatchScope()
    {
      std::lock_guard<std::mutex> lock(this->In.LastBatchMutex);
      this->In.LastBatch = this->Counts;
    }
  };

  const double* GlobalPoint(vtkIdType primitive, int k) const
  {
    return this->Global.data() + 3 * (this->N * primitive + k);
  }
  Vec3 LocalPoint(vtkIdType primitive, int k) const
  {
    const double* p = this->Local.data() + 3 * (this->N * primitive + k);
    return Vec3(p[0], p[1], p[2]);
  }
  void ToLocal(const double x[3], double p[3]) const { this->Tree.ToLocal(x, p); }

  //@{
  /** The primitives of a data set (mtLocatorGeometry.cxx): N, Global, PrimitiveCell and
   * LeafRank from a vtkUnstructuredGrid of tetrahedra or a vtkPolyData of polygons and strips
   * (mtCheckMesh has passed it). Returns an empty string, or what is wrong with the first
   * offending cell. */
  std::string ExtractPrimitives(vtkDataSet* data);
  /** The face planes of the tetrahedra (local coordinates, double, rounded to float) and the
   * bound on a float plane test's error (PlaneBound). */
  void ComputePlanes();
  //@}

  //@{
  /** Host searches (mtLocatorSearch.cxx). */
  // Exact: whether the closed tetrahedron (positive) holds global point x.
  bool ExactTetContains(vtkIdType t, const double x[3]) const;
  // Exact point location: the primitive of smallest cell id that holds global point x, or -1.
  vtkIdType ExactLocate(const double x[3]) const;
  // Squared distance from local point p to primitive q, and the closest point (local).
  double PrimitiveDistance2(vtkIdType q, const double p[3], Vec3& closest) const;
  // Best-first search for the closest primitive to local point p within sqrt(bound2).
  vtkIdType Closest(const double p[3], double bound2, Vec3& closest, double& dist2) const;
  // The children of node n (found at `slot` of its level) appended to `out`.
  void PushChildren(
    const mt::locator::NodeVisit& n, mt_i32 slot, std::vector<mt::locator::NodeVisit>& out) const;
  // The root cells as nodes to visit.
  void PushRoots(std::vector<mt::locator::NodeVisit>& out) const;
  //@}

  /** The device copies for batches (mtLocatorBatch.cxx): made once per build, or null when no
   * OpenCL device is usable. */
  Device* PrepareDevice();

  /** Calls visit(primitive) for the primitives of every leaf whose box `accept` takes, visiting
   * only nodes whose box it takes (a search from the root cells down). */
  template <typename Accept, typename Visit>
  void VisitLeaves(Accept&& accept, Visit&& visit) const
  {
    const mt::f64::mtTreeView view = this->Tree.View();
    std::vector<mt::locator::NodeVisit> stack;
    this->PushRoots(stack);
    while (!stack.empty())
    {
      const mt::locator::NodeVisit n = stack.back();
      stack.pop_back();
      if (!accept(n.Box))
      {
        continue;
      }
      this->ExpandNode(view, n, stack, visit);
    }
  }

  /** Node n of the tree: nothing if it does not exist, visit(primitive) for each primitive of a
   * leaf, its children appended to `children` for an inner node. */
  template <typename Visit>
  void ExpandNode(const mt::f64::mtTreeView& view, const mt::locator::NodeVisit& n,
    std::vector<mt::locator::NodeVisit>& children, Visit&& visit) const
  {
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt_i32 slot;
    const mt_i32 entry = mt::f64::mtTreeEntry(&view, n.Level, n.Index, &slot, &c);
    if (entry >= 0)
    {
      for (mt_i32 k = this->Tree.LeafStart[entry]; k < this->Tree.LeafStart[entry + 1]; ++k)
      {
        visit(this->Tree.LeafItems[k]);
      }
    }
    else if (entry != MT_NODE_ABSENT)
    {
      this->PushChildren(n, slot, children);
    }
  }

  /** The cells of the primitives that `test(q)` accepts in the leaves that `accept(box)` keeps,
   * each cell once and in increasing id order (a cell's other primitives are skipped once it is
   * taken). */
  template <typename Accept, typename Test>
  void CollectCells(vtkIdType numberOfCells, Accept&& accept, Test&& test, vtkIdList* cells) const
  {
    std::vector<char> taken(numberOfCells, 0);
    this->VisitLeaves(accept,
      [&](mt_i32 q)
      {
        const vtkIdType id = this->PrimitiveCell[q];
        if (!taken[id] && test(q))
        {
          taken[id] = 1;
        }
      });
    for (vtkIdType id = 0; id < numberOfCells; ++id)
    {
      if (taken[id])
      {
        cells->InsertNextId(id);
      }
    }
  }
};

#endif
