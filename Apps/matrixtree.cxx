// matrixtree — the command-line tool for the main job on the embedded default scene.
//
//   matrixtree demo [--cells N] [--far]   generate the CFD-like channel (the default scene),
//                                         print its size and quality, and the OpenCL device
//   matrixtree devices                    list the OpenCL devices and the default choice
//   matrixtree bench [--out DIR] [--quick] [files...]
//                                         the speed-against-error report (docs/benchmarks.md)
//
// Exit code 0 on success, 2 on bad arguments, 1 on failure.
#ifdef MATRIXTREE_WITH_BENCHMARK
#include "mtBenchReport.h"
#endif
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMeshQuality.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
void Usage(std::ostream& os)
{
  os
    << "usage: matrixtree <command> [options]\n"
       "commands:\n"
       "  demo [--cells N] [--far]  generate the default scene (the CFD-like channel around a\n"
       "                            cylinder, about N tetrahedra, default 200000), print its size\n"
       "                            and quality statistics and the OpenCL device found;\n"
       "                            --far translates it to 1e6 with cells of 1e-3\n"
       "  devices                   list the OpenCL devices and the default choice\n"
       "  bench [--out DIR] [--quick] [--points N] [--peer-points N] [mesh files...]\n"
       "                            the speed-against-error report against VTK's locators:\n"
       "                            DIR/benchmarks.md, benchmarks.csv and plots/*.png (default\n"
       "                            DIR docs; plots need an X display: run under xvfb-run -a);\n"
       "                            files (.vtu .vtp .vtk .stl) join the generated scenes\n"
       "  help                      this text\n";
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

int Demo(const std::vector<std::string>& args)
{
  vtkIdType cells = 200000;
  bool far = false;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--cells" && i + 1 < args.size())
    {
      char* end = nullptr;
      const long long value = std::strtoll(args[++i].c_str(), &end, 10);
      if (!end || *end != '\0' || value < 100 || value > 4000000)
      {
        std::cerr << "matrixtree demo: --cells needs an integer in [100, 4000000], got '" << args[i]
                  << "'\n";
        return 2;
      }
      cells = static_cast<vtkIdType>(value);
    }
    else if (args[i] == "--far")
    {
      far = true;
    }
    else
    {
      std::cerr << "matrixtree demo: unknown argument '" << args[i] << "'\n";
      Usage(std::cerr);
      return 2;
    }
  }

  PrintDevices();

  vtkNew<vtkMatrixTreeTetSceneSource> scene;
  scene->SetSceneToChannel();
  scene->SetTargetNumberOfCells(cells);
  scene->SetFarFromOrigin(far);
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  scene->Update();
  timer->StopTimer();
  vtkUnstructuredGrid* mesh = scene->GetOutput();
  if (mesh->GetNumberOfCells() == 0)
  {
    std::cerr << "matrixtree demo: generating the channel failed\n";
    return 1;
  }

  double bounds[6];
  mesh->GetBounds(bounds);
  std::printf("\nDefault scene: %s%s (target %lld tetrahedra), generated in %.2f s\n",
    scene->GetSceneAsString(), far ? ", far from the origin" : "", static_cast<long long>(cells),
    timer->GetElapsedTime());
  std::printf("  points      %lld\n  tetrahedra  %lld\n",
    static_cast<long long>(mesh->GetNumberOfPoints()),
    static_cast<long long>(mesh->GetNumberOfCells()));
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
  return 0;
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
  if (command == "demo")
  {
    return Demo(args);
  }
  if (command == "devices")
  {
    PrintDevices();
    return 0;
  }
  if (command == "bench")
  {
#ifdef MATRIXTREE_WITH_BENCHMARK
    mtBenchOptions options;
    std::string error;
    if (!mtParseBenchArguments(args, options, error))
    {
      std::cerr << "matrixtree bench: " << error << "\n";
      Usage(std::cerr);
      return 2;
    }
    options.Command = "xvfb-run -a -s \"-screen 0 1280x1024x24\" matrixtree bench";
    for (const std::string& a : args)
    {
      options.Command += " " + a;
    }
    return mtRunBenchmarkReport(options, std::cerr);
#else
    std::cerr << "matrixtree bench: this build has no benchmark report (configure with "
                 "MATRIXTREE_BUILD_TESTING=ON and MATRIXTREE_BUILD_BENCHMARKS=ON)\n";
    return 1;
#endif
  }
  if (command == "help" || command == "--help" || command == "-h")
  {
    Usage(std::cout);
    return 0;
  }
  std::cerr << "matrixtree: unknown command '" << command << "'\n";
  Usage(std::cerr);
  return 2;
}
