/*=============================================================================
  vtkMatrixTreeLocator

  BuildLocator turns the data set into primitives (tetrahedra, or triangles from the polygons
  and strips of a vtkPolyData), checks them (finite points, supported cells with valid point
  ids, no degenerate ones), stores their points (global double for exact predicates, local
  double for the tree and the kernels, local float for float rays; tetrahedra also as float face
  planes), and builds the matrix tree over them (mtMatrixTreeBuilder, in OpenCL when a device is
  usable). Tetrahedra are stored in Morton order of their centroids and leaves list them in cell
  order (PrimitiveCell maps a primitive to its cell); triangles stay in cell order. Every array
  is kept for the next build: a deforming mesh rebuilds in place.

  Queries read the tree through the shared host/device functions of Kernels/mtShared*.h, in
  double on the host. Point location certifies every decision (mtLocatePoint); a decision that
  cannot be certified is made with exact predicates on the global coordinates (ExactLocate). The
  tie rule (smallest cell id) makes every path give the same answer.

  Batches run as kernels (Kernels/mtLocate.cl) over chunks of points or rays: float first, then
  the uncertain ones again in double, then what is still uncertain on the host, exactly.
=============================================================================*/
#include "vtkMatrixTreeLocator.h"

#include "mtExactPredicates.h"
#include "mtHostPrimitives.h"
#include "mtLocateSource.h"
#include "mtMatrixTree.h"
#include "mtMatrixTreeBuilder.h"
#include "mtMatrixTreeDevice.h"
#include "mtMeshCheck.h"
#include "mtOpenCL.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreeLocator);

namespace
{
using Vec3 = Eigen::Vector3d;
using Clock = std::chrono::steady_clock;

constexpr double UnitDouble = 1.1102230246251565e-16; // 2^-53
constexpr double UnitFloat = 5.9604644775390625e-08;  // 2^-24
// Extents of a domain over which the arithmetic neither over- nor underflows (products of up to
// three local coordinates, error bounds of a few ulps of the extent): the build and the double
// path everywhere in the first range, the float path in the second.
constexpr double MinimumExtent = 0x1p-250, MaximumExtent = 0x1p300;
constexpr double MinimumFloatExtent = 0x1p-30, MaximumFloatExtent = 0x1p40;

// Whether every one of n values is finite: a single query with NaN or infinite input finds
// nothing (NaN compares false everywhere, and the traversal took that for "inside everything").
bool AllFinite(const double* v, int n)
{
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

//------------------------------------------------------------------------------
// Closest point of a triangle (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Whether the segment a + t (b - a), t in [0, 1], meets the closed box [lo - tol, hi + tol].
bool SegmentMeetsBox(
  const double a[3], const double dir[3], const double lo[3], const double hi[3], double tol)
{
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    const double l = lo[k] - tol, h = hi[k] + tol;
    if (dir[k] == 0.0)
    {
      if (a[k] < l || a[k] > h)
      {
        return false;
      }
      continue;
    }
    double u = (l - a[k]) / dir[k], v = (h - a[k]) / dir[k];
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 <= t1;
}

double BoxDistance2(const mt::f64::mtBounds& box, const double p[3])
{
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    const double d =
      p[a] < box.Min[a] ? box.Min[a] - p[a] : (p[a] > box.Max[a] ? p[a] - box.Max[a] : 0.0);
    d2 += d * d;
  }
  return d2;
}

// The Morton code (10 bits per axis) of a point at fractions f of a box along each axis (clamped
// to [0, 1]): sorting by it puts points that are close in space close in memory.
std::uint64_t MortonCode(const double f[3])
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

// A node of the tree while searching it from the root.
struct NodeVisit
{
  double Distance2;
  int Level;
  mt_i32 Index[3];
  mt::f64::mtBounds Box;
  bool operator>(const NodeVisit& other) const { return this->Distance2 > other.Distance2; }
};
} // namespace

//==============================================================================
struct vtkMatrixTreeLocatorInternals
{
  int N = 0;                            // points per primitive: 3 triangles, 4 tetrahedra
  std::vector<vtkIdType> PrimitiveCell; // the data set's cell of each primitive
  std::vector<mt_u32> LeafRank; // tetrahedra: each primitive's place in leaf order (its cell)
  // Working arrays of the extraction, kept for the next build (a deforming mesh).
  struct
  {
    std::vector<std::uint64_t> Codes, Keys;
    std::vector<std::uint32_t> Order, Values;
    std::vector<signed char> Flags; // per cell: orientation, or what is wrong with it
  } Scratch;
  int Allocations = 0; // arrays (of this object and the builder) that grew in the last build

