/**
 * @file mtMatrixTreeDevice.h
 * @brief A matrix tree on an OpenCL device: the buffers of MT_TREE_BUFFERS (mtSharedTree.h) as
 *        kernels read them, the one object that crosses between host and device.
 *
 * It is made either by uploading a host tree (Upload), or by an OpenCL build, which leaves the
 * tree it built on the device (mtMatrixTreeSettings::LeaveOnDevice): queries on the device then
 * read it with no download and upload in between, and the host copy is downloaded only when a
 * host query needs it (mtMatrixTree::EnsureOnHost).
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtMatrixTreeDevice_h
#define mtMatrixTreeDevice_h

#include "mtOpenCL.h"
#include "mtShared.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <memory>

class mtMatrixTree;

class VTKMATRIXTREECORE_EXPORT mtMatrixTreeDevice
{
public:
  /** The device the buffers live on (not owned). */
  mtOpenCLDevice* Device = nullptr;

  //@{
  /** One buffer per entry of MT_TREE_BUFFERS, and how many elements it holds (an empty one is a
   * one-element placeholder: OpenCL has no empty buffers). The level table exists once per
   * precision: Levels[0] float, Levels[1] double (only where the device has fp64). */
  cl::Buffer Levels[2];
#define MT_DEVICE_BUFFER(Name, Type, argument)                                                     \
  cl::Buffer Name;                                                                                 \
  std::size_t Name##Count = 0;
  MT_TREE_BUFFERS(MT_TREE_SKIP, MT_DEVICE_BUFFER)
#undef MT_DEVICE_BUFFER
  std::size_t LevelsCount = 0;
  mt::f64::mtTreeShape Shape = { 0, 0, 0, 0 };
  //@}

  /** A copy of a host tree's buffers (one upload per buffer). Throws mtOpenCLError. */
  static std::shared_ptr<mtMatrixTreeDevice> Upload(
    const mtMatrixTree& tree, mtOpenCLDevice& device);

  /** The level tables of `tree` (host; both precisions) written to Levels, and Shape from it. */
  void WriteLevels(const mtMatrixTree& tree);

  /** The buffers other than the levels back into the host arrays of `tree`. */
  void Download(mtMatrixTree& tree) const;

  /** Sets the tree's kernel arguments (MT_TREE_ARGUMENTS) of `kernel` for precision 0 (float) or
   * 1 (double) from argument `first` on; returns the next argument's index. */
  cl_uint SetArguments(cl::Kernel& kernel, int precision, cl_uint first = 0) const;

  /** Bytes of the buffers (as the host tree would count them). */
  std::size_t GetMemorySize() const;

  /** A buffer of n elements of `bytes` each (a one-element placeholder when n is 0). */
  cl::Buffer NewBuffer(std::size_t n, std::size_t bytes) const;
};

#endif
