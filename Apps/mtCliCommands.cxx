#include "mtCliCommands.h"

#include "mtCliRender.h"
#include "mtCliSupport.h"

#include "vtkCellTreeLocator.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One of a few named values of an option, or a usage error naming them.
int ParseChoice(const std::string& option, const std::string& text,
  const std::vector<std::pair<std::string, int>>& choices)
{
  std::string names;
  for (const auto& choice : choices)
  {
    if (text == choice.first)
    {
      return choice.second;
    }
    names += (names.empty() ? "" : &choice == &choices.back() ? " or " : ", ") + choice.first;
  }
  throw mtCliError{ 2, option + " needs " + names + ", got '" + text + "'" };
}

int ParseBackend(const std::string& text)
{
  return ParseChoice("--backend", text,
    { { "auto", vtkMatrixTreeLocator::AUTO }, { "opencl", vtkMatrixTreeLocator::OPENCL },
      { "host", vtkMatrixTreeLocator::HOST } });
}

int ParsePrecision(const std::string& text)
{
  return ParseChoice("--precision", text,
    { { "float32", vtkMatrixTreeLocator::FLOAT32 }, { "float64", vtkMatrixTreeLocator::FLOAT64 },
      { "adaptive", vtkMatrixTreeLocator::ADAPTIVE } });
}

// A command's non-option argument (a file); anything else starting with '-' is unknown.
const std::string& FileArgument(const std::string& arg)
{
  if (!arg.empty() && arg[0] == '-')
  {
    throw mtCliError{ 2, "unknown option '" + arg + "'" };
  }
  return arg;
}

void RequireAtMostOneMesh(const std::string& command, const std::vector<std::string>& files)
{
  if (files.size() > 1)
  {
    throw mtCliError{ 2, command + " takes one mesh (the default scene when none)" };
  }
}

vtkUnstructuredGrid* RequireTetrahedra(vtkDataSet* data, const std::string& file)
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    throw mtCliError{ 1,
      file + " is not an unstructured grid of tetrahedra (got a " + data->GetClassName() + ")" };
  }
  return grid;
}

// Runs the probe filter with a progress bar; throws when the filter reports an error.
vtkSmartPointer<vtkDataSet> Probe(vtkDataSet* points, vtkUnstructuredGrid* mesh, int backend,
  int precision, bool cellIds, vtkMatrixTreeProbeFilter* reuse = nullptr)
{
  vtkSmartPointer<vtkMatrixTreeProbeFilter> probe = reuse;
  if (!probe)
  {
    probe = vtkSmartPointer<vtkMatrixTreeProbeFilter>::New();
  }
  probe->SetInputData(points);
  probe->SetSourceData(mesh);
  probe->GetLocatorPrototype()->SetBackend(backend);
  probe->GetLocatorPrototype()->SetPrecision(precision);
  probe->SetOutputCellIds(cellIds);
  vtkNew<mtProgressBar> bar;
  bar->Watch(probe, "probing");
  probe->Update();
  bar->Finish();
  probe->RemoveObserver(bar);
  if (probe->GetErrorCode() != 0 || !probe->GetOutput())
  {
    throw mtCliError{ 1, "probing failed" };
  }
  vtkSmartPointer<vtkDataSet> out =
    vtkSmartPointer<vtkDataSet>::Take(probe->GetOutput()->NewInstance());
  out->ShallowCopy(probe->GetOutput());
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid> DefaultScene(vtkIdType cells)
{
  vtkNew<vtkMatrixTreeTetSceneSource> scene;
  scene->SetSceneToChannel();
  scene->SetTargetNumberOfCells(cells);
  vtkNew<mtProgressBar> bar;
  bar->Watch(scene, "meshing the channel");
  scene->Update();
  bar->Finish();
  if (scene->GetOutput()->GetNumberOfCells() == 0)
  {
    throw mtCliError{ 1, "generating the default scene failed" };
  }
  return scene->GetOutput();
}
} // namespace

