#include "mtMatrixTreeDevice.h"

#include "mtMatrixTree.h"

#include <algorithm>

//------------------------------------------------------------------------------
cl::Buffer mtMatrixTreeDevice::NewBuffer(std::size_t n, std::size_t bytes) const
{
  return cl::Buffer(
    this->Device->Context(), CL_MEM_READ_WRITE, bytes * std::max<std::size_t>(n, 1));
}

//------------------------------------------------------------------------------
std::shared_ptr<mtMatrixTreeDevice> mtMatrixTreeDevice::Upload(
  const mtMatrixTree& tree, mtOpenCLDevice& device)
{
  auto copy = std::make_shared<mtMatrixTreeDevice>();
  copy->Device = &device;
  tree.EnsureOnHost();
  const cl::CommandQueue& queue = device.Queue();
#define MT_UPLOAD_BUFFER(Name, Type, argument)                                                     \
  copy->Name##Count = tree.Name.size();                                                            \
  copy->Name = copy->NewBuffer(tree.Name.size(), sizeof(Type));                                    \
  if (!tree.Name.empty())                                                                          \
  {                                                                                                \
    queue.enqueueWriteBuffer(                                                                      \
      copy->Name, CL_FALSE, 0, sizeof(Type) * tree.Name.size(), tree.Name.data());                 \
  }
  MT_TREE_BUFFERS(MT_TREE_SKIP, MT_UPLOAD_BUFFER)
#undef MT_UPLOAD_BUFFER
  copy->WriteLevels(tree);
  queue.finish(); // the host arrays may change once this returns
  return copy;
}

//------------------------------------------------------------------------------
void mtMatrixTreeDevice::WriteLevels(const mtMatrixTree& tree)
{
  const cl::CommandQueue& queue = this->Device->Queue();
  const std::vector<mt::f32::mtTreeLevel>& floatLevels = tree.GetFloatLevels();
  this->LevelsCount = tree.Levels.size();
  this->Levels[0] = this->NewBuffer(floatLevels.size(), sizeof(mt::f32::mtTreeLevel));
  if (!floatLevels.empty())
  {
    queue.enqueueWriteBuffer(this->Levels[0], CL_TRUE, 0,
      sizeof(mt::f32::mtTreeLevel) * floatLevels.size(), floatLevels.data());
  }
  if (this->Device->Info().SupportsFloat64)
  {
    this->Levels[1] = this->NewBuffer(tree.Levels.size(), sizeof(mt::f64::mtTreeLevel));
    if (!tree.Levels.empty())
    {
      queue.enqueueWriteBuffer(this->Levels[1], CL_TRUE, 0,
        sizeof(mt::f64::mtTreeLevel) * tree.Levels.size(), tree.Levels.data());
    }
  }
  this->Shape = { tree.GetNumberOfLevels(), tree.Kind, tree.BlockBits, tree.SuperBits };
}

//------------------------------------------------------------------------------
void mtMatrixTreeDevice::Download(mtMatrixTree& tree) const
{
  const cl::CommandQueue& queue = this->Device->Queue();
#define MT_DOWNLOAD_BUFFER(Name, Type, argument)                                                   \
  tree.Name.resize(this->Name##Count);                                                             \
  if (this->Name##Count > 0)                                                                       \
  {                                                                                                \
    queue.enqueueReadBuffer(                                                                       \
      this->Name, CL_FALSE, 0, sizeof(Type) * this->Name##Count, tree.Name.data());                \
  }
  MT_TREE_BUFFERS(MT_TREE_SKIP, MT_DOWNLOAD_BUFFER)
#undef MT_DOWNLOAD_BUFFER
  queue.finish();
}

//------------------------------------------------------------------------------
cl_uint mtMatrixTreeDevice::SetArguments(cl::Kernel& kernel, int precision, cl_uint first) const
{
  cl_uint arg = first;
#define MT_LEVELS_ARGUMENT(Name, Type, argument) kernel.setArg(arg++, this->Name[precision]);
#define MT_BUFFER_ARGUMENT(Name, Type, argument) kernel.setArg(arg++, this->Name);
  MT_TREE_BUFFERS(MT_LEVELS_ARGUMENT, MT_BUFFER_ARGUMENT)
#undef MT_LEVELS_ARGUMENT
#undef MT_BUFFER_ARGUMENT
  kernel.setArg(arg++, this->Shape);
  return arg;
}

//------------------------------------------------------------------------------
std::size_t mtMatrixTreeDevice::GetMemorySize() const
{
  std::size_t bytes = sizeof(mt::f64::mtTreeLevel) * this->LevelsCount;
#define MT_BUFFER_BYTES(Name, Type, argument) bytes += sizeof(Type) * this->Name##Count;
  MT_TREE_BUFFERS(MT_TREE_SKIP, MT_BUFFER_BYTES)
#undef MT_BUFFER_BYTES
  return bytes;
}
