// vtkMatrixTreeLocator's batches, and its single point query: point location in tetrahedra and
// first hits of rays on triangles as query kinds of the one certification ladder
// (mtLocatorLadder.h), each stage on the host (the shared functions of Kernels/mtShared*.h) or
// on the device (Kernels/mtLocate.cl, the same functions), plus the device copies they read.
#include "mtLocatorBatch.h"

#include "mtHostPrimitives.h"
#include "mtLocateSource.h"
#include "mtLocatorLadder.h"

#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

using namespace mt::locator;

namespace
{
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

// A read-only device copy of n items (a one-item placeholder when n is 0).
template <typename T>
cl::Buffer Input(mtOpenCLDevice& device, const T* data, std::size_t n)
{
  static const T zero{};
  return cl::Buffer(device.Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
    sizeof(T) * std::max<std::size_t>(n, 1), const_cast<T*>(n > 0 ? data : &zero));
}

// One launch of a locate kernel: its tree arguments set, then the caller's; the batch's
// counters (lookups, primitive tests) summed on the device and added to the counts.
class Launch
{
public:
  Launch(vtkMatrixTreeLocatorInternals::Device& d, int precision, const char* name)
    : Kernel(d.Programs[precision], name)
    , CL(*d.CL)
    , Totals(d.CL->Context(), CL_MEM_READ_WRITE, 2 * sizeof(cl_int))
  {
    const cl_int zeros[2] = { 0, 0 };
    this->CL.Queue().enqueueWriteBuffer(this->Totals, CL_TRUE, 0, sizeof(zeros), zeros);
    this->Next = d.Tree->SetArguments(this->Kernel, precision);
  }
  template <typename T>
  void Add(const T& value)
  {
    this->Kernel.setArg(this->Next++, value);
  }
  // A kernel does not hold its buffer arguments: the launch keeps them until it is done.
  void Add(const cl::Buffer& buffer)
  {
    this->Kept.push_back(buffer);
    this->Kernel.setArg(this->Next++, buffer);
  }
  // The totals buffer and the item count are the last arguments of every locate kernel.
  void Run(std::size_t items, BatchCounts& counts)
  {
    this->Add(this->Totals);
    this->Add(static_cast<cl_long>(items));
    this->CL.Launch(this->Kernel, items);
    cl_int sums[2];
    this->CL.Queue().enqueueReadBuffer(this->Totals, CL_TRUE, 0, sizeof(sums), sums);
    counts.Lookups += sums[0];
    counts.PrimitiveTests += sums[1];
  }
  mtOpenCLDevice& Device() { return this->CL; }

private:
  cl::Kernel Kernel;
  mtOpenCLDevice& CL;
  cl::Buffer Totals;
  cl_uint Next = 0;
  std::vector<cl::Buffer> Kept;
};

//------------------------------------------------------------------------------
// Point location in tetrahedra: Result[i] is a primitive, MT_LOCATE_NONE, or (undecided)
// MT_LOCATE_UNCERTAIN.
struct PointQuery
{
  const vtkMatrixTreeLocatorInternals& In;
  const double* Global; // 3 per point
  const double* Local;
  mt_i32* Result;
  vtkMatrixTreeLocatorInternals::Device* D = nullptr;
  mt::f64::mtTreeView View;
  mt::f32::mtTreeView FloatView;
  // What the fast stage reads per query, loaded once (not through In in the loop).
  const float* Planes;
  float PlaneBound, QueryError;

  PointQuery(const vtkMatrixTreeLocatorInternals& in, const double* global, const double* local,
    mt_i32* result, vtkMatrixTreeLocatorInternals::Device* device)
    : In(in)
    , Global(global)
    , Local(local)
    , Result(result)
    , D(device)
    , Planes(in.Planes.data())
    , PlaneBound(static_cast<float>(in.PlaneBound))
    , QueryError(static_cast<float>(in.InputErrorFloat))
  {
  }
  // Before the first host stage: the host views of the tree (a batch decided on the device
  // needs none, and an OpenCL-built tree is then never downloaded).
  void PrepareHost()
  {
    this->View = this->In.Tree.View();
    this->FloatView = this->In.Tree.ViewFloat();
  }

  bool Decided(vtkIdType i) const { return this->Result[i] != MT_LOCATE_UNCERTAIN; }
  bool Confirm(vtkIdType) const { return true; }

  bool Fast(vtkIdType i, bool certify, HostCounters& counters)
  {
    const double* p = this->Local + 3 * i;
    const float pf[3] = { static_cast<float>(p[0]), static_cast<float>(p[1]),
      static_cast<float>(p[2]) };
    mt::f32::mtTraversalCounters c = { 0, 0, 0, 0 };
    this->Result[i] = mt::f32::mtLocatePointPlanes(
      &this->FloatView, this->Planes, pf, certify ? this->PlaneBound : 0.0f, this->QueryError, &c);
    counters.Lookups += c.Lookups;
    counters.PrimitiveTests += c.PrimitiveTests;
    return this->Decided(i);
  }
  bool Double(vtkIdType i, bool certify, HostCounters& counters)
  {
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    this->Result[i] = mt::f64::mtLocatePoint(&this->View, this->In.Local.data(),
      this->Local + 3 * i, certify ? this->In.InputErrorDouble : 0.0, certify ? 1 : 0, &c);
    counters.Lookups += c.Lookups;
    counters.PrimitiveTests += c.PrimitiveTests;
    return this->Decided(i);
  }
  void Exact(vtkIdType i)
  {
    this->Result[i] = static_cast<mt_i32>(this->In.ExactLocate(this->Global + 3 * i));
  }

