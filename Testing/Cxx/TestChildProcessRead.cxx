// The CLI's reads in a child process (Apps/mtChildProcessRead.h): every array, cell and attribute
// comes back as it was, bit for bit; a failure in the child is its message; a child that crashes
// or ends without a mesh is a clear error.
#include "mtChildProcessRead.h"
#include "mtCliSupport.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <regex>
#include <unistd.h> // _exit

namespace
{
vtkSmartPointer<vtkDataSet> ThroughChild(vtkDataSet* data)
{
  vtkSmartPointer<vtkDataSet> keep = data;
  return mtReadInChildProcess([&] { return keep; }, "mesh.vtk", "vtkTestReader");
}

// The message of the mtCliError that `read` in a child gives.
std::string FailureOf(const std::function<vtkSmartPointer<vtkDataSet>()>& read)
{
  try
  {
    mtReadInChildProcess(read, "bad.obj", "vtkOBJReader");
  }
  catch (const mtCliError& error)
  {
    EXPECT_EQ(error.Code, 1);
    return error.Message;
  }
  ADD_FAILURE() << "no error";
  return std::string();
}

void ExpectSameArray(vtkDataArray* expected, vtkDataArray* actual)
{
  ASSERT_NE(actual, nullptr);
  EXPECT_EQ(actual->GetDataType(), expected->GetDataType());
  EXPECT_STREQ(actual->GetName(), expected->GetName());
  ASSERT_EQ(actual->GetNumberOfComponents(), expected->GetNumberOfComponents());
  ASSERT_EQ(actual->GetNumberOfTuples(), expected->GetNumberOfTuples());
  EXPECT_EQ(0,
    std::memcmp(actual->GetVoidPointer(0), expected->GetVoidPointer(0),
      static_cast<std::size_t>(expected->GetNumberOfValues() * expected->GetDataTypeSize())));
}

void ExpectSameAttributes(vtkDataSetAttributes* expected, vtkDataSetAttributes* actual)
{
  ASSERT_EQ(actual->GetNumberOfArrays(), expected->GetNumberOfArrays());
  for (int a = 0; a < expected->GetNumberOfArrays(); ++a)
  {
    ExpectSameArray(expected->GetArray(a), actual->GetArray(a));
  }
  int want[vtkDataSetAttributes::NUM_ATTRIBUTES], got[vtkDataSetAttributes::NUM_ATTRIBUTES];
  expected->GetAttributeIndices(want);
  actual->GetAttributeIndices(got);
  for (int kind = 0; kind < vtkDataSetAttributes::NUM_ATTRIBUTES; ++kind)
  {
    EXPECT_EQ(got[kind], want[kind]) << vtkDataSetAttributes::GetAttributeTypeAsString(kind);
  }
}

void ExpectSameCells(vtkDataSet* expected, vtkDataSet* actual)
{
  ASSERT_EQ(actual->GetNumberOfCells(), expected->GetNumberOfCells());
  ASSERT_EQ(actual->GetNumberOfPoints(), expected->GetNumberOfPoints());
  vtkNew<vtkIdList> want, got;
  for (vtkIdType c = 0; c < expected->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(actual->GetCellType(c), expected->GetCellType(c)) << "cell " << c;
    expected->GetCellPoints(c, want);
    actual->GetCellPoints(c, got);
    ASSERT_EQ(got->GetNumberOfIds(), want->GetNumberOfIds()) << "cell " << c;
    for (vtkIdType i = 0; i < want->GetNumberOfIds(); ++i)
    {
      EXPECT_EQ(got->GetId(i), want->GetId(i)) << "cell " << c;
    }
  }
}

vtkSmartPointer<vtkDoubleArray> Numbers(const char* name, int components, vtkIdType tuples)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  for (vtkIdType i = 0; i < array->GetNumberOfValues(); ++i)
  {
    array->SetValue(i, 0.1 * static_cast<double>(i) + 1e-17 * static_cast<double>(i * i));
  }
  return array;
}
} // namespace

