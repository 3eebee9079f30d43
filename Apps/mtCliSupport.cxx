#include "mtCliSupport.h"

#include "mtChildProcessRead.h"
#include "mtMeshCheck.h"
#include "mtPlyReader.h"

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkDataSetWriter.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkRenderWindow.h"
#include "vtkSTLReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridWriter.h"
#include "vtkWindowToImageFilter.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <type_traits>

namespace
{
std::string Extension(const std::string& file)
{
  return vtksys::SystemTools::LowerCase(vtksys::SystemTools::GetFilenameLastExtension(file));
}

// Collects the errors VTK objects report (instead of printing them).
struct ErrorCatcher
{
  vtkNew<vtkCallbackCommand> Command;
  std::string Text;
  ErrorCatcher(vtkObject* object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long, void* self, void* message)
      {
        auto* catcher = static_cast<ErrorCatcher*>(self);
        if (catcher->Text.empty() && message)
        {
          // "ERROR: In file, line N\nvtkClass (0x...): what" -> "what"
          std::string text = static_cast<const char*>(message);
          const std::size_t object = text.find("): ", text.find('\n') + 1);
          catcher->Text = object == std::string::npos ? text : text.substr(object + 3);
        }
      });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

vtkSmartPointer<vtkDataSet> Run(vtkAlgorithm* reader, const std::string& file)
{
  ErrorCatcher errors(reader);
  reader->Update();
  vtkDataSet* output = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!errors.Text.empty() || !output)
  {
    std::string why = errors.Text;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' '))
    {
      why.pop_back();
    }
    throw mtCliError{ 1, "cannot read " + file + (why.empty() ? "" : ": " + why) };
  }
  vtkSmartPointer<vtkDataSet> copy = vtkSmartPointer<vtkDataSet>::Take(output->NewInstance());
  copy->ShallowCopy(output);
  return copy;
}

// VTK's readers run in a child process (mtChildProcessRead.h): they crash on malformed files.
vtkSmartPointer<vtkDataSet> RunIsolated(vtkAlgorithm* reader, const std::string& file)
{
  return mtReadInChildProcess([&] { return Run(reader, file); }, file, reader->GetClassName());
}

// What is wrong with a binary .stl file's size, or an empty string: vtkSTLReader reads a
// truncated binary file as one point and no triangles, without an error.
std::string CheckStlFile(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::uint64_t size = bytes.size();
  std::uint32_t count = 0;
  if (size >= 84)
  {
    std::memcpy(&count, bytes.data() + 80, 4); // little-endian, as STL is
    if (size >= 84 + 50 * static_cast<std::uint64_t>(count))
    {
      return std::string(); // binary, all its triangles there
    }
  }
  // Else it must be text throughout: vtkSTLReader takes a file with other bytes for binary and
  // trusts its triangle count (a NUL in an ASCII file made it allocate gigabytes).
  const auto binary = std::find_if(bytes.begin(), bytes.end(),
    [](char c) {
      return (c < 32 && c != '\n' && c != '\r' && c != '\t') || static_cast<unsigned char>(c) > 126;
    });
  if (binary == bytes.end() && bytes.compare(0, 5, "solid") == 0)
  {
    return std::string(); // ascii
  }
  if (size < 84)
  {
    return "neither an ASCII STL file nor a binary one (" + std::to_string(size) + " bytes)";
  }
  return "truncated: its header announces " + std::to_string(count) + " triangles (" +
    std::to_string(84 + 50 * static_cast<std::uint64_t>(count)) + " bytes), the file has " +
    std::to_string(size) + " bytes";
}

} // namespace

vtkSmartPointer<vtkDataSet> mtReadDataSet(const std::string& file)
{
  if (!vtksys::SystemTools::FileExists(file, true))
  {
    throw mtCliError{ 1, "no such file: " + file };
  }
  const std::string ext = Extension(file);
  vtkSmartPointer<vtkDataSet> data;
  if (ext == ".vtu")
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    data = RunIsolated(reader, file);
  }
  else if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.c_str());
    data = RunIsolated(reader, file);
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkDataSetReader> reader;
    reader->SetFileName(file.c_str());
    data = RunIsolated(reader, file);
  }
  else if (ext == ".stl")
  {
    const std::string problem = CheckStlFile(file);
    if (!problem.empty())
    {
      throw mtCliError{ 1, "cannot read " + file + ": " + problem };
    }
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(file.c_str());
    data = RunIsolated(reader, file);
  }
  else if (ext == ".ply")
  {
    auto surface = vtkSmartPointer<vtkPolyData>::New();
    const std::string problem = mtReadPly(file, surface);
    if (!problem.empty())
    {
      throw mtCliError{ 1, "cannot read " + file + ": " + problem };
    }
    data = surface;
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(file.c_str());
    data = RunIsolated(reader, file);
  }
  else
  {
    throw mtCliError{ 1,
      file + ": unknown extension '" + ext + "' (want .vtu, .vtp, .vtk, .stl, .ply or .obj)" };
  }
  if (data->GetNumberOfPoints() == 0)
  {
    throw mtCliError{ 1, "cannot read " + file + ": no points in it" };
  }
  // Before any filter sees the mesh: VTK's filters trust its connectivity.
  const std::string problem = mtCheckMesh(data);
  if (!problem.empty())
  {
    throw mtCliError{ 1, file + ": " + problem };
  }
  return data;
}

