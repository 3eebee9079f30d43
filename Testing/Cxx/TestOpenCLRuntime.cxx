// The OpenCL runtime: device discovery and choice, one shared context per device, programs
// compiled once from embedded sources, build failures that carry the log and the error name,
// fp64 detection; and, with no OpenCL platform at all, a clear answer and working host paths.
#include "mtOpenCL.h"
#include "mtShared.h"
#include "mtTestSupport.h"

#include "vtkCellArray.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkNew.h"
#include "vtkTetGenMesher.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
std::string Environment(const char* name)
{
  const char* value = std::getenv(name);
  return value ? value : "";
}

std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

const char* SquareSource = R"CL(
__kernel void mtSquare(__global const mt_real* in, __global mt_real* out, const int n)
{
  const int i = get_global_id(0);
  if (i < n)
  {
    out[i] = in[i] * in[i] + (mt_real)1;
  }
}
)CL";

template <typename Real>
void RunSquareKernel(bool useFloat64)
{
  mtOpenCLDevice* device = vtkMatrixTreeOpenCLContext::GetDefault()->GetDevice();
  ASSERT_NE(nullptr, device);
  const int n = 1 << 20;
  std::vector<Real> in(n), out(n, Real(-1));
  for (int i = 0; i < n; ++i)
  {
    in[i] = static_cast<Real>(i % 4096) * Real(0.5);
  }
  cl::Program program = device->GetSharedProgram("mtTestSquare", SquareSource, useFloat64);
  cl::Kernel kernel(program, "mtSquare");
  cl::Buffer input(
    device->Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(Real) * n, in.data());
  cl::Buffer output(device->Context(), CL_MEM_WRITE_ONLY, sizeof(Real) * n);
  kernel.setArg(0, input);
  kernel.setArg(1, output);
  kernel.setArg(2, n);
  device->Launch(kernel, n);
  device->Queue().enqueueReadBuffer(output, CL_TRUE, 0, sizeof(Real) * n, out.data());
  int wrong = 0;
  for (int i = 0; i < n; ++i)
  {
    wrong += out[i] != in[i] * in[i] + Real(1);
  }
  EXPECT_EQ(0, wrong);
}
} // namespace

//------------------------------------------------------------------------------
TEST(OpenCLRuntime, DefaultDeviceIsUsable)
{
  // OpenCL is always present where the tests run (PoCL on the CPU): not finding it fails.
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  ASSERT_TRUE(context->IsUsable()) << context->GetErrorMessage();
  EXPECT_TRUE(context->GetErrorMessage().empty());
  EXPECT_FALSE(context->GetDeviceName().empty());
  EXPECT_FALSE(context->GetPlatformName().empty());
  EXPECT_GT(context->GetComputeUnits(), 0);
  EXPECT_GT(context->GetGlobalMemorySize(), 0);
  EXPECT_GE(vtkMatrixTreeOpenCLContext::GetNumberOfDevices(), 1);
  EXPECT_TRUE(vtkMatrixTreeOpenCLContext::IsOpenCLUsable());
}

TEST(OpenCLRuntime, DefaultIsTheFirstGpuElseTheFirstCpu)
{
  if (!Environment("MATRIXTREE_OPENCL_DEVICE").empty())
  {
    GTEST_FAIL() << "run this test without MATRIXTREE_OPENCL_DEVICE";
  }
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  ASSERT_TRUE(context->IsUsable());
  const int devices = vtkMatrixTreeOpenCLContext::GetNumberOfDevices();
  int firstGpu = -1, firstCpu = -1;
  for (int i = 0; i < devices; ++i)
  {
    const std::string type = vtkMatrixTreeOpenCLContext::GetContext(i)->GetDeviceType();
    if (type == "GPU" && firstGpu < 0)
    {
      firstGpu = i;
    }
    if (type == "CPU" && firstCpu < 0)
    {
      firstCpu = i;
    }
  }
  EXPECT_EQ(firstGpu >= 0 ? firstGpu : firstCpu, context->GetDeviceIndex());
}

TEST(OpenCLRuntime, OneSharedContextPerDevice)
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  ASSERT_TRUE(context->IsUsable());
  EXPECT_EQ(context, vtkMatrixTreeOpenCLContext::GetDefault());
  EXPECT_EQ(context, vtkMatrixTreeOpenCLContext::GetContext(context->GetDeviceIndex()));
  EXPECT_EQ(nullptr, vtkMatrixTreeOpenCLContext::GetContext(-1));
  EXPECT_EQ(nullptr,
    vtkMatrixTreeOpenCLContext::GetContext(vtkMatrixTreeOpenCLContext::GetNumberOfDevices()));
}

