#include "mtCliCommands.h"

#include "mtCliSupport.h"

#include "vtkActor.h"
#include "vtkAppendPolyData.h"
#include "vtkCamera.h"
#include "vtkCellLocator.h"
#include "vtkCellLocatorInterpolatedVelocityField.h"
#include "vtkCellTreeLocator.h"
#include "vtkCharArray.h"
#include "vtkColorTransferFunction.h"
#include "vtkCutter.h"
#include "vtkCylinderSource.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkLineSource.h"
#include "vtkLookupTable.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkMatrixTreeSurfaceRayCastMapper.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMatrixTreeVolumeRayCastMapper.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkProbeFilter.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkRendererCollection.h"
#include "vtkStaticCellLocator.h"
#include "vtkStreamTracer.h"
#include "vtkTransform.h"
#include "vtkTransformPolyDataFilter.h"
#include "vtkTubeFilter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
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

bool HasDisplay()
{
  const char* display = std::getenv("DISPLAY");
  return display && *display;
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

//------------------------------------------------------------------------------
// Rendering to PNG with the ray-cast mappers.
struct RenderSettings
{
  std::string Mode = "auto"; // surface, volume, both (files get -surface / -volume)
  std::string Array;
  int Width = 800, Height = 600;
};

vtkDataArray* ColorArray(vtkDataSet* data, const std::string& name)
{
  vtkPointData* pd = data->GetPointData();
  if (!name.empty())
  {
    vtkDataArray* a = pd->GetArray(name.c_str());
    if (!a)
    {
      throw mtCliError{ 2, "--array: no point array '" + name + "' in the mesh" };
    }
    return a;
  }
  if (pd->GetScalars())
  {
    return pd->GetScalars();
  }
  for (int k = 0; k < pd->GetNumberOfArrays(); ++k)
  {
    if (pd->GetArray(k) && pd->GetArray(k)->GetNumberOfComponents() == 1)
    {
      return pd->GetArray(k);
    }
  }
  return nullptr;
}

void StandardView(vtkRenderer* renderer)
{
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Elevation(35.0);
  renderer->GetActiveCamera()->Azimuth(-30.0);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Zoom(1.2);
  renderer->ResetCameraClippingRange();
}

// A renderer with one actor of `mapper` (a little specular), in an offscreen window of the
// settings' size.
vtkSmartPointer<vtkRenderWindow> SurfaceWindow(
  vtkMapper* mapper, const RenderSettings& settings, double specular, double power)
{
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetSpecular(specular);
  actor->GetProperty()->SetSpecularPower(power);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(0.12, 0.12, 0.16);
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(settings.Width, settings.Height);
  window->AddRenderer(renderer);
  return window;
}

// Returns the seconds of the frame.
double RenderSurface(vtkDataSet* data, const RenderSettings& settings, const std::string& file)
{
  vtkSmartPointer<vtkPolyData> surface = vtkPolyData::SafeDownCast(data);
  if (!surface)
  {
    vtkNew<vtkDataSetSurfaceFilter> extract;
    extract->SetInputData(data);
    extract->Update();
    surface = extract->GetOutput();
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SetFeatureAngle(40.0); // sharp edges stay sharp
  normals->Update();
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  vtkDataArray* colors = ColorArray(normals->GetOutput(), settings.Array);
  if (colors)
  {
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(colors->GetName());
    mapper->SetScalarRange(colors->GetRange(0));
    mapper->ScalarVisibilityOn();
  }
  else
  {
    mapper->ScalarVisibilityOff();
  }
  vtkSmartPointer<vtkRenderWindow> window = SurfaceWindow(mapper, settings, 0.3, 25);
  StandardView(window->GetRenderers()->GetFirstRenderer());
  const auto start = Clock::now();
  window->Render();
  const double seconds = Since(start);
  mtWritePng(window, file);
  return seconds;
}

double RenderVolume(
  vtkUnstructuredGrid* grid, const RenderSettings& settings, const std::string& file)
{
  vtkDataArray* scalars = ColorArray(grid, settings.Array);
  if (!scalars)
  {
    throw mtCliError{ 1, "volume rendering needs a point array (none in the mesh)" };
  }
  double range[2];
  scalars->GetRange(range, 0);
  if (range[1] <= range[0])
  {
    range[1] = range[0] + 1.0;
  }
  // Diverging about the median: the bulk of the field is see-through, both tails show.
  std::vector<double> values(scalars->GetNumberOfTuples());
  for (vtkIdType k = 0; k < scalars->GetNumberOfTuples(); ++k)
  {
    values[k] = scalars->GetComponent(k, 0);
  }
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  double median = values.empty() ? 0.5 * (range[0] + range[1]) : values[values.size() / 2];
  median = std::min(std::max(median, range[0] + 1e-6 * (range[1] - range[0])),
    range[1] - 1e-6 * (range[1] - range[0]));
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  color->AddRGBPoint(median, 0.87, 0.87, 0.87);
  color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.9);
  opacity->AddPoint(0.5 * (range[0] + median), 0.15);
  opacity->AddPoint(median, 0.0);
  opacity->AddPoint(0.5 * (median + range[1]), 0.15);
  opacity->AddPoint(range[1], 0.9);
  double bounds[6];
  grid->GetBounds(bounds);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(
    0.01 * std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] }));
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray(scalars->GetName());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.05, 0.05, 0.08);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(settings.Width, settings.Height);
  window->AddRenderer(renderer);
  StandardView(renderer);
  const auto start = Clock::now();
  window->Render();
  const double seconds = Since(start);
  if (mapper->GetErrorCode() != 0)
  {
    throw mtCliError{ 1, "volume rendering failed" };
  }
  mtWritePng(window, file);
  return seconds;
}

