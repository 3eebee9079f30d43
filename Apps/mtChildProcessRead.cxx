#include "mtChildProcessRead.h"

#include "mtCliSupport.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>

#ifndef _WIN32
#include <sys/wait.h>
#include <unistd.h>
#endif

#ifndef _WIN32
namespace
{
// What the child sends first: how the rest is to be read.
enum class Reply : char
{
  Raw = 'R',        // an unstructured grid or polydata as its arrays
  Marshalled = 'M', // vtkCommunicator::MarshalDataObject's bytes
  Failed = 'E'      // the reader's error message
};

// No single array of a mesh this command reads is near 2^46 bytes (64 TiB): a larger size can
// only be a broken stream.
constexpr std::uint64_t MaximumBytes = std::uint64_t(1) << 46;

// One end of the pipe. The child writes, the parent reads; either stops at the first failure
// (the other end closed or died), after which Good is false.
struct Channel
{
  int Descriptor;
  bool Good = true;

  void Write(const void* bytes, std::size_t size)
  {
    const char* next = static_cast<const char*>(bytes);
    while (this->Good && size > 0)
    {
      const ssize_t written = ::write(this->Descriptor, next, size);
      if (written < 0 && errno == EINTR)
      {
        continue;
      }
      this->Good = written > 0;
      next += written > 0 ? written : 0;
      size -= written > 0 ? static_cast<std::size_t>(written) : 0;
    }
  }
  void Read(void* bytes, std::size_t size)
  {
    char* next = static_cast<char*>(bytes);
    while (this->Good && size > 0)
    {
      const ssize_t got = ::read(this->Descriptor, next, size);
      if (got < 0 && errno == EINTR)
      {
        continue;
      }
      this->Good = got > 0;
      next += got > 0 ? got : 0;
      size -= got > 0 ? static_cast<std::size_t>(got) : 0;
    }
  }
  template <class T>
  void Put(T value)
  {
    this->Write(&value, sizeof(T));
  }
  template <class T>
  T Get()
  {
    T value{};
    this->Read(&value, sizeof(T));
    return value;
  }
  void PutText(const std::string& text)
  {
    this->Put<std::uint64_t>(text.size());
    this->Write(text.data(), text.size());
  }
  std::string GetText()
  {
    const auto size = this->Get<std::uint64_t>();
    this->Good = this->Good && size < MaximumBytes;
    std::string text(this->Good ? static_cast<std::size_t>(size) : 0, '\0');
    this->Read(&text[0], text.size());
    return text;
  }
};

// Whether a mesh can go as raw arrays: an unstructured grid without polyhedra or a polydata
// whose every array is a data array in one block of memory.
bool SendsRaw(vtkDataSet* data)
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!(grid && !grid->GetFaces()) && !vtkPolyData::SafeDownCast(data))
  {
    return false;
  }
  for (vtkFieldData* fields : { static_cast<vtkFieldData*>(data->GetPointData()),
         static_cast<vtkFieldData*>(data->GetCellData()), data->GetFieldData() })
  {
    for (int a = 0; a < fields->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = fields->GetAbstractArray(a);
      if (!vtkDataArray::SafeDownCast(array) || !array->HasStandardMemoryLayout())
      {
        return false;
      }
    }
  }
  auto* points =
    data->GetNumberOfPoints() > 0 ? vtkPointSet::SafeDownCast(data)->GetPoints() : nullptr;
  return !points || points->GetData()->HasStandardMemoryLayout();
}

void PutArray(Channel& out, vtkDataArray* array)
{
  out.Put<char>(array ? 1 : 0);
  if (!array)
  {
    return;
  }
  out.Put<std::int32_t>(array->GetDataType());
  out.Put<std::int32_t>(array->GetNumberOfComponents());
  out.Put<std::int64_t>(array->GetNumberOfTuples());
  out.PutText(array->GetName() ? array->GetName() : "");
  out.Put<char>(array->GetName() ? 1 : 0);
  const std::uint64_t bytes = static_cast<std::uint64_t>(array->GetNumberOfValues()) *
    static_cast<std::uint64_t>(array->GetDataTypeSize());
  out.Put<std::uint64_t>(bytes);
  out.Write(array->GetVoidPointer(0), static_cast<std::size_t>(bytes));
}