TEST(OpenCLRuntime, DeviceSelectionByIndexTypeAndName)
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetContext(0);
  ASSERT_NE(nullptr, context);
  ASSERT_TRUE(context->IsUsable());
  EXPECT_EQ(0, vtkMatrixTreeOpenCLContext::FindDeviceIndex("0"));
  EXPECT_EQ(-1,
    vtkMatrixTreeOpenCLContext::FindDeviceIndex(
      std::to_string(vtkMatrixTreeOpenCLContext::GetNumberOfDevices())));
  EXPECT_EQ(0, vtkMatrixTreeOpenCLContext::FindDeviceIndex(Lower(context->GetDeviceType())));
  // A case-insensitive piece of the device name picks the first device that has it.
  const std::string piece = context->GetDeviceName().substr(0, 6);
  const int found = vtkMatrixTreeOpenCLContext::FindDeviceIndex(piece);
  ASSERT_GE(found, 0);
  EXPECT_NE(std::string::npos,
    Lower(vtkMatrixTreeOpenCLContext::GetContext(found)->GetDeviceName()).find(Lower(piece)));
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex("no-such-device-anywhere"));
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex("none"));
}

TEST(OpenCLRuntime, EnvironmentVariableChoosesTheDefaultDevice)
{
  // Run by ctest three ways: unset, MATRIXTREE_OPENCL_DEVICE=cpu and =none.
  const std::string selection = Environment("MATRIXTREE_OPENCL_DEVICE");
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (Lower(selection) == "none")
  {
    EXPECT_FALSE(context->IsUsable());
    EXPECT_NE(std::string::npos, context->GetErrorMessage().find("MATRIXTREE_OPENCL_DEVICE=none"));
    EXPECT_FALSE(vtkMatrixTreeOpenCLContext::IsOpenCLUsable());
  }
  else
  {
    ASSERT_TRUE(context->IsUsable()) << context->GetErrorMessage();
    EXPECT_EQ(vtkMatrixTreeOpenCLContext::FindDeviceIndex(selection), context->GetDeviceIndex());
    if (Lower(selection) == "cpu")
    {
      EXPECT_EQ("CPU", context->GetDeviceType());
    }
  }
}

// Device numbers are read whole: 2^32 named device 0 when atoi wrapped it.
TEST(OpenCLRuntime, DeviceNumbersOutOfRangeChooseNoDevice)
{
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex("4294967296"));
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex("99999999999999999999999"));
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex("no-such-device"));
  if (vtkMatrixTreeOpenCLContext::GetNumberOfDevices() > 0)
  {
    EXPECT_EQ(0, vtkMatrixTreeOpenCLContext::FindDeviceIndex("0"));
  }
}

TEST(OpenCLRuntime, KernelRunsWithCheckedResultsInFloat)
{
  RunSquareKernel<float>(false);
}

TEST(OpenCLRuntime, KernelRunsWithCheckedResultsInDouble)
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  ASSERT_TRUE(context->IsUsable());
  // PoCL on the CPU supports fp64; a device that does not is told so by the runtime.
  ASSERT_TRUE(context->GetSupportsFloat64()) << context->GetDescription();
  RunSquareKernel<double>(true);
}

TEST(OpenCLRuntime, ProgramsAreCompiledOnceAndCached)
{
  mtOpenCLDevice* device = vtkMatrixTreeOpenCLContext::GetDefault()->GetDevice();
  ASSERT_NE(nullptr, device);
  const std::string source = "__kernel void mtCached(__global int* x) { x[0] = 42; }";
  const int before = device->GetNumberOfCompilations();
  cl::Program first = device->GetProgram("mtCached", { source }, "");
  EXPECT_EQ(before + 1, device->GetNumberOfCompilations());
  cl::Program second = device->GetProgram("mtCached", { source }, "");
  EXPECT_EQ(before + 1, device->GetNumberOfCompilations());
  EXPECT_EQ(first(), second());
  // Other options are another program.
  device->GetProgram("mtCached", { source }, "-DUNUSED=1");
  EXPECT_EQ(before + 2, device->GetNumberOfCompilations());
  EXPECT_GT(device->GetCompileSeconds(), 0.0);
}