//------------------------------------------------------------------------------
int mtLocateCommand(const std::vector<std::string>& args)
{
  std::vector<std::string> files;
  std::string out;
  int backend = vtkMatrixTreeLocator::AUTO, precision = vtkMatrixTreeLocator::ADAPTIVE;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--out")
    {
      out = mtOptionValue(args, i);
    }
    else if (args[i] == "--backend")
    {
      backend = ParseBackend(mtOptionValue(args, i));
    }
    else if (args[i] == "--precision")
    {
      precision = ParsePrecision(mtOptionValue(args, i));
    }
    else
    {
      files.push_back(FileArgument(args[i]));
    }
  }
  if (files.size() != 2)
  {
    throw mtCliError{ 2,
      "locate needs a mesh and a points file (got " + std::to_string(files.size()) + " files)" };
  }
  vtkSmartPointer<vtkDataSet> mesh = mtReadDataSet(files[0]);
  vtkUnstructuredGrid* grid = RequireTetrahedra(mesh, files[0]);
  vtkSmartPointer<vtkPolyData> points = mtReadPoints(files[1]);
  const auto start = Clock::now();
  vtkSmartPointer<vtkDataSet> result = Probe(points, grid, backend, precision, true);
  const double seconds = Since(start);
  vtkDataArray* mask = result->GetPointData()->GetArray("vtkValidPointMask");
  vtkIdType inside = 0;
  for (vtkIdType i = 0; i < result->GetNumberOfPoints(); ++i)
  {
    inside += mask->GetComponent(i, 0) != 0;
  }
  std::fprintf(stderr, "located %lld points (%lld inside) in %.3f s\n",
    static_cast<long long>(result->GetNumberOfPoints()), static_cast<long long>(inside), seconds);
  if (out.empty())
  {
    mtWriteCsvToStandardOutput(result);
  }
  else
  {
    mtWriteDataSet(result, out);
    std::fprintf(stderr, "wrote %s\n", out.c_str());
  }
  return 0;
}

//------------------------------------------------------------------------------
int mtProbeCommand(const std::vector<std::string>& args)
{
  std::vector<std::string> files;
  std::string out, pointsFile;
  std::vector<double> line, plane;
  long long samples = 100, resolution = 100;
  double size = 0.0;
  int backend = vtkMatrixTreeLocator::AUTO;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--out")
    {
      out = mtOptionValue(args, i);
    }
    else if (args[i] == "--line")
    {
      line = mtParseNumbers(mtOptionValue(args, i), 6, "--line");
    }
    else if (args[i] == "--samples")
    {
      samples = mtParseCount(mtOptionValue(args, i), 2, 100000000, "--samples");
    }
    else if (args[i] == "--plane")
    {
      plane = mtParseNumbers(mtOptionValue(args, i), 6, "--plane");
    }
    else if (args[i] == "--resolution")
    {
      resolution = mtParseCount(mtOptionValue(args, i), 1, 10000, "--resolution");
    }
    else if (args[i] == "--size")
    {
      size = mtParseNumbers(mtOptionValue(args, i), 1, "--size")[0];
      if (size <= 0)
      {
        throw mtCliError{ 2, "--size needs a positive number" };
      }
    }
    else if (args[i] == "--points")
    {
      pointsFile = mtOptionValue(args, i);
    }
    else if (args[i] == "--backend")
    {
      backend = ParseBackend(mtOptionValue(args, i));
    }
    else
    {
      files.push_back(FileArgument(args[i]));
    }
  }
  RequireAtMostOneMesh("probe", files);
  const int shapes = !line.empty() + !plane.empty() + !pointsFile.empty();
  if (shapes != 1)
  {
    throw mtCliError{ 2, "probe needs exactly one of --line, --plane or --points" };
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkSmartPointer<vtkDataSet> mesh;
  if (files.empty())
  {
    grid = DefaultScene(200000);
  }
  else
  {
    mesh = mtReadDataSet(files[0]);
    grid = RequireTetrahedra(mesh, files[0]);
  }
  vtkSmartPointer<vtkDataSet> probeInput;
  if (!line.empty())
  {
    auto polyline = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (long long k = 0; k < samples; ++k)
    {
      const double f = static_cast<double>(k) / (samples - 1);
      pts->InsertNextPoint(line[0] + f * (line[3] - line[0]), line[1] + f * (line[4] - line[1]),
        line[2] + f * (line[5] - line[2]));
    }
    polyline->SetPoints(pts);
    probeInput = polyline;
  }
  else if (!plane.empty())
  {
    double bounds[6];
    grid->GetBounds(bounds);
    const double extent = size > 0
      ? size
      : std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    vtkNew<vtkPlaneSource> source;
    source->SetOrigin(-0.5 * extent, -0.5 * extent, 0.0);
    source->SetPoint1(0.5 * extent, -0.5 * extent, 0.0);
    source->SetPoint2(-0.5 * extent, 0.5 * extent, 0.0);
    source->SetResolution(static_cast<int>(resolution), static_cast<int>(resolution));
    source->SetCenter(plane[0], plane[1], plane[2]);
    if (plane[3] == 0 && plane[4] == 0 && plane[5] == 0)
    {
      throw mtCliError{ 2, "--plane needs a nonzero normal" };
    }
    source->SetNormal(plane[3], plane[4], plane[5]);
    source->Update();
    probeInput = source->GetOutput();
  }
  else
  {
    probeInput = mtReadPoints(pointsFile);
  }
  vtkSmartPointer<vtkDataSet> result =
    Probe(probeInput, grid, backend, vtkMatrixTreeLocator::ADAPTIVE, false);
  if (out.empty())
  {
    mtWriteCsvToStandardOutput(result);
  }
  else
  {
    mtWriteDataSet(result, out);
    std::fprintf(stderr, "wrote %s (%lld points)\n", out.c_str(),
      static_cast<long long>(result->GetNumberOfPoints()));
  }
  return 0;
}

