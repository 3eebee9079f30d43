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
typedef double4 mt_real4; /* four lanes: a quad of boxes (mtRayMeetsQuad) */
#define MT_REAL4_FROM_FLOAT4(v) convert_double4(v)
#else
typedef float mt_real;
typedef float4 mt_real4;
#define MT_REAL4_FROM_FLOAT4(v) (v)
#endif

#endif /* mtSharedReal_h */