TEST(OpenCLRuntime, BuildFailureCarriesTheLogAndTheErrorName)
{
  mtOpenCLDevice* device = vtkMatrixTreeOpenCLContext::GetDefault()->GetDevice();
  ASSERT_NE(nullptr, device);
  try
  {
    device->GetProgram(
      "mtBroken", { "__kernel void mtBroken(__global int* x) { x[0] = undeclared_name; }" }, "");
    FAIL() << "a broken program compiled";
  }
  catch (const mtOpenCLError& e)
  {
    const std::string what = e.what();
    EXPECT_EQ(CL_BUILD_PROGRAM_FAILURE, e.Code());
    EXPECT_NE(std::string::npos, what.find("CL_BUILD_PROGRAM_FAILURE")) << what;
    EXPECT_NE(std::string::npos, what.find("mtBroken")) << what;
    EXPECT_NE(std::string::npos, what.find("undeclared_name")) << what; // from the build log
  }
  // A failed build is not cached as a success: it fails again, and good programs still build.
  EXPECT_THROW(device->GetProgram("mtBroken",
                 { "__kernel void mtBroken(__global int* x) { x[0] = undeclared_name; }" }, ""),
    mtOpenCLError);
  EXPECT_NO_THROW(RunSquareKernel<float>(false));
}

TEST(OpenCLRuntime, SharedHeadersCompileInBothPrecisions)
{
  mtOpenCLDevice* device = vtkMatrixTreeOpenCLContext::GetDefault()->GetDevice();
  ASSERT_NE(nullptr, device);
  const std::string& shared = mtSharedKernelSource();
  EXPECT_NE(std::string::npos, shared.find("mtBoxTetrahedronOverlap"));
  EXPECT_NE(std::string::npos, shared.find("#line 1 \"mtSharedLevel.h\""));
  EXPECT_NO_THROW(device->GetSharedProgram("mtEmpty", "", false));
  EXPECT_NO_THROW(device->GetSharedProgram("mtEmpty", "", true));
}

TEST(OpenCLRuntime, ErrorNamesAreSpelledOut)
{
  EXPECT_EQ("CL_SUCCESS", mtOpenCLErrorName(CL_SUCCESS));
  EXPECT_EQ("CL_OUT_OF_RESOURCES", mtOpenCLErrorName(CL_OUT_OF_RESOURCES));
  EXPECT_EQ("CL_INVALID_KERNEL_NAME", mtOpenCLErrorName(CL_INVALID_KERNEL_NAME));
  EXPECT_EQ("CL_PLATFORM_NOT_FOUND_KHR", mtOpenCLErrorName(-1001));
  EXPECT_EQ("CL_UNKNOWN_ERROR(-12345)", mtOpenCLErrorName(-12345));
}

//------------------------------------------------------------------------------
// Run by ctest with OCL_ICD_VENDORS pointing at an empty directory: no platform at all.
TEST(NoPlatform, ContextSaysWhyAndHostPathsStillWork)
{
  ASSERT_EQ("1", Environment("MATRIXTREE_EXPECT_NO_OPENCL"))
    << "this test is run by ctest as NoOpenCLPlatform.HostPathsStillWork";
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  EXPECT_FALSE(context->IsUsable());
  EXPECT_NE(std::string::npos, context->GetErrorMessage().find("CL_PLATFORM_NOT_FOUND_KHR"))
    << context->GetErrorMessage();
  EXPECT_EQ(nullptr, context->GetDevice());
  EXPECT_EQ(0, vtkMatrixTreeOpenCLContext::GetNumberOfDevices());
  EXPECT_EQ(-1, vtkMatrixTreeOpenCLContext::FindDeviceIndex(""));
  EXPECT_EQ(nullptr, vtkMatrixTreeOpenCLContext::GetContext(0));

  // Host paths: the shared arithmetic and the TetGen mesher.
  const int ijkIn[3] = { 1, 2, 3 };
  mt::f64::mtLevel level = { { 0.5, 0.5, 0.5 }, { 2.0, 2.0, 2.0 }, { 4, 4, 4 }, { 2, 2, 2 } };
  mt::f64::mtBounds box;
  mt::f64::mtLevelNodeBounds(&level, ijkIn, &box);
  EXPECT_EQ(0.5, box.Min[0]);
  EXPECT_EQ(2.0, box.Max[2]);

  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkCleanPolyData> merged; // the cube source repeats corners per face
  merged->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(merged->GetOutputPort());
  vtkNew<vtkTetGenMesher> mesher;
  mesher->SetInputConnection(triangles->GetOutputPort());
  mesher->SetMaximumVolume(0.01);
  mesher->Update();
  EXPECT_GT(mesher->GetOutput()->GetNumberOfCells(), 100);
}