  void FastOnDevice(vtkIdType begin, vtkIdType count, bool certify, BatchCounts& counts)
  {
    Launch run(*this->D, 0, "mtLocatePointsPlanesKernel");
    std::vector<float> points(this->Local + 3 * begin, this->Local + 3 * (begin + count));
    cl::Buffer result(run.Device().Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * count);
    run.Add(this->D->Planes);
    run.Add(Input(run.Device(), points.data(), points.size()));
    run.Add(certify ? static_cast<float>(this->In.PlaneBound) : 0.0f);
    run.Add(static_cast<float>(this->In.InputErrorFloat));
    run.Add(result);
    run.Run(static_cast<std::size_t>(count), counts);
    run.Device().Queue().enqueueReadBuffer(
      result, CL_TRUE, 0, sizeof(cl_int) * count, this->Result + begin);
  }
  void DoubleOnDevice(vtkIdType begin, vtkIdType count, const std::vector<cl_int>* index,
    bool certify, BatchCounts& counts)
  {
    Launch run(*this->D, 1, "mtLocatePointsKernel");
    const std::size_t items = index ? index->size() : static_cast<std::size_t>(count);
    std::vector<cl_int> out(items);
    cl::Buffer result(run.Device().Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * items);
    run.Add(this->D->Geometry[1]);
    run.Add(Input(run.Device(), this->Local + 3 * begin, 3 * static_cast<std::size_t>(count)));
    run.Add(Input(run.Device(), index ? index->data() : nullptr, index ? index->size() : 0));
    run.Add(index ? 1 : 0);
    run.Add(certify ? this->In.InputErrorDouble : 0.0);
    run.Add(certify ? 1 : 0);
    run.Add(result);
    run.Run(items, counts);
    run.Device().Queue().enqueueReadBuffer(result, CL_TRUE, 0, sizeof(cl_int) * items, out.data());
    for (std::size_t k = 0; k < items; ++k)
    {
      this->Result[begin + (index ? (*index)[k] : static_cast<cl_int>(k))] = out[k];
    }
  }
};

// Rays for the float stage: the values rounded to float, the end of the range rounded up (a
// hit found just past it goes to Confirm, which tests the double range; none is lost).
void ToFloatRays(const double* rays, std::size_t count, float* out)
{
  for (std::size_t i = 0; i < count; ++i)
  {
    const double* r = rays + RayValues * i;
    float* f = out + RayValues * i;
    std::copy(r, r + RayValues, f);
    if (f[9] < r[9])
    {
      f[9] = std::nextafter(f[9], std::numeric_limits<float>::infinity());
    }
  }
}

//------------------------------------------------------------------------------
// First hits (or with MT_RAY_ANY_HIT some hit) of rays on triangles: Result[i] a primitive, -1
// (no hit before TMax), or (undecided) MT_LOCATE_UNCERTAIN; T[i] the hit's distance. Rays are
// RayValues local doubles each: origin, direction, reciprocal direction, and the end of the
// range traced. The double stage decides.
//
// Every stage traces the ray from where it enters the domain (EnterDomain): Offset[i] is the
// distance to there, added to the hits found; the range traced ends at TMax - Offset[i]. A ray
// traced from a camera 1e5 extents away rounds its float origin by more than the smallest
// leaves; its float traversal stepped past leaves it crosses, no triangle there was tested, and
// nothing flagged the miss (issue 13). From the entry, both precisions round coordinates of the
// domain's magnitude only, as their margins assume, however far away the ray starts.
struct RayQuery
{
  const vtkMatrixTreeLocatorInternals& In;
  const double* Rays;
  const double* Offset;
  int Flags; // 0 or MT_RAY_ANY_HIT
  mt_i32* Result;
  double* T;
  vtkMatrixTreeLocatorInternals::Device* D = nullptr;
  mt::f64::mtTreeView View;
  mt::f32::mtTreeView FloatView;
  mt::f64::mtRayGroups GroupBoxes;
  mt::f32::mtRayGroups FloatGroupBoxes;
  const mt::f64::mtRayGroups* Groups = nullptr; // null: no boxes
  const mt::f32::mtRayGroups* FloatGroups = nullptr;

  RayQuery(const vtkMatrixTreeLocatorInternals& in, const double* rays, const double* offset,
    int flags, mt_i32* result, double* t, vtkMatrixTreeLocatorInternals::Device* device)
    : In(in)
    , Rays(rays)
    , Offset(offset)
    , Flags(flags)
    , Result(result)
    , T(t)
    , D(device)
  {
  }
  // Before the first host stage: the host views of the tree (a batch decided on the device
  // needs none; its groups, PrepareDeviceRayGroups, are made from the host's copy, downloaded
  // once after an OpenCL build).
  void PrepareHost()
  {
    this->View = this->In.Tree.View();
    this->FloatView = this->In.Tree.ViewFloat();
    // The boxes are float: none for a domain whose coordinates float cannot hold.
    if (this->In.FloatCertifies)
    {
      this->In.PrepareRayGroups();
      this->GroupBoxes = this->In.RayGroupsView<mt::f64::mtRayGroups>();
      this->FloatGroupBoxes = this->In.RayGroupsView<mt::f32::mtRayGroups>();
      this->Groups = &this->GroupBoxes;
      this->FloatGroups = &this->FloatGroupBoxes;
    }
  }

  bool Decided(vtkIdType i) const { return this->Result[i] != MT_LOCATE_UNCERTAIN; }

  // A stage's answer, its distance from the ray's origin as given.
  bool Answer(vtkIdType i, mt_i32 primitive, double t)
  {
    this->Result[i] = primitive;
    this->T[i] = this->Offset[i] + t;
    return this->Decided(i);
  }