  // Resizes a kept array, counting the times it must grow (rebuilds of a deforming mesh reuse
  // every array: see GetLastBuildAllocations).
  template <typename T>
  std::vector<T>& Fit(std::vector<T>& v, std::size_t n)
  {
    if (v.capacity() < n)
    {
      ++this->Allocations;
      v.reserve(mtMatrixTreeBuilder::GrownCapacity(n));
    }
    v.resize(n);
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
  // programs, made on the first batch after a build.
  struct Device
  {
    mtOpenCLDevice* CL = nullptr;
    bool HasDouble = false;
    std::shared_ptr<mtMatrixTreeDevice> Tree;
    cl::Buffer Geometry[2];
    cl::Buffer Planes; // float face planes of tetrahedra
    cl::Program Programs[2];
  };
  std::unique_ptr<Device> OnDevice;
  std::mutex DeviceMutex; // the first batches on several threads fill OnDevice once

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

  // What a batch counts: its own (batches may run on several threads), published as the last
  // batch's when it ends.
  struct BatchCounts
  {
    vtkIdType CertifiedFloat = 0, RedoneInDouble = 0, DecidedExactly = 0;
    vtkIdType Lookups = 0, PrimitiveTests = 0;
    const char* Backend = "none";
  };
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

  // Exact: whether the closed tetrahedron (positive) holds global point x.
  bool ExactTetContains(vtkIdType t, const double x[3]) const
  {
    const double* v[4] = { this->GlobalPoint(t, 0), this->GlobalPoint(t, 1),
      this->GlobalPoint(t, 2), this->GlobalPoint(t, 3) };
    return mtTetrahedronContains(v, x);
  }

  // Exact point location: the leaves around x (mtTreeLeavesAround), exact predicates; the cell
  // of smallest id that holds x.
  vtkIdType ExactLocate(const double x[3]) const
  {
    double p[3];
    this->ToLocal(x, p);
    const mt::f64::mtTreeView view = this->Tree.View();
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt_i32 leaves[8];
    const int count = mt::f64::mtTreeLeavesAround(&view, p, leaves, &c);
    vtkIdType best = -1;
    for (int l = 0; l < count; ++l)
    {
      for (mt_i32 k = this->Tree.LeafStart[leaves[l]]; k < this->Tree.LeafStart[leaves[l] + 1]; ++k)
      {
        const mt_i32 t = this->Tree.LeafItems[k];
        if (best >= 0 && this->PrimitiveCell[t] >= this->PrimitiveCell[best])
        {
          break; // leaves list their cells in increasing order of cell id
        }
        if (this->ExactTetContains(t, x))
        {
          best = t;
          break;
        }
      }
    }
    return best;
  }

  // Certified point location on the host: the float plane test, then double, then exact
  // predicates; `path` says which decided (0 float, 1 double, 2 exact).
  vtkIdType Locate(const double x[3], const mt::f32::mtTreeView& floatView,
    const mt::f64::mtTreeView& view, mt::f64::mtTraversalCounters& c, int& path) const
  {
    double p[3];
    this->ToLocal(x, p);
    mt_i32 found = MT_LOCATE_UNCERTAIN;
    path = 0;
    if (this->FloatCertifies)
    {
      const float pf[3] = { static_cast<float>(p[0]), static_cast<float>(p[1]),
        static_cast<float>(p[2]) };
      mt::f32::mtTraversalCounters cf = { 0, 0, 0, 0 };
      found = mt::f32::mtLocatePointPlanes(&floatView, this->Planes.data(), pf,
        static_cast<float>(this->PlaneBound), static_cast<float>(this->InputErrorFloat), &cf);
      c.Lookups += cf.Lookups;
      c.PrimitiveTests += cf.PrimitiveTests;
    }
    if (found == MT_LOCATE_UNCERTAIN)
    {
      path = 1;
      found = mt::f64::mtLocatePoint(&view, this->Local.data(), p, this->InputErrorDouble, 1, &c);
    }
    if (found == MT_LOCATE_UNCERTAIN)
    {
      path = 2;
      return this->ExactLocate(x);
    }
    return found >= 0 ? found : -1;
  }

  // The face planes of the tetrahedra (local coordinates, double, rounded to float).
  void ComputePlanes()
  {
    const std::size_t n = this->PrimitiveCell.size();
    this->Fit(this->Planes, 16 * n);
    static const int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    vtkSMPTools::For(0, static_cast<vtkIdType>(n),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType t = b; t < e; ++t)
        {
          for (int f = 0; f < 4; ++f)
          {
            const Vec3 a = this->LocalPoint(t, faces[f][0]), u = this->LocalPoint(t, faces[f][1]),
                       w = this->LocalPoint(t, faces[f][2]), opposite = this->LocalPoint(t, f);
            Vec3 normal = (u - a).cross(w - a).normalized();
            double d = -normal.dot(a);
            if (normal.dot(opposite) + d > 0.0)
            {
              normal = -normal;
              d = -d;
            }
            float* q = this->Planes.data() + 16 * t + 4 * f;
            q[0] = static_cast<float>(normal[0]);
            q[1] = static_cast<float>(normal[1]);
            q[2] = static_cast<float>(normal[2]);
            q[3] = static_cast<float>(d);
          }
        }
      });
    // |n| = 1 and |p|, |d| <= sqrt(3) E in the domain [0, E]^3: the stored coefficients, the
    // query's float coordinates and the four float operations each err by a few ulps of
    // sqrt(3) E (10 sqrt(3) in all, see mtTetrahedronContainsPlanes); twice that for safety,
    // and the double plane's own error.
    const double extent =
      std::max({ this->Tree.Extent[0], this->Tree.Extent[1], this->Tree.Extent[2] });
    this->PlaneBound = 20.0 * std::sqrt(3.0) * UnitFloat * extent + 1e-12 * extent;
  }

  // Extraction of a tetrahedral mesh (mtCheckMesh has passed it), in parallel: every cell
  // checked (a tetrahedron, not flat), its points stored positively oriented, the tetrahedra in Morton
  // order of their centroids (a leaf's tetrahedra then lie close together in memory, and the
  // build reads them in order) while leaves keep listing them in cell order (LeafRank), which is
  // the tie order. Returns an empty string, or what is wrong with the first offending cell.
  std::string ExtractTetrahedra(vtkUnstructuredGrid* grid)
  {
    const vtkIdType numCells = grid->GetNumberOfCells();
    vtkCellArray* cells = grid->GetCells();
    vtkPoints* points = grid->GetPoints();
    double bounds[6];
    points->GetBounds(bounds);
    double scale = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      scale = std::max(scale, bounds[2 * a + 1] - bounds[2 * a]);
    }
    scale = scale > 0.0 ? 1.0 / scale : 0.0;
    // Per cell: its Morton code, and its orientation (0: rejected).
    std::vector<std::uint64_t>& codes = this->Fit(this->Scratch.Codes, numCells);
    std::vector<std::uint32_t>& order = this->Fit(this->Scratch.Order, numCells);
    std::vector<signed char>& orientation = this->Fit(this->Scratch.Flags, numCells);
    vtkSMPThreadLocalObject<vtkIdList> lists;
    vtkSMPTools::For(0, numCells,
      [&](vtkIdType begin, vtkIdType end)
      {
        vtkIdList* ids = lists.Local();
        for (vtkIdType c = begin; c < end; ++c)
        {
          double p[4][3];
          orientation[c] = 0;
          codes[c] = 0;
          order[c] = static_cast<std::uint32_t>(c);
          if (grid->GetCellType(c) != VTK_TETRA)
          {
            continue;
          }
          this->TetrahedronPoints(cells, points, c, ids, p);
          orientation[c] =
            static_cast<signed char>(mtTetrahedronOrientation(p[0], p[1], p[2], p[3]));
          double f[3];
          for (int a = 0; a < 3; ++a)
          {
            f[a] = (0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]) - bounds[2 * a]) * scale;
          }
          codes[c] = MortonCode(f);
        }
      });
    const auto bad = std::find(orientation.begin(), orientation.end(), 0);
    if (bad != orientation.end())
    {
      return this->DescribeBadTetrahedron(grid, bad - orientation.begin());
    }
    mtHostRadixSort(codes.data(), order.data(), this->Fit(this->Scratch.Keys, numCells).data(),
      this->Fit(this->Scratch.Values, numCells).data(), static_cast<std::size_t>(numCells), 30);
    // The tetrahedra in that order, each ranked by its cell in leaf order.
    this->Fit(this->Global, 12 * static_cast<std::size_t>(numCells));
    this->Fit(this->PrimitiveCell, numCells);
    this->Fit(this->LeafRank, numCells);
    vtkSMPTools::For(0, numCells,
      [&](vtkIdType begin, vtkIdType end)
      {
        vtkIdList* ids = lists.Local();
        for (vtkIdType m = begin; m < end; ++m)
        {
          const vtkIdType c = order[m];
          double p[4][3];
          this->TetrahedronPoints(cells, points, c, ids, p);
          if (orientation[c] < 0)
          {
            std::swap(p[0], p[1]); // every tetrahedron positively oriented
          }
          std::copy(&p[0][0], &p[0][0] + 12, this->Global.data() + 12 * m);
          this->PrimitiveCell[m] = c;
          this->LeafRank[m] = static_cast<mt_u32>(c);
        }
      });
    return std::string();
  }

  // The four points of tetrahedron c (mtCheckMesh has checked its ids).
  static void TetrahedronPoints(
    vtkCellArray* cells, vtkPoints* points, vtkIdType c, vtkIdList* ids, double p[4][3])
  {
    cells->GetCellAtId(c, ids);
    for (int k = 0; k < 4; ++k)
    {
      points->GetPoint(ids->GetId(k), p[k]);
    }
  }

  // What is wrong with cell c of a tetrahedral mesh (ExtractTetrahedra rejected it).
  static std::string DescribeBadTetrahedron(vtkUnstructuredGrid* grid, vtkIdType c)
  {
    std::ostringstream os;
    const int type = grid->GetCellType(c);
    os << "Cell " << c;
    if (type != VTK_TETRA)
    {
      os << " is a " << vtkCellTypes::GetClassNameFromTypeId(type) << " (type " << type
         << "); a vtkUnstructuredGrid must hold tetrahedra only.";
      return os.str();
    }
    os << " is a degenerate tetrahedron (zero volume, exactly); no search structure was built.";
    return os.str();
  }

  // Whether a triangle is flat: its three points collinear, exactly (every projection has zero
  // area).
  static bool TriangleIsFlat(const double p[3][3])
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      const double a[2] = { p[0][(axis + 1) % 3], p[0][(axis + 2) % 3] };
      const double b[2] = { p[1][(axis + 1) % 3], p[1][(axis + 2) % 3] };
      const double d[2] = { p[2][(axis + 1) % 3], p[2][(axis + 2) % 3] };
      if (mtOrient2d(a, b, d) != 0.0)
      {
        return false;
      }
    }
    return true;
  }

  // Extraction of a surface made of triangles only (what VTK's sources and filters mostly
  // give), in parallel and in cell order. Returns false when the surface holds other cells (the
  // general path triangulates polygons and strips); `problem` names the first cell with no
  // area (mtCheckMesh has checked the ids).
  bool ExtractTriangles(vtkPolyData* surface, std::string& problem)
  {
    const vtkIdType numCells = surface->GetNumberOfCells();
    if (surface->GetNumberOfPolys() != numCells || surface->GetPolys()->IsHomogeneous() != 3)
    {
      return false;
    }
    vtkCellArray* polys = surface->GetPolys();
    vtkPoints* points = surface->GetPoints();
    this->Fit(this->Global, 9 * static_cast<std::size_t>(numCells));
    this->Fit(this->PrimitiveCell, numCells);
    std::vector<signed char>& bad = this->Fit(this->Scratch.Flags, numCells);
    vtkSMPThreadLocalObject<vtkIdList> lists;
    vtkSMPTools::For(0, numCells,
      [&](vtkIdType begin, vtkIdType end)
      {
        vtkIdList* ids = lists.Local();
        for (vtkIdType c = begin; c < end; ++c)
        {
          polys->GetCellAtId(c, ids);
          double p[3][3];
          for (int k = 0; k < 3; ++k)
          {
            points->GetPoint(ids->GetId(k), p[k]);
          }
          bad[c] = TriangleIsFlat(p) ? 1 : 0;
          std::copy(&p[0][0], &p[0][0] + 9, this->Global.data() + 9 * c);
          this->PrimitiveCell[c] = c;
        }
      });
    const auto first = std::find_if(bad.begin(), bad.end(), [](signed char b) { return b != 0; });
    if (first != bad.end())
    {
      std::ostringstream os;
      const vtkIdType c = first - bad.begin();
      os << "Cell " << c << " is degenerate (zero area, exactly); no search structure was built.";
      problem = os.str();
    }
    return true;
  }

  // Squared distance from local point p to primitive q, and the closest point (local).
  double PrimitiveDistance2(vtkIdType q, const double p[3], Vec3& closest) const
  {
    const Vec3 x(p[0], p[1], p[2]);
    if (this->N == 3)
    {
      closest = ClosestPointOnTriangle(
        x, this->LocalPoint(q, 0), this->LocalPoint(q, 1), this->LocalPoint(q, 2));
      return (closest - x).squaredNorm();
    }
    // Inside (certified, else exact): distance 0.
    mt::f64::mt_real v[4][3];
    mt::f64::mtLoadPrimitive(this->Local.data(), 4, q, v);
    int inside = mt::f64::mtTetrahedronContainsCertified(v, p, this->InputErrorDouble);
    if (inside == MT_UNCERTAIN)
    {
      double global[3] = { p[0] + this->Tree.Origin[0], p[1] + this->Tree.Origin[1],
        p[2] + this->Tree.Origin[2] };
      inside = this->ExactTetContains(q, global) ? MT_INSIDE : MT_OUTSIDE_CELL;
    }
    if (inside == MT_INSIDE)
    {
      closest = x;
      return 0.0;
    }
    static const int faces[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } };
    double best = std::numeric_limits<double>::max();
    for (const auto& f : faces)
    {
      const Vec3 y = ClosestPointOnTriangle(
        x, this->LocalPoint(q, f[0]), this->LocalPoint(q, f[1]), this->LocalPoint(q, f[2]));
      const double d2 = (y - x).squaredNorm();
      if (d2 < best)
      {
        best = d2;
        closest = y;
      }
    }
    return best;
  }

  // Calls visit(primitive) for the primitives of every leaf whose box `accept` takes, visiting
  // only nodes whose box it takes (a search from the root cells down).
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

  template <typename Accept, typename Visit>
  void VisitLeaves(Accept&& accept, Visit&& visit) const
  {
    const mt::f64::mtTreeView view = this->Tree.View();
    const auto& root = this->Tree.Levels[0].Grid;
    std::vector<NodeVisit> stack;
    mt_i32 ijk[3];
    for (ijk[2] = 0; ijk[2] < root.Dims[2]; ++ijk[2])
    {
      for (ijk[1] = 0; ijk[1] < root.Dims[1]; ++ijk[1])
      {
        for (ijk[0] = 0; ijk[0] < root.Dims[0]; ++ijk[0])
        {
          NodeVisit n;
          n.Distance2 = 0;
          n.Level = 0;
          std::copy(ijk, ijk + 3, n.Index);
          mt::f64::mtLevelNodeBounds(&root, ijk, &n.Box);
          stack.push_back(n);
        }
      }
    }
    while (!stack.empty())
    {
      const NodeVisit n = stack.back();
      stack.pop_back();
      if (!accept(n.Box))
      {
        continue;
      }
      mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
      mt_i32 slot;
      const mt_i32 entry = mt::f64::mtTreeEntry(&view, n.Level, n.Index, &slot, &c);
      if (entry == MT_NODE_ABSENT)
      {
        continue;
      }
      if (entry >= 0)
      {
        for (mt_i32 k = this->Tree.LeafStart[entry]; k < this->Tree.LeafStart[entry + 1]; ++k)
        {
          visit(this->Tree.LeafItems[k]);
        }
        continue;
      }
      this->PushChildren(view, n, slot, stack);
    }
  }

  template <typename Container>
  void PushChildren(
    const mt::f64::mtTreeView& view, const NodeVisit& n, mt_i32 slot, Container& out) const
  {
    const auto& level = this->Tree.Levels[n.Level];
    const auto& child = this->Tree.Levels[n.Level + 1];
    const int children = mt::f64::mtLevelNumberOfChildren(&level.Grid, &child.Grid);
    const double split = this->Tree.Kind == MT_GENERAL_KD_TREE ? this->Tree.Splits[slot] : 0.0;
    for (int c = 0; c < children; ++c)
    {
      NodeVisit m;
      m.Level = n.Level + 1;
      m.Distance2 = 0;
      mt::f64::mtChildBounds(
        &level, &child, this->Tree.Kind, n.Index, &n.Box, split, c, m.Index, &m.Box);
      (void)view;
      out.push_back(m);
    }
  }

  // Best-first search for the closest primitive to local point p within sqrt(bound2).
  vtkIdType Closest(const double p[3], double bound2, Vec3& closest, double& dist2) const
  {
    const mt::f64::mtTreeView view = this->Tree.View();
    const auto& root = this->Tree.Levels[0].Grid;
    std::priority_queue<NodeVisit, std::vector<NodeVisit>, std::greater<NodeVisit>> queue;
    mt_i32 ijk[3];
    for (ijk[2] = 0; ijk[2] < root.Dims[2]; ++ijk[2])
    {
      for (ijk[1] = 0; ijk[1] < root.Dims[1]; ++ijk[1])
      {
        for (ijk[0] = 0; ijk[0] < root.Dims[0]; ++ijk[0])
        {
          NodeVisit n;
          n.Level = 0;
          std::copy(ijk, ijk + 3, n.Index);
          mt::f64::mtLevelNodeBounds(&root, ijk, &n.Box);
          n.Distance2 = BoxDistance2(n.Box, p);
          queue.push(n);
        }
      }
    }
    vtkIdType best = -1;
    dist2 = bound2;
    std::vector<NodeVisit> children;
    while (!queue.empty())
    {
      const NodeVisit n = queue.top();
      queue.pop();
      if (n.Distance2 > dist2)
      {
        break;
      }
      mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
      mt_i32 slot;
      const mt_i32 entry = mt::f64::mtTreeEntry(&view, n.Level, n.Index, &slot, &c);
      if (entry == MT_NODE_ABSENT)
      {
        continue;
      }
      if (entry >= 0)
      {
        for (mt_i32 k = this->Tree.LeafStart[entry]; k < this->Tree.LeafStart[entry + 1]; ++k)
        {
          const mt_i32 q = this->Tree.LeafItems[k];
          Vec3 y;
          const double d2 = this->PrimitiveDistance2(q, p, y);
          // Ties: the smaller cell id, so the answer does not depend on the order of leaves.
          if (d2 < dist2 ||
            (d2 == dist2 && (best < 0 || this->PrimitiveCell[q] < this->PrimitiveCell[best])))
          {
            best = q;
            dist2 = d2;
            closest = y;
          }
        }
        continue;
      }
      children.clear();
      this->PushChildren(view, n, slot, children);
      for (NodeVisit& m : children)
      {
        m.Distance2 = BoxDistance2(m.Box, p);
        if (m.Distance2 <= dist2)
        {
          queue.push(m);
        }
      }
    }
    return best;
  }
};