//------------------------------------------------------------------------------
int mtRenderCommand(const std::vector<std::string>& args)
{
  std::vector<std::string> files;
  std::string out = "render.png";
  mtRenderSettings settings;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--out")
    {
      out = mtOptionValue(args, i);
      if (vtksys::SystemTools::LowerCase(vtksys::SystemTools::GetFilenameLastExtension(out)) !=
        ".png")
      {
        throw mtCliError{ 2, "--out needs a .png file, got '" + out + "'" };
      }
    }
    else if (args[i] == "--mode")
    {
      settings.Mode = mtOptionValue(args, i);
      if (settings.Mode != "surface" && settings.Mode != "volume" && settings.Mode != "both" &&
        settings.Mode != "auto")
      {
        throw mtCliError{ 2,
          "--mode needs surface, volume, both or auto, got '" + settings.Mode + "'" };
      }
    }
    else if (args[i] == "--array")
    {
      settings.Array = mtOptionValue(args, i);
    }
    else if (args[i] == "--size")
    {
      const std::string& text = mtOptionValue(args, i);
      const std::size_t x = text.find('x');
      if (x == std::string::npos)
      {
        throw mtCliError{ 2, "--size needs WIDTHxHEIGHT, got '" + text + "'" };
      }
      settings.Width = static_cast<int>(mtParseCount(text.substr(0, x), 16, 8192, "--size width"));
      settings.Height =
        static_cast<int>(mtParseCount(text.substr(x + 1), 16, 8192, "--size height"));
    }
    else
    {
      files.push_back(FileArgument(args[i]));
    }
  }
  RequireAtMostOneMesh("render", files);
  vtkSmartPointer<vtkDataSet> data;
  if (files.empty())
  {
    data = DefaultScene(200000);
    if (settings.Array.empty())
    {
      settings.Array = "pressure";
    }
  }
  else
  {
    data = mtReadDataSet(files[0]);
    if (data->GetNumberOfCells() == 0)
    {
      throw mtCliError{ 1, files[0] + ": no cells in it, nothing to render" };
    }
  }
  mtRender(data, settings, out);
  return 0;
}