namespace
{
// Whether a CSV row (commas already blanks) is a header: no field of it is a number. A first
// row with a number in it is data, and an error if it is not all numbers.
bool IsHeader(const std::string& row)
{
  std::istringstream fields(row);
  std::string field;
  while (fields >> field)
  {
    char* end = nullptr;
    std::strtod(field.c_str(), &end);
    if (end != field.c_str())
    {
      return false;
    }
  }
  return true;
}
} // namespace

vtkSmartPointer<vtkPolyData> mtReadPoints(const std::string& file)
{
  auto points = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> xyz;
  xyz->SetDataTypeToDouble();
  if (Extension(file) == ".csv")
  {
    std::ifstream in(file);
    if (!in)
    {
      throw mtCliError{ 1, "no such file: " + file };
    }
    std::string line;
    long long row = 0;
    while (std::getline(in, line))
    {
      ++row;
      if (line.empty() || line[0] == '#')
      {
        continue;
      }
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream fields(line);
      double x[3];
      if (!(fields >> x[0] >> x[1] >> x[2]))
      {
        if (row == 1 && IsHeader(line))
        {
          continue; // a header: names, no numbers
        }
        throw mtCliError{ 1, file + ":" + std::to_string(row) + ": expected x,y,z numbers" };
      }
      xyz->InsertNextPoint(x);
    }
    if (xyz->GetNumberOfPoints() == 0)
    {
      throw mtCliError{ 1, file + ": no points in it" };
    }
    points->SetPoints(xyz);
    return points;
  }
  vtkSmartPointer<vtkDataSet> data = mtReadDataSet(file);
  xyz->SetNumberOfPoints(data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    xyz->SetPoint(i, data->GetPoint(i));
  }
  points->SetPoints(xyz);
  return points;
}

void mtWriteCsv(vtkDataSet* data, std::ostream& out)
{
  vtkPointData* pd = data->GetPointData();
  out << "id,x,y,z";
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = pd->GetArray(a);
    if (!array)
    {
      continue;
    }
    for (int c = 0; c < array->GetNumberOfComponents(); ++c)
    {
      out << "," << array->GetName()
          << (array->GetNumberOfComponents() > 1 ? "_" + std::to_string(c) : "");
    }
  }
  out << "\n";
  char buffer[64];
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    double x[3];
    data->GetPoint(i, x);
    out << i;
    for (double v : x)
    {
      std::snprintf(buffer, sizeof(buffer), ",%.17g", v);
      out << buffer;
    }
    for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = pd->GetArray(a);
      if (!array)
      {
        continue;
      }
      for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      {
        std::snprintf(buffer, sizeof(buffer), ",%.17g", array->GetComponent(i, c));
        out << buffer;
      }
    }
    out << "\n";
  }
}

namespace
{
// A failed write leaves no partial file behind and says why.
[[noreturn]] void WriteFailed(const std::string& file, const std::string& why)
{
  if (!vtksys::SystemTools::FileIsSymlink(file)) // a link (to /dev/full, say) is not ours
  {
    vtksys::SystemTools::RemoveFile(file);
  }
  throw mtCliError{ 1, "cannot write " + file + (why.empty() ? "" : ": " + why) };
}

// Runs a VTK writer; its result, its error code and any error it reports must all say success
// (vtkXMLWriter returns 1 from Write() on a full device, and vtkDataWriter for a file it
// could not open).
template <class Writer>
void RunWriter(Writer* writer, const std::string& file)
{
  ErrorCatcher errors(writer);
  int written = 1;
  if constexpr (std::is_void_v<decltype(writer->Write())>)
  {
    writer->Write(); // vtkImageWriter says only through its error code and errors
  }
  else
  {
    written = writer->Write();
  }
  if (!written || writer->GetErrorCode() != 0 || !errors.Text.empty())
  {
    std::string why = errors.Text;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' '))
    {
      why.pop_back();
    }
    if (why.empty() && writer->GetErrorCode() != 0)
    {
      why = vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode());
    }
    WriteFailed(file, why);
  }
  if (!vtksys::SystemTools::FileExists(file, true))
  {
    WriteFailed(file, "the file is not there after writing");
  }
}

template <class Writer>
void WriteLegacy(Writer* writer, const std::string& file)
{
  writer->SetFileName(file.c_str());
  writer->SetFileTypeToBinary();
  RunWriter(writer, file);
}

// A missing directory is named as such, before any writer opens the file.
void CheckDirectory(const std::string& file)
{
  const std::string directory = vtksys::SystemTools::GetFilenamePath(file);
  if (!directory.empty() && !vtksys::SystemTools::FileIsDirectory(directory))
  {
    throw mtCliError{ 1, "cannot write " + file + ": no directory " + directory };
  }
}