//==============================================================================
vtkMatrixTreeLocator::vtkMatrixTreeLocator()
  : Internals(new vtkMatrixTreeLocatorInternals)
{
}

vtkMatrixTreeLocator::~vtkMatrixTreeLocator()
{
  this->FreeCellBounds(); // vtkAbstractCellLocator's destructor does not
}

//------------------------------------------------------------------------------
// Query settings: Modified() (pipelines see the change), but no rebuild (QueryChangeMTime).
template <class T>
void vtkMatrixTreeLocator::SetQuerySetting(T& setting, T value)
{
  if (value != setting)
  {
    setting = value;
    this->Modified();
    this->Internals->QueryChangeMTime = this->GetMTime();
  }
}

void vtkMatrixTreeLocator::SetPrecision(int value)
{
  this->SetQuerySetting(this->Precision, std::min(std::max(value, int(FLOAT32)), int(ADAPTIVE)));
}

void vtkMatrixTreeLocator::SetBackend(int value)
{
  this->SetQuerySetting(this->Backend, std::min(std::max(value, int(AUTO)), int(HOST)));
}

void vtkMatrixTreeLocator::SetChunkSize(vtkIdType value)
{
  this->SetQuerySetting(this->ChunkSize, std::max<vtkIdType>(value, 256));
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FreeSearchStructure()
{
  auto& in = *this->Internals;
  in.Tree.Clear();
  in.PrimitiveCell.clear();
  in.LeafRank.clear();
  in.Global.clear();
  in.Local.clear();
  in.LocalFloat.clear();
  in.Planes.clear();
  in.OnDevice.reset();
  in.Built = false;
  this->FreeCellBounds();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::BuildLocator()
{
  auto& in = *this->Internals;
  vtkDataSet* data = this->DataSet;
  if (this->UseExistingSearchStructure && in.Built)
  {
    if (data == in.BuiltFor)
    {
      return;
    }
    if (!in.WarnedExistingStructure)
    {
      // The structure names cells of another data set: queries would read out of range.
      vtkWarningMacro("UseExistingSearchStructure is on, but the data set is not the one the "
                      "structure was built for: rebuilding.");
      in.WarnedExistingStructure = true;
    }
  }
  const auto latest = [&]
  { return std::max(this->GetMTime(), data ? data->GetMTime() : vtkMTimeType(0)); };
  if (in.VerifiedFor.load() == data && in.VerifiedAt.load() == latest())
  {
    return; // nothing changed since the last look: no lock on the query path
  }
  std::lock_guard<std::mutex> lock(in.BuildMutex);
  if (in.VerifiedFor.load() == data && in.VerifiedAt.load() == latest())
  {
    return; // another thread has just built it
  }
  if (!(in.Built && data == in.BuiltFor && data && this->BuildTime > data->GetMTime() &&
        (this->BuildTime > this->MTime ||
          (this->MTime == in.QueryChangeMTime && in.BuiltSettings == this->StructureSettings()))))
  {
    // Something that shapes the structure changed since the build (the locator's other
    // settings, Precision between FLOAT32 and ADAPTIVE, Backend when the built one serves,
    // apply to queries only).
    this->Build();
  }
  in.VerifiedAt = latest();
  in.VerifiedFor = data;
}

void vtkMatrixTreeLocator::ForceBuildLocator()
{
  auto& in = *this->Internals;
  std::lock_guard<std::mutex> lock(in.BuildMutex);
  this->Build();
  in.VerifiedAt = std::max(this->GetMTime(), this->DataSet ? this->DataSet->GetMTime() : 0);
  in.VerifiedFor = this->DataSet;
}

std::array<int, 8> vtkMatrixTreeLocator::StructureSettings() const
{
  // What shapes the tree: its kind, budget, height, blocks and whether its margin covers float
  // queries. (The backend does not: both build the same tree.)
  return { this->TreeType, this->LeafBudget, this->MaxHeight, this->BlockBits,
    this->Precision != FLOAT64, this->Automatic ? 0 : this->MaxLevel + 1, 0, 0 };
}

bool vtkMatrixTreeLocator::UseOpenCL() const
{
  // AUTO picks by measurement (docs/benchmarks.md): on a CPU device (PoCL) the host runs the
  // same shared code faster (1M tetrahedra: build 3.5 s host against 7.6 s PoCL, 1M points
  // 0.23 s against 0.27 s), so OpenCL is used on GPUs and other accelerators; OPENCL forces it.
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  return context->IsUsable() &&
    (this->Backend == OPENCL || (this->Backend == AUTO && context->GetDeviceType() != "CPU"));
}

bool vtkMatrixTreeLocator::EnsureBuilt()
{
  this->BuildLocator();
  return this->Internals->Built;
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeLocator::Build()
{
  auto& in = *this->Internals;
  ++in.Builds;
  this->FreeSearchStructure();
  in.Allocations = 0;
  const auto start = Clock::now();
  vtkDataSet* data = this->DataSet;
  if (!data)
  {
    vtkErrorMacro("No data set to build a matrix tree over (SetDataSet).");
    return false;
  }
  vtkPolyData* surface = vtkPolyData::SafeDownCast(data);
  vtkUnstructuredGrid* volume = vtkUnstructuredGrid::SafeDownCast(data);
  if (!surface && !volume)
  {
    vtkErrorMacro("vtkMatrixTreeLocator needs a vtkPolyData of triangles or a vtkUnstructuredGrid "
                  "of tetrahedra, not a "
      << data->GetClassName() << ".");
    return false;
  }
  const vtkIdType numCells = data->GetNumberOfCells();
  const vtkIdType numPoints = data->GetNumberOfPoints();
  if (numCells == 0 || numPoints == 0)
  {
    vtkErrorMacro("The data set is empty (" << numCells << " cells, " << numPoints
                                            << " points): nothing to locate.");
    return false;
  }
  {
    const std::string problem = mtCheckMesh(data);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return false;
    }
    double bounds[6];
    data->GetBounds(bounds);
    const double extent =
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    if (!(extent >= MinimumExtent && extent <= MaximumExtent))
    {
      vtkErrorMacro("The mesh's extent ("
        << extent << ") lies outside what the build and the certified double path handle "
        << "without over- or underflow (2^-250 = " << MinimumExtent << " to 2^300 = "
        << MaximumExtent << "); no search structure was built. Scale the mesh first.");
      return false;
    }
  }

  // Primitives.
  in.N = surface ? 3 : 4;
  if (volume)
  {
    const std::string problem = in.ExtractTetrahedra(volume);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return false;
    }
  }
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> triangles;
  bool triangulate = surface != nullptr;
  if (surface)
  {
    // vtkPolyData builds its cell table lazily on first access, which is not thread safe: build
    // it here, so that queries on several threads (GetCell of the cells they find) may follow.
    if (surface->NeedToBuildCells())
    {
      surface->BuildCells();
    }
    std::string problem;
    triangulate = !in.ExtractTriangles(surface, problem);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return false;
    }
    if (triangulate)
    {
      in.Global.clear();
      in.PrimitiveCell.clear();
      in.Global.reserve(static_cast<std::size_t>(numCells) * 9);
    }
  }
  for (vtkIdType c = 0; triangulate && c < numCells; ++c)
  {
    const int type = data->GetCellType(c);
    if (type != VTK_TRIANGLE && type != VTK_POLYGON && type != VTK_QUAD &&
      type != VTK_TRIANGLE_STRIP)
    {
      vtkErrorMacro("Cell " << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type)
                            << " (type " << type
                            << "); a vtkPolyData must hold triangles, polygons or strips.");
      return false;
    }
    data->GetCell(c, cell);
    ids->Reset();
    triangles->Reset();
    if (type == VTK_TRIANGLE)
    {
      for (int k = 0; k < 3; ++k)
      {
        ids->InsertNextId(cell->GetPointId(k));
      }
    }
    else
    {
      cell->Triangulate(0, ids, triangles);
    }
    if (ids->GetNumberOfIds() == 0 || ids->GetNumberOfIds() % 3 != 0)
    {
      vtkErrorMacro("Cell " << c << " (a " << vtkCellTypes::GetClassNameFromTypeId(type)
                            << ") could not be triangulated; it is degenerate.");
      return false;
    }
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); k += 3)
    {
      double p[3][3];
      for (int j = 0; j < 3; ++j)
      {
        data->GetPoint(ids->GetId(k + j), p[j]);
      }
      if (in.TriangleIsFlat(p))
      {
        vtkErrorMacro("Cell " << c
                              << " is degenerate (zero area, exactly); no search structure was "
                                 "built.");
        return false;
      }
      for (int j = 0; j < 3; ++j)
      {
        in.Global.insert(in.Global.end(), p[j], p[j] + 3);
      }
      in.PrimitiveCell.push_back(c);
    }
  }

  // The tree.
  mtMatrixTreeSettings settings;
  settings.Kind = this->TreeType;
  settings.LeafBudget = this->LeafBudget;
  settings.MaxHeight =
    this->MaxHeight > 0 ? this->MaxHeight : (this->Automatic ? 0 : this->MaxLevel);
  settings.BlockBits = this->BlockBits;
  settings.FloatQueries = this->Precision != FLOAT64;
  settings.LeaveOnDevice = true; // batches read it there; host queries download it (once)
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  bool useOpenCL = this->UseOpenCL();
  const std::string problem = GetBackendProblem(this->Backend);
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return false;
  }
  const std::size_t primitives = in.PrimitiveCell.size();
  in.Fit(in.Local, in.Global.size());
  try
  {
    if (useOpenCL)
    {
      in.Builder.SetDevice(context->GetDevice());
      try
      {
        in.Builder.Build(in.Global.data(), primitives, in.N, settings,
          mtMatrixTreeBuilder::Backend::OpenCL, in.Tree, in.LeafRank, &in.Local);
      }
      catch (const mtOpenCLError& e)
      {
        if (this->Backend == OPENCL)
        {
          throw;
        }
        if (!in.WarnedOpenCL)
        {
          vtkWarningMacro("The OpenCL build failed; building on the host instead: " << e.what());
          in.WarnedOpenCL = true;
        }
        useOpenCL = false;
      }
    }
    if (!useOpenCL)
    {
      in.Builder.Build(in.Global.data(), primitives, in.N, settings,
        mtMatrixTreeBuilder::Backend::Host, in.Tree, in.LeafRank, &in.Local);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Building the matrix tree failed: " << e.what());
    in.Tree.Clear();
    return false;
  }
  in.BuiltWithOpenCL = useOpenCL;

  // Local coordinates (the builder left them in Local), in float for float rays, and the bounds
  // on their rounding.
  in.Allocations += in.Builder.GetNumberOfAllocations();
  if (in.N == 3)
  {
    in.Fit(in.LocalFloat, in.Local.size());
    vtkSMPTools::For(0, static_cast<vtkIdType>(in.Local.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          in.LocalFloat[i] = static_cast<float>(in.Local[i]);
        }
      });
  }
  const double extent = std::max({ in.Tree.Extent[0], in.Tree.Extent[1], in.Tree.Extent[2] });
  in.InputErrorDouble = 2.0 * UnitDouble * extent;
  in.InputErrorFloat = 2.0 * (UnitFloat + UnitDouble) * extent;
  // The float path's certificate holds only where its arithmetic neither over- nor underflows
  // over the domain: products of up to three local coordinates, bounds of a few ulps of the
  // extent. Elsewhere queries skip it (certified double instead), never trust it.
  in.FloatCertifies = extent >= MinimumFloatExtent && extent <= MaximumFloatExtent;
  if (in.N == 4)
  {
    in.ComputePlanes();
  }

  if (this->CacheCellBounds)
  {
    this->StoreCellBounds();
  }
  this->Level = in.Tree.GetHeight();
  in.Built = true;
  in.BuiltFor = data;
  in.BuiltSettings = this->StructureSettings();
  in.BuildSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  this->BuildTime.Modified();

  return true;
}