TEST(ChildProcessRead, UnstructuredGridComesBackBitForBit)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double xyz[7][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1.0 / 3.0, 1e-300, 1e300 }, { 1, 1, 0 }, { 1, 1, 1 } };
  for (const auto& p : xyz)
  {
    points->InsertNextPoint(p);
  }
  grid->SetPoints(points);
  const vtkIdType tet[4] = { 0, 1, 2, 3 }, wedge[6] = { 0, 1, 2, 3, 4, 5 }, line[2] = { 5, 6 };
  grid->InsertNextCell(VTK_TETRA, 4, tet);
  grid->InsertNextCell(VTK_WEDGE, 6, wedge);
  grid->InsertNextCell(VTK_LINE, 2, line);
  grid->GetPointData()->SetScalars(Numbers("pressure", 1, 7));
  grid->GetPointData()->SetVectors(Numbers("velocity", 3, 7));
  grid->GetPointData()->AddArray(Numbers(nullptr, 2, 7));
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  material->InsertNextValue(7);
  material->InsertNextValue(-3);
  material->InsertNextValue(1 << 30);
  grid->GetCellData()->AddArray(material);
  grid->GetFieldData()->AddArray(Numbers("time", 1, 1));

  vtkSmartPointer<vtkDataSet> copy = ThroughChild(grid);
  ASSERT_NE(vtkUnstructuredGrid::SafeDownCast(copy), nullptr);
  ExpectSameArray(
    grid->GetPoints()->GetData(), vtkPointSet::SafeDownCast(copy)->GetPoints()->GetData());
  ExpectSameCells(grid, copy);
  ExpectSameAttributes(grid->GetPointData(), copy->GetPointData());
  ExpectSameAttributes(grid->GetCellData(), copy->GetCellData());
  ASSERT_EQ(copy->GetFieldData()->GetNumberOfArrays(), 1);
  ExpectSameArray(grid->GetFieldData()->GetArray(0), copy->GetFieldData()->GetArray(0));
}

TEST(ChildProcessRead, PolyDataOfEveryCellKindAndStorage)
{
  for (const bool use32Bits : { false, true })
  {
    vtkNew<vtkPolyData> surface;
    vtkNew<vtkPoints> points; // float, as most sources and readers give
    for (int i = 0; i < 6; ++i)
    {
      points->InsertNextPoint(i, i * i, 0.5f * i);
    }
    surface->SetPoints(points);
    vtkNew<vtkCellArray> verts, lines, polys, strips;
    for (vtkCellArray* cells : { verts.Get(), lines.Get(), polys.Get(), strips.Get() })
    {
      if (use32Bits)
      {
        cells->Use32BitStorage();
      }
    }
    const vtkIdType vertex[1] = { 5 }, polyline[3] = { 0, 1, 2 }, quad[4] = { 0, 1, 2, 3 },
                    triangle[3] = { 3, 4, 5 }, strip[5] = { 0, 1, 2, 3, 4 };
    verts->InsertNextCell(1, vertex);
    lines->InsertNextCell(3, polyline);
    polys->InsertNextCell(4, quad);
    polys->InsertNextCell(3, triangle);
    strips->InsertNextCell(5, strip);
    surface->SetVerts(verts);
    surface->SetLines(lines);
    surface->SetPolys(polys);
    surface->SetStrips(strips);
    surface->GetPointData()->SetNormals(Numbers("Normals", 3, 6));
    surface->GetCellData()->SetScalars(Numbers("area", 1, 5));

    vtkSmartPointer<vtkDataSet> copy = ThroughChild(surface);
    auto* result = vtkPolyData::SafeDownCast(copy);
    ASSERT_NE(result, nullptr);
    EXPECT_EQ(result->GetPoints()->GetDataType(), VTK_FLOAT);
    ExpectSameArray(surface->GetPoints()->GetData(), result->GetPoints()->GetData());
    EXPECT_EQ(result->GetNumberOfVerts(), 1);
    EXPECT_EQ(result->GetNumberOfLines(), 1);
    EXPECT_EQ(result->GetNumberOfPolys(), 2);
    EXPECT_EQ(result->GetNumberOfStrips(), 1);
    EXPECT_EQ(result->GetPolys()->IsStorage64Bit(), !use32Bits);
    ExpectSameCells(surface, copy);
    ExpectSameAttributes(surface->GetPointData(), copy->GetPointData());
    ExpectSameAttributes(surface->GetCellData(), copy->GetCellData());
  }
}

