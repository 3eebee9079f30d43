/**
 * @file mtLocatorLadder.h
 * @brief The certification ladder of vtkMatrixTreeLocator, written once for every query kind.
 *
 * A query goes up three stages until one decides it: fast (float, certified against a bound on
 * its rounding, or plain for FLOAT32), double (certified, or plain for FLOAT64), exact (host
 * only; rays need none: their double stage decides). Single queries go up on the host one by one
 * (DecideOnHost); a batch runs its first stages on the device in chunks when one is usable, and
 * what they leave undecided goes up the rest of the ladder on the host (RunLadder). Each query
 * is counted once, at the stage that decided it.
 *
 * A query kind (PointQuery, RayQuery in mtLocatorBatch.cxx) provides, for query i:
 *   bool Fast(i, certify, counters)    the float stage on the host; false: undecided
 *   bool Double(i, certify, counters)  the double stage on the host; false: undecided
 *   void Exact(i)                      the exact stage (decides)
 *   bool Confirm(i)                    whether a certified fast answer from the device stands
 *   bool Decided(i)
 *   void PrepareHost()                 before the first host stage runs (serially)
 *   void FastOnDevice(begin, count, certify, counts)
 *   void DoubleOnDevice(begin, count, index, certify, counts)  index: null for the whole chunk
 *
 * Not wrapped for Python; include it only from the locator's sources.
 */
#ifndef mtLocatorLadder_h
#define mtLocatorLadder_h

#include "mtLocatorInternals.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <vector>

namespace mt
{
namespace locator
{
/** The stages, in order. */
enum Stage
{
  FastStage = 0,
  DoubleStage = 1,
  ExactStage = 2
};

/** How a batch (or a single query) goes up the ladder. */
struct LadderPlan
{
  int FirstStage = FastStage; // DoubleStage for FLOAT64, and where float cannot certify
  bool CertifyFast = true;    // ADAPTIVE: the fast stage passes up what it cannot certify
  bool CertifyDouble = true;  // not FLOAT64: the double stage passes up what it cannot certify
  bool OnDevice = false;      // the first stages on the device, in chunks
  bool DeviceDouble = false;  // the device has fp64: the double stage there too
  vtkIdType ChunkSize = 1 << 20;
};

/** A host thread's counters (lookups, primitive tests) and what its queries keep from one to
 * the next: the nodes the previous ray of each precision went through (a camera's rays in order
 * go through nearly the same ones, and so do the shadow rays from their hits). */
struct HostCounters
{
  vtkIdType Lookups = 0, PrimitiveTests = 0;
  mt::f32::mtRayPath RayPath;
  mt::f64::mtRayPath DoubleRayPath;
  HostCounters()
  {
    mt::f32::mtRayPathReset(&this->RayPath);
    mt::f64::mtRayPathReset(&this->DoubleRayPath);
  }
};

/** Query i up the ladder on the host from stage `first`; returns the stage that decided it. */
template <class Query>
int DecideOnHost(Query& q, vtkIdType i, int first, const LadderPlan& plan, HostCounters& c)
{
  if (first <= FastStage && q.Fast(i, plan.CertifyFast, c))
  {
    return FastStage;
  }
  if (first <= DoubleStage && q.Double(i, plan.CertifyDouble, c))
  {
    return DoubleStage;
  }
  q.Exact(i);
  return ExactStage;
}

/** Queries `which` (or all n when `which` is null) up the ladder on the host from `first`, in
 * parallel; their counts added to `counts`. */
template <class Query>
void DecideAllOnHost(Query& q, vtkIdType n, const std::vector<vtkIdType>* which, int first,
  const LadderPlan& plan, BatchCounts& counts)
{
  const vtkIdType size = which ? static_cast<vtkIdType>(which->size()) : n;
  if (size == 0)
  {
    return;
  }
  q.PrepareHost();
  // Sums per chunk, added atomically: no thread-local objects (batches may run on several
  // threads at once, and VTK 9.1 makes every backend's thread-local storage, TBB's too).
  std::array<std::atomic<vtkIdType>, 5> sums{}; // lookups, tests, per stage decided
  vtkSMPTools::For(0, size,
    [&](vtkIdType b, vtkIdType e)
    {
      HostCounters c;
      vtkIdType decided[3] = { 0, 0, 0 };
      for (vtkIdType k = b; k < e; ++k)
      {
        ++decided[DecideOnHost(q, which ? (*which)[k] : k, first, plan, c)];
      }
      sums[0] += c.Lookups;
      sums[1] += c.PrimitiveTests;
      for (int stage = 0; stage < 3; ++stage)
      {
        sums[2 + stage] += decided[stage];
      }
    });
  counts.Lookups += sums[0];
  counts.PrimitiveTests += sums[1];
  counts.CertifiedFloat += sums[2 + FastStage];
  counts.RedoneInDouble += sums[2 + DoubleStage];
  counts.DecidedExactly += sums[2 + ExactStage];
}

/** A batch of n queries up the whole ladder. */
template <class Query>
void RunLadder(Query& q, vtkIdType n, const LadderPlan& plan, BatchCounts& counts)
{
  counts.Backend = plan.OnDevice ? "OpenCL" : "host";
  if (!plan.OnDevice || (plan.FirstStage == DoubleStage && !plan.DeviceDouble))
  {
    counts.Backend = "host";
    DecideAllOnHost(q, n, nullptr, plan.FirstStage, plan, counts);
    return;
  }
  std::vector<vtkIdType> toDouble, toExact; // what the device left for the host
  std::vector<cl_int> undecided;
  for (vtkIdType begin = 0; begin < n; begin += plan.ChunkSize)
  {
    const vtkIdType count = std::min(plan.ChunkSize, n - begin);
    const bool fast = plan.FirstStage == FastStage;
    if (fast)
    {
      q.FastOnDevice(begin, count, plan.CertifyFast, counts);
    }
    else
    {
      q.DoubleOnDevice(begin, count, nullptr, plan.CertifyDouble, counts);
    }
    // What stands (a certified fast answer the host does not confirm does not), what is left.
    std::vector<char> stands(static_cast<std::size_t>(count));
    vtkSMPTools::For(0, count,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          stands[k] = q.Decided(begin + k) && (!fast || !plan.CertifyFast || q.Confirm(begin + k));
        }
      });
    undecided.clear();
    for (vtkIdType k = 0; k < count; ++k)
    {
      if (!stands[k])
      {
        undecided.push_back(static_cast<cl_int>(k));
      }
    }
    (fast ? counts.CertifiedFloat : counts.RedoneInDouble) +=
      count - static_cast<vtkIdType>(undecided.size());
    if (undecided.empty())
    {
      continue;
    }
    if (fast && plan.DeviceDouble)
    {
      q.DoubleOnDevice(begin, count, &undecided, plan.CertifyDouble, counts);
      for (cl_int k : undecided)
      {
        if (q.Decided(begin + k))
        {
          ++counts.RedoneInDouble;
        }
        else
        {
          toExact.push_back(begin + k);
        }
      }
      continue;
    }
    for (cl_int k : undecided)
    {
      (fast ? toDouble : toExact).push_back(begin + k);
    }
  }
  DecideAllOnHost(q, n, &toDouble, DoubleStage, plan, counts);
  DecideAllOnHost(q, n, &toExact, ExactStage, plan, counts);
}
} // namespace locator
} // namespace mt

#endif
