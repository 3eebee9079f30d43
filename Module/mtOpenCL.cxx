#include "mtOpenCL.h"

#include "mtSharedBuildSource.h"
#include "mtSharedLevelSource.h"
#include "mtSharedOverlapSource.h"
#include "mtSharedPreludeSource.h"
#include "mtSharedQuerySource.h"
#include "mtSharedRealSource.h"
#include "mtSharedTreeSource.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <sstream>

//------------------------------------------------------------------------------
std::string mtOpenCLErrorName(cl_int code)
{
  switch (code)
  {
#define MT_CL_ERROR(name)                                                                          \
  case name:                                                                                       \
    return #name
    MT_CL_ERROR(CL_SUCCESS);
    MT_CL_ERROR(CL_DEVICE_NOT_FOUND);
    MT_CL_ERROR(CL_DEVICE_NOT_AVAILABLE);
    MT_CL_ERROR(CL_COMPILER_NOT_AVAILABLE);
    MT_CL_ERROR(CL_MEM_OBJECT_ALLOCATION_FAILURE);
    MT_CL_ERROR(CL_OUT_OF_RESOURCES);
    MT_CL_ERROR(CL_OUT_OF_HOST_MEMORY);
    MT_CL_ERROR(CL_PROFILING_INFO_NOT_AVAILABLE);
    MT_CL_ERROR(CL_MEM_COPY_OVERLAP);
    MT_CL_ERROR(CL_IMAGE_FORMAT_MISMATCH);
    MT_CL_ERROR(CL_IMAGE_FORMAT_NOT_SUPPORTED);
    MT_CL_ERROR(CL_BUILD_PROGRAM_FAILURE);
    MT_CL_ERROR(CL_MAP_FAILURE);
    MT_CL_ERROR(CL_MISALIGNED_SUB_BUFFER_OFFSET);
    MT_CL_ERROR(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST);
    MT_CL_ERROR(CL_COMPILE_PROGRAM_FAILURE);
    MT_CL_ERROR(CL_LINKER_NOT_AVAILABLE);
    MT_CL_ERROR(CL_LINK_PROGRAM_FAILURE);
    MT_CL_ERROR(CL_DEVICE_PARTITION_FAILED);
    MT_CL_ERROR(CL_KERNEL_ARG_INFO_NOT_AVAILABLE);
    MT_CL_ERROR(CL_INVALID_VALUE);
    MT_CL_ERROR(CL_INVALID_DEVICE_TYPE);
    MT_CL_ERROR(CL_INVALID_PLATFORM);
    MT_CL_ERROR(CL_INVALID_DEVICE);
    MT_CL_ERROR(CL_INVALID_CONTEXT);
    MT_CL_ERROR(CL_INVALID_QUEUE_PROPERTIES);
    MT_CL_ERROR(CL_INVALID_COMMAND_QUEUE);
    MT_CL_ERROR(CL_INVALID_HOST_PTR);
    MT_CL_ERROR(CL_INVALID_MEM_OBJECT);
    MT_CL_ERROR(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR);
    MT_CL_ERROR(CL_INVALID_IMAGE_SIZE);
    MT_CL_ERROR(CL_INVALID_SAMPLER);
    MT_CL_ERROR(CL_INVALID_BINARY);
    MT_CL_ERROR(CL_INVALID_BUILD_OPTIONS);
    MT_CL_ERROR(CL_INVALID_PROGRAM);
    MT_CL_ERROR(CL_INVALID_PROGRAM_EXECUTABLE);
    MT_CL_ERROR(CL_INVALID_KERNEL_NAME);
    MT_CL_ERROR(CL_INVALID_KERNEL_DEFINITION);
    MT_CL_ERROR(CL_INVALID_KERNEL);
    MT_CL_ERROR(CL_INVALID_ARG_INDEX);
    MT_CL_ERROR(CL_INVALID_ARG_VALUE);
    MT_CL_ERROR(CL_INVALID_ARG_SIZE);
    MT_CL_ERROR(CL_INVALID_KERNEL_ARGS);
    MT_CL_ERROR(CL_INVALID_WORK_DIMENSION);
    MT_CL_ERROR(CL_INVALID_WORK_GROUP_SIZE);
    MT_CL_ERROR(CL_INVALID_WORK_ITEM_SIZE);
    MT_CL_ERROR(CL_INVALID_GLOBAL_OFFSET);
    MT_CL_ERROR(CL_INVALID_EVENT_WAIT_LIST);
    MT_CL_ERROR(CL_INVALID_EVENT);
    MT_CL_ERROR(CL_INVALID_OPERATION);
    MT_CL_ERROR(CL_INVALID_GL_OBJECT);
    MT_CL_ERROR(CL_INVALID_BUFFER_SIZE);
    MT_CL_ERROR(CL_INVALID_MIP_LEVEL);
    MT_CL_ERROR(CL_INVALID_GLOBAL_WORK_SIZE);
    MT_CL_ERROR(CL_INVALID_PROPERTY);
    MT_CL_ERROR(CL_INVALID_IMAGE_DESCRIPTOR);
    MT_CL_ERROR(CL_INVALID_COMPILER_OPTIONS);
    MT_CL_ERROR(CL_INVALID_LINKER_OPTIONS);
    MT_CL_ERROR(CL_INVALID_DEVICE_PARTITION_COUNT);
#undef MT_CL_ERROR
    case -1001:
      return "CL_PLATFORM_NOT_FOUND_KHR";
    default:
      break;
  }
  return "CL_UNKNOWN_ERROR(" + std::to_string(code) + ")";
}

