#include "vtkMatrixTreeOpenCLContext.h"

#include "mtOpenCL.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <mutex>

//==============================================================================
// Process-wide registry. Contexts are created on first use and never destroyed: OpenCL ICD
// loaders and drivers may already be torn down when static destructors run, so releasing a
// context at exit can crash; the operating system reclaims them.
namespace
{
struct ContextRegistry
{
  std::mutex Mutex;
  std::mutex DefaultMutex; // held while the default is chosen: its first use may be on threads
  std::map<int, vtkMatrixTreeOpenCLContext*> ByIndex;
  vtkMatrixTreeOpenCLContext* Default = nullptr;
};

ContextRegistry& Registry()
{
  static ContextRegistry* registry = new ContextRegistry;
  return *registry;
}

std::string Lowercase(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// The device index that `selection` (MATRIXTREE_OPENCL_DEVICE) names, or -1 with `error` set.
int ChooseDevice(const std::vector<std::pair<cl::Platform, cl::Device>>& devices,
  const std::string& selection, std::string& error)
{
  std::vector<mtOpenCLDeviceInfo> infos;
  for (std::size_t i = 0; i < devices.size(); ++i)
  {
    infos.push_back(mtOpenCLDevice::Describe(devices[i].first, devices[i].second));
    infos.back().Index = static_cast<int>(i);
  }
  std::string available;
  for (const mtOpenCLDeviceInfo& info : infos)
  {
    available += "\n  " + info.Describe();
  }
  if (devices.empty())
  {
    error = "OpenCL platforms exist but have no devices";
    return -1;
  }

  const std::string wanted = Lowercase(selection);
  auto firstOfType = [&](const char* type)
  {
    for (const mtOpenCLDeviceInfo& info : infos)
    {
      if (info.Type == type)
      {
        return info.Index;
      }
    }
    return -1;
  };
  if (wanted.empty())
  {
    int index = firstOfType("GPU");
    if (index < 0)
    {
      index = firstOfType("CPU");
    }
    return index < 0 ? 0 : index;
  }
  if (wanted == "gpu" || wanted == "cpu" || wanted == "accelerator")
  {
    const int index = firstOfType(wanted == "gpu" ? "GPU"
        : wanted == "cpu"                         ? "CPU"
                                                  : "ACCELERATOR");
    if (index < 0)
    {
      error =
        "MATRIXTREE_OPENCL_DEVICE=" + selection + " but no such device; available:" + available;
    }
    return index;
  }
  if (std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); }))
  {
    // Compared as text first: atoi wrapped 4294967296 to device 0.
    const bool small = wanted.size() <= 9;
    const int index = small ? std::stoi(wanted) : -1;
    if (!small || index >= static_cast<int>(devices.size()))
    {
      error = "MATRIXTREE_OPENCL_DEVICE=" + selection + " is out of range; available:" + available;
      return -1;
    }
    return index;
  }
  for (const mtOpenCLDeviceInfo& info : infos)
  {
    if (Lowercase(info.PlatformName + " " + info.Name).find(wanted) != std::string::npos)
    {
      return info.Index;
    }
  }
  error = "MATRIXTREE_OPENCL_DEVICE=" + selection + " matches no device; available:" + available;
  return -1;
}
} // namespace

//==============================================================================
vtkMatrixTreeOpenCLContext::vtkMatrixTreeOpenCLContext() = default;
vtkMatrixTreeOpenCLContext::~vtkMatrixTreeOpenCLContext() = default;

//------------------------------------------------------------------------------
vtkMatrixTreeOpenCLContext* vtkMatrixTreeOpenCLContext::Create(
  int index, const std::string& selection)
{
  auto* context = new vtkMatrixTreeOpenCLContext;
  context->InitializeObjectBase();
  context->Selection = selection;
  try
  {
    const auto devices = mtOpenCLDevice::Enumerate();
    context->Device =
      std::make_unique<mtOpenCLDevice>(devices.at(index).first, devices.at(index).second, index);
  }
  catch (const std::exception& e)
  {
    context->ErrorMessage = e.what();
  }
  return context;
}

//------------------------------------------------------------------------------
vtkMatrixTreeOpenCLContext* vtkMatrixTreeOpenCLContext::GetContext(int index)
{
  if (index < 0 || index >= vtkMatrixTreeOpenCLContext::GetNumberOfDevices())
  {
    return nullptr;
  }
  ContextRegistry& registry = Registry();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  vtkMatrixTreeOpenCLContext*& slot = registry.ByIndex[index];
  if (!slot)
  {
    slot = vtkMatrixTreeOpenCLContext::Create(index, std::to_string(index));
  }
  return slot;
}