  // A certified float hit stands if double finds the same triangle hit (its distance then in
  // double); should it not (float rounding beyond the margin), the ray is decided in double.
  bool Confirm(vtkIdType i)
  {
    if (this->Result[i] < 0)
    {
      return true;
    }
    const double* r = this->Rays + RayValues * i;
    mt::f64::mtWatertightRay ray;
    mt::f64::mtWatertightSetup(r, r + 3, &ray);
    double v[4][3];
    mt::f64::mtLoadPrimitive(this->In.Local.data(), 3, this->Result[i], v);
    double t, u, w;
    if (!mt::f64::mtIntersectTriangle(&ray, v[0], v[1], v[2], 0.0, r[9], &t, &u, &w))
    {
      this->Result[i] = MT_LOCATE_UNCERTAIN;
      return false;
    }
    this->T[i] = this->Offset[i] + t;
    return true;
  }

  bool Fast(vtkIdType i, bool certify, HostCounters& counters)
  {
    const double* r = this->Rays + RayValues * i;
    float rf[RayValues];
    ToFloatRays(r, 1, rf);
    const int flags = this->Flags | (certify ? MT_RAY_NEAR_MISSES : 0);
    mt::f32::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt::f32::mtRayHit hit;
    mt::f32::mtRayCastOnPath(&this->FloatView, this->FloatGroups, this->In.LocalFloat.data(), rf,
      rf + 3, rf + 6, 0.0f, rf[9], flags, &counters.RayPath, &hit, &c);
    counters.Lookups += c.Lookups;
    counters.PrimitiveTests += c.PrimitiveTests;
    this->Answer(i, hit.Primitive, hit.T);
    if (certify &&
      mt::f32::mtRayCastUncertain(
        this->In.LocalFloat.data(), rf, &hit, flags, static_cast<float>(mt::RayEdgeMargin)))
    {
      // Uncertain for its near misses alone: the certified double test of the few triangles
      // kept decides most such rays (on the needles, a third of all rays) without tracing them
      // again; a hit too close to its triangle's edge for float is traced again.
      if (hit.NearMiss &&
        (hit.Primitive < 0 ||
          !mt::f32::mtRayHitNeedsDouble(
            this->In.LocalFloat.data(), rf, &hit, static_cast<float>(mt::RayEdgeMargin))) &&
        this->ResolveCandidates(i, hit))
      {
        return true;
      }
      this->Result[i] = MT_LOCATE_UNCERTAIN;
      return false;
    }
    return !certify || this->Confirm(i);
  }
  // The first hit among a certified float cast's candidates, in double (mtRayResolveCandidates).
  bool ResolveCandidates(vtkIdType i, const mt::f32::mtRayHit& cast)
  {
    const double* r = this->Rays + RayValues * i;
    double scale = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      scale = std::max(scale, std::abs(r[a]) + this->In.Tree.Extent[a]);
    }
    mt::f64::mtRayHit candidates;
    candidates.CandidateCount = cast.CandidateCount;
    candidates.CandidateHits = cast.CandidateHits;
    std::copy(cast.Candidates, cast.Candidates + MT_RAY_CANDIDATES, candidates.Candidates);
    mt::f64::mtRayHit hit;
    if (!mt::f64::mtRayResolveCandidates(
          this->In.Local.data(), r, r + 3, scale, 0.0, r[9], &candidates, &hit))
    {
      return false;
    }
    this->Answer(i, hit.Primitive, hit.T);
    return true;
  }
  bool Double(vtkIdType i, bool, HostCounters& counters)
  {
    const double* r = this->Rays + RayValues * i;
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    mt::f64::mtRayHit hit;
    mt::f64::mtRayCastOnPath(&this->View, this->Groups, this->In.Local.data(), r, r + 3, r + 6, 0.0,
      r[9], this->Flags, &counters.DoubleRayPath, &hit, &c);
    counters.Lookups += c.Lookups;
    counters.PrimitiveTests += c.PrimitiveTests;
    return this->Answer(i, hit.Primitive, hit.T);
  }
  void Exact(vtkIdType i)
  {
    HostCounters unused;
    this->Double(i, false, unused); // never reached: the double stage decides
  }