//------------------------------------------------------------------------------
mtOpenCLError::mtOpenCLError(const std::string& what, cl_int code)
  : std::runtime_error(what + " (" + mtOpenCLErrorName(code) + ")")
  , ErrorCode(code)
{
}

//------------------------------------------------------------------------------
std::string mtOpenCLDeviceInfo::Describe() const
{
  std::ostringstream os;
  os << "[" << this->Index << "] " << this->Type << " " << this->Name << " (" << this->PlatformName
     << ", " << this->Version << ", fp64 " << (this->SupportsFloat64 ? "yes" : "no") << ", "
     << this->ComputeUnits << " compute units, " << (this->GlobalMemorySize >> 20) << " MiB)";
  return os.str();
}

//------------------------------------------------------------------------------
std::vector<std::pair<cl::Platform, cl::Device>> mtOpenCLDevice::Enumerate()
{
  // One enumeration at a time: the ICD loader and PoCL initialize on the first call, and
  // concurrent first calls crashed inside PoCL.
  static std::mutex enumerating;
  std::lock_guard<std::mutex> lock(enumerating);
  std::vector<cl::Platform> platforms;
  try
  {
    cl::Platform::get(&platforms);
  }
  catch (const cl::Error& e)
  {
    throw mtOpenCLError("no OpenCL platform found: clGetPlatformIDs failed", e.err());
  }
  if (platforms.empty())
  {
    throw mtOpenCLError("no OpenCL platform found", -1001);
  }
  std::vector<std::pair<cl::Platform, cl::Device>> devices;
  for (const cl::Platform& platform : platforms)
  {
    std::vector<cl::Device> platformDevices;
    try
    {
      platform.getDevices(CL_DEVICE_TYPE_ALL, &platformDevices);
    }
    catch (const cl::Error& e)
    {
      if (e.err() == CL_DEVICE_NOT_FOUND)
      {
        continue; // a platform without devices is not an error
      }
      throw mtOpenCLError("clGetDeviceIDs failed", e.err());
    }
    for (const cl::Device& device : platformDevices)
    {
      devices.emplace_back(platform, device);
    }
  }
  return devices;
}