//------------------------------------------------------------------------------
vtkIdType vtkMatrixTreeLocator::FindCell(
  double x[3], double tol2, vtkGenericCell* cell, double pcoords[3], double* weights)
{
  if (!AllFinite(x, 3) || std::isnan(tol2) || !this->EnsureBuilt())
  {
    return -1;
  }
  auto& in = *this->Internals;
  vtkIdType found = -1;
  if (in.N == 4)
  {
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    int path;
    const vtkIdType t = in.Locate(x, in.Tree.ViewFloat(), in.Tree.View(), c, path);
    found = t >= 0 ? in.PrimitiveCell[t] : -1;
  }
  if (found < 0 && (in.N == 3 || tol2 > 0.0))
  {
    // Surfaces hold a point on a cell; volumes with tol2 take the closest cell within sqrt(tol2).
    double p[3];
    in.ToLocal(x, p);
    Vec3 closest;
    double dist2;
    const vtkIdType q = in.Closest(p, std::max(tol2, 0.0), closest, dist2);
    found = q >= 0 ? in.PrimitiveCell[q] : -1;
  }
  if (found >= 0)
  {
    this->DataSet->GetCell(found, cell);
    double closest[3], dist2;
    int subId;
    cell->EvaluatePosition(x, closest, subId, pcoords, dist2, weights);
  }
  return found;
}