  void FastOnDevice(vtkIdType begin, vtkIdType count, bool certify, BatchCounts& counts)
  {
    this->RunOnDevice(0, begin, count, nullptr, certify, counts);
  }
  void DoubleOnDevice(
    vtkIdType begin, vtkIdType count, const std::vector<cl_int>* index, bool, BatchCounts& counts)
  {
    this->RunOnDevice(1, begin, count, index, false, counts);
  }
  // The ray groups on the device, uploaded once after a build (made on the host first, where
  // the first host ray batch would make them; an OpenCL-built tree is downloaded for it).
  void PrepareDeviceRayGroups()
  {
    vtkMatrixTreeLocatorInternals::Device& d = *this->D;
    std::lock_guard<std::mutex> lock(d.RayGroupsMutex);
    if (d.RayGroupsReady)
    {
      return;
    }
    mtOpenCLDevice& cl = *d.CL;
    d.UseRayGroups = this->In.FloatCertifies;
    if (d.UseRayGroups)
    {
      this->In.PrepareRayGroups();
    }
    const auto& groups = this->In.RayGroups;
    d.RayGroupItems = UploadOrDummy(cl, d.UseRayGroups ? groups.Items : std::vector<mt_i32>());
    for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
    {
      d.RayGroupStart[level] =
        UploadOrDummy(cl, d.UseRayGroups ? groups.Start[level] : std::vector<mt_i32>());
      d.RayGroupBoxes[level] =
        UploadOrDummy(cl, d.UseRayGroups ? groups.Boxes[level] : std::vector<float>());
    }
    d.RayGroupsReady = true;
  }
  void RunOnDevice(int p, vtkIdType begin, vtkIdType count, const std::vector<cl_int>* index,
    bool certify, BatchCounts& counts)
  {
    this->PrepareDeviceRayGroups();
    Launch run(*this->D, p, "mtIntersectRaysKernel");
    mtOpenCLDevice& cl = run.Device();
    const std::size_t items = index ? index->size() : static_cast<std::size_t>(count);
    const double* rays = this->Rays + RayValues * begin;
    const std::size_t values = RayValues * static_cast<std::size_t>(count);
    std::vector<float> raysFloat;
    if (p == 0)
    {
      raysFloat.resize(values);
      ToFloatRays(rays, static_cast<std::size_t>(count), raysFloat.data());
    }
    std::vector<cl_int> result(items);
    cl::Buffer resultBuffer(cl.Context(), CL_MEM_WRITE_ONLY, sizeof(cl_int) * items);
    cl::Buffer tBuffer(cl.Context(), CL_MEM_WRITE_ONLY, (p == 0 ? 4 : 8) * items);
    run.Add(this->D->Geometry[p]);
    run.Add(p == 0 ? Input(cl, raysFloat.data(), values) : Input(cl, rays, values));
    run.Add(Input(cl, index ? index->data() : nullptr, index ? index->size() : 0));
    run.Add(index ? 1 : 0);
    run.Add(this->Flags);
    run.Add(certify ? 1 : 0);
    if (p == 0)
    {
      run.Add(static_cast<float>(mt::RayEdgeMargin));
    }
    else
    {
      run.Add(mt::RayEdgeMargin);
    }
    run.Add(this->D->UseRayGroups ? 1 : 0);
    run.Add(this->D->RayGroupItems);
    for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
    {
      run.Add(this->D->RayGroupStart[level]);
    }
    for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
    {
      run.Add(this->D->RayGroupBoxes[level]);
    }
    run.Add(resultBuffer);
    run.Add(tBuffer);
    run.Run(items, counts);
    cl.Queue().enqueueReadBuffer(resultBuffer, CL_TRUE, 0, sizeof(cl_int) * items, result.data());
    std::vector<double> t(items);
    if (p == 0)
    {
      std::vector<float> tf(items);
      cl.Queue().enqueueReadBuffer(tBuffer, CL_TRUE, 0, sizeof(float) * items, tf.data());
      std::copy(tf.begin(), tf.end(), t.begin());
    }
    else
    {
      cl.Queue().enqueueReadBuffer(tBuffer, CL_TRUE, 0, sizeof(double) * items, t.data());
    }
    for (std::size_t k = 0; k < items; ++k)
    {
      const vtkIdType i = begin + (index ? (*index)[k] : static_cast<cl_int>(k));
      this->Answer(i, result[k], t[k]);
    }
  }
};

// a + b = s + e exactly (Knuth's TwoSum; no fast-math, no contraction: -ffp-contract=off).
inline void TwoSum(double a, double b, double& s, double& e)
{
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// Ray r (RayValues local doubles, see RayQuery; origin `global` in global coordinates) moved to
// where it enters the tree's domain grown by half its extent on every side, the distance moved,
// t0 (0 when the ray starts inside that box or never meets it in [0, tMax]), and the range left,
// r[9] = tMax - t0. No primitive lies
// before the entry: the domain holds the mesh's bounds. The moved origin global - Origin +
// t0 * dir is summed without intermediate rounding (TwoSum, fma) and rounded once, so it lies
// within half an ulp of the domain's coordinates of the line as given: a camera a million
// extents away costs no more accuracy than one beside the mesh.
} // namespace

void mt::locator::EnterDomain(
  const double global[3], const mtMatrixTree& tree, double tMax, double r[RayValues], double& t0)
{
  t0 = 0.0;
  r[9] = tMax;
  const double largest = std::max({ tree.Extent[0], tree.Extent[1], tree.Extent[2] });
  const double grow = 0.5 * largest;
  double tEnter = 0.0, tLeave = tMax;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = -grow, hi = tree.Extent[a] + grow;
    if (r[3 + a] == 0.0)
    {
      if (!(r[a] >= lo && r[a] <= hi))
      {
        return;
      }
      continue;
    }
    const double tNear = ((r[3 + a] > 0.0 ? lo : hi) - r[a]) * r[6 + a];
    const double tFar = ((r[3 + a] > 0.0 ? hi : lo) - r[a]) * r[6 + a];
    tEnter = std::max(tEnter, tNear);
    tLeave = std::min(tLeave, tFar);
  }
  if (!(tEnter > 0.0 && tEnter <= tLeave))
  {
    return;
  }
  double moved[3];
  bool outside = false, finite = true;
  for (int a = 0; a < 3; ++a)
  {
    const double step = tEnter * r[3 + a];
    const double stepError = std::fma(tEnter, r[3 + a], -step);
    double local, localError, sum, sumError;
    TwoSum(global[a], -tree.Origin[a], local, localError);
    TwoSum(local, step, sum, sumError);
    moved[a] = sum + (localError + sumError + stepError);
    finite = finite && std::isfinite(moved[a]);
    outside = outside || moved[a] < -0.25 * largest || moved[a] > tree.Extent[a] + 0.25 * largest;
  }
  // The entry must stay off the domain grown by a quarter of its extent: from farther away than
  // about 1e15 extents t0 itself rounds by more, and such a ray is traced as given.
  if (!finite || !outside)
  {
    return;
  }
  std::copy(moved, moved + 3, r);
  t0 = tEnter;
  r[9] = tMax - tEnter;
}