vtkSmartPointer<vtkDataArray> GetArray(Channel& in)
{
  if (!in.Get<char>() || !in.Good)
  {
    return nullptr;
  }
  const auto type = in.Get<std::int32_t>();
  const auto components = in.Get<std::int32_t>();
  const auto tuples = in.Get<std::int64_t>();
  const std::string name = in.GetText();
  const bool named = in.Get<char>() != 0;
  const auto bytes = in.Get<std::uint64_t>();
  auto array = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(type));
  in.Good = in.Good && array && components > 0 && tuples >= 0 && bytes < MaximumBytes &&
    bytes ==
      static_cast<std::uint64_t>(tuples) * static_cast<std::uint64_t>(components) *
        static_cast<std::uint64_t>(array->GetDataTypeSize());
  if (!in.Good)
  {
    return nullptr;
  }
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  in.Read(array->GetVoidPointer(0), static_cast<std::size_t>(bytes));
  if (named)
  {
    array->SetName(name.c_str());
  }
  return array;
}

void PutCells(Channel& out, vtkCellArray* cells)
{
  PutArray(out, cells ? cells->GetOffsetsArray() : nullptr);
  PutArray(out, cells ? cells->GetConnectivityArray() : nullptr);
}

// A cell array from its offsets and connectivity, or null (and in.Good false) when they do not
// make one.
vtkSmartPointer<vtkCellArray> GetCells(Channel& in)
{
  vtkSmartPointer<vtkDataArray> offsets = GetArray(in);
  vtkSmartPointer<vtkDataArray> connectivity = GetArray(in);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  in.Good = in.Good && offsets && connectivity && offsets->GetNumberOfValues() > 0 &&
    cells->SetData(offsets, connectivity);
  return in.Good ? cells : nullptr;
}

void PutFields(Channel& out, vtkFieldData* fields)
{
  out.Put<std::int32_t>(fields->GetNumberOfArrays());
  for (int a = 0; a < fields->GetNumberOfArrays(); ++a)
  {
    PutArray(out, fields->GetArray(a));
  }
  if (auto* attributes = vtkDataSetAttributes::SafeDownCast(fields))
  {
    int indices[vtkDataSetAttributes::NUM_ATTRIBUTES];
    attributes->GetAttributeIndices(indices);
    out.Write(indices, sizeof(indices));
  }
}

void GetFields(Channel& in, vtkFieldData* fields)
{
  const auto count = in.Get<std::int32_t>();
  for (std::int32_t a = 0; in.Good && a < count; ++a)
  {
    vtkSmartPointer<vtkDataArray> array = GetArray(in);
    in.Good = in.Good && array;
    if (in.Good)
    {
      fields->AddArray(array);
    }
  }
  if (auto* attributes = vtkDataSetAttributes::SafeDownCast(fields))
  {
    int indices[vtkDataSetAttributes::NUM_ATTRIBUTES];
    in.Read(indices, sizeof(indices));
    for (int kind = 0; in.Good && kind < vtkDataSetAttributes::NUM_ATTRIBUTES; ++kind)
    {
      if (indices[kind] >= 0 && indices[kind] < fields->GetNumberOfArrays())
      {
        attributes->SetActiveAttribute(indices[kind], kind);
      }
    }
  }
}

void PutRaw(Channel& out, vtkDataSet* data)
{
  out.Put<std::int32_t>(data->GetDataObjectType());
  vtkPoints* points = vtkPointSet::SafeDownCast(data)->GetPoints();
  PutArray(out, points ? points->GetData() : nullptr);
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    PutArray(out, grid->GetCellTypesArray());
    PutCells(out, grid->GetCells());
  }
  else
  {
    auto* surface = vtkPolyData::SafeDownCast(data);
    for (vtkCellArray* cells :
      { surface->GetVerts(), surface->GetLines(), surface->GetPolys(), surface->GetStrips() })
    {
      PutCells(out, cells);
    }
  }
  PutFields(out, data->GetPointData());
  PutFields(out, data->GetCellData());
  PutFields(out, data->GetFieldData());
}

vtkSmartPointer<vtkDataSet> GetRaw(Channel& in)
{
  const auto type = in.Get<std::int32_t>();
  vtkSmartPointer<vtkDataSet> data;
  vtkSmartPointer<vtkDataArray> coordinates = GetArray(in);
  if (type == VTK_UNSTRUCTURED_GRID)
  {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkSmartPointer<vtkDataArray> types = GetArray(in);
    vtkSmartPointer<vtkCellArray> cells = GetCells(in);
    auto* typesArray = vtkUnsignedCharArray::SafeDownCast(types);
    in.Good = in.Good && typesArray;
    if (in.Good)
    {
      grid->SetCells(typesArray, cells);
    }
    data = grid;
  }
  else if (type == VTK_POLY_DATA)
  {
    auto surface = vtkSmartPointer<vtkPolyData>::New();
    vtkSmartPointer<vtkCellArray> kinds[4];
    for (auto& cells : kinds)
    {
      cells = GetCells(in);
    }
    if (in.Good)
    {
      surface->SetVerts(kinds[0]);
      surface->SetLines(kinds[1]);
      surface->SetPolys(kinds[2]);
      surface->SetStrips(kinds[3]);
    }
    data = surface;
  }
  in.Good = in.Good && data && (!coordinates || coordinates->GetNumberOfComponents() == 3);
  if (!in.Good)
  {
    return nullptr;
  }
  if (coordinates)
  {
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    vtkPointSet::SafeDownCast(data)->SetPoints(points);
  }
  GetFields(in, data->GetPointData());
  GetFields(in, data->GetCellData());
  GetFields(in, data->GetFieldData());
  return in.Good ? data : nullptr;
}