void WriteXml(vtkXMLWriter* writer, vtkDataSet* data, const std::string& file)
{
  writer->SetFileName(file.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  RunWriter(writer, file);
}
} // namespace

void mtWriteDataSet(vtkDataSet* data, const std::string& file)
{
  const std::string ext = Extension(file);
  CheckDirectory(file);
  if (ext == ".csv")
  {
    std::ofstream out(file);
    if (!out)
    {
      throw mtCliError{ 1, "cannot write " + file };
    }
    mtWriteCsv(data, out);
    out.close();
    if (out.fail())
    {
      WriteFailed(file, std::strerror(errno));
    }
    return;
  }
  // The concrete writers: vtkDataSetWriter and vtkXMLDataSetWriter delegate to an inner writer
  // whose errors and error code they do not pass on.
  if (ext == ".vtk")
  {
    if (auto* surface = vtkPolyData::SafeDownCast(data))
    {
      vtkNew<vtkPolyDataWriter> writer;
      writer->SetInputData(surface);
      WriteLegacy(writer.GetPointer(), file);
    }
    else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
    {
      vtkNew<vtkUnstructuredGridWriter> writer;
      writer->SetInputData(grid);
      WriteLegacy(writer.GetPointer(), file);
    }
    else
    {
      vtkNew<vtkDataSetWriter> writer;
      writer->SetInputData(data);
      WriteLegacy(writer.GetPointer(), file);
    }
    return;
  }
  const std::string wanted = data->IsA("vtkPolyData") ? ".vtp"
    : data->IsA("vtkUnstructuredGrid")                ? ".vtu"
                                                      : "";
  if (ext != ".vtp" && ext != ".vtu")
  {
    throw mtCliError{ 2,
      file + ": unknown output extension '" + ext + "' (want .csv, .vtp, .vtu or .vtk)" };
  }
  if (ext != wanted)
  {
    throw mtCliError{ 2,
      file + ": this output is a " + data->GetClassName() + ", write it as " +
        (wanted.empty() ? std::string(".vtk") : wanted) + " (or .csv, .vtk)" };
  }
  if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    WriteXml(writer.GetPointer(), data, file);
  }
  else
  {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    WriteXml(writer.GetPointer(), data, file);
  }
}

void mtWritePng(vtkRenderWindow* window, const std::string& file)
{
  CheckDirectory(file);
  // The back buffer of the frame just rendered, RGB: the picture without rendering again.
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->ShouldRerenderOff();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputConnection(capture->GetOutputPort());
  RunWriter(writer.GetPointer(), file);
}

void mtWriteCsvToStandardOutput(vtkDataSet* data)
{
  mtWriteCsv(data, std::cout);
  std::cout.flush();
  if (!std::cout)
  {
    throw mtCliError{ 1, "cannot write to the standard output" };
  }
}

std::vector<double> mtParseNumbers(
  const std::string& text, std::size_t count, const std::string& option)
{
  std::vector<double> values;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ','))
  {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || !end || *end || errno == ERANGE || !std::isfinite(v))
    {
      throw mtCliError{ 2,
        option + " needs " + std::to_string(count) + " comma-separated numbers, got '" + text +
          "'" };
    }
    values.push_back(v);
  }
  if (values.size() != count)
  {
    throw mtCliError{ 2,
      option + " needs " + std::to_string(count) + " comma-separated numbers, got '" + text + "'" };
  }
  return values;
}

long long mtParseCount(
  const std::string& text, long long lo, long long hi, const std::string& option)
{
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || !end || *end || errno == ERANGE || v < lo || v > hi)
  {
    throw mtCliError{ 2,
      option + " needs an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
        "], got '" + text + "'" };
  }
  return v;
}

const std::string& mtOptionValue(const std::vector<std::string>& args, std::size_t& i)
{
  if (i + 1 >= args.size())
  {
    throw mtCliError{ 2, args[i] + " needs a value" };
  }
  return args[++i];
}

void mtProgressBar::Watch(vtkAlgorithm* algorithm, const std::string& label)
{
  this->Label = label;
  this->Shown = -1;
  algorithm->AddObserver(vtkCommand::ProgressEvent, this);
}

void mtProgressBar::Execute(vtkObject*, unsigned long, void* data)
{
  const double progress = data ? *static_cast<double*>(data) : 0.0;
  const int percent = static_cast<int>(100.0 * progress + 0.5);
  if (percent / 5 == this->Shown / 5 || percent < 0 || percent > 100)
  {
    return; // a change of at least 5% (and each percentage once)
  }
  this->Shown = percent;
  const int filled = percent / 5;
  std::cerr << "\r" << this->Label << " [" << std::string(filled, '#')
            << std::string(20 - filled, '.') << "] "
            << (percent < 10       ? "  "
                   : percent < 100 ? " "
                                   : "")
            << percent << "%" << std::flush;
}

void mtProgressBar::Finish()
{
  if (this->Shown >= 0)
  {
    std::cerr << "\n";
    this->Shown = -1;
  }
}
