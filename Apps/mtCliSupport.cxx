#include "mtCliSupport.h"

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkDataSetWriter.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLDataSetWriter.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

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
          catcher->Text = static_cast<const char*>(message);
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
    data = Run(reader, file);
  }
  else if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.c_str());
    data = Run(reader, file);
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkDataSetReader> reader;
    reader->SetFileName(file.c_str());
    data = Run(reader, file);
  }
  else if (ext == ".stl")
  {
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(file.c_str());
    data = Run(reader, file);
  }
  else if (ext == ".ply")
  {
    vtkNew<vtkPLYReader> reader;
    reader->SetFileName(file.c_str());
    data = Run(reader, file);
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(file.c_str());
    data = Run(reader, file);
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
  return data;
}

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
        if (row == 1)
        {
          continue; // a header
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

void mtWriteDataSet(vtkDataSet* data, const std::string& file)
{
  const std::string ext = Extension(file);
  const std::string directory = vtksys::SystemTools::GetFilenamePath(file);
  if (!directory.empty() && !vtksys::SystemTools::FileIsDirectory(directory))
  {
    throw mtCliError{ 1, "cannot write " + file + ": no directory " + directory };
  }
  if (ext == ".csv")
  {
    std::ofstream out(file);
    if (!out)
    {
      throw mtCliError{ 1, "cannot write " + file };
    }
    mtWriteCsv(data, out);
    return;
  }
  if (ext == ".vtk")
  {
    vtkNew<vtkDataSetWriter> writer;
    writer->SetFileName(file.c_str());
    writer->SetInputData(data);
    writer->SetFileTypeToBinary();
    if (!writer->Write())
    {
      throw mtCliError{ 1, "cannot write " + file };
    }
    return;
  }
  vtkNew<vtkXMLDataSetWriter> writer;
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
  writer->SetFileName(file.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (!writer->Write())
  {
    throw mtCliError{ 1, "cannot write " + file };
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