vtkIdType vtkMatrixTreeLocator::FindCell(double x[3])
{
  double pcoords[3], weights[VTK_CELL_SIZE];
  return this->FindCell(x, 0.0, this->GenericCell, pcoords, weights);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindClosestPoint(const double x[3], double closestPoint[3],
  vtkGenericCell* cell, vtkIdType& cellId, int& subId, double& dist2)
{
  int inside;
  if (!this->FindClosestPointWithinRadius(
        const_cast<double*>(x), VTK_DOUBLE_MAX, closestPoint, cell, cellId, subId, dist2, inside))
  {
    cellId = -1;
    dist2 = -1.0;
  }
}

vtkIdType vtkMatrixTreeLocator::FindClosestPointWithinRadius(double x[3], double radius,
  double closestPoint[3], vtkGenericCell* cell, vtkIdType& cellId, int& subId, double& dist2,
  int& inside)
{
  cellId = -1;
  inside = 0;
  subId = 0;
  if (!AllFinite(x, 3) || std::isnan(radius) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  double p[3];
  in.ToLocal(x, p);
  Vec3 closest;
  const double bound2 = radius >= std::sqrt(VTK_DOUBLE_MAX) ? VTK_DOUBLE_MAX : radius * radius;
  const vtkIdType q = in.Closest(p, bound2, closest, dist2);
  if (q < 0)
  {
    return 0;
  }
  cellId = in.PrimitiveCell[q];
  // The answer in VTK's terms: the data set's own cell evaluates the position (the closest
  // point, its squared distance, inside or not).
  this->DataSet->GetCell(cellId, cell);
  double pcoords[3], weights[VTK_CELL_SIZE];
  inside = cell->EvaluatePosition(x, closestPoint, subId, pcoords, dist2, weights) == 1;
  return 1;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeLocator::IntersectWithLine(const double p1[3], const double p2[3], double tol,
  double& t, double x[3], double pcoords[3], int& subId, vtkIdType& cellId, vtkGenericCell* cell)
{
  cellId = -1;
  subId = 0;
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !std::isfinite(tol) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  double org[3], dir[3], inv[3];
  in.ToLocal(p1, org);
  for (int a = 0; a < 3; ++a)
  {
    dir[a] = p2[a] - p1[a];
    inv[a] = dir[a] != 0.0 ? 1.0 / dir[a] : 0.0;
  }
  const mt::f64::mtTreeView view = in.Tree.View();
  if (in.N == 3)
  {
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt::f64::mtRayHit hit;
    mt::f64::mtRayFirstHit(&view, in.Local.data(), org, dir, inv, 0.0, 1.0, 0, &hit, &c);
    if (hit.Primitive >= 0)
    {
      cellId = in.PrimitiveCell[hit.Primitive];
      t = hit.T;
      for (int a = 0; a < 3; ++a)
      {
        x[a] = p1[a] + t * dir[a];
      }
      this->DataSet->GetCell(cellId, cell);
      double closest[3], dist2, weights[VTK_CELL_SIZE];
      cell->EvaluatePosition(x, closest, subId, pcoords, dist2, weights);
      return 1;
    }
    if (tol <= 0.0)
    {
      return 0;
    }
  }
  // Tetrahedra (and triangles missed by less than tol): the cells' own test, over the leaves
  // along the segment.
  vtkNew<vtkIdList> candidates;
  this->FindCellsAlongLine(p1, p2, tol, candidates);
  double best = VTK_DOUBLE_MAX;
  vtkNew<vtkGenericCell> work;
  for (vtkIdType k = 0; k < candidates->GetNumberOfIds(); ++k)
  {
    const vtkIdType id = candidates->GetId(k);
    this->DataSet->GetCell(id, work);
    double tk, xk[3], pk[3];
    int sk;
    if (work->IntersectWithLine(p1, p2, tol, tk, xk, pk, sk) && tk < best)
    {
      best = tk;
      cellId = id;
      t = tk;
      std::copy(xk, xk + 3, x);
      std::copy(pk, pk + 3, pcoords);
      subId = sk;
    }
  }
  if (cellId >= 0)
  {
    this->DataSet->GetCell(cellId, cell);
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeLocator::IntersectWithLine(
  const double p1[3], const double p2[3], vtkPoints* points, vtkIdList* cellIds)
{
  if (points)
  {
    points->Reset();
  }
  if (cellIds)
  {
    cellIds->Reset();
  }
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !this->EnsureBuilt())
  {
    return 0;
  }
  auto& in = *this->Internals;
  double org[3], dir[3];
  in.ToLocal(p1, org);
  for (int a = 0; a < 3; ++a)
  {
    dir[a] = p2[a] - p1[a];
  }
  std::vector<std::pair<double, vtkIdType>> hits; // (t, cell)
  std::vector<char> tested(in.PrimitiveCell.size(), 0);
  if (in.N == 3)
  {
    mt::f64::mtWatertightRay ray;
    mt::f64::mtWatertightSetup(org, dir, &ray);
    in.VisitLeaves([&](const mt::f64::mtBounds& box)
      { return SegmentMeetsBox(org, dir, box.Min, box.Max, 0.0); },
      [&](mt_i32 q)
      {
        if (tested[q])
        {
          return;
        }
        tested[q] = 1;
        double v[4][3];
        mt::f64::mtLoadPrimitive(in.Local.data(), 3, q, v);
        double t, u, w;
        if (mt::f64::mtIntersectTriangle(&ray, v[0], v[1], v[2], 0.0, 1.0, &t, &u, &w))
        {
          hits.emplace_back(t, in.PrimitiveCell[q]);
        }
      });
  }
  else
  {
    vtkNew<vtkIdList> candidates;
    this->FindCellsAlongLine(p1, p2, 0.0, candidates);
    vtkNew<vtkGenericCell> work;
    for (vtkIdType k = 0; k < candidates->GetNumberOfIds(); ++k)
    {
      this->DataSet->GetCell(candidates->GetId(k), work);
      double t, x[3], pc[3];
      int sub;
      if (work->IntersectWithLine(p1, p2, 0.0, t, x, pc, sub))
      {
        hits.emplace_back(t, candidates->GetId(k));
      }
    }
  }
  std::sort(hits.begin(), hits.end());
  for (const auto& hit : hits)
  {
    if (points)
    {
      points->InsertNextPoint(
        p1[0] + hit.first * dir[0], p1[1] + hit.first * dir[1], p1[2] + hit.first * dir[2]);
    }
    if (cellIds)
    {
      cellIds->InsertNextId(hit.second);
    }
  }
  return static_cast<int>(hits.size());
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindCellsWithinBounds(double* bbox, vtkIdList* cells)
{
  cells->Reset();
  if (std::any_of(bbox, bbox + 6, [](double v) { return std::isnan(v); }) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double lo[3], hi[3];
  const double glo[3] = { bbox[0], bbox[2], bbox[4] }, ghi[3] = { bbox[1], bbox[3], bbox[5] };
  in.ToLocal(glo, lo);
  in.ToLocal(ghi, hi);
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box)
    {
      for (int a = 0; a < 3; ++a)
      {
        if (box.Max[a] < lo[a] || box.Min[a] > hi[a])
        {
          return false;
        }
      }
      return true;
    },
    [&](mt_i32 q)
    {
      for (int a = 0; a < 3; ++a)
      {
        double mn = VTK_DOUBLE_MAX, mx = -VTK_DOUBLE_MAX;
        for (int k = 0; k < in.N; ++k)
        {
          mn = std::min(mn, in.GlobalPoint(q, k)[a]);
          mx = std::max(mx, in.GlobalPoint(q, k)[a]);
        }
        if (mx < glo[a] || mn > ghi[a])
        {
          return false;
        }
      }
      return true;
    },
    cells);
}

void vtkMatrixTreeLocator::FindCellsAlongLine(
  const double p1[3], const double p2[3], double tolerance, vtkIdList* cells)
{
  // VTK's meaning (vtkCellLocator): the cells whose bounds the segment meets, here grown by the
  // tolerance. Candidates come from the leaves along the segment.
  cells->Reset();
  if (!AllFinite(p1, 3) || !AllFinite(p2, 3) || !std::isfinite(tolerance) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double a[3], b[3];
  in.ToLocal(p1, a);
  in.ToLocal(p2, b);
  const double dir[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double tol = std::max(0.0, tolerance);
  const double dg[3] = { p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2] };
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box) { return SegmentMeetsBox(a, dir, box.Min, box.Max, tol); },
    [&](mt_i32 q)
    {
      double bounds[6];
      this->DataSet->GetCellBounds(in.PrimitiveCell[q], bounds);
      const double lo[3] = { bounds[0], bounds[2], bounds[4] };
      const double hi[3] = { bounds[1], bounds[3], bounds[5] };
      return SegmentMeetsBox(p1, dg, lo, hi, tol);
    },
    cells);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindCellsAlongPlane(
  const double o[3], const double n[3], double tolerance, vtkIdList* cells)
{
  cells->Reset();
  if (!AllFinite(o, 3) || !AllFinite(n, 3) || !std::isfinite(tolerance) || !this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  double origin[3];
  in.ToLocal(o, origin);
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(length > 0.0))
  {
    vtkErrorMacro("FindCellsAlongPlane needs a nonzero normal.");
    return;
  }
  const double normal[3] = { n[0] / length, n[1] / length, n[2] / length };
  const double tol = std::max(0.0, tolerance);
  in.CollectCells(
    this->DataSet->GetNumberOfCells(),
    [&](const mt::f64::mtBounds& box)
    {
      double center = 0.0, radius = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        center += normal[a] * (0.5 * (box.Min[a] + box.Max[a]) - origin[a]);
        radius += 0.5 * (box.Max[a] - box.Min[a]) * std::abs(normal[a]);
      }
      return std::abs(center) <= radius + tol;
    },
    [&](mt_i32 q)
    {
      double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
      for (int k = 0; k < in.N; ++k)
      {
        const Vec3 p = in.LocalPoint(q, k);
        const double d = normal[0] * (p[0] - origin[0]) + normal[1] * (p[1] - origin[1]) +
          normal[2] * (p[2] - origin[2]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      return lo <= tol && hi >= -tol;
    },
    cells);
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeLocator::InsideCellBounds(double x[3], vtkIdType cellId)
{
  if (this->CellBounds)
  {
    const double* b = this->CellBounds[cellId];
    return x[0] >= b[0] && x[0] <= b[1] && x[1] >= b[2] && x[1] <= b[3] && x[2] >= b[4] &&
      x[2] <= b[5];
  }
  return this->Superclass::InsideCellBounds(x, cellId);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::GenerateRepresentation(int level, vtkPolyData* pd)
{
  if (!pd)
  {
    return;
  }
  pd->Initialize();
  if (!this->EnsureBuilt())
  {
    return;
  }
  auto& in = *this->Internals;
  const mtMatrixTree& tree = in.Tree;
  const int levels = tree.GetNumberOfLevels();

  // Primitive references per node: a leaf's own, an inner node's the sum over its children
  // (deepest level first, each node adding its count to its parent).
  auto key = [](const mt_i32 ijk[3])
  {
    return (static_cast<std::uint64_t>(ijk[0]) << 42) ^ (static_cast<std::uint64_t>(ijk[1]) << 21) ^
      static_cast<std::uint64_t>(ijk[2]);
  };
  struct Node
  {
    mt_i32 Index[3];
    mt_i32 Entry;
    long long Count;
  };
  std::vector<std::unordered_map<std::uint64_t, Node>> nodes(levels);
  for (int l = 0; l < levels; ++l)
  {
    tree.VisitNodes(l,
      [&](int, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        Node n{ { ijk[0], ijk[1], ijk[2] }, entry,
          entry >= 0 ? tree.LeafStart[entry + 1] - tree.LeafStart[entry] : 0 };
        nodes[l][key(ijk)] = n;
      });
  }
  for (int l = levels - 1; l > 0; --l)
  {
    const mt::f64::mtLevel child = tree.Levels[l].Grid;
    const mt::f64::mtLevel parent = tree.Levels[l - 1].Grid;
    for (const auto& entry : nodes[l])
    {
      mt_i32 up[3];
      mt::f64::mtLevelAncestorIndex(&child, &parent, entry.second.Index, up);
      auto at = nodes[l - 1].find(key(up));
      if (at != nodes[l - 1].end())
      {
        at->second.Count += entry.second.Count;
      }
    }
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkIntArray> levelArray, leafArray;
  vtkNew<vtkIdTypeArray> countArray;
  levelArray->SetName("Level");
  leafArray->SetName("IsLeaf");
  countArray->SetName("PrimitiveCount");
  auto addBox = [&](const mt::f64::mtBounds& box, int lv, const Node& node)
  {
    const vtkIdType base = points->GetNumberOfPoints();
    for (int c = 0; c < 8; ++c)
    {
      points->InsertNextPoint((c & 1 ? box.Max[0] : box.Min[0]) + tree.Origin[0],
        (c & 2 ? box.Max[1] : box.Min[1]) + tree.Origin[1],
        (c & 4 ? box.Max[2] : box.Min[2]) + tree.Origin[2]);
    }
    static const vtkIdType faces[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 },
      { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
    for (const auto& f : faces)
    {
      const vtkIdType ids[4] = { base + f[0], base + f[1], base + f[2], base + f[3] };
      quads->InsertNextCell(4, ids);
      levelArray->InsertNextValue(lv);
      leafArray->InsertNextValue(node.Entry >= 0);
      countArray->InsertNextValue(node.Count);
    }
  };
  for (int l = 0; l < levels; ++l)
  {
    if (level >= 0 && l != level)
    {
      continue;
    }
    // In a fixed order (the directory's), not the hash map's.
    tree.VisitNodes(l,
      [&](int lv, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        if (level >= 0 || entry >= 0)
        {
          addBox(tree.NodeBounds(lv, ijk), lv, nodes[lv][key(ijk)]);
        }
      });
  }
  pd->SetPoints(points);
  pd->SetPolys(quads);
  pd->GetCellData()->AddArray(levelArray);
  pd->GetCellData()->AddArray(leafArray);
  pd->GetCellData()->SetScalars(countArray);
}

//------------------------------------------------------------------------------
namespace
{
// Reads N x 3 tuples of any real array into global coordinates.
bool ReadTuples(vtkDataArray* array, const char* what, vtkObject* self, std::vector<double>& out)
{
  if (!array || array->GetNumberOfComponents() != 3)
  {
    vtkErrorWithObjectMacro(
      self, << what << " must be an array of 3 components" << (array ? "" : " (got none)") << ".");
    return false;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  out.resize(3 * static_cast<std::size_t>(n));
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        array->GetTuple(i, &out[3 * i]);
      }
    });
  return true;
}

template <typename T>
cl::Buffer UploadOrDummy(mtOpenCLDevice& device, const std::vector<T>& data)
{
  if (data.empty())
  {
    const T zero{};
    return cl::Buffer(
      device.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T), const_cast<T*>(&zero));
  }
  return cl::Buffer(device.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
    sizeof(T) * data.size(), const_cast<T*>(data.data()));
}
} // namespace

// The device copies of the tree and geometry (float and, when available, double).
static vtkMatrixTreeLocatorInternals::Device* PrepareDevice(vtkMatrixTreeLocatorInternals& in)
{
  std::lock_guard<std::mutex> lock(in.DeviceMutex);
  if (in.OnDevice)
  {
    return in.OnDevice.get();
  }
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    return nullptr;
  }
  auto device = std::make_unique<vtkMatrixTreeLocatorInternals::Device>();
  device->CL = context->GetDevice();
  mtOpenCLDevice& cl = *device->CL;
  device->HasDouble = cl.Info().SupportsFloat64;
  device->Tree = in.Tree.GetDeviceCopy();
  if (!device->Tree || device->Tree->Device != device->CL)
  {
    device->Tree = mtMatrixTreeDevice::Upload(in.Tree, cl);
    in.Tree.SetDeviceCopy(device->Tree, true);
    in.Tree.CountTransfer();
  }
  device->Geometry[0] = UploadOrDummy(cl, in.LocalFloat);
  device->Planes = UploadOrDummy(cl, in.Planes);
  device->Programs[0] = cl.GetSharedProgram("mtLocate", mtLocateSource, false);
  if (device->HasDouble)
  {
    device->Geometry[1] = UploadOrDummy(cl, in.Local);
    device->Programs[1] = cl.GetSharedProgram("mtLocate", mtLocateSource, true);
  }
  in.OnDevice = std::move(device);
  return in.OnDevice.get();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FindCellsForPoints(
  vtkDataArray* points, vtkIdTypeArray* cellIds, vtkDoubleArray* pcoords)
{
  auto& in = *this->Internals;
  vtkMatrixTreeLocatorInternals::BatchScope batch(in);
  auto& counts = batch.Counts;
  if (!cellIds)
  {
    vtkErrorMacro("FindCellsForPoints needs an output vtkIdTypeArray for the cell ids.");
    return;
  }
  std::vector<double> x;
  if (!ReadTuples(points, "FindCellsForPoints: the points", this, x))
  {
    cellIds->SetNumberOfTuples(0);
    return;
  }
  const vtkIdType n = points->GetNumberOfTuples();
  cellIds->SetNumberOfComponents(1);
  cellIds->SetNumberOfTuples(n);
  if (pcoords)
  {
    pcoords->SetNumberOfComponents(3);
    pcoords->SetNumberOfTuples(n);
    pcoords->Fill(0.0);
  }
  if (!this->EnsureBuilt())
  {
    cellIds->Fill(-1);
    return;
  }
  if (in.N != 4)
  {
    vtkErrorMacro("FindCellsForPoints locates points in tetrahedra; this data set is a surface "
                  "(use FindClosestPoint or IntersectRays).");
    cellIds->Fill(-1);
    return;
  }
  vtkIdType nonFinite = 0, firstNonFinite = -1;
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (!std::isfinite(x[3 * i]) || !std::isfinite(x[3 * i + 1]) || !std::isfinite(x[3 * i + 2]))
    {
      firstNonFinite = nonFinite++ == 0 ? i : firstNonFinite;
    }
  }
  if (nonFinite > 0)
  {
    vtkWarningMacro(<< nonFinite << " query point(s) have non-finite coordinates (the first is "
                    << firstNonFinite << "); their cell id is -1.");
  }

  // Queries in Morton order of their position (10 bits per axis): neighbouring queries then
  // read the same leaves and cells, which stay in cache; random points otherwise pay a cache
  // miss for every lookup. The answers do not depend on the order; they are put back below.
  std::vector<vtkIdType> order(n);
  {
    std::vector<std::uint64_t> codes(n);
    std::vector<std::uint32_t> index(n);
    const double* extent = in.Tree.Extent;
    vtkSMPTools::For(0, n,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          double p[3];
          in.ToLocal(&x[3 * i], p);
          const double f[3] = { p[0] / extent[0], p[1] / extent[1], p[2] / extent[2] };
          codes[i] = MortonCode(f);
          index[i] = static_cast<std::uint32_t>(i);
        }
      });
    std::vector<std::uint64_t> scratchKeys(n);
    std::vector<std::uint32_t> scratchValues(n);
    mtHostRadixSort(codes.data(), index.data(), scratchKeys.data(), scratchValues.data(),
      static_cast<std::size_t>(n), 30);
    std::copy(index.begin(), index.end(), order.begin());
  }
  // The points in that order, global and local (in double; the float ones are rounded from
  // them).
  {
    std::vector<double> sorted(x.size());
    for (vtkIdType s = 0; s < n; ++s)
    {
      std::copy(&x[3 * order[s]], &x[3 * order[s]] + 3, &sorted[3 * s]);
    }
    x.swap(sorted);
  }
  std::vector<double> local(x.size());
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        in.ToLocal(&x[3 * i], &local[3 * i]);
      }
    });
  std::vector<mt_i32> result(n, MT_LOCATE_NONE); // primitives, MT_LOCATE_NONE or _UNCERTAIN
  // The path each query took: the fast one (float planes; FLOAT64: double), double, exact.
  const bool certify = this->Precision == ADAPTIVE;
  const bool fastInDouble = this->Precision == FLOAT64;
  const bool onDevice = this->UseOpenCL() && PrepareDevice(in);
  std::vector<cl_int> again; // uncertain after the fast path (indices into the batch)

  if (!fastInDouble && !in.FloatCertifies)
  {
    // Float arithmetic over- or underflows over this domain: no answer from it, not even an
    // uncertified one (FLOAT32); certified double, then exact.
    counts.Backend = "host";
    std::fill(result.begin(), result.end(), MT_LOCATE_UNCERTAIN);
    again.resize(static_cast<std::size_t>(n));
    std::iota(again.begin(), again.end(), 0);
  }
  else if (onDevice)
  {
    counts.Backend = "OpenCL";
    auto& d = *in.OnDevice;
    mtOpenCLDevice& cl = *d.CL;
    cl::Buffer totals(cl.Context(), CL_MEM_READ_WRITE, 2 * sizeof(cl_int));
    const cl_int zeros[2] = { 0, 0 };
    cl_int sums[2];
    auto addTotals = [&]
    {
      cl.Queue().enqueueReadBuffer(totals, CL_TRUE, 0, sizeof(sums), sums);
      counts.Lookups += sums[0];
      counts.PrimitiveTests += sums[1];
    };
    // The double kernel over points[index] (all points of the chunk when index is null).
    auto runDouble = [&](const double* chunk, vtkIdType count, const std::vector<cl_int>* index,
                       int certifyThis, cl_int* out)
    {
      const std::size_t items = index ? index->size() : static_cast<std::size_t>(count);
      cl.Queue().enqueueWriteBuffer(totals, CL_TRUE, 0, sizeof(zeros), zeros);
      cl::Buffer pointsBuffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
        sizeof(double) * 3 * count, const_cast<double*>(chunk));
      cl::Buffer indexBuffer = index
        ? cl::Buffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
            sizeof(cl_int) * index->size(), const_cast<cl_int*>(index->data()))
        : cl::Buffer(cl.Context(), CL_MEM_READ_ONLY, sizeof(cl_int));
      cl::Buffer resultBuffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * items);
      cl::Kernel kernel(d.Programs[1], "mtLocatePointsKernel");
      cl_uint arg = d.Tree->SetArguments(kernel, 1);
      kernel.setArg(arg++, d.Geometry[1]);
      kernel.setArg(arg++, pointsBuffer);
      kernel.setArg(arg++, indexBuffer);
      kernel.setArg(arg++, index ? 1 : 0);
      kernel.setArg(arg++, in.InputErrorDouble);
      kernel.setArg(arg++, certifyThis);
      kernel.setArg(arg++, resultBuffer);
      kernel.setArg(arg++, totals);
      kernel.setArg(arg++, static_cast<cl_long>(items));
      cl.Launch(kernel, items);
      cl.Queue().enqueueReadBuffer(resultBuffer, CL_TRUE, 0, sizeof(cl_int) * items, out);
      addTotals();
    };
    std::vector<float> chunkFloat;
    std::vector<cl_int> chunkAgain, redone;
    for (vtkIdType begin = 0; begin < n; begin += this->ChunkSize)
    {
      const vtkIdType count = std::min(this->ChunkSize, n - begin);
      const double* chunk = local.data() + 3 * begin;
      if (fastInDouble && d.HasDouble)
      {
        runDouble(chunk, count, nullptr, 0, result.data() + begin);
        continue;
      }
      // The fast path: float planes.
      cl.Queue().enqueueWriteBuffer(totals, CL_TRUE, 0, sizeof(zeros), zeros);
      chunkFloat.assign(chunk, chunk + 3 * count);
      cl::Buffer pointsBuffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
        sizeof(float) * chunkFloat.size(), chunkFloat.data());
      cl::Buffer resultBuffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * count);
      cl::Kernel kernel(d.Programs[0], "mtLocatePointsPlanesKernel");
      cl_uint arg = d.Tree->SetArguments(kernel, 0);
      kernel.setArg(arg++, d.Planes);
      kernel.setArg(arg++, pointsBuffer);
      kernel.setArg(arg++, certify ? static_cast<float>(in.PlaneBound) : 0.0f);
      kernel.setArg(arg++, static_cast<float>(in.InputErrorFloat));
      kernel.setArg(arg++, resultBuffer);
      kernel.setArg(arg++, totals);
      kernel.setArg(arg++, static_cast<cl_long>(count));
      cl.Launch(kernel, static_cast<std::size_t>(count));
      cl.Queue().enqueueReadBuffer(
        resultBuffer, CL_TRUE, 0, sizeof(cl_int) * count, result.data() + begin);
      addTotals();
      chunkAgain.clear();
      for (vtkIdType i = 0; i < count; ++i)
      {
        if (result[begin + i] == MT_LOCATE_UNCERTAIN)
        {
          chunkAgain.push_back(static_cast<cl_int>(i));
        }
      }
      counts.CertifiedFloat += count - static_cast<vtkIdType>(chunkAgain.size());
      if (chunkAgain.empty())
      {
        continue;
      }
      if (!d.HasDouble)
      {
        for (cl_int i : chunkAgain)
        {
          again.push_back(static_cast<cl_int>(begin + i)); // the host takes them in double
        }
        continue;
      }
      redone.resize(chunkAgain.size());
      runDouble(chunk, count, &chunkAgain, 1, redone.data());
      for (std::size_t k = 0; k < chunkAgain.size(); ++k)
      {
        result[begin + chunkAgain[k]] = redone[k];
        counts.RedoneInDouble += redone[k] != MT_LOCATE_UNCERTAIN;
      }
    }
  }
  else
  {
    counts.Backend = "host";
    const mt::f64::mtTreeView view = in.Tree.View();
    const mt::f32::mtTreeView floatView = in.Tree.ViewFloat();
    const float bound = certify ? static_cast<float>(in.PlaneBound) : 0.0f;
    const float queryError = static_cast<float>(in.InputErrorFloat);
    vtkSMPThreadLocal<std::array<vtkIdType, 3>> counters; // lookups, tests, certified in float
    vtkSMPTools::For(0, n,
      [&](vtkIdType b, vtkIdType e)
      {
        auto& local3 = counters.Local();
        for (vtkIdType i = b; i < e; ++i)
        {
          const double* p = &local[3 * i];
          if (fastInDouble)
          {
            mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
            result[i] = mt::f64::mtLocatePoint(&view, in.Local.data(), p, 0.0, 0, &c);
            local3[0] += c.Lookups;
            local3[1] += c.PrimitiveTests;
            continue;
          }
          const float pf[3] = { static_cast<float>(p[0]), static_cast<float>(p[1]),
            static_cast<float>(p[2]) };
          mt::f32::mtTraversalCounters c = { 0, 0, 0, 0 };
          result[i] =
            mt::f32::mtLocatePointPlanes(&floatView, in.Planes.data(), pf, bound, queryError, &c);
          local3[0] += c.Lookups;
          local3[1] += c.PrimitiveTests;
          local3[2] += result[i] != MT_LOCATE_UNCERTAIN;
        }
      });
    for (const auto& c : counters)
    {
      counts.Lookups += c[0];
      counts.PrimitiveTests += c[1];
      counts.CertifiedFloat += c[2];
    }
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (result[i] == MT_LOCATE_UNCERTAIN)
      {
        again.push_back(static_cast<cl_int>(i));
      }
    }
  }

  // Uncertain after the fast path without a device double: certified double on the host.
  if (!again.empty())
  {
    const mt::f64::mtTreeView view = in.Tree.View();
    std::vector<char> decided(again.size(), 0);
    vtkSMPTools::For(0, static_cast<vtkIdType>(again.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
          const vtkIdType i = again[k];
          result[i] = mt::f64::mtLocatePoint(
            &view, in.Local.data(), &local[3 * i], in.InputErrorDouble, 1, &c);
          decided[k] = result[i] != MT_LOCATE_UNCERTAIN;
        }
      });
    counts.RedoneInDouble += std::count(decided.begin(), decided.end(), 1);
  }

  // What is still uncertain: exact predicates on the host.
  std::vector<vtkIdType> uncertain;
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (result[i] == MT_LOCATE_UNCERTAIN)
    {
      uncertain.push_back(i);
    }
  }
  vtkSMPTools::For(0, static_cast<vtkIdType>(uncertain.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType k = b; k < e; ++k)
      {
        const vtkIdType i = uncertain[k];
        result[i] = static_cast<mt_i32>(in.ExactLocate(&x[3 * i]));
      }
    });
  counts.DecidedExactly = static_cast<vtkIdType>(uncertain.size());
  if (fastInDouble)
  {
    counts.RedoneInDouble = n; // FLOAT64: the double path decided everything
  }

  // Cell ids, and parametric coordinates (Eigen, in double, in the cell's own point order).
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      vtkNew<vtkIdList> ids;
      for (vtkIdType i = b; i < e; ++i)
      {
        const mt_i32 q = result[i];
        const vtkIdType cell = q >= 0 ? in.PrimitiveCell[q] : -1;
        cellIds->SetValue(order[i], cell);
        if (pcoords && cell >= 0)
        {
          this->DataSet->GetCellPoints(cell, ids);
          double p[4][3];
          for (int k = 0; k < 4; ++k)
          {
            this->DataSet->GetPoint(ids->GetId(k), p[k]);
          }
          Eigen::Matrix3d m;
          Eigen::Vector3d r;
          for (int a = 0; a < 3; ++a)
          {
            m(a, 0) = p[1][a] - p[0][a];
            m(a, 1) = p[2][a] - p[0][a];
            m(a, 2) = p[3][a] - p[0][a];
            r(a) = x[3 * i + a] - p[0][a];
          }
          const Eigen::Vector3d s = m.partialPivLu().solve(r);
          pcoords->SetTypedTuple(order[i], s.data());
        }
      }
    });
  cellIds->Modified();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::IntersectRays(vtkDataArray* origins, vtkDataArray* directions,
  double tMax, vtkIdTypeArray* cellIds, vtkDoubleArray* t)
{
  auto& in = *this->Internals;
  vtkMatrixTreeLocatorInternals::BatchScope batch(in);
  auto& counts = batch.Counts;
  if (!cellIds || !t)
  {
    vtkErrorMacro("IntersectRays needs output arrays for the cell ids and the hit distances.");
    return;
  }
  std::vector<double> o, d;
  if (!ReadTuples(origins, "IntersectRays: the origins", this, o) ||
    !ReadTuples(directions, "IntersectRays: the directions", this, d))
  {
    cellIds->SetNumberOfTuples(0);
    t->SetNumberOfTuples(0);
    return;
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  if (directions->GetNumberOfTuples() != n)
  {
    vtkErrorMacro("IntersectRays: " << n << " origins but " << directions->GetNumberOfTuples()
                                    << " directions.");
    cellIds->SetNumberOfTuples(0);
    t->SetNumberOfTuples(0);
    return;
  }
  cellIds->SetNumberOfComponents(1);
  cellIds->SetNumberOfTuples(n);
  t->SetNumberOfComponents(1);
  t->SetNumberOfTuples(n);
  cellIds->Fill(-1);
  t->Fill(tMax);
  if (!this->EnsureBuilt())
  {
    return;
  }
  if (in.N != 3)
  {
    vtkErrorMacro("IntersectRays casts rays against triangles; this data set is a tetrahedral "
                  "mesh (use IntersectWithLine).");
    return;
  }
  // Rays in local coordinates with their reciprocal directions.
  std::vector<double> rays(9 * static_cast<std::size_t>(n));
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        in.ToLocal(&o[3 * i], &rays[9 * i]);
        for (int a = 0; a < 3; ++a)
        {
          rays[9 * i + 3 + a] = d[3 * i + a];
          rays[9 * i + 6 + a] = d[3 * i + a] != 0.0 ? 1.0 / d[3 * i + a] : 0.0;
        }
      }
    });
  std::vector<mt_i32> result(n, -1);
  std::vector<double> hitT(n, tMax);
  // No float path where float over- or underflows over the domain: every ray in double.
  const bool certify = this->Precision == ADAPTIVE && in.FloatCertifies;
  // A hit closer than this to an edge of its triangle (barycentric) is redone in double: which
  // of the triangles sharing the edge is hit first can depend on float rounding.
  const double edgeMargin = 1e-4;
  const bool onDevice = in.FloatCertifies && this->UseOpenCL() && PrepareDevice(in);
  std::vector<vtkIdType> redo;
  if (onDevice)
  {
    counts.Backend = "OpenCL";
    auto& dev = *in.OnDevice;
    mtOpenCLDevice& cl = *dev.CL;
    const int first = this->Precision == FLOAT64 && dev.HasDouble ? 1 : 0;
    cl::Buffer totalsBuffer(cl.Context(), CL_MEM_READ_WRITE, 2 * sizeof(cl_int));
    const cl_int zeros[2] = { 0, 0 };
    cl_int totals[2];
    auto run = [&](int p, const std::vector<cl_int>* index, vtkIdType begin, vtkIdType count,
                 int certifyThis, std::vector<cl_int>& outResult, std::vector<double>& outT)
    {
      cl.Queue().enqueueWriteBuffer(totalsBuffer, CL_TRUE, 0, sizeof(zeros), zeros);
      cl::Buffer rayBuffer, tBuffer;
      if (p == 0)
      {
        std::vector<float> rf(rays.begin() + 9 * begin, rays.begin() + 9 * (begin + count));
        rayBuffer = cl::Buffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
          sizeof(float) * rf.size(), rf.data());
        tBuffer = cl::Buffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(float) * outResult.size());
      }
      else
      {
        rayBuffer = cl::Buffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
          sizeof(double) * 9 * count, rays.data() + 9 * begin);
        tBuffer = cl::Buffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(double) * outResult.size());
      }
      cl::Buffer indexBuffer = index && !index->empty()
        ? cl::Buffer(cl.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
            sizeof(cl_int) * index->size(), const_cast<cl_int*>(index->data()))
        : cl::Buffer(cl.Context(), CL_MEM_READ_ONLY, sizeof(cl_int));
      cl::Buffer resultBuffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * outResult.size());
      cl::Kernel kernel(dev.Programs[p], "mtIntersectRaysKernel");
      cl_uint a = dev.Tree->SetArguments(kernel, p);
      kernel.setArg(a++, dev.Geometry[p]);
      kernel.setArg(a++, rayBuffer);
      kernel.setArg(a++, indexBuffer);
      kernel.setArg(a++, index ? 1 : 0);
      if (p == 0)
      {
        kernel.setArg(a++, static_cast<float>(tMax));
      }
      else
      {
        kernel.setArg(a++, tMax);
      }
      kernel.setArg(a++, certifyThis);
      if (p == 0)
      {
        kernel.setArg(a++, static_cast<float>(edgeMargin));
      }
      else
      {
        kernel.setArg(a++, edgeMargin);
      }
      kernel.setArg(a++, resultBuffer);
      kernel.setArg(a++, tBuffer);
      kernel.setArg(a++, totalsBuffer);
      kernel.setArg(a++, static_cast<cl_long>(outResult.size()));
      cl.Launch(kernel, outResult.size());
      cl.Queue().enqueueReadBuffer(
        resultBuffer, CL_TRUE, 0, sizeof(cl_int) * outResult.size(), outResult.data());
      if (p == 0)
      {
        std::vector<float> tf(outResult.size());
        cl.Queue().enqueueReadBuffer(tBuffer, CL_TRUE, 0, sizeof(float) * tf.size(), tf.data());
        outT.assign(tf.begin(), tf.end());
      }
      else
      {
        outT.resize(outResult.size());
        cl.Queue().enqueueReadBuffer(
          tBuffer, CL_TRUE, 0, sizeof(double) * outT.size(), outT.data());
      }
      cl.Queue().enqueueReadBuffer(totalsBuffer, CL_TRUE, 0, sizeof(totals), totals);
      counts.Lookups += totals[0];
      counts.PrimitiveTests += totals[1];
    };
    for (vtkIdType begin = 0; begin < n; begin += this->ChunkSize)
    {
      const vtkIdType count = std::min(this->ChunkSize, n - begin);
      std::vector<cl_int> chunkResult(count);
      std::vector<double> chunkT;
      run(first, nullptr, begin, count, certify ? 1 : 0, chunkResult, chunkT);
      std::vector<cl_int> again;
      for (vtkIdType i = 0; i < count; ++i)
      {
        result[begin + i] = chunkResult[i];
        hitT[begin + i] = chunkT[i];
        if (chunkResult[i] == -2)
        {
          again.push_back(static_cast<cl_int>(i));
        }
      }
      counts.CertifiedFloat += first == 0 ? count - static_cast<vtkIdType>(again.size()) : 0;
      if (!again.empty() && dev.HasDouble)
      {
        std::vector<cl_int> againResult(again.size());
        std::vector<double> againT;
        run(1, &again, begin, count, 0, againResult, againT);
        for (std::size_t k = 0; k < again.size(); ++k)
        {
          result[begin + again[k]] = againResult[k];
          hitT[begin + again[k]] = againT[k];
        }
        counts.RedoneInDouble += static_cast<vtkIdType>(again.size());
      }
      else
      {
        for (cl_int i : again)
        {
          redo.push_back(begin + i);
        }
      }
    }
  }
  else
  {
    counts.Backend = "host";
    const mt::f64::mtTreeView view = in.Tree.View();
    const mt::f32::mtTreeView floatView = in.Tree.ViewFloat();
    const bool useFloat = this->Precision != FLOAT64 && in.FloatCertifies;
    vtkSMPThreadLocal<std::array<vtkIdType, 2>> counters;
    vtkSMPTools::For(0, n,
      [&](vtkIdType b, vtkIdType e)
      {
        auto& local = counters.Local();
        for (vtkIdType i = b; i < e; ++i)
        {
          const double* r = &rays[9 * i];
          if (useFloat)
          {
            float rf[9];
            std::copy(r, r + 9, rf);
            mt::f32::mtTraversalCounters c = { 0, 0, 0, 0 };
            mt::f32::mtRayHit hit;
            mt::f32::mtRayFirstHit(&floatView, in.LocalFloat.data(), rf, rf + 3, rf + 6, 0.0f,
              static_cast<float>(tMax), certify ? 1 : 0, &hit, &c);
            result[i] = hit.Primitive;
            hitT[i] = hit.T;
            if (certify &&
              (hit.NearMiss ||
                (hit.Primitive >= 0 &&
                  mt::f32::mtRayHitNeedsDouble(
                    in.LocalFloat.data(), rf, &hit, static_cast<float>(edgeMargin)))))
            {
              result[i] = -2;
            }
            local[0] += c.Lookups;
            local[1] += c.PrimitiveTests;
          }
          else
          {
            mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
            mt::f64::mtRayHit hit;
            mt::f64::mtRayFirstHit(&view, in.Local.data(), r, r + 3, r + 6, 0.0, tMax, 0, &hit, &c);
            result[i] = hit.Primitive;
            hitT[i] = hit.T;
            local[0] += c.Lookups;
            local[1] += c.PrimitiveTests;
          }
        }
      });
    for (const auto& c : counters)
    {
      counts.Lookups += c[0];
      counts.PrimitiveTests += c[1];
    }
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (result[i] == -2)
      {
        redo.push_back(i);
      }
    }
    counts.CertifiedFloat = useFloat ? n - static_cast<vtkIdType>(redo.size()) : 0;
  }
  // Rays traced again in double on the host, whole.
  const mt::f64::mtTreeView view = in.Tree.View();
  auto redoInDouble = [&](const std::vector<vtkIdType>& which)
  {
    vtkSMPTools::For(0, static_cast<vtkIdType>(which.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          const vtkIdType i = which[k];
          const double* r = &rays[9 * i];
          mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
          mt::f64::mtRayHit hit;
          mt::f64::mtRayFirstHit(&view, in.Local.data(), r, r + 3, r + 6, 0.0, tMax, 0, &hit, &c);
          result[i] = hit.Primitive;
          hitT[i] = hit.T;
        }
      });
    counts.RedoneInDouble += static_cast<vtkIdType>(which.size());
  };
  // Near-edge hits that no device redid.
  redoInDouble(redo);
  if (certify)
  {
    // The float path found the triangle; its distance again in double (one triangle per ray).
    // Should double find no hit on it (float rounding beyond the margin), the whole ray is
    // decided again in double.
    std::vector<unsigned char> doubt(n, 0);
    vtkSMPTools::For(0, n,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          if (result[i] < 0)
          {
            continue;
          }
          const double* r = &rays[9 * i];
          mt::f64::mtWatertightRay ray;
          mt::f64::mtWatertightSetup(r, r + 3, &ray);
          double v[4][3];
          mt::f64::mtLoadPrimitive(in.Local.data(), 3, result[i], v);
          double th, u, w;
          if (mt::f64::mtIntersectTriangle(&ray, v[0], v[1], v[2], 0.0, tMax, &th, &u, &w))
          {
            hitT[i] = th;
          }
          else
          {
            doubt[i] = 1;
          }
        }
      });
    std::vector<vtkIdType> again;
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (doubt[i])
      {
        again.push_back(i);
      }
    }
    redoInDouble(again);
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    cellIds->SetValue(i, result[i] >= 0 ? in.PrimitiveCell[result[i]] : -1);
    t->SetValue(i, result[i] >= 0 ? hitT[i] : tMax);
  }
}