namespace
{

// A float's bits as an unsigned integer of the same order (negative values flipped below the
// positive ones; -0 just below +0).
std::uint32_t SortableBits(float x)
{
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  return bits & 0x80000000u ? ~bits : bits | 0x80000000u;
}

// Reads N x 3 tuples of any real array into global coordinates.
bool ReadTuples(vtkDataArray* array, const char* what, vtkObject* self,
  std::vector<double>& storage, const double*& values, vtkDataArray* output = nullptr)
{
  if (!array || array->GetNumberOfComponents() != 3)
  {
    vtkErrorWithObjectMacro(
      self, << what << " must be an array of 3 components" << (array ? "" : " (got none)") << ".");
    return false;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  // A double array is read where it lies (most are: vtkPoints of double, numpy's float64),
  // unless it is also the output, which is resized before it is read.
  vtkDoubleArray* doubles = vtkDoubleArray::FastDownCast(array);
  if (doubles && array != output)
  {
    values = doubles->GetPointer(0);
    return true;
  }
  storage.resize(3 * static_cast<std::size_t>(n));
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        array->GetTuple(i, &storage[3 * i]);
      }
    });
  values = storage.data();
  return true;
}

// A batch's plan from the locator's precision, the domain and the device.
LadderPlan MakePlan(const vtkMatrixTreeLocatorInternals& in, const mtBatchSettings& s,
  vtkMatrixTreeLocatorInternals::Device* device)
{
  LadderPlan plan;
  // Float arithmetic over- or underflows over some domains: no answer from it there, not even
  // an uncertified one (FLOAT32); the ladder starts certified in double.
  plan.FirstStage =
    s.Precision == mtBatchSettings::Float64 || !in.FloatCertifies ? DoubleStage : FastStage;
  plan.CertifyFast = s.Precision == mtBatchSettings::Adaptive;
  plan.CertifyDouble = s.Precision != mtBatchSettings::Float64;
  plan.OnDevice = device != nullptr;
  plan.DeviceDouble = device && device->HasDouble;
  plan.ChunkSize = s.ChunkSize;
  return plan;
}

} // namespace

//------------------------------------------------------------------------------
vtkMatrixTreeLocatorInternals::Device* vtkMatrixTreeLocatorInternals::PrepareDevice()
{
  std::lock_guard<std::mutex> lock(this->DeviceMutex);
  if (this->OnDevice)
  {
    return this->OnDevice.get();
  }
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    return nullptr;
  }
  auto device = std::make_unique<Device>();
  device->CL = context->GetDevice();
  mtOpenCLDevice& cl = *device->CL;
  device->HasDouble = cl.Info().SupportsFloat64;
  device->Tree = this->Tree.GetDeviceCopy();
  if (!device->Tree || device->Tree->Device != device->CL)
  {
    device->Tree = mtMatrixTreeDevice::Upload(this->Tree, cl);
    this->Tree.SetDeviceCopy(device->Tree, true);
    this->Tree.CountTransfer();
  }
  device->Geometry[0] = UploadOrDummy(cl, this->LocalFloat);
  device->Planes = UploadOrDummy(cl, this->Planes);
  device->Programs[0] = cl.GetSharedProgram("mtLocate", mtLocateSource, false);
  if (device->HasDouble)
  {
    device->Geometry[1] = UploadOrDummy(cl, this->Local);
    device->Programs[1] = cl.GetSharedProgram("mtLocate", mtLocateSource, true);
  }
  this->OnDevice = std::move(device);
  return this->OnDevice.get();
}

