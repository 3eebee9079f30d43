/**
 * @file mtPrecision.h
 * @brief The numbers the certification rests on, in one place: unit roundoffs, the extents over
 *        which each arithmetic neither over- nor underflows, and the margins of the ladder.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtPrecision_h
#define mtPrecision_h

namespace mt
{
/** Unit roundoff of double and of float (the shared headers' mtUnitRoundoff()). */
constexpr double UnitDouble = 0x1p-53;
constexpr double UnitFloat = 0x1p-24;

/** Extents of a domain over which the arithmetic neither over- nor underflows (products of up
 * to three local coordinates, error bounds of a few ulps of the extent): the build and the
 * double path everywhere in the first range (a mesh outside it is refused), the float path in
 * the second (outside it, queries skip float and start certified in double). */
constexpr double MinimumExtent = 0x1p-250, MaximumExtent = 0x1p300;
constexpr double MinimumFloatExtent = 0x1p-30, MaximumFloatExtent = 0x1p40;

/** A first hit closer than this to an edge of its triangle (barycentric) is redone in double:
 * which of the triangles sharing the edge is hit first can depend on float rounding. */
constexpr double RayEdgeMargin = 1e-4;
} // namespace mt

#endif