//------------------------------------------------------------------------------
vtkMatrixTreeOpenCLContext* vtkMatrixTreeOpenCLContext::GetDefault()
{
  ContextRegistry& registry = Registry();
  // One thread chooses (enumerating devices, creating the context); the others wait for it and
  // get the same default. Without this they enumerated at once and each created a context.
  std::lock_guard<std::mutex> choosing(registry.DefaultMutex);
  {
    std::lock_guard<std::mutex> lock(registry.Mutex);
    if (registry.Default)
    {
      return registry.Default;
    }
  }

  const char* variable = std::getenv("MATRIXTREE_OPENCL_DEVICE");
  const std::string selection = variable ? variable : "";
  std::string error;
  int index = -1;
  if (Lowercase(selection) == "none")
  {
    error = "OpenCL disabled by MATRIXTREE_OPENCL_DEVICE=none";
  }
  else
  {
    try
    {
      index = ChooseDevice(mtOpenCLDevice::Enumerate(), selection, error);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }

  if (index < 0 && !selection.empty() && Lowercase(selection) != "none")
  {
    // The user named a device that is not there: say so once (the host paths serve AUTO).
    vtkGenericWarningMacro(<< error);
  }
  vtkMatrixTreeOpenCLContext* chosen = index >= 0 ? GetContext(index) : nullptr;
  std::lock_guard<std::mutex> lock(registry.Mutex);
  if (!registry.Default)
  {
    if (!chosen)
    {
      chosen = new vtkMatrixTreeOpenCLContext;
      chosen->InitializeObjectBase();
      chosen->Selection = selection;
      chosen->ErrorMessage = error;
    }
    registry.Default = chosen;
  }
  return registry.Default;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeOpenCLContext::FindDeviceIndex(const std::string& selection)
{
  if (Lowercase(selection) == "none")
  {
    return -1;
  }
  try
  {
    std::string error;
    return ChooseDevice(mtOpenCLDevice::Enumerate(), selection, error);
  }
  catch (const std::exception&)
  {
    return -1;
  }
}

//------------------------------------------------------------------------------
int vtkMatrixTreeOpenCLContext::GetNumberOfDevices()
{
  try
  {
    return static_cast<int>(mtOpenCLDevice::Enumerate().size());
  }
  catch (const std::exception&)
  {
    return 0;
  }
}

//------------------------------------------------------------------------------
std::string vtkMatrixTreeOpenCLContext::GetDeviceDescription(int index)
{
  try
  {
    const auto devices = mtOpenCLDevice::Enumerate();
    if (index < 0 || index >= static_cast<int>(devices.size()))
    {
      return std::string();
    }
    mtOpenCLDeviceInfo info = mtOpenCLDevice::Describe(devices[index].first, devices[index].second);
    info.Index = index;
    return info.Describe();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeOpenCLContext::IsOpenCLUsable()
{
  return vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable();
}

//------------------------------------------------------------------------------
std::string vtkMatrixTreeOpenCLContext::GetDeviceName() const
{
  return this->Device ? this->Device->Info().Name : std::string();
}

std::string vtkMatrixTreeOpenCLContext::GetPlatformName() const
{
  return this->Device ? this->Device->Info().PlatformName : std::string();
}

std::string vtkMatrixTreeOpenCLContext::GetDeviceVersion() const
{
  return this->Device ? this->Device->Info().Version : std::string();
}

std::string vtkMatrixTreeOpenCLContext::GetDeviceType() const
{
  return this->Device ? this->Device->Info().Type : std::string();
}

std::string vtkMatrixTreeOpenCLContext::GetDescription() const
{
  return this->Device ? this->Device->Info().Describe() : "no OpenCL device: " + this->ErrorMessage;
}

int vtkMatrixTreeOpenCLContext::GetDeviceIndex() const
{
  return this->Device ? this->Device->Info().Index : -1;
}

bool vtkMatrixTreeOpenCLContext::GetSupportsFloat64() const
{
  return this->Device && this->Device->Info().SupportsFloat64;
}

int vtkMatrixTreeOpenCLContext::GetComputeUnits() const
{
  return this->Device ? this->Device->Info().ComputeUnits : 0;
}

vtkTypeInt64 vtkMatrixTreeOpenCLContext::GetGlobalMemorySize() const
{
  return this->Device ? static_cast<vtkTypeInt64>(this->Device->Info().GlobalMemorySize) : 0;
}

vtkTypeInt64 vtkMatrixTreeOpenCLContext::GetMaxAllocationSize() const
{
  return this->Device ? static_cast<vtkTypeInt64>(this->Device->Info().MaxAllocationSize) : 0;
}

int vtkMatrixTreeOpenCLContext::GetNumberOfCompilations() const
{
  return this->Device ? this->Device->GetNumberOfCompilations() : 0;
}

double vtkMatrixTreeOpenCLContext::GetCompileSeconds() const
{
  return this->Device ? this->Device->GetCompileSeconds() : 0.0;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeOpenCLContext::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Selection: " << (this->Selection.empty() ? "(default)" : this->Selection)
     << "\n";
  os << indent << "Usable: " << (this->IsUsable() ? "On" : "Off") << "\n";
  if (this->IsUsable())
  {
    os << indent << "Device: " << this->GetDescription() << "\n";
    os << indent << "Compilations: " << this->GetNumberOfCompilations() << "\n";
  }
  else
  {
    os << indent << "Error Message: " << this->ErrorMessage << "\n";
  }
}