TEST(ChildProcessRead, OtherDataSetsAreMarshalledByVTK)
{
  // Image data, and an unstructured grid with a string array: not raw arrays, so VTK's
  // marshalling carries them.
  vtkNew<vtkImageData> image;
  image->SetDimensions(3, 4, 5);
  image->SetSpacing(0.5, 0.25, 2);
  image->SetOrigin(-1, 2, 1e6);
  image->GetPointData()->SetScalars(Numbers("density", 1, 60));
  vtkSmartPointer<vtkDataSet> copy = ThroughChild(image);
  auto* result = vtkImageData::SafeDownCast(copy);
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->GetNumberOfPoints(), 60);
  EXPECT_EQ(result->GetSpacing()[1], 0.25);
  EXPECT_EQ(result->GetOrigin()[2], 1e6);
  ExpectSameArray(image->GetPointData()->GetScalars(), result->GetPointData()->GetScalars());

  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < 4; ++i)
  {
    points->InsertNextPoint(i == 1, i == 2, i == 3);
  }
  grid->SetPoints(points);
  const vtkIdType tet[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, tet);
  vtkNew<vtkStringArray> label;
  label->SetName("label");
  label->InsertNextValue("inlet");
  grid->GetFieldData()->AddArray(label);
  copy = ThroughChild(grid);
  ASSERT_NE(vtkUnstructuredGrid::SafeDownCast(copy), nullptr);
  ExpectSameCells(grid, copy);
  auto* labels = vtkStringArray::SafeDownCast(copy->GetFieldData()->GetAbstractArray("label"));
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(labels->GetValue(0), "inlet");
}

TEST(ChildProcessRead, TheReadersErrorIsTheMessage)
{
  EXPECT_EQ(FailureOf(
              []() -> vtkSmartPointer<vtkDataSet> {
                throw mtCliError{ 1, "cannot read bad.obj: line 3: no vertices" };
              }),
    "cannot read bad.obj: line 3: no vertices");
}

TEST(ChildProcessRead, ACrashingReaderIsAnError)
{
  // Under ASan or TSan the child's SEGV handler exits (with status 1 or 66) instead of dying of
  // the signal.
  const std::regex crashed("cannot read bad.obj: VTK's vtkOBJReader failed on it, it "
                           "(crashed \\(Segmentation fault\\)|stopped with status [0-9]+); the "
                           "file is malformed");
  const std::string segv = FailureOf(
    []() -> vtkSmartPointer<vtkDataSet>
    {
      std::raise(SIGSEGV);
      return nullptr;
    });
  EXPECT_TRUE(std::regex_match(segv, crashed)) << segv;
  const std::string aborted = FailureOf(
    []() -> vtkSmartPointer<vtkDataSet>
    {
      std::signal(SIGABRT, SIG_DFL);
      std::abort();
    });
  EXPECT_TRUE(std::regex_search(aborted, std::regex("it (crashed \\(Aborted\\)|stopped)")))
    << aborted;
  EXPECT_EQ(FailureOf(
              []() -> vtkSmartPointer<vtkDataSet>
              {
                ::_exit(0); // gone before it sent anything
              }),
    "cannot read bad.obj: VTK's vtkOBJReader failed on it, it gave no mesh; the file is "
    "malformed");
  EXPECT_EQ(FailureOf([]() -> vtkSmartPointer<vtkDataSet> { throw std::bad_alloc(); }),
    "cannot read bad.obj: out of memory (is the file malformed?)");
}
