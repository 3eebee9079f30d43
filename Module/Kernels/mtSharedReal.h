/*
 * mtSharedReal.h — the real type of an OpenCL program, chosen at program build time by
 * -DMT_USE_DOUBLE=0|1 (docs/design.md section 4: the same kernel source is compiled for float and
 * for double). The host does not include this file: mtShared.h gives each precision its own
 * namespace and its own mt_real instead.
 */
#ifndef mtSharedReal_h
#define mtSharedReal_h

#if !defined(MT_USE_DOUBLE)
#error "build OpenCL programs with -DMT_USE_DOUBLE=0 or -DMT_USE_DOUBLE=1"
#endif

#if MT_USE_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double mt_real;
/* SIMD lanes of mt_real, 16 bytes, as on the host (mtRayMeetsQuad): loaded from floats, and a
 * lane of a comparison's result */
typedef double2 mt_realv;
#define MT_LOAD_REALV(p) convert_double2(vload2(0, p))
#define MT_LANE(v, l) ((l) == 0 ? (v).s0 : (v).s1)
#else
typedef float mt_real;
typedef float4 mt_realv;
#define MT_LOAD_REALV(p) vload4(0, p)
#define MT_LANE(v, l) ((l) == 0 ? (v).s0 : (l) == 1 ? (v).s1 : (l) == 2 ? (v).s2 : (v).s3)
#endif

#endif /* mtSharedReal_h */
