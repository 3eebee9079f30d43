/**
 * @file mtExactPredicates.h
 * @brief Exact orientation predicates (Shewchuk's, as exported by libtet).
 *
 * The sign of each result is exact for any finite double input. A fast floating-point filter
 * decides most calls; uncertain ones go to Shewchuk's exact expansion arithmetic, on the inputs
 * scaled by a power of two (exact) so that nothing over- or underflows, and the few whose
 * magnitudes span more than 2^200 to exact rationals (GMP). Only the sign is meant: the magnitude
 * is the determinant's, or a scaled one. We do not call
 * libtet's orient3d() itself: its optional static filter depends on a bounding box that every
 * TetGen run resets globally, which would make our answers depend on the last mesh meshed.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtExactPredicates_h
#define mtExactPredicates_h

#include "vtkMatrixTreeCoreModule.h" // for export macro

/** Shewchuk's orient3d: positive when d lies below the plane through a, b, c (a, b, c appear
 * counterclockwise seen from above), negative above, zero when coplanar: the sign of
 * det[a-d; b-d; c-d]. */
VTKMATRIXTREECORE_EXPORT double mtOrient3d(
  const double a[3], const double b[3], const double c[3], const double d[3]);

/** Shewchuk's orient2d: positive when a, b, c turn counterclockwise in the plane. */
VTKMATRIXTREECORE_EXPORT double mtOrient2d(const double a[2], const double b[2], const double c[2]);

/** Sign (-1, 0, +1) of the VTK volume of tetrahedron (p0, p1, p2, p3), det[p1-p0, p2-p0, p3-p0]:
 * +1 for a tetrahedron VTK calls valid (p0 p1 p2 counterclockwise seen from p3). */
VTKMATRIXTREECORE_EXPORT int mtTetrahedronOrientation(
  const double p0[3], const double p1[3], const double p2[3], const double p3[3]);

/** Whether the closed tetrahedron v (either orientation, not flat) holds p, exactly. A point
 * outside the tetrahedron's bounding box is outside (compared first: the expansions of orient3d
 * underflow for a point a denormal away from a vertex's coordinate, and would call it on a
 * face). */
VTKMATRIXTREECORE_EXPORT bool mtTetrahedronContains(const double* const v[4], const double p[3]);

#endif
