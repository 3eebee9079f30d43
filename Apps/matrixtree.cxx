// matrixtree — the command-line tool: the main job on the embedded default scene, and the
// locator, probe, renderers and benchmark for users' own meshes.
//
//   matrixtree demo [--cells N] [--points N] [--out DIR] [--tree-layer]   the main job (README)
//   matrixtree scene [--cells N] [--far] [--hybrid] [--out FILE]  the default scene, quality
//   matrixtree locate MESH POINTS [--out FILE]              cell ids and interpolated values
//   matrixtree probe [MESH] --line|--plane|--points ...     probe along a line, plane, cloud
//   matrixtree render [MESH] [--out PNG] [--mode ...]       ray-cast pictures
//   matrixtree bench [--out DIR] [--quick] [files...]       runs matrixtree-bench, the report
//   matrixtree devices                                      the OpenCL devices
//
// Exit code 0 on success, 2 on bad arguments, 1 on failure (with a message on stderr).
#include "mtCliCommands.h"
#include "mtCliSupport.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMeshQuality.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtksys/SystemTools.hxx"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h> // execv

namespace
{
void Usage(std::ostream& os)
{
  os << "usage: matrixtree <command> [options]\n"
        "commands:\n"
        "  demo [--cells N] [--points N] [--out DIR] [--no-render] [--tree-layer]\n"
        "      the main job on the default scene (the CFD-like channel around a cylinder, about N\n"
        "      tetrahedra, default 200000): probe N random points (default 1000000) through the\n"
        "      matrix tree, compare speed and agreement with vtkProbeFilter, write DIR/channel-\n"
        "      probed.vtp and pictures (default DIR matrixtree-output): the surface, the speed\n"
        "      volume, the flow (mid-plane and streamlines; --tree-layer adds the tree's leaves)\n"
        "  scene [--cells N] [--far] [--hybrid] [--out FILE.vtu]\n"
        "      generate the default scene, print its size and quality; --far moves it to 1e6,\n"
        "      --hybrid makes its boundary layer prisms, pyramids and tetrahedra\n"
        "  locate MESH POINTS [--out FILE] [--backend auto|opencl|host]\n"
        "         [--precision float32|float64|adaptive]\n"
        "      the cell of each point (vtkCellId, -1 outside) and the mesh's arrays interpolated\n"
        "      there; POINTS is a .csv of x,y,z rows or any mesh file; output .csv (default: to\n"
        "      stdout), .vtp or .vtk\n"
        "  probe [MESH] (--line X0,Y0,Z0,X1,Y1,Z1 [--samples N] | --plane CX,CY,CZ,NX,NY,NZ\n"
        "         [--size S] [--resolution N] | --points FILE) [--out FILE] [--backend ...]\n"
        "      probe a line, a plane or a point cloud through MESH (the default scene if none)\n"
        "  render [MESH] [--out FILE.png] [--mode surface|volume|both|auto] [--array NAME]\n"
        "         [--size WxH]\n"
        "      ray-cast pictures (surface and, for tetrahedra, volume) of MESH or the default "
        "scene\n"
        "  bench [--out DIR] [--quick] [--no-render] [--points N] [--peer-points N] [files...]\n"
        "      the speed-against-error report against VTK's locators: DIR/benchmarks.md, .csv and\n"
        "      plots/*.png (default DIR docs); runs matrixtree-bench, which builds with the tests\n"
        "      and is not installed\n"
        "  devices   list the OpenCL devices and the default choice\n"
        "  help      this text\n"
        "Meshes: .vtu .vtk .vtp .stl .ply .obj. Pictures need an X display: run under xvfb-run "
        "-a.\n";
}

void PrintDevices()
{
  const int count = vtkMatrixTreeOpenCLContext::GetNumberOfDevices();
  std::cout << "OpenCL devices: " << count << "\n";
  for (int i = 0; i < count; ++i)
  {
    std::cout << "  " << vtkMatrixTreeOpenCLContext::GetDeviceDescription(i) << "\n";
  }
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (context->IsUsable())
  {
    std::cout << "OpenCL device in use: " << context->GetDescription() << "\n";
  }
  else
  {
    std::cout << "OpenCL device in use: none (" << context->GetErrorMessage()
              << "); host paths only\n";
  }
}

// min / mean / max of one vtkMeshQuality measure over the tetrahedra.
struct Statistic
{
  double Min = 0, Mean = 0, Max = 0;
};

Statistic Measure(vtkUnstructuredGrid* mesh, void (vtkMeshQuality::*select)())
{
  vtkNew<vtkMeshQuality> quality;
  quality->SetInputData(mesh);
  (quality.Get()->*select)();
  quality->SaveCellQualityOff();
  quality->Update();
  vtkDataArray* summary =
    quality->GetOutput()->GetFieldData()->GetArray("Mesh Tetrahedron Quality");
  Statistic s;
  if (summary && summary->GetNumberOfTuples() > 0)
  {
    s.Min = summary->GetComponent(0, 0);
    s.Mean = summary->GetComponent(0, 1);
    s.Max = summary->GetComponent(0, 2);
  }
  return s;
}

int Scene(const std::vector<std::string>& args)
{
  vtkIdType cells = 200000;
  bool far = false;
  bool hybrid = false;
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--hybrid")
    {
      hybrid = true;
    }
    else if (args[i] == "--cells")
    {
      cells = static_cast<vtkIdType>(mtParseCount(mtOptionValue(args, i), 100, 4000000, "--cells"));
    }
    else if (args[i] == "--far")
    {
      far = true;
    }
    else if (args[i] == "--out")
    {
      out = mtOptionValue(args, i);
    }
    else
    {
      throw mtCliError{ 2, "unknown argument '" + args[i] + "'" };
    }
  }

