/**
 * @file mtOpenCLPrimitives.h
 * @brief Exclusive scan, stream compaction and stable radix sort of (key, value) pairs on
 * OpenCL buffers, on the device or on the host, whichever is faster for the device.
 *
 * The matrix-tree build (docs/design.md section 3, steps 3, 4 and 7) needs three data-parallel
 * primitives; Debian has no maintained OpenCL library for them, so they live here, small and
 * tested against std::exclusive_scan and std::stable_sort up to 16M elements.
 *
 * **Blocks.** Every device kernel works on blocks of B = W * I consecutive elements: a work-group
 * of W work-items (a power of two) where each work-item owns a contiguous run of I elements
 * (W and I are compile-time constants, -DMT_WG and -DMT_ITEMS; see SetWorkGroupSize() and
 * SetItemsPerWorkItem()). Contiguous runs with a serial loop per work-item are what a CPU device
 * runs fast (PoCL turns the work-group into loops; measured earlier here, 8-16 items per
 * work-item beat the textbook two-per-item Blelloch scan 3-4x); the tree scan among the W
 * work-items of a group is the work-efficient up-sweep / down-sweep in local memory.
 *
 * **Scan.** One level scans every block independently (serial sums per work-item, group scan
 * of the W sums, serial write-out) and writes the block sums; the block sums are scanned the
 * same way, recursively, until one block remains (16M elements at B = 1024 take three levels);
 * then each level adds its scanned block sums back to its blocks. Sums are 64-bit inside a
 * group, so a total beyond 32 bits is detected (and thrown) instead of wrapping silently.
 *
 * **Compaction.** Pass 1 counts the nonzero flags of each block; the counts are scanned; pass 2
 * recomputes each work-item's offset inside its block and writes the indices of its flagged
 * elements from the block's offset on. The indices come out in increasing order and no n-sized
 * scratch array is needed.
 *
 * **Radix sort.** A stable LSD radix sort, 4 bits (16 buckets) per pass, over the low `keyBits`
 * bits only: ceil(keyBits / 4) passes, so the tree's node keys (a few tens of significant bits)
 * pay for the bits they have, not for 32 or 64. Each pass: (1) a 16-bucket histogram per block,
 * stored bucket-major (hist[digit * blocks + block]); (2) an exclusive scan of that matrix,
 * whose entries are then the global output position of each (digit, block); (3) a stable
 * scatter: each work-item counts its run's digits in a private array, and one group scan of the
 * 16 counts (packed 16 bits each into a ulong4, so B < 65536) gives, for every digit, the equal
 * digits in the runs before it; an element's position is its (digit, block) entry plus those
 * plus the equal digits before it in its own run. Passes ping-pong between the caller's buffers and scratch
 * buffers owned by this object (grown on demand, kept for reuse until Release()); after an odd
 * number of passes the result is copied back, so the sort is in place for the caller. 32- and
 * 64-bit keys share one kernel source compiled twice (-DMT_KEY=uint / ulong). A pass of fewer
 * than four bits masks its digit, so keys are sorted by (key mod 2^keyBits) even if they have
 * higher bits set; that is still a caller error (the keys would not be sorted), checked in
 * debug builds (mtOpenCLError, CL_INVALID_VALUE).
 *
 * **Host backend.** The same algorithms on the host, on the buffers mapped into host memory
 * (zero-copy on a CPU device): chunked two-pass scan and (branch-free) compaction, and a stable
 * LSD radix sort with 8-bit digits (fewer passes; 4- to 7-bit digits, interleaved pairs and
 * write-combining buffers measured slower here), parallel over a few chunks per thread with
 * vtkSMPTools (TBB). vtkSMPTools::Sort is not stable, hence the radix sort. The host sort also
 * skips a pass whose digits are all equal (its histogram shows it for free).
 *
 * **Auto.** Backend::Auto is Host on a CPU device and Device otherwise. Measured with
 * BenchPrimitives on PoCL here (2 cores, pthread device; best of 9 samples at 1M, 4M and 16M
 * elements): the host scan and compaction are 1.5-2.8x faster than the kernels; the host sort is
 * 1.4-1.7x faster at 1M, level at 4M (the kernels up to 11% ahead with 32-bit keys, behind with
 * 64-bit keys; within the noise of this shared machine) and 7-18% faster at 16M (32-bit keys by
 * 24 or 32 bits, 64-bit keys by 40 bits: 40-170M pairs/s either way, 5-14x std::stable_sort).
 * docs/design.md's 2-5x thus holds for scan and compaction, not for the sort once its kernels use
 * small work-groups with long runs (8 x 128, measured best; 256 x 16 was 2-4x slower). The host
 * also needs no kernel compilation, about 2 s on a cold PoCL cache (0.7 s build, 1.3 s first
 * launch). On a GPU the kernels avoid the transfers that mapping costs there (not measured
 * here: no GPU).
 *
 * All calls are synchronous: when one returns, its results are in the buffers (the in-order
 * queue of the device is finished). Failures throw mtOpenCLError naming the primitive, the
 * sizes and the OpenCL error. Not thread safe (an object holds its kernels and scratch); use one
 * object per thread. Not wrapped for Python.
 */
