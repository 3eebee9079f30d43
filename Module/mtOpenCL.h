/**
 * @file mtOpenCL.h
 * @brief The C++ side of the OpenCL runtime: device, context, queue and program cache.
 *
 * vtkMatrixTreeOpenCLContext is the VTK-facing object (wrapped for Python); this header is
 * what code that launches kernels includes, and the only place that includes <CL/opencl.hpp>,
 * so that every translation unit sees the same OpenCL C++ bindings configuration.
 *
 * One mtOpenCLDevice exists per OpenCL device for the life of the process, shared by every
 * locator and mapper. Programs are compiled once per (name, options) from sources embedded in
 * the library and cached; a failed build throws mtOpenCLError whose message carries the OpenCL
 * error name and the build log. The cache is thread safe; kernels are not (a cl::Kernel holds
 * its arguments), so callers create their own cl::Kernel objects from the cached program.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtOpenCL_h
#define mtOpenCL_h

#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

/** The name of an OpenCL error code ("CL_OUT_OF_RESOURCES"), or "CL_UNKNOWN_ERROR(<code>)". */
VTKMATRIXTREECORE_EXPORT std::string mtOpenCLErrorName(cl_int code);

/** An OpenCL failure: what was attempted, the error name, and (for builds) the build log. */
class VTKMATRIXTREECORE_EXPORT mtOpenCLError : public std::runtime_error
{
public:
  mtOpenCLError(const std::string& what, cl_int code);
  cl_int Code() const { return this->ErrorCode; }

private:
  cl_int ErrorCode;
};

/** What the runtime knows about a device. */
struct mtOpenCLDeviceInfo
{
  int Index = -1;           // position in mtOpenCLDevice::Enumerate()
  std::string PlatformName; // e.g. "Portable Computing Language"
  std::string Name;         // e.g. "pthread-skylake-avx512-..."
  std::string Vendor;
  std::string Version; // CL_DEVICE_VERSION
  std::string DriverVersion;
  std::string Type; // "GPU", "CPU", "ACCELERATOR" or "OTHER"
  bool SupportsFloat64 = false;
  int ComputeUnits = 0;
  std::size_t MaxWorkGroupSize = 0;
  cl_ulong GlobalMemorySize = 0;
  cl_ulong MaxAllocationSize = 0;
  cl_ulong LocalMemorySize = 0;

  /** One line: "[index] type name (platform, version, fp64 yes|no)". */
  std::string Describe() const;
};

/** One OpenCL device with its context, in-order queue and program cache. */
class VTKMATRIXTREECORE_EXPORT mtOpenCLDevice
{
public:
  /** Every device of every platform, in platform then device order. Throws mtOpenCLError when
   * no platform can be queried (no ICD installed: CL_PLATFORM_NOT_FOUND_KHR). */
  static std::vector<std::pair<cl::Platform, cl::Device>> Enumerate();

  /** Describes a device without creating a context. */
  static mtOpenCLDeviceInfo Describe(const cl::Platform& platform, const cl::Device& device);

  /** Creates the context and queue; throws mtOpenCLError. */
  mtOpenCLDevice(const cl::Platform& platform, const cl::Device& device, int index);

  const mtOpenCLDeviceInfo& Info() const { return this->DeviceInfo; }
  const cl::Context& Context() const { return this->CLContext; }
  const cl::Device& Device() const { return this->CLDevice; }
  const cl::CommandQueue& Queue() const { return this->CLQueue; }

  /**
   * The program built from `sources` (joined in order) with `options`, compiled on first use
   * and cached under `name` + `options`. Throws mtOpenCLError with the build log on failure.
   */
  cl::Program GetProgram(
    const std::string& name, const std::vector<std::string>& sources, const std::string& options);

  /**
   * The program built from the shared host/device headers followed by `kernelSource`, for
   * float (`useFloat64` false) or double, with -DMT_USE_DOUBLE set accordingly.
   */
  cl::Program GetSharedProgram(const std::string& name, const std::string& kernelSource,
    bool useFloat64, const std::string& extraOptions = std::string());

  /**
   * Runs a 1-D kernel over n items (the kernel must skip ids >= n) in work-groups of a fixed
   * size (64, or the device's maximum if smaller). PoCL compiles a kernel once per work-group
   * size and runs a work-group's private memory on one thread's stack: letting the runtime pick
   * the size recompiles for many global sizes, and a size it picks (4000 was seen) can overflow
   * that stack.
   */
  void Launch(const cl::Kernel& kernel, std::size_t n) const;

  /** How many programs this device compiled (not served from the cache) so far. */
  int GetNumberOfCompilations() const;

  /** Seconds spent in clBuildProgram so far (cold compiles cost ~1-2 s on PoCL). */
  double GetCompileSeconds() const;

private:
  mtOpenCLDeviceInfo DeviceInfo;
  cl::Context CLContext;
  cl::Device CLDevice;
  cl::CommandQueue CLQueue;
  mutable std::mutex CacheMutex;
  std::map<std::string, cl::Program> Programs;
  int Compilations = 0;
  double CompileSeconds = 0.0;
};

/** The shared host/device headers, in the order programs need them (prelude, real, level,
 * overlap, tree, build), each preceded by a #line directive naming the file. */
VTKMATRIXTREECORE_EXPORT const std::string& mtSharedKernelSource();

#endif