//------------------------------------------------------------------------------
vtkIdType vtkMatrixTreeLocator::GetMemorySize()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetMemorySize());
}

std::string vtkMatrixTreeLocator::GetBackendProblem(int backend)
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (backend == OPENCL && !context->IsUsable())
  {
    return "Backend is OPENCL but no OpenCL device is usable (" + context->GetErrorMessage() +
      "); use AUTO to fall back to the host.";
  }
  return std::string();
}

vtkIdType vtkMatrixTreeLocator::GetPointerTreeMemorySize()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetPointerTreeMemorySize());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfNodes()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfNodes());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfLeaves()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfLeaves());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfLeafItems()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfLeafItems());
}

int vtkMatrixTreeLocator::GetTreeHeight()
{
  return this->Internals->Built ? this->Internals->Tree.GetHeight() : -1;
}

double vtkMatrixTreeLocator::GetLastBuildTime()
{
  return this->Internals->BuildSeconds;
}

vtkIdType vtkMatrixTreeLocator::GetGeometryMemorySize()
{
  const auto& in = *this->Internals;
  return static_cast<vtkIdType>(sizeof(double) * (in.Global.size() + in.Local.size()) +
    sizeof(float) * in.LocalFloat.size() + sizeof(vtkIdType) * in.PrimitiveCell.size());
}