// The child's side: read, send, and end without running the parent's exit handlers.
[[noreturn]] void ReadAndSend(
  const std::function<vtkSmartPointer<vtkDataSet>()>& read, const std::string& file, int pipe)
{
  // One thread came with the fork (the parent's SMP workers did not), so serial SMP.
  vtkSMPTools::SetBackend("Sequential");
  Channel out{ pipe };
  std::string failure;
  vtkSmartPointer<vtkDataSet> data;
  try
  {
    data = read();
  }
  catch (const mtCliError& error)
  {
    failure = error.Message;
  }
  catch (const std::bad_alloc&)
  {
    failure = "cannot read " + file + ": out of memory (is the file malformed?)";
  }
  vtkNew<vtkCharArray> marshalled;
  if (data && SendsRaw(data))
  {
    out.Put(Reply::Raw);
    PutRaw(out, data);
  }
  else if (data && vtkCommunicator::MarshalDataObject(data, marshalled))
  {
    out.Put(Reply::Marshalled);
    out.Put<std::uint64_t>(static_cast<std::uint64_t>(marshalled->GetNumberOfValues()));
    out.Write(marshalled->GetPointer(0), static_cast<std::size_t>(marshalled->GetNumberOfValues()));
  }
  else
  {
    out.Put(Reply::Failed);
    out.PutText(
      failure.empty() ? "cannot read " + file + ": its mesh could not be passed on" : failure);
  }
  ::_exit(out.Good ? 0 : 3);
}
} // namespace
#endif

vtkSmartPointer<vtkDataSet> mtReadInChildProcess(
  const std::function<vtkSmartPointer<vtkDataSet>()>& read, const std::string& file,
  const std::string& readerName)
{
#ifdef _WIN32
  return read();
#else
  int ends[2];
  if (::pipe(ends) != 0)
  {
    return read();
  }
  std::fflush(nullptr); // what the parent printed comes before what the child prints
  const pid_t child = ::fork();
  if (child < 0)
  {
    ::close(ends[0]);
    ::close(ends[1]);
    return read();
  }
  if (child == 0)
  {
    ::close(ends[0]);
    ReadAndSend(read, file, ends[1]);
  }
  ::close(ends[1]);
  Channel in{ ends[0] };
  const auto reply = in.Get<Reply>();
  vtkSmartPointer<vtkDataSet> data;
  std::string failure;
  if (reply == Reply::Raw)
  {
    data = GetRaw(in);
  }
  else if (reply == Reply::Marshalled)
  {
    const auto size = in.Get<std::uint64_t>();
    in.Good = in.Good && size < MaximumBytes;
    vtkNew<vtkCharArray> marshalled;
    marshalled->SetNumberOfValues(in.Good ? static_cast<vtkIdType>(size) : 0);
    in.Read(marshalled->GetPointer(0), static_cast<std::size_t>(marshalled->GetNumberOfValues()));
    if (in.Good)
    {
      data = vtkDataSet::SafeDownCast(vtkCommunicator::UnMarshalDataObject(marshalled));
    }
  }
  else if (reply == Reply::Failed)
  {
    failure = in.GetText();
  }
  ::close(ends[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR)
  {
  }
  if (in.Good && reply == Reply::Failed)
  {
    throw mtCliError{ 1, failure };
  }
  if (!in.Good || !data || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    const std::string how = WIFSIGNALED(status)
      ? std::string("it crashed (") + ::strsignal(WTERMSIG(status)) + ")"
      : WIFEXITED(status) && WEXITSTATUS(status) != 0
      ? "it stopped with status " + std::to_string(WEXITSTATUS(status))
      : "it gave no mesh";
    throw mtCliError{ 1,
      "cannot read " + file + ": VTK's " + readerName + " failed on it, " + how +
        "; the file is malformed" };
  }
  return data;
#endif
}