//------------------------------------------------------------------------------
mtOpenCLDeviceInfo mtOpenCLDevice::Describe(const cl::Platform& platform, const cl::Device& device)
{
  mtOpenCLDeviceInfo info;
  try
  {
    info.PlatformName = platform.getInfo<CL_PLATFORM_NAME>();
    info.Name = device.getInfo<CL_DEVICE_NAME>();
    info.Vendor = device.getInfo<CL_DEVICE_VENDOR>();
    info.Version = device.getInfo<CL_DEVICE_VERSION>();
    info.DriverVersion = device.getInfo<CL_DRIVER_VERSION>();
    const cl_device_type type = device.getInfo<CL_DEVICE_TYPE>();
    info.Type = (type & CL_DEVICE_TYPE_GPU) ? "GPU"
      : (type & CL_DEVICE_TYPE_CPU)         ? "CPU"
      : (type & CL_DEVICE_TYPE_ACCELERATOR) ? "ACCELERATOR"
                                            : "OTHER";
    // fp64 is core-optional: a nonzero double FP config, or the extension, means support.
    const std::string extensions = device.getInfo<CL_DEVICE_EXTENSIONS>();
    const cl_device_fp_config fp64 = device.getInfo<CL_DEVICE_DOUBLE_FP_CONFIG>();
    info.SupportsFloat64 = fp64 != 0 || extensions.find("cl_khr_fp64") != std::string::npos;
    info.ComputeUnits = static_cast<int>(device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
    info.MaxWorkGroupSize = device.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
    info.GlobalMemorySize = device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
    info.MaxAllocationSize = device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
    info.LocalMemorySize = device.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
  }
  catch (const cl::Error& e)
  {
    throw mtOpenCLError(std::string("clGetDeviceInfo failed in ") + e.what(), e.err());
  }
  return info;
}

//------------------------------------------------------------------------------
mtOpenCLDevice::mtOpenCLDevice(const cl::Platform& platform, const cl::Device& device, int index)
  : DeviceInfo(mtOpenCLDevice::Describe(platform, device))
  , CLDevice(device)
{
  this->DeviceInfo.Index = index;
  try
  {
    cl_context_properties properties[] = { CL_CONTEXT_PLATFORM,
      reinterpret_cast<cl_context_properties>(platform()), 0 };
    this->CLContext = cl::Context(device, properties);
    this->CLQueue = cl::CommandQueue(this->CLContext, device);
  }
  catch (const cl::Error& e)
  {
    throw mtOpenCLError(std::string("cannot create an OpenCL context and queue on ") +
        this->DeviceInfo.Name + ": " + e.what() + " failed",
      e.err());
  }
}

//------------------------------------------------------------------------------
cl::Program mtOpenCLDevice::GetProgram(
  const std::string& name, const std::vector<std::string>& sources, const std::string& options)
{
  const std::string key = name + "|" + options;
  std::lock_guard<std::mutex> lock(this->CacheMutex);
  auto it = this->Programs.find(key);
  if (it != this->Programs.end())
  {
    return it->second;
  }

  std::string text;
  for (const std::string& source : sources)
  {
    text += source;
    text += '\n';
  }
  cl::Program program;
  const auto start = std::chrono::steady_clock::now();
  try
  {
    program = cl::Program(this->CLContext, text);
    program.build(std::vector<cl::Device>{ this->CLDevice }, options.c_str());
  }
  catch (const cl::BuildError& e)
  {
    std::string log;
    for (const auto& entry : e.getBuildLog())
    {
      log += entry.second;
    }
    throw mtOpenCLError("building OpenCL program '" + name + "' with options '" + options +
        "' on " + this->DeviceInfo.Name + " failed; build log:\n" + log + "\n",
      e.err());
  }
  catch (const cl::Error& e)
  {
    std::string log;
    try
    {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(this->CLDevice);
    }
    catch (const cl::Error&)
    {
    }
    throw mtOpenCLError("building OpenCL program '" + name + "' with options '" + options +
        "' on " + this->DeviceInfo.Name + " failed in " + e.what() + "; build log:\n" + log + "\n",
      e.err());
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  this->CompileSeconds += elapsed.count();
  ++this->Compilations;
  this->Programs.emplace(key, program);
  return program;
}

//------------------------------------------------------------------------------
cl::Program mtOpenCLDevice::GetSharedProgram(const std::string& name,
  const std::string& kernelSource, bool useFloat64, const std::string& extraOptions)
{
  if (useFloat64 && !this->DeviceInfo.SupportsFloat64)
  {
    throw mtOpenCLError("program '" + name + "' needs double precision, which " +
        this->DeviceInfo.Name + " does not support (no cl_khr_fp64)",
      CL_INVALID_OPERATION);
  }
  std::string options = "-cl-std=CL1.2 -DMT_USE_DOUBLE=";
  options += useFloat64 ? "1" : "0";
  if (!extraOptions.empty())
  {
    options += " " + extraOptions;
  }
  return this->GetProgram(
    name, { mtSharedKernelSource(), "#line 1 \"" + name + ".cl\"", kernelSource }, options);
}

//------------------------------------------------------------------------------
void mtOpenCLDevice::Launch(const cl::Kernel& kernel, std::size_t n) const
{
  if (n == 0)
  {
    return;
  }
  const std::size_t group =
    std::min<std::size_t>(64, std::max<std::size_t>(1, this->DeviceInfo.MaxWorkGroupSize));
  this->CLQueue.enqueueNDRangeKernel(
    kernel, cl::NullRange, cl::NDRange((n + group - 1) / group * group), cl::NDRange(group));
}

//------------------------------------------------------------------------------
int mtOpenCLDevice::GetNumberOfCompilations() const
{
  std::lock_guard<std::mutex> lock(this->CacheMutex);
  return this->Compilations;
}

//------------------------------------------------------------------------------
double mtOpenCLDevice::GetCompileSeconds() const
{
  std::lock_guard<std::mutex> lock(this->CacheMutex);
  return this->CompileSeconds;
}

//------------------------------------------------------------------------------
const std::string& mtSharedKernelSource()
{
  static const std::string text = []
  {
    const std::pair<const char*, const char*> parts[] = {
      { "mtSharedPrelude.h", mtSharedPreludeSource },
      { "mtSharedReal.h", mtSharedRealSource },
      { "mtSharedLevel.h", mtSharedLevelSource },
      { "mtSharedOverlap.h", mtSharedOverlapSource },
      { "mtSharedTree.h", mtSharedTreeSource },
      { "mtSharedBuild.h", mtSharedBuildSource },
      { "mtSharedQuery.h", mtSharedQuerySource },
    };
    std::string joined;
    for (const auto& part : parts)
    {
      joined += "#line 1 \"";
      joined += part.first;
      joined += "\"\n";
      joined += part.second;
      joined += "\n";
    }
    return joined;
  }();
  return text;
}