int vtkMatrixTreeLocator::GetLastBuildAllocations() const
{
  return this->Internals->Allocations;
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfBuilds() const
{
  return this->Internals->Builds;
}

vtkIdType vtkMatrixTreeLocator::GetLastCertifiedFloat() const
{
  return this->Internals->GetLastBatch().CertifiedFloat;
}

vtkIdType vtkMatrixTreeLocator::GetLastRedoneInDouble() const
{
  return this->Internals->GetLastBatch().RedoneInDouble;
}

vtkIdType vtkMatrixTreeLocator::GetLastDecidedExactly() const
{
  return this->Internals->GetLastBatch().DecidedExactly;
}

vtkIdType vtkMatrixTreeLocator::GetLastNodeLookups() const
{
  return this->Internals->GetLastBatch().Lookups;
}

vtkIdType vtkMatrixTreeLocator::GetLastPrimitiveTests() const
{
  return this->Internals->GetLastBatch().PrimitiveTests;
}

const char* vtkMatrixTreeLocator::GetLastBackendUsed() const
{
  return this->Internals->GetLastBatch().Backend;
}

bool vtkMatrixTreeLocator::GetBuiltWithOpenCL() const
{
  return this->Internals->BuiltWithOpenCL;
}

int vtkMatrixTreeLocator::GetNumberOfTreeTransfers() const
{
  return this->Internals->Tree.GetNumberOfTransfers();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* types[] = { "OCTREE", "KD_TREE", "GENERAL_KD_TREE" };
  static const char* precisions[] = { "FLOAT32", "FLOAT64", "ADAPTIVE" };
  static const char* backends[] = { "AUTO", "OPENCL", "HOST" };
  os << indent << "Tree Type: " << types[this->TreeType] << "\n";
  os << indent << "Precision: " << precisions[this->Precision] << "\n";
  os << indent << "Backend: " << backends[this->Backend] << "\n";
  os << indent << "Leaf Budget: " << this->LeafBudget << (this->LeafBudget ? "" : " (automatic)")
     << "\n";
  os << indent << "Max Height: " << this->MaxHeight << (this->MaxHeight ? "" : " (automatic)")
     << "\n";
  os << indent << "Block Bits: " << this->BlockBits << "\n";
  os << indent << "Chunk Size: " << this->ChunkSize << "\n";
  const auto& in = *this->Internals;
  if (in.Built)
  {
    os << indent << "Tree: " << in.Tree.Describe() << "\n";
    os << indent << "Built With OpenCL: " << (in.BuiltWithOpenCL ? "On" : "Off") << "\n";
    os << indent << "Build Time: " << in.BuildSeconds << " s\n";
  }
  else
  {
    os << indent << "Tree: (none)\n";
  }
  const auto last = in.GetLastBatch();
  os << indent << "Last Batch: " << last.Backend << ", certified in float " << last.CertifiedFloat
     << ", redone in double " << last.RedoneInDouble << ", decided exactly " << last.DecidedExactly
     << "\n";
}
