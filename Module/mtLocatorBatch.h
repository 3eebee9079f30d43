/**
 * @file mtLocatorBatch.h
 * @brief vtkMatrixTreeLocator's batches (FindCellsForPoints, IntersectRays) and its certified
 *        single point query, on the certification ladder of mtLocatorLadder.h.
 *
 * Not wrapped for Python; include it only from the locator's sources.
 */
#ifndef mtLocatorBatch_h
#define mtLocatorBatch_h

#include "mtLocatorInternals.h"

class vtkDataArray;
class vtkDoubleArray;
class vtkIdTypeArray;
class vtkObject;

/** What a batch takes from the locator. Precision as vtkMatrixTreeLocator's (FLOAT32,
 * FLOAT64, ADAPTIVE). */
struct mtBatchSettings
{
  enum
  {
    Float32 = 0,
    Float64 = 1,
    Adaptive = 2
  };
  int Precision = Adaptive;
  vtkIdType ChunkSize = 1 << 20;
  bool UseOpenCL = false; // run the first stages on the default OpenCL device
  bool Built = true;      // the locator's structure is built (else every answer is "none")
};

namespace mt
{
namespace locator
{
/** The certified location of global point x: the primitive of smallest cell id holding it, or
 * -1 (fast, double, exact on the host, as FindCell promises). */
vtkIdType LocatePoint(const vtkMatrixTreeLocatorInternals& in, const double x[3]);

/** vtkMatrixTreeLocator::FindCellsForPoints; errors reported for `self`. */
void FindCellsForPoints(vtkObject* self, vtkMatrixTreeLocatorInternals& in, vtkDataSet* data,
  const mtBatchSettings& settings, vtkDataArray* points, vtkIdTypeArray* cellIds,
  vtkDoubleArray* pcoords, BatchCounts& counts);

/** A ray as the ray stages take it: origin (local coordinates), direction, reciprocal
 * direction, and the end of its range. */
constexpr int RayValues = 10;

/** Ray r (its first 9 values set from the ray as given, whose origin is `global`) moved to where
 * it enters the tree's domain grown by half its extent, in one rounding; t0 the distance moved
 * (0: not moved), r[9] = tMax - t0. Every ray query traces rays from there (far origins round by
 * more than the leaves are small). */
void EnterDomain(
  const double global[3], const mtMatrixTree& tree, double tMax, double r[RayValues], double& t0);

/** vtkMatrixTreeLocator::IntersectRays, or with `anyHit` IntersectRaysAny (some hit, the first
 * found); errors reported for `self`. */
void IntersectRays(vtkObject* self, vtkMatrixTreeLocatorInternals& in,
  const mtBatchSettings& settings, vtkDataArray* origins, vtkDataArray* directions, double tMax,
  bool anyHit, vtkIdTypeArray* cellIds, vtkDoubleArray* t, BatchCounts& counts);
} // namespace locator
} // namespace mt

#endif