// The channel as a CFD user looks at it: the mid-height plane colored by speed, the cylinder,
// and streamlines seeded upstream, traced through our locator (vtkStreamTracer with a
// vtkCellLocatorInterpolatedVelocityField whose prototype is a vtkMatrixTreeLocator), all ray
// traced by our surface mapper. Returns the seconds of the frame.
double RenderFlow(
  vtkUnstructuredGrid* grid, const RenderSettings& settings, const std::string& file)
{
  vtkDataArray* velocity = grid->GetPointData()->GetArray("velocity");
  if (!velocity || velocity->GetNumberOfComponents() != 3)
  {
    throw mtCliError{ 1, "the flow picture needs a 3-component point array \"velocity\"" };
  }
  vtkNew<vtkUnstructuredGrid> flow;
  flow->ShallowCopy(grid);
  vtkNew<vtkDoubleArray> speed;
  speed->SetName("speed");
  speed->SetNumberOfTuples(velocity->GetNumberOfTuples());
  for (vtkIdType p = 0; p < velocity->GetNumberOfTuples(); ++p)
  {
    const double* u = velocity->GetTuple3(p);
    speed->SetValue(p, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
  }
  flow->GetPointData()->AddArray(speed);
  double bounds[6];
  flow->GetBounds(bounds);
  const double midZ = 0.5 * (bounds[4] + bounds[5]);
  // The slice.
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0.0, 0.0, midZ);
  plane->SetNormal(0.0, 0.0, 1.0);
  vtkNew<vtkCutter> cutter;
  cutter->SetInputData(flow);
  cutter->SetCutFunction(plane);
  // Streamlines from a rake upstream, slightly above the slice, as tubes.
  vtkNew<vtkLineSource> rake;
  const double x0 = bounds[0] + 0.05 * (bounds[1] - bounds[0]);
  rake->SetPoint1(x0, bounds[2] + 0.2 * (bounds[3] - bounds[2]), midZ + 0.6);
  rake->SetPoint2(x0, bounds[2] + 0.8 * (bounds[3] - bounds[2]), midZ + 0.6);
  rake->SetResolution(10);
  vtkNew<vtkMatrixTreeLocator> prototype;
  vtkNew<vtkCellLocatorInterpolatedVelocityField> field;
  field->SetCellLocatorPrototype(prototype);
  vtkNew<vtkStreamTracer> tracer;
  tracer->SetInputData(flow);
  tracer->SetSourceConnection(rake->GetOutputPort());
  tracer->SetInterpolatorPrototype(field);
  tracer->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "velocity");
  tracer->SetIntegrationDirectionToForward();
  tracer->SetIntegratorTypeToRungeKutta45();
  tracer->SetMaximumPropagation(2.0 * (bounds[1] - bounds[0]));
  tracer->SetInitialIntegrationStep(0.2);
  // The streamlines in a light neutral color over the colored slice: their speed is NaN, the
  // lookup table's NaN color.
  tracer->Update();
  vtkNew<vtkPolyData> lines;
  lines->ShallowCopy(tracer->GetOutput());
  vtkNew<vtkDoubleArray> blank;
  blank->SetName("speed");
  blank->SetNumberOfTuples(lines->GetNumberOfPoints());
  blank->Fill(std::nan(""));
  lines->GetPointData()->Initialize();
  lines->GetPointData()->AddArray(blank);
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(lines);
  tubes->SetRadius(0.007 * (bounds[3] - bounds[2]));
  tubes->SetNumberOfSides(10);
  tubes->CappingOn();
  // The cylinder (radius 0.5 about (5, 4), along z), in the neutral color too.
  vtkNew<vtkCylinderSource> cylinder;
  cylinder->SetRadius(0.5);
  cylinder->SetHeight(bounds[5] - bounds[4]);
  cylinder->SetResolution(72);
  vtkNew<vtkTransform> alongZ;
  alongZ->Translate(5.0, 4.0, midZ);
  alongZ->RotateX(90.0);
  vtkNew<vtkTransformPolyDataFilter> placed;
  placed->SetInputConnection(cylinder->GetOutputPort());
  placed->SetTransform(alongZ);
  placed->Update();
  vtkNew<vtkPolyData> wall;
  wall->ShallowCopy(placed->GetOutput());
  vtkNew<vtkDoubleArray> still;
  still->SetName("speed");
  still->SetNumberOfTuples(wall->GetNumberOfPoints());
  still->Fill(std::nan(""));
  wall->GetPointData()->Initialize();
  wall->GetPointData()->AddArray(still);
  vtkNew<vtkAppendPolyData> scene;
  scene->AddInputConnection(cutter->GetOutputPort());
  scene->AddInputConnection(tubes->GetOutputPort());
  scene->AddInputData(wall);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(scene->GetOutputPort());
  normals->SetFeatureAngle(60.0);
  normals->Update();
  double range[2];
  speed->GetRange(range);
  vtkNew<vtkLookupTable> cool;
  cool->SetHueRange(0.667, 0.0); // blue (still) to red (fast)
  cool->SetTableRange(range);
  cool->SetNanColor(0.85, 0.85, 0.82, 1.0);
  cool->Build();
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  mapper->SetLookupTable(cool);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("speed");
  mapper->SetScalarRange(range);
  mapper->ScalarVisibilityOn();
  vtkSmartPointer<vtkRenderWindow> window = SurfaceWindow(mapper, settings, 0.2, 20);
  vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer();
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Elevation(-30.0); // from above the mid-plane, tilted toward the inlet
  camera->OrthogonalizeViewUp();
  renderer->ResetCamera();
  camera->Zoom(1.6);
  renderer->ResetCameraClippingRange();
  const auto start = Clock::now();
  window->Render();
  const double seconds = Since(start);
  if (mapper->GetErrorCode() != 0)
  {
    throw mtCliError{ 1, "rendering the flow picture failed" };
  }
  mtWritePng(window, file);
  return seconds;
}