//------------------------------------------------------------------------------
// The main job on the embedded default scene.
int mtMainJob(const std::vector<std::string>& args)
{
  long long cells = 200000, points = 1000000;
  std::string outDir = "matrixtree-output";
  bool render = true;
  bool treeLayer = false;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--cells")
    {
      cells = mtParseCount(mtOptionValue(args, i), 100, 4000000, "--cells");
    }
    else if (args[i] == "--tree-layer")
    {
      treeLayer = true;
    }
    else if (args[i] == "--points")
    {
      points = mtParseCount(mtOptionValue(args, i), 1, 100000000, "--points");
    }
    else if (args[i] == "--out")
    {
      outDir = mtOptionValue(args, i);
    }
    else if (args[i] == "--no-render")
    {
      render = false;
    }
    else
    {
      throw mtCliError{ 2, "unknown argument '" + args[i] + "'" };
    }
  }
  if (!vtksys::SystemTools::MakeDirectory(outDir))
  {
    throw mtCliError{ 1, "cannot create the output directory " + outDir };
  }
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  const std::string device = context->IsUsable()
    ? std::string(context->GetDescription())
    : "none (" + std::string(context->GetErrorMessage()) + "); host paths";
  std::printf("OpenCL: %s\n", device.c_str());

  auto t0 = Clock::now();
  vtkSmartPointer<vtkUnstructuredGrid> grid = DefaultScene(cells);
  const double meshSeconds = Since(t0);
  double bounds[6];
  grid->GetBounds(bounds);
  std::printf("Default scene: CFD-like channel around a cylinder, %lld tetrahedra, %lld points "
              "(TetGen, %.2f s)\n",
    static_cast<long long>(grid->GetNumberOfCells()),
    static_cast<long long>(grid->GetNumberOfPoints()), meshSeconds);

  // The probe points: uniform in the channel's box (some fall in the cylinder, outside the mesh).
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPoints> xyz;
  xyz->SetDataTypeToDouble();
  xyz->SetNumberOfPoints(points);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (vtkIdType i = 0; i < points; ++i)
  {
    xyz->SetPoint(i, bounds[0] + unit(rng) * (bounds[1] - bounds[0]),
      bounds[2] + unit(rng) * (bounds[3] - bounds[2]),
      bounds[4] + unit(rng) * (bounds[5] - bounds[4]));
  }
  cloud->SetPoints(xyz);

  // Ours.
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  t0 = Clock::now();
  vtkSmartPointer<vtkDataSet> ours =
    Probe(cloud, grid, vtkMatrixTreeLocator::AUTO, vtkMatrixTreeLocator::ADAPTIVE, false, probe);
  const double oursSeconds = Since(t0);
  const double oursBuild = probe->GetLastBuildSeconds(), oursLocate = probe->GetLastLocateSeconds(),
               oursInterpolate = probe->GetLastInterpolateSeconds();
  // A second update with moved points: the locator is reused.
  t0 = Clock::now();
  cloud->GetPoints()->Modified();
  probe->Update();
  const double oursWarm = Since(t0);

  // Accuracy against the channel's analytic velocity (the mesh interpolates it linearly).
  vtkDataArray* velocity = ours->GetPointData()->GetArray("velocity");
  vtkDataArray* mask = ours->GetPointData()->GetArray("vtkValidPointMask");
  double worst = 0.0, sum2 = 0.0;
  vtkIdType inside = 0;
  for (vtkIdType i = 0; i < points; ++i)
  {
    if (!mask->GetComponent(i, 0))
    {
      continue;
    }
    ++inside;
    double x[3], exact[3];
    ours->GetPoint(i, x);
    vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(x, exact);
    for (int a = 0; a < 3; ++a)
    {
      const double e = velocity ? std::abs(velocity->GetComponent(i, a) - exact[a]) : 0.0;
      worst = std::max(worst, e);
      sum2 += e * e;
    }
  }

  // VTK's vtkProbeFilter: its default search, and with VTK's cell locators as prototypes.
  struct Peer
  {
    const char* Name;
    vtkSmartPointer<vtkAbstractCellLocator> Prototype;
  };
  std::vector<Peer> peers = { { "vtkProbeFilter (default FindCell)", nullptr },
    { "vtkProbeFilter + vtkCellTreeLocator", vtkSmartPointer<vtkCellTreeLocator>::New() },
    { "vtkProbeFilter + vtkStaticCellLocator", vtkSmartPointer<vtkStaticCellLocator>::New() } };
  std::printf("\nProbing %lld random points (%lld inside the mesh):\n\n",
    static_cast<long long>(points), static_cast<long long>(inside));
  std::printf(
    "| method | seconds | M points/s | ratio | inside | disagree with ours | max |dv| to ours |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  std::printf("| vtkMatrixTreeProbeFilter (%s, build %.3f s + locate %.3f s + interpolate %.3f s) "
              "| %.3f | %.2f | 1.00x | %lld | - | - |\n",
    probe->GetLastBackendUsed(), oursBuild, oursLocate, oursInterpolate, oursSeconds,
    points / oursSeconds / 1e6, static_cast<long long>(inside));
  std::printf("| vtkMatrixTreeProbeFilter, points moved (locator reused) | %.3f | %.2f | %.2fx | "
              "%lld | - | - |\n",
    oursWarm, points / oursWarm / 1e6, oursSeconds / oursWarm, static_cast<long long>(inside));
  for (Peer& peer : peers)
  {
    vtkNew<vtkProbeFilter> vtkProbe;
    vtkProbe->SetInputData(cloud);
    vtkProbe->SetSourceData(grid);
    if (peer.Prototype)
    {
      vtkProbe->SetCellLocatorPrototype(peer.Prototype);
    }
    t0 = Clock::now();
    vtkProbe->Update();
    const double seconds = Since(t0);
    vtkDataSet* theirs = vtkProbe->GetOutput();
    vtkDataArray* theirMask = theirs->GetPointData()->GetArray("vtkValidPointMask");
    vtkDataArray* theirVelocity = theirs->GetPointData()->GetArray("velocity");
    vtkIdType theirInside = 0, disagree = 0;
    double maxDiff = 0.0;
    for (vtkIdType i = 0; i < points; ++i)
    {
      const bool a = mask->GetComponent(i, 0) != 0, b = theirMask->GetComponent(i, 0) != 0;
      theirInside += b;
      disagree += a != b;
      if (a && b && velocity && theirVelocity)
      {
        for (int c = 0; c < 3; ++c)
        {
          maxDiff = std::max(
            maxDiff, std::abs(velocity->GetComponent(i, c) - theirVelocity->GetComponent(i, c)));
        }
      }
    }
    std::printf("| %s | %.3f | %.2f | %.2fx slower | %lld | %lld | %.3g |\n", peer.Name, seconds,
      points / seconds / 1e6, seconds / oursSeconds, static_cast<long long>(theirInside),
      static_cast<long long>(disagree), maxDiff);
  }
  std::printf(
    "\nInterpolation against the analytic velocity (inside points): max |dv| %.4g, RMS %.4g "
    "(the linear interpolation error of this mesh).\n",
    worst, inside ? std::sqrt(sum2 / (3.0 * inside)) : 0.0);

  const std::string probed = outDir + "/channel-probed.vtp";
  mtWriteDataSet(ours, probed);
  std::printf("\nwrote %s\n", probed.c_str());
  if (render)
  {
    if (!mtHasDisplay())
    {
      std::printf("pictures skipped: no X display (run under xvfb-run -a for the renders)\n");
    }
    else
    {
      mtRenderSettings settings;
      settings.Array = "pressure";
      settings.Mode = "surface";
      settings.TreeLayer = treeLayer;
      mtRender(grid, settings, outDir + "/channel-surface.png");
      const std::string volumePicture = outDir + "/channel-volume.png";
      double s = mtRenderSpeedVolume(grid, settings, volumePicture);
      std::printf("wrote %s (speed near the cylinder: slow flow blue, fast flow red, the free "
                  "stream clear; volume ray cast, %.3f s)\n",
        volumePicture.c_str(), s);
      const std::string flowPicture = outDir + "/channel-flow.png";
      s = mtRenderFlow(grid, settings, flowPicture);
      std::printf("wrote %s (mid-plane speed, streamlines traced with vtkMatrixTreeLocator%s, "
                  "surface ray cast, %.3f s)\n",
        flowPicture.c_str(), treeLayer ? ", the tree's leaves in the plane" : "", s);
    }
  }
  return 0;
}
