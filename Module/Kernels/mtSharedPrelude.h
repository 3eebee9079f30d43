/*
 * mtSharedPrelude.h — the common ground of host C++ and OpenCL C (docs/design.md section 4).
 *
 * Geometry and traversal are written once, in headers that compile both as C++ (on the host)
 * and as OpenCL C 1.2 (in kernels). This prelude gives them what differs between the two:
 * address spaces, fixed-width integers, the function qualifier, and a few math macros. It is
 * precision-agnostic; `mt_real` is defined by whoever includes the precision-dependent headers:
 *
 *  - OpenCL: the program is built with -DMT_USE_DOUBLE=0|1; mtSharedReal.h typedefs mt_real.
 *  - Host:   mtShared.h includes the precision-dependent headers twice, inside the namespaces
 *            mt::f32 and mt::f64, each with its own mt_real.
 *
 * Rules for shared code: plain structs (no float3/double3 members: they take four lanes in
 * OpenCL), plain functions (no templates, overloads or references), results out through
 * pointers, no division or sqrt in anything compared bit for bit (OpenCL's float division is
 * not correctly rounded; reciprocals are computed once on the host and passed in), and no
 * contraction of a*b+c into fma on either side (-ffp-contract=off on the host, the pragma below
 * in OpenCL), so that host and device round every operation the same way.
 */
#ifndef mtSharedPrelude_h
#define mtSharedPrelude_h

#if defined(__OPENCL_C_VERSION__)
#pragma OPENCL FP_CONTRACT OFF
#define MT_GLOBAL __global
#define MT_CONSTANT __constant
#define MT_FN static inline
typedef char mt_i8;
typedef uchar mt_u8;
typedef int mt_i32;
typedef uint mt_u32;
typedef long mt_i64; /* long is 64-bit in OpenCL C */
typedef ulong mt_u64;
#define MT_FLOOR(x) floor(x)
#define MT_FABS(x) fabs(x)
#define MT_SQRT(x) sqrt(x)
#define MT_INFINITY INFINITY
#define MT_PREFETCH(p)
#else
#include <cmath>
#include <cstdint>
#define MT_GLOBAL
#define MT_CONSTANT const
#define MT_FN static inline
typedef std::int8_t mt_i8;
typedef std::uint8_t mt_u8;
typedef std::int32_t mt_i32;
typedef std::uint32_t mt_u32;
typedef std::int64_t mt_i64;
typedef std::uint64_t mt_u64;
#define MT_FLOOR(x) std::floor(x)
#define MT_FABS(x) std::fabs(x)
#define MT_SQRT(x) std::sqrt(x)
#define MT_INFINITY HUGE_VALF /* float infinity, converted to either precision */
/* A hint to fetch what a loop reads a few items ahead (the host's caches; kernels hide latency
 * by running many items at once). */
#define MT_PREFETCH(p) __builtin_prefetch(p)
#endif

/* Branch-free-friendly min/max with C semantics on both sides (no NaN special cases). */
#define MT_MIN(a, b) ((a) < (b) ? (a) : (b))
#define MT_MAX(a, b) ((a) > (b) ? (a) : (b))

/* Error codes returned by shared functions (results go out through pointers). */
#define MT_OK 0
#define MT_OUTSIDE 1

#endif /* mtSharedPrelude_h */