std::string Suffixed(const std::string& file, const std::string& suffix)
{
  const std::string base = vtksys::SystemTools::GetFilenameWithoutLastExtension(file);
  const std::string dir = vtksys::SystemTools::GetFilenamePath(file);
  return (dir.empty() ? "" : dir + "/") + base + suffix + ".png";
}

void Render(vtkDataSet* data, const RenderSettings& settings, const std::string& file)
{
  if (!HasDisplay())
  {
    throw mtCliError{ 1,
      "rendering needs an X display (VTK 9.1 renders offscreen through X): run under "
      "xvfb-run -a" };
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  std::string mode = settings.Mode;
  if (mode == "auto")
  {
    mode = grid ? "both" : "surface";
  }
  if ((mode == "volume" || mode == "both") && !grid)
  {
    throw mtCliError{ 2, "--mode volume needs an unstructured grid of tetrahedra" };
  }
  if (mode == "surface" || mode == "both")
  {
    const std::string out = mode == "both" ? Suffixed(file, "-surface") : file;
    const double s = RenderSurface(data, settings, out);
    std::printf("wrote %s (surface ray cast, %.3f s)\n", out.c_str(), s);
  }
  if (mode == "volume" || mode == "both")
  {
    const std::string out = mode == "both" ? Suffixed(file, "-volume") : file;
    const double s = RenderVolume(grid, settings, out);
    std::printf("wrote %s (volume ray cast, %.3f s)\n", out.c_str(), s);
  }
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
  RenderSettings settings;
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
  Render(data, settings, out);
  return 0;
}

//------------------------------------------------------------------------------
// The main job on the embedded default scene.
int mtMainJob(const std::vector<std::string>& args)
{
  long long cells = 200000, points = 1000000;
  std::string outDir = "matrixtree-output";
  bool render = true;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--cells")
    {
      cells = mtParseCount(mtOptionValue(args, i), 100, 4000000, "--cells");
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
    if (!HasDisplay())
    {
      std::printf("pictures skipped: no X display (run under xvfb-run -a for the renders)\n");
    }
    else
    {
      RenderSettings settings;
      settings.Array = "pressure";
      settings.Mode = "both";
      Render(grid, settings, outDir + "/channel.png");
      const std::string flowPicture = outDir + "/channel-flow.png";
      const double s = RenderFlow(grid, settings, flowPicture);
      std::printf("wrote %s (mid-plane speed, streamlines traced with vtkMatrixTreeLocator, "
                  "surface ray cast, %.3f s)\n",
        flowPicture.c_str(), s);
    }
  }
  return 0;
}