//------------------------------------------------------------------------------
std::size_t vtkMatrixTreeLocatorInternals::RayGroupsMemorySize() const
{
  std::size_t bytes = sizeof(mt_i32) * this->RayGroups.Items.size();
  for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
  {
    bytes += sizeof(mt_i32) * this->RayGroups.Start[level].size() +
      sizeof(float) * this->RayGroups.Boxes[level].size();
  }
  return bytes;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocatorInternals::PrepareRayGroups() const
{
  if (this->RayGroups.Ready)
  {
    return;
  }
  std::lock_guard<std::mutex> lock(this->RayGroups.Mutex);
  if (this->RayGroups.Ready)
  {
    return;
  }
  const mt::f64::mtTreeView view = this->Tree.View();
  const vtkIdType leaves = static_cast<vtkIdType>(this->Tree.GetNumberOfLeaves());
  const float* local = this->LocalFloat.data();
  const float infinity = std::numeric_limits<float>::infinity();
  auto& items = this->RayGroups.Items;
  items.resize(static_cast<std::size_t>(view.LeafStart[leaves]));
  auto& start = this->RayGroups.Start;
  auto& boxes = this->RayGroups.Boxes;
  for (int level = 0, size = MT_RAY_GROUP; level < MT_RAY_GROUP_LEVELS;
       ++level, size *= MT_RAY_GROUP)
  {
    start[level].resize(leaves + 1);
    start[level][0] = 0;
    for (vtkIdType leaf = 0; leaf < leaves; ++leaf)
    {
      // A level's groups only where mtRayGroupsSkip tests them (more than one there), in whole
      // quads.
      const mt_i32 count = view.LeafStart[leaf + 1] - view.LeafStart[leaf];
      const mt_i32 groups =
        mt::f32::mtRayGroupsAtLevel(count, level) ? (count + size - 1) / size : 0;
      const mt_i32 quads = (groups + MT_RAY_GROUP - 1) / MT_RAY_GROUP;
      start[level][leaf + 1] = start[level][leaf] + MT_RAY_GROUP * quads;
    }
    boxes[level].resize(6 * static_cast<std::size_t>(start[level][leaves]));
  }
  // Per leaf, in one pass over its triangles' float vertices (half the bytes of the double ones
  // to gather, each gathered once):
  // - Its items in an order of their own, so that a group's triangles lie close together and its
  //   box is tight: each block of a largest group (in the leaf's order) split in two at a group
  //   boundary by their boxes' centres along the axis where these spread most, and each part
  //   again, down to single groups (a small kd-tree). The leaf's own order, by id, serves point
  //   queries' ties; a ray's answer does not depend on the order it tests triangles in.
  // - The first level's boxes, one float step outward: a float vertex lies within half a step
  //   of the exact one, so the box contains the exact vertices. Each next level: the union of
  //   MT_RAY_GROUP boxes below.
  mt_i32 largest = 1; // the largest group's items
  for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
  {
    largest *= MT_RAY_GROUP;
  }
  // Group g's box among quads from `quads` on: its min x; coordinate c lies MT_RAY_GROUP * c on.
  auto inQuads = [](auto* quads, mt_i32 g)
  { return quads + 6 * MT_RAY_GROUP * (g / MT_RAY_GROUP) + g % MT_RAY_GROUP; };
  vtkSMPTools::For(0, leaves,
    [&](vtkIdType first, vtkIdType last)
    {
      std::vector<float> bounds; // per item of the leaf: its triangle's min and max corners
      std::vector<float> centres;
      std::vector<mt_i32> order;
      std::vector<std::uint64_t> keyed;
      std::vector<std::array<mt_i32, 2>> ranges;
      for (vtkIdType leaf = first; leaf < last; ++leaf)
      {
        const mt_i32 begin = view.LeafStart[leaf], end = view.LeafStart[leaf + 1];
        const mt_i32 count = end - begin;
        bounds.resize(6 * static_cast<std::size_t>(count));
        for (mt_i32 i = 0; i < count; ++i)
        {
          const float* v = local + 9 * static_cast<std::size_t>(view.LeafItems[begin + i]);
          float* b = &bounds[6 * static_cast<std::size_t>(i)];
          for (int a = 0; a < 3; ++a)
          {
            b[a] = std::min(std::min(v[a], v[3 + a]), v[6 + a]);
            b[3 + a] = std::max(std::max(v[a], v[3 + a]), v[6 + a]);
          }
        }
        centres.resize(3 * static_cast<std::size_t>(count)); // twice each box's centre
        for (mt_i32 i = 0; i < count; ++i)
        {
          for (int a = 0; a < 3; ++a)
          {
            centres[3 * i + a] = bounds[6 * i + a] + bounds[6 * i + 3 + a];
          }
        }
        auto centre = [&](mt_i32 i, int a) { return centres[3 * i + a]; };
        order.resize(static_cast<std::size_t>(count));
        std::iota(order.begin(), order.end(), 0);
        keyed.resize(static_cast<std::size_t>(count));
        ranges.push_back({ 0, count });
        while (!ranges.empty())
        {
          const mt_i32 lo = ranges.back()[0], hi = ranges.back()[1];
          ranges.pop_back();
          if (hi - lo <= MT_RAY_GROUP)
          {
            continue;
          }
          if (hi - lo > largest)
          {
            // Above the largest group the mesh's own order stands: it keeps a needle's
            // triangles together, where the split by centres cut needles across (tests per
            // ray on the needles' octree, leaves of thousands: 10.6 kept, 16.0 split).
            for (mt_i32 k = lo; k < hi; k += largest)
            {
              ranges.push_back({ k, std::min(k + largest, hi) });
            }
            continue;
          }
          // The largest group size below the range's, and a split at a multiple of it.
          mt_i32 unit = MT_RAY_GROUP;
          while (unit * MT_RAY_GROUP < hi - lo)
          {
            unit *= MT_RAY_GROUP;
          }
          const mt_i32 middle = lo + unit * ((hi - lo + 2 * unit - 1) / (2 * unit));
          float low[3] = { infinity, infinity, infinity };
          float high[3] = { -infinity, -infinity, -infinity };
          for (mt_i32 k = lo; k < hi; ++k)
          {
            for (int a = 0; a < 3; ++a)
            {
              low[a] = std::min(low[a], centre(order[k], a));
              high[a] = std::max(high[a], centre(order[k], a));
            }
          }
          int axis = 0;
          for (int a = 1; a < 3; ++a)
          {
            axis = high[a] - low[a] > high[axis] - low[axis] ? a : axis;
          }
          // Split at `middle` by (centre along the axis, item): one 64-bit key each, the
          // centre's bits made to order as unsigned integers, so that selection compares
          // contiguous integers (the order is total: the parts are those of a sort).
          for (mt_i32 k = lo; k < hi; ++k)
          {
            keyed[k] = (static_cast<std::uint64_t>(SortableBits(centre(order[k], axis))) << 32) |
              static_cast<std::uint32_t>(order[k]);
          }
          std::nth_element(keyed.begin() + lo, keyed.begin() + middle, keyed.begin() + hi);
          for (mt_i32 k = lo; k < hi; ++k)
          {
            order[k] = static_cast<mt_i32>(keyed[k] & 0xffffffffu);
          }
          ranges.push_back({ lo, middle });
          ranges.push_back({ middle, hi });
        }
        // The first level in quads (see mtRayGroups), padded with boxes every ray misses.
        float* quads = &boxes[0][6 * static_cast<std::size_t>(start[0][leaf])];
        std::fill(quads, quads + 6 * (start[0][leaf + 1] - start[0][leaf]), infinity);
        for (mt_i32 k = 0; k < count; k += MT_RAY_GROUP)
        {
          float* box = inQuads(quads, k / MT_RAY_GROUP);
          float low[3] = { infinity, infinity, infinity };
          float high[3] = { -infinity, -infinity, -infinity };
          for (mt_i32 i = k; i < std::min(k + MT_RAY_GROUP, count); ++i)
          {
            items[begin + i] = view.LeafItems[begin + order[i]];
            const float* b = &bounds[6 * static_cast<std::size_t>(order[i])];
            for (int a = 0; a < 3; ++a)
            {
              low[a] = std::min(low[a], b[a]);
              high[a] = std::max(high[a], b[3 + a]);
            }
          }
          for (int a = 0; a < 3; ++a)
          {
            box[MT_RAY_GROUP * a] = std::nextafter(low[a], -infinity);
            box[MT_RAY_GROUP * (3 + a)] = std::nextafter(high[a], infinity);
          }
        }
        // Each next level: the union of MT_RAY_GROUP boxes below, a quad's real ones.
        for (int level = 1; level < MT_RAY_GROUP_LEVELS; ++level)
        {
          if (start[level][leaf + 1] == start[level][leaf])
          {
            break; // no groups at this level, nor above
          }
          const mt_i32 below = start[level - 1][leaf + 1] - start[level - 1][leaf];
          const float* parts =
            &boxes[level - 1][6 * static_cast<std::size_t>(start[level - 1][leaf])];
          float* groups = &boxes[level][6 * static_cast<std::size_t>(start[level][leaf])];
          std::fill(groups, groups + 6 * (start[level][leaf + 1] - start[level][leaf]), infinity);
          for (mt_i32 g = 0; g < below; ++g)
          {
            const float* part = inQuads(parts, g);
            if (part[0] == infinity)
            {
              continue; // a quad's padding
            }
            float* group = inQuads(groups, g / MT_RAY_GROUP);
            for (int c = 0; c < 6; ++c)
            {
              const float value = part[MT_RAY_GROUP * c];
              float& bound = group[MT_RAY_GROUP * c];
              bound = g % MT_RAY_GROUP == 0 ? value
                : c < 3                     ? std::min(bound, value)
                                            : std::max(bound, value);
            }
          }
        }
      }
    });
  this->RayGroups.Ready = true;
}

//------------------------------------------------------------------------------
vtkIdType mt::locator::LocatePoint(const vtkMatrixTreeLocatorInternals& in, const double x[3])
{
  double local[3];
  in.ToLocal(x, local);
  mt_i32 result = MT_LOCATE_NONE;
  PointQuery q(in, x, local, &result, nullptr);
  q.PrepareHost();
  const LadderPlan plan = MakePlan(in, mtBatchSettings(), nullptr); // single queries: ADAPTIVE
  HostCounters unused;
  DecideOnHost(q, 0, plan.FirstStage, plan, unused);
  return result >= 0 ? result : -1;
}

//------------------------------------------------------------------------------
void mt::locator::FindCellsForPoints(vtkObject* self, vtkMatrixTreeLocatorInternals& in,
  vtkDataSet* data, const mtBatchSettings& settings, vtkDataArray* points, vtkIdTypeArray* cellIds,
  vtkDoubleArray* pcoords, BatchCounts& counts)
{
  std::vector<double> xStorage;
  const double* x = nullptr;
  if (!ReadTuples(points, "FindCellsForPoints: the points", self, xStorage, x))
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
  if (!settings.Built)
  {
    cellIds->Fill(-1);
    return;
  }
  if (in.N != 4)
  {
    vtkErrorWithObjectMacro(self,
      "FindCellsForPoints locates points in tetrahedra; this data set is a surface (use "
      "FindClosestPoint or IntersectRays).");
    cellIds->Fill(-1);
    return;
  }
  vtkIdType nonFinite = 0, firstNonFinite = -1;
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (!AllFinite(&x[3 * i], 3))
    {
      firstNonFinite = nonFinite++ == 0 ? i : firstNonFinite;
    }
  }
  if (nonFinite > 0)
  {
    vtkWarningWithObjectMacro(self, << nonFinite
                                    << " query point(s) have non-finite coordinates (the first is "
                                    << firstNonFinite << "); their cell id is -1.");
  }

  // Queries in Morton order of their position: neighbouring queries then read the same leaves
  // and cells, which stay in cache; random points otherwise pay a cache miss for every lookup.
  // The answers do not depend on the order; they are put back below.
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint64_t> codes(n);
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
          order[i] = static_cast<std::uint32_t>(i);
        }
      });
    std::vector<std::uint64_t> scratchKeys(n);
    std::vector<std::uint32_t> scratchValues(n);
    mtHostRadixSort(codes.data(), order.data(), scratchKeys.data(), scratchValues.data(),
      static_cast<std::size_t>(n), 30);
  }
  // The points in that order, global and local (in double; the float ones are rounded from
  // them).
  std::vector<double> sorted(3 * static_cast<std::size_t>(n)),
    local(3 * static_cast<std::size_t>(n));
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType s = b; s < e; ++s)
      {
        std::copy(&x[3 * order[s]], &x[3 * order[s]] + 3, &sorted[3 * s]);
        in.ToLocal(&sorted[3 * s], &local[3 * s]);
      }
    });
  std::vector<mt_i32> result(n, MT_LOCATE_NONE);
  vtkMatrixTreeLocatorInternals::Device* device = settings.UseOpenCL ? in.PrepareDevice() : nullptr;
  const LadderPlan plan = MakePlan(in, settings, device);
  PointQuery q(in, sorted.data(), local.data(), result.data(), device);
  RunLadder(q, n, plan, counts);

  // Cell ids, and parametric coordinates: of a tetrahedron by Eigen, in double, in the cell's
  // own point order; of another cell (split into tetrahedra for the search) by its own
  // EvaluatePosition.
  // Per chunk, not vtkSMPThreadLocalObject: batches may run on several threads at once, and
  // TBB's thread-local constructor is not for that.
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      vtkNew<vtkIdList> ids;
      vtkNew<vtkGenericCell> generic;
      for (vtkIdType i = b; i < e; ++i)
      {
        const mt_i32 primitive = result[i];
        const vtkIdType cell = primitive >= 0 ? in.PrimitiveCell[primitive] : -1;
        cellIds->SetValue(order[i], cell);
        if (pcoords && cell >= 0 && data->GetCellType(cell) != VTK_TETRA)
        {
          data->GetCell(cell, generic);
          double x[3] = { sorted[3 * i], sorted[3 * i + 1], sorted[3 * i + 2] };
          double closest[3], r[3], dist2, weights[VTK_CELL_SIZE];
          int subId;
          generic->EvaluatePosition(x, closest, subId, r, dist2, weights);
          pcoords->SetTypedTuple(order[i], r);
        }
        else if (pcoords && cell >= 0)
        {
          data->GetCellPoints(cell, ids);
          double p[4][3];
          for (int k = 0; k < 4; ++k)
          {
            data->GetPoint(ids->GetId(k), p[k]);
          }
          Eigen::Matrix3d m;
          Eigen::Vector3d r;
          for (int a = 0; a < 3; ++a)
          {
            m(a, 0) = p[1][a] - p[0][a];
            m(a, 1) = p[2][a] - p[0][a];
            m(a, 2) = p[3][a] - p[0][a];
            r(a) = sorted[3 * i + a] - p[0][a];
          }
          const Eigen::Vector3d s = m.partialPivLu().solve(r);
          pcoords->SetTypedTuple(order[i], s.data());
        }
      }
    });
  cellIds->Modified();
}

