/**
 * @file mtShared.h
 * @brief Host view of the shared host/device headers (docs/design.md section 4).
 *
 * The headers in Kernels/ are written in the common subset of C++ and OpenCL C. OpenCL programs
 * get them concatenated, prelude first, and pick float or double with -DMT_USE_DOUBLE. The host
 * includes the precision-dependent ones twice, in mt::f32 and mt::f64, so one host binary has
 * both precisions of the very same functions the kernels run.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtShared_h
#define mtShared_h

#include "Kernels/mtSharedPrelude.h"

// Lane l of a vector (GCC's vector extension; OpenCL's in mtSharedReal.h).
#define MT_LANE(v, l) ((v)[l])

// clang-format off
namespace mt
{
namespace f32
{
typedef float mt_real;
typedef float mt_realv __attribute__((vector_size(16))); // SIMD lanes (mtRayMeetsQuad)
#include "Kernels/mtSharedLevel.h"
#include "Kernels/mtSharedOverlap.h"
#include "Kernels/mtSharedTree.h"
#include "Kernels/mtSharedBuild.h"
#include "Kernels/mtSharedQuery.h"
} // namespace f32

namespace f64
{
typedef double mt_real;
typedef double mt_realv __attribute__((vector_size(16)));
#include "Kernels/mtSharedLevel.h"
#include "Kernels/mtSharedOverlap.h"
#include "Kernels/mtSharedTree.h"
#include "Kernels/mtSharedBuild.h"
#include "Kernels/mtSharedQuery.h"
} // namespace f64
} // namespace mt
// clang-format on

#endif
