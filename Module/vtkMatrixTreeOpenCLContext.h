/**
 * @class   vtkMatrixTreeOpenCLContext
 * @brief   The OpenCL device that matrix trees build and query on, shared process-wide.
 *
 * There is one context (and one in-order queue, and one program cache) per OpenCL device,
 * shared by every locator and mapper of the process. GetDefault() returns the one chosen by
 * the environment variable `MATRIXTREE_OPENCL_DEVICE`:
 *
 *  - unset or empty: the first GPU, else the first CPU, else the first device;
 *  - a number: that device in the order of GetDeviceDescription() (platforms, then devices);
 *  - `gpu`, `cpu` or `accelerator`: the first device of that type;
 *  - `none`: no device (OpenCL disabled; everything with a host path keeps working);
 *  - anything else: the first device whose "platform device" names contain it, ignoring case.
 *
 * A context that could not be created stays usable as an object: IsUsable() is false and
 * GetErrorMessage() says why, with the OpenCL error name (CL_PLATFORM_NOT_FOUND_KHR when no
 * OpenCL driver is installed). Contexts live until the process ends.
 *
 * C++ code that launches kernels reaches the device through GetDevice() (mtOpenCL.h); the rest
 * of the interface is wrapped for Python:
 * @code{.py}
 * from matrixtree import vtkMatrixTreeOpenCLContext
 * ctx = vtkMatrixTreeOpenCLContext.GetDefault()
 * print(ctx.IsUsable(), ctx.GetDeviceName(), ctx.GetSupportsFloat64())
 * @endcode
 *
 * @sa vtkMatrixTreeLocator
 */
#ifndef vtkMatrixTreeOpenCLContext_h
#define vtkMatrixTreeOpenCLContext_h

#include "vtkMatrixTreeCoreModule.h" // for export macro
#include "vtkObject.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class mtOpenCLDevice;

class VTKMATRIXTREECORE_EXPORT vtkMatrixTreeOpenCLContext : public vtkObject
{
public:
  vtkTypeMacro(vtkMatrixTreeOpenCLContext, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The context of the device chosen by MATRIXTREE_OPENCL_DEVICE (see the class comment).
   * Never null; owned by the process, do not Delete() it.
   */
  static vtkMatrixTreeOpenCLContext* GetDefault();

  /**
   * The context of device `index` (0 <= index < GetNumberOfDevices()), or null for an index
   * out of range. Owned by the process.
   */
  static vtkMatrixTreeOpenCLContext* GetContext(int index);

  /** Number of OpenCL devices over all platforms (0 when no platform is installed). */
  static int GetNumberOfDevices();

  /** One line describing device `index`: type, name, platform, version, fp64, memory. */
  static std::string GetDeviceDescription(int index);

  /**
   * The device index that a MATRIXTREE_OPENCL_DEVICE value names (see the class comment), or
   * -1 when it names none (or is `none`, or no platform exists).
   */
  static int FindDeviceIndex(const std::string& selection);

  /** Whether GetDefault() is usable: a shorthand for scripts and tests. */
  static bool IsOpenCLUsable();

  /** Whether the context and queue exist: kernels can be compiled and run on this device. */
  bool IsUsable() const { return this->Device != nullptr; }

  /** Why the context is not usable (empty when it is). */
  const std::string& GetErrorMessage() const { return this->ErrorMessage; }

  ///@{
  /** Properties of the device (empty or zero when the context is not usable). */
  std::string GetDeviceName() const;
  std::string GetPlatformName() const;
  std::string GetDeviceVersion() const;
  std::string GetDeviceType() const;
  std::string GetDescription() const;
  int GetDeviceIndex() const;
  bool GetSupportsFloat64() const;
  int GetComputeUnits() const;
  vtkTypeInt64 GetGlobalMemorySize() const;
  vtkTypeInt64 GetMaxAllocationSize() const;
  ///@}

  /** Programs compiled on this device so far, and the seconds that took. */
  int GetNumberOfCompilations() const;
  double GetCompileSeconds() const;

#ifndef __VTK_WRAP__
  /** The device, context, queue and program cache; null when not usable. */
  mtOpenCLDevice* GetDevice() const
  {
    return this->Device.get();
  }
#endif

protected:
  vtkMatrixTreeOpenCLContext();
  ~vtkMatrixTreeOpenCLContext() override;

private:
  vtkMatrixTreeOpenCLContext(const vtkMatrixTreeOpenCLContext&) = delete;
  void operator=(const vtkMatrixTreeOpenCLContext&) = delete;

  static vtkMatrixTreeOpenCLContext* Create(int index, const std::string& selection);

  std::unique_ptr<mtOpenCLDevice> Device; // null when not usable
  std::string ErrorMessage;               // why not usable
  std::string Selection;                  // how the device was chosen
};

#endif