  PrintDevices();

  vtkNew<vtkMatrixTreeTetSceneSource> scene;
  scene->SetSceneToChannel();
  scene->SetTargetNumberOfCells(cells);
  scene->SetFarFromOrigin(far);
  scene->SetHybridBoundaryLayer(hybrid);
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  scene->Update();
  timer->StopTimer();
  vtkUnstructuredGrid* mesh = scene->GetOutput();
  if (mesh->GetNumberOfCells() == 0)
  {
    throw mtCliError{ 1, "generating the channel failed" };
  }

  double bounds[6];
  mesh->GetBounds(bounds);
  std::printf("\nDefault scene: %s%s%s (target %lld cells), generated in %.2f s\n",
    scene->GetSceneAsString(), hybrid ? ", hybrid boundary layer" : "",
    far ? ", far from the origin" : "", static_cast<long long>(cells), timer->GetElapsedTime());
  vtkIdType counts[VTK_NUMBER_OF_CELL_TYPES] = {};
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    ++counts[mesh->GetCellType(c)];
  }
  std::printf(
    "  points      %lld\n  cells       %lld:", static_cast<long long>(mesh->GetNumberOfPoints()),
    static_cast<long long>(mesh->GetNumberOfCells()));
  for (int type = 0; type < VTK_NUMBER_OF_CELL_TYPES; ++type)
  {
    if (counts[type])
    {
      std::printf(" %lld %s", static_cast<long long>(counts[type]),
        vtkCellTypes::GetClassNameFromTypeId(type));
    }
  }
  std::printf("\n");
  std::printf("  bounds      [%.9g, %.9g] x [%.9g, %.9g] x [%.9g, %.9g]\n", bounds[0], bounds[1],
    bounds[2], bounds[3], bounds[4], bounds[5]);
  std::printf("  point data ");
  for (int a = 0; a < mesh->GetPointData()->GetNumberOfArrays(); ++a)
  {
    std::printf(" %s(%d)", mesh->GetPointData()->GetArrayName(a),
      mesh->GetPointData()->GetArray(a)->GetNumberOfComponents());
  }
  std::printf("\n\nQuality (vtkMeshQuality over all tetrahedra)\n");
  std::printf("  %-26s %12s %12s %12s\n", "measure", "min", "mean", "max");
  const struct
  {
    const char* Name;
    void (vtkMeshQuality::*Select)();
  } measures[] = {
    { "volume", &vtkMeshQuality::SetTetQualityMeasureToVolume },
    { "aspect ratio", &vtkMeshQuality::SetTetQualityMeasureToAspectRatio },
    { "radius ratio", &vtkMeshQuality::SetTetQualityMeasureToRadiusRatio },
    { "edge ratio", &vtkMeshQuality::SetTetQualityMeasureToEdgeRatio },
    { "min dihedral angle (deg)", &vtkMeshQuality::SetTetQualityMeasureToMinAngle },
  };
  for (const auto& measure : measures)
  {
    const Statistic s = Measure(mesh, measure.Select);
    std::printf("  %-26s %12.4g %12.4g %12.4g\n", measure.Name, s.Min, s.Mean, s.Max);
  }
  if (!out.empty())
  {
    mtWriteDataSet(mesh, out);
    std::printf("\nwrote %s\n", out.c_str());
  }
  return 0;
}

// The benchmark report is a program of its own, matrixtree-bench (Testing/Benchmarks): it links
// the tests' exact references, so it is built with the tests and never installed. `matrixtree
// bench` runs the one beside this executable, when there is one.
int Bench(const std::vector<std::string>& args)
{
  const std::string self = vtksys::SystemTools::GetRealPath("/proc/self/exe");
  const std::string bench = vtksys::SystemTools::GetFilenamePath(self) + "/matrixtree-bench";
  if (self.empty() || !vtksys::SystemTools::FileExists(bench, true))
  {
    throw mtCliError{ 1,
      "the benchmark report is the program matrixtree-bench, which is not beside this "
      "matrixtree (it is built, never installed, with -DMATRIXTREE_BUILD_TESTING=ON and "
      "-DMATRIXTREE_BUILD_BENCHMARKS=ON: run <build>/bin/matrixtree-bench)" };
  }
  std::vector<char*> argv{ const_cast<char*>(bench.c_str()) };
  for (const std::string& a : args)
  {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  std::cout.flush();
  execv(bench.c_str(), argv.data());
  throw mtCliError{ 1, "cannot run " + bench + ": " + std::strerror(errno) };
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    Usage(std::cerr);
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  using Command = int (*)(const std::vector<std::string>&);
  const struct
  {
    const char* Name;
    Command Run;
  } commands[] = { { "demo", &mtMainJob }, { "scene", &Scene }, { "locate", &mtLocateCommand },
    { "probe", &mtProbeCommand }, { "render", &mtRenderCommand }, { "bench", &Bench } };
  if (command == "devices")
  {
    PrintDevices();
    return 0;
  }
  if (command == "help" || command == "--help" || command == "-h")
  {
    Usage(std::cout);
    return 0;
  }
  for (const auto& c : commands)
  {
    if (command == c.Name)
    {
      try
      {
        return c.Run(args);
      }
      catch (const mtCliError& e)
      {
        std::cerr << "matrixtree " << command << ": " << e.Message << "\n";
        if (e.Code == 2)
        {
          std::cerr << "(matrixtree help lists the commands and their options)\n";
        }
        return e.Code;
      }
    }
  }
  std::cerr << "matrixtree: unknown command '" << command << "'\n";
  Usage(std::cerr);
  return 2;
}