//------------------------------------------------------------------------------
void mt::locator::IntersectRays(vtkObject* self, vtkMatrixTreeLocatorInternals& in,
  const mtBatchSettings& settings, vtkDataArray* origins, vtkDataArray* directions, double tMax,
  bool anyHit, vtkIdTypeArray* cellIds, vtkDoubleArray* t, BatchCounts& counts)
{
  const std::string name = anyHit ? "IntersectRaysAny" : "IntersectRays";
  std::vector<double> oStorage, dStorage;
  const double *o = nullptr, *d = nullptr;
  if (!ReadTuples(origins, (name + ": the origins").c_str(), self, oStorage, o, t) ||
    !ReadTuples(directions, (name + ": the directions").c_str(), self, dStorage, d, t))
  {
    cellIds->SetNumberOfTuples(0);
    t->SetNumberOfTuples(0);
    return;
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  if (directions->GetNumberOfTuples() != n)
  {
    vtkErrorWithObjectMacro(self,
      "" << name << ": " << n << " origins but " << directions->GetNumberOfTuples()
         << " directions.");
    cellIds->SetNumberOfTuples(0);
    t->SetNumberOfTuples(0);
    return;
  }
  cellIds->SetNumberOfComponents(1);
  cellIds->SetNumberOfTuples(n);
  t->SetNumberOfComponents(1);
  t->SetNumberOfTuples(n);
  if (!settings.Built || in.N != 3)
  {
    cellIds->Fill(-1);
    t->Fill(tMax);
  }
  if (!settings.Built)
  {
    return;
  }
  if (in.N != 3)
  {
    vtkErrorWithObjectMacro(self,
      "" << name
         << " casts rays against triangles; this data set is a tetrahedral mesh (use "
            "IntersectWithLine).");
    return;
  }
  vtkMatrixTreeLocatorInternals::Device* device = settings.UseOpenCL ? in.PrepareDevice() : nullptr;
  const LadderPlan plan = MakePlan(in, settings, device);
  vtkIdType* cellOut = cellIds->GetPointer(0);
  double* tOut = t->GetPointer(0);
  // In chunks whose scratch (about 100 bytes a ray) is reused from chunk to chunk: a fresh 100 MB
  // for a million rays cost more in page faults than their setup. The device takes its own
  // chunks (ChunkSize) at once.
  const vtkIdType chunk = std::max<vtkIdType>(
    1, std::min<vtkIdType>(n, plan.OnDevice ? plan.ChunkSize : vtkIdType(1) << 16));
  std::vector<double> rays(RayValues * static_cast<std::size_t>(chunk));
  std::vector<double> offset(chunk), hitT(chunk);
  std::vector<mt_i32> result(chunk);
  for (vtkIdType begin = 0; begin < n; begin += chunk)
  {
    const vtkIdType count = std::min(chunk, n - begin);
    // Rays in local coordinates with their reciprocal directions, from where they enter the
    // domain (EnterDomain).
    vtkSMPTools::For(0, count,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          const vtkIdType i = begin + k;
          double* r = &rays[RayValues * k];
          in.ToLocal(&o[3 * i], r);
          for (int a = 0; a < 3; ++a)
          {
            r[3 + a] = d[3 * i + a];
            r[6 + a] = d[3 * i + a] != 0.0 ? 1.0 / d[3 * i + a] : 0.0;
          }
          EnterDomain(&o[3 * i], in.Tree, tMax, r, offset[k]);
          result[k] = -1;
          hitT[k] = tMax;
        }
      });
    RayQuery q(in, rays.data(), offset.data(), anyHit ? MT_RAY_ANY_HIT : 0, result.data(),
      hitT.data(), device);
    RunLadder(q, count, plan, counts);
    vtkSMPTools::For(0, count,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          cellOut[begin + k] = result[k] >= 0 ? in.PrimitiveCell[result[k]] : -1;
          tOut[begin + k] = result[k] >= 0 ? hitT[k] : tMax;
        }
      });
  }
  cellIds->Modified();
  t->Modified();
}