#ifndef mtOpenCLPrimitives_h
#define mtOpenCLPrimitives_h

#include "mtOpenCL.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <memory>

class VTKMATRIXTREECORE_EXPORT mtOpenCLPrimitives
{
public:
  /** Where the work runs. Auto: Host on a CPU device, Device otherwise (see the file comment). */
  enum class Backend
  {
    Auto,
    Device,
    Host
  };

  explicit mtOpenCLPrimitives(mtOpenCLDevice& device);
  ~mtOpenCLPrimitives();
  mtOpenCLPrimitives(const mtOpenCLPrimitives&) = delete;
  mtOpenCLPrimitives& operator=(const mtOpenCLPrimitives&) = delete;

  ///@{
  /** The backend asked for (Auto by default). */
  void SetBackend(Backend b);
  Backend GetBackend() const;
  ///@}

  /** The backend that runs: what Auto means on this device, otherwise the one set. */
  Backend Resolve() const;

  /** "Auto", "Device" or "Host". */
  static const char* GetBackendName(Backend b);

  ///@{
  /**
   * Device kernel tunables; 0 restores the default for the device type. The work-group size is
   * rounded down to a power of two and reduced to what the device, the kernels and the local
   * memory allow; items per work-item are clamped to [1, 256] and so that a block holds fewer
   * than 65536 elements (the sort counts a block's digits in 16 bits). Changing them rebuilds the
   * programs on next use. Defaults: 8 work-items x 128 items on a CPU device (measured best with
   * `BenchPrimitives --tune` on PoCL here); 256 x 8 on other devices (a usual GPU shape, not
   * measured here).
   */
  void SetWorkGroupSize(std::size_t size);
  void SetItemsPerWorkItem(int items);
  ///@}

  ///@{
  /** The values the kernels are compiled with (after defaults and the device's limits; exact
   * once the programs are built, e.g. after Prepare()). */
  std::size_t GetWorkGroupSize() const;
  int GetItemsPerWorkItem() const;
  ///@}

  /**
   * Builds the device programs and launches each kernel once now (otherwise that happens on
   * first use), so that later timings exclude compilation.
   */
  void Prepare();

  /**
   * Exclusive scan of n cl_uint: out[i] = in[0] + ... + in[i - 1]. Returns the total. Throws
   * mtOpenCLError (CL_INVALID_VALUE) if the total does not fit in 32 bits; `out` is then
   * unspecified. `in` and `out` may be the same buffer.
   */
  cl_ulong ExclusiveScan(const cl::Buffer& in, const cl::Buffer& out, std::size_t n);

  /**
   * Stream compaction: writes, in increasing order, the indices i < n with flags[i] != 0
   * (flags: cl_uint) to outIndices (cl_uint, capacity n) and returns their count. Entries of
   * outIndices past the count are left as they were. n must be below 2^32.
   */
  std::size_t Compact(const cl::Buffer& flags, const cl::Buffer& outIndices, std::size_t n);

  ///@{
  /**
   * Stable LSD radix sort of n (key, value) pairs by key, in place, looking at the low
   * `keyBits` bits of the keys only (0..32 for cl_uint keys, 0..64 for cl_ulong keys): keys
   * must have no higher bit set (checked in debug builds). Equal keys keep their order. Values
   * are cl_uint; keys and values must be different buffers. n must be below 2^32.
   */
  void SortPairs(cl::Buffer& keys32, cl::Buffer& values, std::size_t n, int keyBits);
  void SortPairs64(cl::Buffer& keys64, cl::Buffer& values, std::size_t n, int keyBits);
  ///@}

  /** Frees the scratch buffers (device and host); they are allocated again when needed. */
  void Release();

  /** Wall-clock seconds of the last primitive call, including its synchronization. */
  double GetLastSeconds() const;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
