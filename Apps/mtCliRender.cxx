#include "mtCliRender.h"

#include "mtCliSupport.h"

#include "vtkAbstractMapper.h"
#include "vtkAbstractVolumeMapper.h"
#include "vtkActor.h"
#include "vtkAppendPolyData.h"
#include "vtkCamera.h"
#include "vtkCellLocatorInterpolatedVelocityField.h"
#include "vtkColorTransferFunction.h"
#include "vtkCutter.h"
#include "vtkCylinderSource.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDoubleArray.h"
#include "vtkLineSource.h"
#include "vtkLookupTable.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeSurfaceRayCastMapper.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMatrixTreeVolumeRayCastMapper.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkRendererCollection.h"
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
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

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
  vtkMapper* mapper, const mtRenderSettings& settings, double specular, double power)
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

// Renders the window once, checks the mapper, writes the PNG; returns the seconds of the frame.
double RenderAndWrite(
  vtkRenderWindow* window, vtkAbstractMapper* mapper, const char* failure, const std::string& file)
{
  const auto start = Clock::now();
  window->Render();
  const double seconds = Since(start);
  if (mapper->GetErrorCode() != 0)
  {
    throw mtCliError{ 1, failure };
  }
  mtWritePng(window, file);
  return seconds;
}

// A renderer with one volume of `mapper` and `property`, in an offscreen window of the settings'
// size.
vtkSmartPointer<vtkRenderWindow> VolumeWindow(
  vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* property, const mtRenderSettings& settings)
{
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.05, 0.05, 0.08);
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(settings.Width, settings.Height);
  window->AddRenderer(renderer);
  return window;
}

// Returns the seconds of the frame.
double RenderSurface(vtkDataSet* data, const mtRenderSettings& settings, const std::string& file)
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
  return RenderAndWrite(window, mapper, "surface rendering failed", file);
}

double RenderVolume(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file)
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
  vtkSmartPointer<vtkRenderWindow> window = VolumeWindow(mapper, property, settings);
  vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer();
  StandardView(renderer);
  return RenderAndWrite(window, mapper, "volume rendering failed", file);
}

// A shallow copy of the grid with the point array "speed", |velocity|.
vtkSmartPointer<vtkUnstructuredGrid> WithSpeed(vtkUnstructuredGrid* grid)
{
  vtkDataArray* velocity = grid->GetPointData()->GetArray("velocity");
  if (!velocity || velocity->GetNumberOfComponents() != 3)
  {
    throw mtCliError{ 1, "the flow pictures need a 3-component point array \"velocity\"" };
  }
  auto flow = vtkSmartPointer<vtkUnstructuredGrid>::New();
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
  return flow;
}

// The polydata's point data replaced by a NaN "speed": the lookup table's neutral NaN color.
void PaintNeutral(vtkPolyData* data)
{
  vtkNew<vtkDoubleArray> none;
  none->SetName("speed");
  none->SetNumberOfTuples(data->GetNumberOfPoints());
  none->Fill(std::nan(""));
  data->GetPointData()->Initialize();
  data->GetPointData()->AddArray(none);
}

std::string Suffixed(const std::string& file, const std::string& suffix)
{
  const std::string base = vtksys::SystemTools::GetFilenameWithoutLastExtension(file);
  const std::string dir = vtksys::SystemTools::GetFilenamePath(file);
  return (dir.empty() ? "" : dir + "/") + base + suffix + ".png";
}

} // namespace

bool mtHasDisplay()
{
  const char* display = std::getenv("DISPLAY");
  return display && *display;
}

// The channel as a CFD user looks at it: the mid-height plane colored by speed, the cylinder,
// and streamlines seeded upstream, traced through our locator (vtkStreamTracer with a
// vtkCellLocatorInterpolatedVelocityField whose prototype is a vtkMatrixTreeLocator), all ray
// traced by our surface mapper. Returns the seconds of the frame.
double mtRenderFlow(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file)
{
  vtkSmartPointer<vtkUnstructuredGrid> flow = WithSpeed(grid);
  vtkDataArray* speed = flow->GetPointData()->GetArray("speed");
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
  PaintNeutral(lines);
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
  PaintNeutral(wall);
  vtkNew<vtkAppendPolyData> scene;
  scene->AddInputConnection(cutter->GetOutputPort());
  scene->AddInputConnection(tubes->GetOutputPort());
  scene->AddInputData(wall);
  if (settings.TreeLayer)
  {
    // The tree: its leaves' boxes cut by a plane just above the slice (off the node planes, which
    // the mid-plane may be one of), as thin tubes in the neutral color.
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(flow);
    locator->BuildLocator();
    vtkNew<vtkPolyData> leaves;
    locator->GenerateRepresentation(-1, leaves);
    vtkNew<vtkPlane> above;
    above->SetOrigin(0.0, 0.0, midZ + 0.01 * (bounds[5] - bounds[4]));
    above->SetNormal(0.0, 0.0, 1.0);
    vtkNew<vtkCutter> outlines;
    outlines->SetInputData(leaves);
    outlines->SetCutFunction(above);
    outlines->Update();
    vtkNew<vtkPolyData> edges;
    edges->ShallowCopy(outlines->GetOutput());
    PaintNeutral(edges);
    vtkNew<vtkTubeFilter> treeTubes;
    treeTubes->SetInputData(edges);
    treeTubes->SetRadius(0.0015 * (bounds[3] - bounds[2]));
    treeTubes->SetNumberOfSides(4);
    scene->AddInputConnection(treeTubes->GetOutputPort());
  }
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
  return RenderAndWrite(window, mapper, "rendering the flow picture failed", file);
}

void mtRender(vtkDataSet* data, const mtRenderSettings& settings, const std::string& file)
{
  if (!mtHasDisplay())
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

double mtRenderSpeedVolume(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file)
{
  vtkSmartPointer<vtkUnstructuredGrid> flow = WithSpeed(grid);
  // In units of the free stream (1 in the channel): the free stream is clear; the slow flow
  // (the stagnation regions before and behind the cylinder, and the no-slip layer on its wall)
  // shows in blues, the fast flow past its sides in oranges and reds.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.05, 0.15, 0.70);
  color->AddRGBPoint(0.6, 0.15, 0.60, 0.95);
  color->AddRGBPoint(1.0, 0.90, 0.90, 0.90);
  color->AddRGBPoint(1.4, 1.00, 0.60, 0.10);
  color->AddRGBPoint(2.0, 0.80, 0.05, 0.05);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.9);
  opacity->AddPoint(0.5, 0.6);
  opacity->AddPoint(0.85, 0.08);
  opacity->AddPoint(0.95, 0.0);
  opacity->AddPoint(1.05, 0.0);
  opacity->AddPoint(1.2, 0.08);
  opacity->AddPoint(1.5, 0.5);
  opacity->AddPoint(2.0, 0.9);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.5);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> mapper;
  mapper->SetInputData(flow);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray("speed");
  vtkSmartPointer<vtkRenderWindow> window = VolumeWindow(mapper, property, settings);
  vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer();
  // From above the cylinder (its axis through (5, 4) along z), tilted toward the lower wall:
  // the flow runs from left to right.
  double center[3];
  vtkMatrixTreeTetSceneSource::GetCylinderCenter(center);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(center[0] + 0.8, center[1], center[2]);
  camera->SetPosition(center[0] + 0.8, center[1] - 2.0, center[2] + 10.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  return RenderAndWrite(window, mapper, "volume rendering the speed failed", file);
}
