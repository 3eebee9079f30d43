// The two ray-cast mappers inside VTK render windows (Release, under xvfb-run): regression
// images against committed baselines; the surface mapper's silhouette, depth and colors
// against VTK's OpenGL rendering of the same polydata; depth-correct compositing with OpenGL
// actors; the exact volume mode against vtkUnstructuredGridVolumeRayCastMapper (Bunyk, with
// VTK's linear ray integrator) within a stated RMSE and the fixed-step mode converging to it;
// rebuilds only on change; clear errors; progress and abort.
#include "mtImageComparison.h"
#include "mtImageMeasures.h"
#include "mtTestSupport.h"

#include "vtkActor.h"
#include "vtkAppendFilter.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCubeSource.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHexahedron.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkMath.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeRayCastImageFilter.h"
#include "vtkMatrixTreeSurfaceRayCastMapper.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMatrixTreeVolumeRayCastMapper.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkPolyDataNormals.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
constexpr int Width = 320, Height = 240;

struct Window
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> RenderWindow;
  Window()
  {
    this->RenderWindow->SetOffScreenRendering(1);
    this->RenderWindow->SetMultiSamples(0);
    this->RenderWindow->SetSize(Width, Height);
    this->RenderWindow->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0.0, 0.0, 0.0);
  }
  std::vector<float> Depth()
  {
    std::vector<float> z(Width * Height);
    this->RenderWindow->GetZbufferData(0, 0, Width - 1, Height - 1, z.data());
    return z;
  }
  std::vector<float> Rgb()
  {
    vtkNew<vtkFloatArray> pixels;
    this->RenderWindow->GetRGBAPixelData(0, 0, Width - 1, Height - 1, 0, pixels);
    std::vector<float> rgb(3 * Width * Height);
    for (int k = 0; k < Width * Height; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        rgb[3 * k + c] = pixels->GetValue(4 * k + c);
      }
    }
    return rgb;
  }
};

vtkSmartPointer<vtkPolyData> Torus(vtkIdType triangles)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetSceneToNonConvex();
  source->SetTargetNumberOfCells(triangles);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(source->GetOutputPort());
  normals->SplittingOff();
  normals->Update();
  vtkSmartPointer<vtkPolyData> surface = normals->GetOutput();
  // A point scalar to color by: the height.
  vtkNew<vtkDoubleArray> height;
  height->SetName("height");
  for (vtkIdType p = 0; p < surface->GetNumberOfPoints(); ++p)
  {
    height->InsertNextValue(surface->GetPoint(p)[2]);
  }
  surface->GetPointData()->SetScalars(height);
  return surface;
}

void ObliqueView(vtkRenderer* renderer, bool parallel)
{
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Elevation(35.0);
  camera->Azimuth(25.0);
  camera->SetParallelProjection(parallel);
  renderer->ResetCamera();
  camera->Zoom(1.3);
  renderer->ResetCameraClippingRange();
}

using mt::test::Covered;
using mt::test::Rmse;

// Coverage and depth agreement of two depth buffers of one view (1 = every pixel agrees).
struct Agreement
{
  double Silhouette = 0;
  double Depth = 0;
};

Agreement Compare(
  vtkCamera* camera, const std::vector<float>& a, const std::vector<float>& b, double tolerance)
{
  const mt::test::DepthImageDifference d = mt::test::CompareDepthImages(camera, a, b, tolerance);
  Agreement r;
  r.Silhouette = 1.0 - d.Silhouette;
  r.Depth = d.BothCovered ? 1.0 - d.Depth : 0.0; // nothing covered in both agrees on nothing
  return r;
}

// Keeps a picture of the window in the test output directory, for looking at a failure.
void Save(vtkRenderWindow* window, const std::string& name)
{
  mtImageComparison::WriteWindow(window, mt::test::OutputDirectory() + "/" + name);
}

vtkNew<mtImageComparison> Comparison(const std::string& baseline)
{
  vtkNew<mtImageComparison> comparison;
  comparison->SetBaselineFileName((mt::test::BaselineDirectory() + "/" + baseline).c_str());
  comparison->SetOutputDirectory(mt::test::OutputDirectory().c_str());
  return comparison;
}

// Counts the errors an object reports.
struct ErrorCounter
{
  vtkNew<vtkCallbackCommand> Command;
  int Count = 0;
  ErrorCounter(vtkObject* object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* self, void*)
      { ++static_cast<ErrorCounter*>(self)->Count; });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};
} // namespace

//------------------------------------------------------------------------------
// Surface mapper.
TEST(SurfaceRayCastMapper, SilhouetteAndDepthAgreeWithOpenGL)
{
  auto torus = Torus(40000);
  for (bool parallel : { false, true })
  {
    Window window;
    vtkNew<vtkPolyDataMapper> glMapper;
    glMapper->SetInputData(torus);
    vtkNew<vtkActor> actor;
    actor->SetMapper(glMapper);
    window.Renderer->AddActor(actor);
    ObliqueView(window.Renderer, parallel);
    window.RenderWindow->Render();
    const std::vector<float> glDepth = window.Depth();

    vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
    ours->SetInputData(torus);
    actor->SetMapper(ours);
    window.RenderWindow->Render();
    const std::vector<float> ourDepth = window.Depth();

    double bounds[6];
    torus->GetBounds(bounds);
    const double size = bounds[1] - bounds[0];
    const Agreement agreement =
      Compare(window.Renderer->GetActiveCamera(), glDepth, ourDepth, 1e-3 * size);
    EXPECT_GE(agreement.Silhouette, 0.99) << (parallel ? "parallel" : "perspective");
    EXPECT_GE(agreement.Depth, 0.99) << (parallel ? "parallel" : "perspective");
    EXPECT_GT(ours->GetLastNumberOfHits(), Width * Height / 10);
    EXPECT_EQ(ours->GetLastNumberOfRays(), Width * Height);
    std::printf(
      "[ figures  ] %s: silhouette agreement %.4f, depth agreement %.4f (tolerance %.2g), "
      "trace %.3f s on %s\n",
      parallel ? "parallel" : "perspective", agreement.Silhouette, agreement.Depth, 1e-3 * size,
      ours->GetLastTraceSeconds(), ours->GetLastBackendUsed());
  }
}

TEST(SurfaceRayCastMapper, UnlitScalarColorsAgreeWithOpenGL)
{
  // Lighting off: the pixel is the lookup table's color of the interpolated scalar.
  auto torus = Torus(40000);
  for (bool cellScalars : { false, true })
  {
    Window window;
    vtkNew<vtkPolyDataMapper> glMapper;
    glMapper->SetInputData(torus);
    vtkNew<vtkActor> actor;
    actor->GetProperty()->LightingOff();
    actor->SetMapper(glMapper);
    window.Renderer->AddActor(actor);
    ObliqueView(window.Renderer, false);
    vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
    ours->SetInputData(torus);
    for (vtkMapper* m : { static_cast<vtkMapper*>(glMapper), static_cast<vtkMapper*>(ours) })
    {
      m->SetScalarRange(torus->GetPointData()->GetScalars()->GetRange());
      if (cellScalars)
      {
        m->SetScalarModeToUseCellFieldData();
        m->SelectColorArray("cellHeight");
      }
    }
    if (cellScalars)
    {
      vtkNew<vtkDoubleArray> cellHeight;
      cellHeight->SetName("cellHeight");
      for (vtkIdType c = 0; c < torus->GetNumberOfCells(); ++c)
      {
        double b[6];
        torus->GetCellBounds(c, b);
        cellHeight->InsertNextValue(0.5 * (b[4] + b[5]));
      }
      torus->GetCellData()->AddArray(cellHeight);
    }
    window.RenderWindow->Render();
    const std::vector<float> glRgb = window.Rgb();
    const std::vector<float> glDepth = window.Depth();
    actor->SetMapper(ours);
    window.RenderWindow->Render();
    const std::vector<float> ourRgb = window.Rgb();
    const std::vector<float> ourDepth = window.Depth();
    long long both = 0, close = 0;
    for (int k = 0; k < Width * Height; ++k)
    {
      if (!Covered(glDepth[k]) || !Covered(ourDepth[k]))
      {
        continue;
      }
      ++both;
      double worst = 0;
      for (int c = 0; c < 3; ++c)
      {
        worst = std::max<double>(worst, std::abs(glRgb[3 * k + c] - ourRgb[3 * k + c]));
      }
      close += worst <= 4.0 / 255.0;
    }
    ASSERT_GT(both, 1000);
    EXPECT_GE(static_cast<double>(close) / both, 0.97)
      << (cellScalars ? "cell" : "point") << " scalars";
    std::printf("[ figures  ] %s scalars: %.4f of pixels within 4/255 of OpenGL's color\n",
      cellScalars ? "cell" : "point", static_cast<double>(close) / both);
  }
}

TEST(SurfaceRayCastMapper, CompositesWithOpenGLActorsByDepth)
{
  // A ray-traced sphere and an OpenGL cube that cuts through it: the depth buffer of the mixed
  // scene equals that of the all-OpenGL scene.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(128);
  sphere->SetPhiResolution(64);
  sphere->Update();
  vtkNew<vtkCubeSource> cube;
  cube->SetCenter(0.3, 0.2, 0.25);
  cube->SetXLength(0.6);
  cube->SetYLength(0.5);
  cube->SetZLength(0.5);
  Window window;
  vtkNew<vtkPolyDataMapper> cubeMapper, sphereGL;
  cubeMapper->SetInputConnection(cube->GetOutputPort());
  sphereGL->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> cubeActor, sphereActor;
  cubeActor->SetMapper(cubeMapper);
  cubeActor->GetProperty()->SetColor(1, 0, 0);
  sphereActor->SetMapper(sphereGL);
  window.Renderer->AddActor(cubeActor);
  window.Renderer->AddActor(sphereActor);
  ObliqueView(window.Renderer, false);
  window.RenderWindow->Render();
  const std::vector<float> allGL = window.Depth();
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
  ours->SetInputConnection(sphere->GetOutputPort());
  sphereActor->SetMapper(ours);
  window.RenderWindow->Render();
  const std::vector<float> mixed = window.Depth();
  const Agreement agreement = Compare(window.Renderer->GetActiveCamera(), allGL, mixed, 1e-3);
  EXPECT_GE(agreement.Silhouette, 0.99);
  EXPECT_GE(agreement.Depth, 0.99);
  // The cube is in front of the sphere somewhere and behind it elsewhere: both show.
  const std::vector<float> rgb = window.Rgb();
  long long red = 0, other = 0;
  for (int k = 0; k < Width * Height; ++k)
  {
    if (!Covered(mixed[k]))
    {
      continue;
    }
    const bool isRed = rgb[3 * k] > 0.2 && rgb[3 * k + 1] < 0.05 && rgb[3 * k + 2] < 0.05;
    red += isRed;
    other += !isRed;
  }
  EXPECT_GT(red, 500);
  EXPECT_GT(other, 500);
}

TEST(SurfaceRayCastMapper, RegressionImageWithShadowsAndOcclusion)
{
  auto torus = Torus(40000);
  Window window;
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
  ours->SetInputData(torus);
  ours->SetScalarRange(torus->GetPointData()->GetScalars()->GetRange());
  ours->ShadowsOn();
  ours->AmbientOcclusionOn();
  ours->SetAmbientOcclusionSamples(16);
  ours->SetAmbientOcclusionRadius(0.25);
  vtkNew<vtkActor> actor;
  actor->SetMapper(ours);
  actor->GetProperty()->SetAmbient(0.2);
  actor->GetProperty()->SetSpecular(0.4);
  actor->GetProperty()->SetSpecularPower(30);
  window.Renderer->AddActor(actor);
  vtkNew<vtkLight> light;
  light->SetLightTypeToSceneLight();
  // Low from the side: the near half of the ring shadows the far half.
  double tb[6];
  torus->GetBounds(tb);
  const double c[3] = { 0.5 * (tb[0] + tb[1]), 0.5 * (tb[2] + tb[3]), 0.5 * (tb[4] + tb[5]) };
  light->SetFocalPoint(c[0], c[1], c[2]);
  light->SetPosition(
    c[0] + 3.0 * (tb[1] - tb[0]), c[1] + 0.5 * (tb[3] - tb[2]), c[2] + 0.6 * (tb[5] - tb[4]));
  window.Renderer->AddLight(light);
  ObliqueView(window.Renderer, false);
  window.RenderWindow->Render();
  auto comparison = Comparison("SurfaceRayCastTorus.png");
  EXPECT_TRUE(comparison->CompareWindow(window.RenderWindow)) << comparison->GetLastMessage();

  // Shadows and occlusion darken: the mean brightness is below the plain rendering's.
  const std::vector<float> shaded = window.Rgb();
  ours->ShadowsOff();
  ours->AmbientOcclusionOff();
  window.RenderWindow->Render();
  const std::vector<float> plain = window.Rgb();
  double a = 0, b = 0;
  for (std::size_t k = 0; k < shaded.size(); ++k)
  {
    a += shaded[k];
    b += plain[k];
  }
  long long brighter = 0;
  for (std::size_t k = 0; k < shaded.size(); ++k)
  {
    brighter += shaded[k] > plain[k] + 1e-6f;
  }
  EXPECT_EQ(0, brighter) << "shadows and occlusion only take light away";
  EXPECT_LT(a, 0.97 * b);
}

TEST(SurfaceRayCastMapper, RebuildsOnlyWhenTheInputChanges)
{
  auto torus = Torus(20000);
  Window window;
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
  ours->SetInputData(torus);
  vtkNew<vtkActor> actor;
  actor->SetMapper(ours);
  window.Renderer->AddActor(actor);
  ObliqueView(window.Renderer, false);
  window.RenderWindow->Render();
  EXPECT_EQ(1, ours->GetNumberOfBuilds());
  window.Renderer->GetActiveCamera()->Azimuth(10);
  window.RenderWindow->Render();
  window.RenderWindow->Render();
  EXPECT_EQ(1, ours->GetNumberOfBuilds());
  EXPECT_EQ(0.0, ours->GetLastBuildSeconds());
  // Deform: same triangles, moved points.
  for (int frame = 0; frame < 2; ++frame)
  {
    vtkPoints* points = torus->GetPoints();
    for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
    {
      double x[3];
      points->GetPoint(p, x);
      x[2] *= 1.05;
      points->SetPoint(p, x);
    }
    points->Modified();
    window.RenderWindow->Render();
    EXPECT_EQ(2 + frame, ours->GetNumberOfBuilds());
    EXPECT_GT(ours->GetLastBuildSeconds(), 0.0);
  }
}

TEST(SurfaceRayCastMapper, ReportsProgressAndHonoursAbort)
{
  auto torus = Torus(20000);
  Window window;
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
  ours->SetInputData(torus);
  vtkNew<vtkActor> actor;
  actor->SetMapper(ours);
  window.Renderer->AddActor(actor);
  ObliqueView(window.Renderer, false);
  std::vector<double> progress;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](vtkObject*, unsigned long, void* data, void* call)
    { static_cast<std::vector<double>*>(data)->push_back(*static_cast<double*>(call)); });
  ours->AddObserver(vtkCommand::ProgressEvent, onProgress);
  window.RenderWindow->Render();
  ASSERT_GE(progress.size(), 3u);
  EXPECT_DOUBLE_EQ(1.0, progress.back());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  // Abort: with the render window's abort flag raised (what an AbortCheckEvent observer
  // does), the frame stops between bands of rows and nothing is drawn.
  std::vector<float> rgba, depth;
  int w = 0, h = 0;
  EXPECT_TRUE(ours->TraceImage(window.Renderer, actor, rgba, depth, w, h));
  window.RenderWindow->SetAbortRender(1);
  EXPECT_FALSE(ours->TraceImage(window.Renderer, actor, rgba, depth, w, h));
  window.RenderWindow->SetAbortRender(0);
}

//------------------------------------------------------------------------------
// Volume mapper.
namespace
{
struct VolumeScene
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkVolume> Volume;
  Window View;

  explicit VolumeScene(vtkIdType cells, int scene = vtkMatrixTreeTetSceneSource::UNIT_CUBE)
  {
    vtkNew<vtkMatrixTreeTetSceneSource> source;
    source->SetScene(scene);
    source->SetTargetNumberOfCells(cells);
    source->Update();
    this->Grid = source->GetOutput();
    // A smooth point scalar: distance from a corner.
    vtkNew<vtkDoubleArray> field;
    field->SetName("field");
    double b[6];
    this->Grid->GetBounds(b);
    vtkDataArray* pressure = this->Grid->GetPointData()->GetArray("pressure");
    double range[2] = { 0, 1 };
    if (scene == vtkMatrixTreeTetSceneSource::CHANNEL && pressure)
    {
      pressure->GetRange(range);
    }
    for (vtkIdType p = 0; p < this->Grid->GetNumberOfPoints(); ++p)
    {
      if (scene == vtkMatrixTreeTetSceneSource::CHANNEL && pressure)
      {
        // The channel: its pressure, scaled to [0, 1].
        field->InsertNextValue((pressure->GetComponent(p, 0) - range[0]) / (range[1] - range[0]));
        continue;
      }
      const double* x = this->Grid->GetPoint(p);
      const double u = (x[0] - b[0]) / (b[1] - b[0]), v = (x[1] - b[2]) / (b[3] - b[2]),
                   w = (x[2] - b[4]) / (b[5] - b[4]);
      field->InsertNextValue(std::sqrt(u * u + v * v + w * w) / std::sqrt(3.0));
    }
    this->Grid->GetPointData()->SetScalars(field);
    // Opacity nodes at color nodes: VTK's vtkUnstructuredGridLinearRayIntegrator splits a
    // segment at the color function's nodes and the scalar range only (its loop over the
    // opacity nodes stops at the first), so an opacity node between color nodes would be
    // smoothed away in the reference (measured: RMSE 0.045 with one, 0.0025 without).
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0.0, 0.1, 0.2, 1.0);
    color->AddRGBPoint(0.4, 0.2, 1.0, 0.3);
    color->AddRGBPoint(0.7, 0.6, 0.6, 0.2);
    color->AddRGBPoint(1.0, 1.0, 0.3, 0.1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(0.4, 0.5);
    opacity->AddPoint(0.7, 0.1);
    opacity->AddPoint(1.0, 0.8);
    this->Property->SetColor(color);
    this->Property->SetScalarOpacity(opacity);
    this->Property->SetScalarOpacityUnitDistance(
      scene == vtkMatrixTreeTetSceneSource::CHANNEL ? 0.05 * (b[1] - b[0]) : 0.5 * (b[1] - b[0]));
    this->Property->ShadeOff();
    this->Property->SetInterpolationTypeToLinear();
    this->Volume->SetProperty(this->Property);
    this->View.Renderer->AddVolume(this->Volume);
  }

  void Look()
  {
    this->View.Renderer->ResetCamera();
    vtkCamera* camera = this->View.Renderer->GetActiveCamera();
    camera->Elevation(30.0);
    camera->Azimuth(40.0);
    this->View.Renderer->ResetCamera();
    this->View.Renderer->ResetCameraClippingRange();
  }
};

} // namespace

// Known quirk of the reference, not of our mapper: in one process, after other rendering tests
// (e.g. --gtest_filter with SurfaceRayCastMapper.SilhouetteAndDepthAgreeWithOpenGL first and
// --gtest_repeat), VTK 9.1's Bunyk mapper sometimes draws its image about 1.3x larger (mean pixel
// 0.068 instead of 0.051) while our image still matches its baseline. ctest runs every test in
// its own process, where this test has always measured RMSE 0.00217.
// Both mappers' locators take the prototype's settings (the volume mapper took only the backend
// before); a structure setting rebuilds at the next frame, the same picture.
TEST(RayCastMappers, LocatorPrototypeSettingsReachTheirLocators)
{
  auto torus = Torus(5000);
  Window window;
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> surface;
  surface->SetInputData(torus);
  vtkNew<vtkActor> actor;
  actor->SetMapper(surface);
  window.Renderer->AddActor(actor);
  ObliqueView(window.Renderer, false);
  window.RenderWindow->Render();
  const vtkIdType hits = surface->GetLastNumberOfHits();
  ASSERT_GT(hits, 0);
  EXPECT_EQ(1, surface->GetNumberOfBuilds());
  surface->GetLocatorPrototype()->SetTreeTypeToGeneralKdTree();
  surface->GetLocatorPrototype()->SetPrecisionToFloat64();
  window.RenderWindow->Render();
  EXPECT_EQ(2, surface->GetNumberOfBuilds());
  EXPECT_EQ(vtkMatrixTreeLocator::GENERAL_KD_TREE, surface->GetLocator()->GetTreeType());
  EXPECT_EQ(vtkMatrixTreeLocator::FLOAT64, surface->GetLocator()->GetPrecision());
  EXPECT_EQ(hits, surface->GetLastNumberOfHits());

  VolumeScene scene(5000);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> volume;
  volume->SetInputData(scene.Grid);
  volume->GetLocatorPrototype()->SetTreeTypeToKdTree();
  volume->GetLocatorPrototype()->SetLeafBudget(8);
  scene.Volume->SetMapper(volume);
  scene.Look();
  scene.View.RenderWindow->Render();
  EXPECT_EQ(vtkMatrixTreeLocator::KD_TREE, volume->GetLocator()->GetTreeType());
  EXPECT_EQ(8, volume->GetLocator()->GetLeafBudget());
}

TEST(VolumeRayCastMapper, ExactModeAgreesWithBunykAndFixedStepConverges)
{
  VolumeScene scene(20000);
  vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
  bunyk->SetInputData(scene.Grid);
  bunyk->SetImageSampleDistance(1.0);
  bunyk->AutoAdjustSampleDistancesOff();
  vtkNew<vtkUnstructuredGridLinearRayIntegrator> linear;
  bunyk->SetRayIntegrator(linear);
  scene.Volume->SetMapper(bunyk);
  scene.Look();
  scene.View.RenderWindow->Render();
  const std::vector<float> reference = scene.View.Rgb();
  Save(scene.View.RenderWindow, "VolumeBunykReference.png");

  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(scene.Grid);
  scene.Volume->SetMapper(ours);
  scene.View.RenderWindow->Render();
  const std::vector<float> exact = scene.View.Rgb();
  Save(scene.View.RenderWindow, "VolumeExactSegments.png");
  const double rmse = Rmse(exact, reference);
  double mean = 0;
  for (float v : reference)
  {
    mean += v;
  }
  mean /= reference.size();
  ASSERT_GT(mean, 0.02) << "the reference image is empty";
  EXPECT_LT(rmse, 0.005) << "exact segments against Bunyk (linear integrator)";
  EXPECT_EQ(0, ours->GetLastNumberOfLostRays());
  std::printf(
    "[ figures  ] exact vs Bunyk RMSE %.5f (mean pixel %.3f), %lld segments, trace %.3f s\n", rmse,
    mean, static_cast<long long>(ours->GetLastNumberOfSegments()), ours->GetLastTraceSeconds());
  auto comparison = Comparison("VolumeRayCastExact.png");
  EXPECT_TRUE(comparison->CompareWindow(scene.View.RenderWindow)) << comparison->GetLastMessage();

  // Fixed steps converge to the exact image: the error shrinks at every halving.
  ours->SetIntegrationModeToFixedStep();
  double b[6];
  scene.Grid->GetBounds(b);
  double previous = VTK_DOUBLE_MAX;
  for (int k = 0; k < 4; ++k)
  {
    const double step = 0.1 * (b[1] - b[0]) / (1 << k);
    ours->SetStepSize(step);
    scene.View.RenderWindow->Render();
    const double error = Rmse(scene.View.Rgb(), exact);
    std::printf("[ figures  ] fixed step %.5f: RMSE to exact %.6f\n", step, error);
    EXPECT_LT(error, previous) << "step " << step;
    previous = error;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(VolumeRayCastMapper, RegressionImageOfTheChannelWithCellScalarsAndMIP)
{
  VolumeScene scene(30000, vtkMatrixTreeTetSceneSource::CHANNEL);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(scene.Grid);
  scene.Volume->SetMapper(ours);
  scene.Look();
  scene.View.RenderWindow->Render();
  EXPECT_EQ(0, ours->GetLastNumberOfLostRays());
  auto comparison = Comparison("VolumeRayCastChannel.png");
  EXPECT_TRUE(comparison->CompareWindow(scene.View.RenderWindow)) << comparison->GetLastMessage();

  // Maximum intensity: every covered pixel is the color of the largest scalar on its ray, so
  // no pixel is brighter than the brightest transfer-function color at full opacity.
  ours->SetBlendModeToMaximumIntensity();
  scene.View.RenderWindow->Render();
  const std::vector<float> mip = scene.View.Rgb();
  float brightest = 0;
  for (float v : mip)
  {
    brightest = std::max(brightest, v);
  }
  EXPECT_GT(brightest, 0.1f);
  EXPECT_LE(brightest, 1.0f);

  // Cell scalars: the mean of the cell's points.
  vtkNew<vtkDoubleArray> cellField;
  cellField->SetName("cellField");
  vtkDataArray* field = scene.Grid->GetPointData()->GetScalars();
  for (vtkIdType c = 0; c < scene.Grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* pts;
    scene.Grid->GetCellPoints(c, n, pts);
    double sum = 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      sum += field->GetComponent(pts[k], 0);
    }
    cellField->InsertNextValue(sum / n);
  }
  scene.Grid->GetCellData()->SetScalars(cellField);
  ours->SetBlendModeToComposite();
  ours->SetScalarModeToUseCellData();
  scene.View.RenderWindow->Render();
  const std::vector<float> cells = scene.View.Rgb();
  ours->SetScalarModeToUsePointData();
  scene.View.RenderWindow->Render();
  const std::vector<float> points = scene.View.Rgb();
  const double difference = Rmse(cells, points);
  EXPECT_GT(difference, 0.0);  // they differ ...
  EXPECT_LT(difference, 0.05); // ... by the piecewise-constant approximation only
}

TEST(VolumeRayCastMapper, StopsAtOpaqueGeometry)
{
  VolumeScene scene(20000);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(scene.Grid);
  scene.Volume->SetMapper(ours);
  scene.Look();
  scene.View.RenderWindow->Render();
  const std::vector<float> alone = scene.View.Rgb();
  // An opaque black plate in front of half of the volume hides it there.
  vtkNew<vtkCubeSource> plate;
  double b[6];
  scene.Grid->GetBounds(b);
  vtkCamera* camera = scene.View.Renderer->GetActiveCamera();
  double eye[3], focal[3];
  camera->GetPosition(eye);
  camera->GetFocalPoint(focal);
  plate->SetCenter(
    0.4 * eye[0] + 0.6 * focal[0], 0.4 * eye[1] + 0.6 * focal[1], 0.4 * eye[2] + 0.6 * focal[2]);
  plate->SetXLength(0.3 * (b[1] - b[0]));
  plate->SetYLength(0.3 * (b[3] - b[2]));
  plate->SetZLength(0.3 * (b[5] - b[4]));
  vtkNew<vtkPolyDataMapper> plateMapper;
  plateMapper->SetInputConnection(plate->GetOutputPort());
  vtkNew<vtkActor> plateActor;
  plateActor->SetMapper(plateMapper);
  plateActor->GetProperty()->SetColor(0, 0, 0);
  plateActor->GetProperty()->SetAmbient(0);
  plateActor->GetProperty()->SetDiffuse(0);
  plateActor->GetProperty()->SetSpecular(0);
  scene.View.Renderer->AddActor(plateActor);
  scene.View.RenderWindow->Render();
  const std::vector<float> depth = scene.View.Depth();
  const std::vector<float> hidden = scene.View.Rgb();
  long long plateWithVolume = 0, covered = 0;
  for (int k = 0; k < Width * Height; ++k)
  {
    if (Covered(depth[k]) && alone[3 * k] + alone[3 * k + 1] + alone[3 * k + 2] > 0.05f)
    {
      ++covered;
      plateWithVolume += hidden[3 * k] + hidden[3 * k + 1] + hidden[3 * k + 2] > 0.01f;
    }
  }
  ASSERT_GT(covered, 500);
  EXPECT_EQ(0, plateWithVolume) << "volume drawn over opaque geometry in front of it";
}

TEST(VolumeRayCastMapper, DeformingMeshRebuildsTheTreeButNotTheAdjacency)
{
  VolumeScene scene(10000);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(scene.Grid);
  scene.Volume->SetMapper(ours);
  scene.Look();
  scene.View.RenderWindow->Render();
  scene.View.RenderWindow->Render();
  EXPECT_EQ(1, ours->GetNumberOfBuilds());
  EXPECT_EQ(1, ours->GetNumberOfTopologyBuilds());
  vtkPoints* points = scene.Grid->GetPoints();
  for (int frame = 0; frame < 2; ++frame)
  {
    for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
    {
      double x[3];
      points->GetPoint(p, x);
      x[0] += 0.05 * x[2];
      points->SetPoint(p, x);
    }
    points->Modified();
    scene.View.RenderWindow->Render();
    EXPECT_EQ(2 + frame, ours->GetNumberOfBuilds());
    EXPECT_EQ(1, ours->GetNumberOfTopologyBuilds());
    EXPECT_GT(ours->GetLastBuildSeconds(), 0.0);
  }
}

TEST(VolumeRayCastMapper, RejectsNonLinearCellsClearly)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 10; ++k)
  {
    points->InsertNextPoint(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  }
  grid->SetPoints(points);
  const vtkIdType quadratic[10] = { 0, 1, 2, 4, 3, 5, 6, 7, 8, 9 };
  grid->InsertNextCell(VTK_QUADRATIC_TETRA, 10, quadratic);
  vtkNew<vtkDoubleArray> s;
  s->SetNumberOfTuples(10);
  s->Fill(0.5);
  grid->GetPointData()->SetScalars(s);
  Window window;
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(grid);
  ErrorCounter errors(ours);
  vtkNew<vtkVolume> volume;
  vtkNew<vtkVolumeProperty> property;
  volume->SetProperty(property);
  volume->SetMapper(ours);
  window.Renderer->AddVolume(volume);
  window.Renderer->ResetCamera();
  window.RenderWindow->Render();
  EXPECT_GE(errors.Count, 1);
  const std::vector<float> rgb = window.Rgb();
  for (float v : rgb)
  {
    ASSERT_EQ(0.0f, v) << "something was drawn for a rejected input";
  }
}

// Mixed cells: a grid of voxels and the same grid of hexahedra render, with a linear scalar field
// and exact segments, as VTK's own tetrahedralization of it (vtkDataSetTriangleFilter, other
// diagonals: a linear field is linear in any tetrahedron, so only rounding differs).
TEST(VolumeRayCastMapper, HexahedraAndVoxelsRenderAsTheirTetrahedra)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(7, 6, 5);
  image->SetSpacing(0.5, 0.6, 0.7);
  vtkNew<vtkDoubleArray> field;
  for (vtkIdType p = 0; p < image->GetNumberOfPoints(); ++p)
  {
    const double* x = image->GetPoint(p);
    field->InsertNextValue(0.1 + 0.2 * x[0] + 0.15 * x[1] + 0.2 * x[2]);
  }
  image->GetPointData()->SetScalars(field);
  vtkNew<vtkAppendFilter> voxels; // an unstructured grid of VTK_VOXEL cells
  voxels->SetInputData(image);
  voxels->Update();
  // The same cells as hexahedra (VTK's other point order).
  vtkNew<vtkUnstructuredGrid> hexahedra;
  hexahedra->SetPoints(voxels->GetOutput()->GetPoints());
  hexahedra->GetPointData()->ShallowCopy(voxels->GetOutput()->GetPointData());
  for (vtkIdType c = 0; c < voxels->GetOutput()->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* v;
    voxels->GetOutput()->GetCellPoints(c, n, v);
    const vtkIdType hex[8] = { v[0], v[1], v[3], v[2], v[4], v[5], v[7], v[6] };
    hexahedra->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  }
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize;
  tetrahedralize->SetInputData(image);
  tetrahedralize->Update();
  auto trace = [](vtkDataSet* grid, std::vector<float>& rgba)
  {
    Window window;
    vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
    ours->SetInputData(grid);
    ErrorCounter errors(ours);
    vtkNew<vtkVolume> volume;
    vtkNew<vtkVolumeProperty> property;
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0.0, 0.1, 0.2, 1.0);
    color->AddRGBPoint(1.5, 1.0, 0.3, 0.1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(1.5, 0.8);
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetScalarOpacityUnitDistance(1.0);
    property->ShadeOff();
    volume->SetProperty(property);
    volume->SetMapper(ours);
    window.Renderer->AddVolume(volume);
    window.Renderer->ResetCamera();
    window.Renderer->GetActiveCamera()->Elevation(25.0);
    window.Renderer->GetActiveCamera()->Azimuth(35.0);
    window.Renderer->ResetCamera();
    int w = 0, h = 0;
    EXPECT_TRUE(ours->TraceImage(window.Renderer, volume, {}, rgba, w, h));
    EXPECT_EQ(0, errors.Count);
  };
  std::vector<float> reference, fromVoxels, fromHexahedra;
  trace(tetrahedralize->GetOutput(), reference);
  trace(voxels->GetOutput(), fromVoxels);
  trace(hexahedra, fromHexahedra);
  ASSERT_EQ(reference.size(), fromVoxels.size());
  double mean = 0.0;
  for (float v : reference)
  {
    mean += v / reference.size();
  }
  EXPECT_GT(mean, 0.02) << "the volume is visible";
  EXPECT_LT(Rmse(reference, fromVoxels), 1e-5);
  EXPECT_LT(Rmse(reference, fromHexahedra), 1e-5);
}

// Bad connectivity (ids out of range, wrong cell sizes, short arrays): an error and the error
// code from both mappers, nothing drawn, no read out of bounds; a good input afterwards draws.
TEST(RayCastMappers, BadConnectivityIsAnErrorAndDrawsNothing)
{
  Window window; // one window for every case: fewer X resources
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> volumeMapper;
  ErrorCounter volumeErrors(volumeMapper);
  vtkNew<vtkVolume> volume;
  vtkNew<vtkVolumeProperty> property;
  volume->SetProperty(property);
  volume->SetMapper(volumeMapper);
  window.Renderer->AddVolume(volume);
  for (const auto& bad : mt::test::BadTetrahedralMeshes())
  {
    SCOPED_TRACE(bad.Name);
    volumeMapper->SetInputData(bad.Data);
    const int before = volumeErrors.Count;
    window.Renderer->ResetCamera();
    window.RenderWindow->Render();
    EXPECT_GT(volumeErrors.Count, before);
    EXPECT_NE(0u, volumeMapper->GetErrorCode());
    for (float v : window.Rgb())
    {
      ASSERT_EQ(0.0f, v) << "something was drawn for a rejected input";
    }
  }
  window.Renderer->RemoveVolume(volume);

  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> surfaceMapper;
  ErrorCounter surfaceErrors(surfaceMapper);
  vtkNew<vtkActor> actor;
  actor->SetMapper(surfaceMapper);
  window.Renderer->AddActor(actor);
  for (const auto& bad : mt::test::BadSurfaces())
  {
    SCOPED_TRACE(bad.Name);
    surfaceMapper->SetInputData(vtkPolyData::SafeDownCast(bad.Data));
    const int before = surfaceErrors.Count;
    window.Renderer->ResetCamera();
    window.RenderWindow->Render();
    EXPECT_GT(surfaceErrors.Count, before);
    EXPECT_NE(0u, surfaceMapper->GetErrorCode());
    for (float v : window.Rgb())
    {
      ASSERT_EQ(0.0f, v) << "something was drawn for a rejected input";
    }
  }
  // The same mapper on a good surface: drawn, and the error code cleared.
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  surfaceMapper->SetInputData(sphere->GetOutput());
  window.Renderer->ResetCamera();
  window.RenderWindow->Render();
  EXPECT_EQ(0u, surfaceMapper->GetErrorCode());
  EXPECT_GT(surfaceMapper->GetLastNumberOfHits(), 0);
}

TEST(RayCastMappers, OpenCLBackendWithoutADeviceIsAClearError)
{
  if (vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
  {
    GTEST_SKIP() << "an OpenCL device is usable; ctest runs this test again without one";
  }
  auto torus = Torus(5000);
  Window window;
  vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
  ours->SetInputData(torus);
  ours->GetLocatorPrototype()->SetBackend(vtkMatrixTreeLocator::OPENCL);
  ErrorCounter errors(ours);
  vtkNew<vtkActor> actor;
  actor->SetMapper(ours);
  window.Renderer->AddActor(actor);
  ObliqueView(window.Renderer, false);
  window.RenderWindow->Render();
  EXPECT_GE(errors.Count, 1);
  // AUTO falls back to the host and draws.
  ours->GetLocatorPrototype()->SetBackend(vtkMatrixTreeLocator::AUTO);
  window.RenderWindow->Render();
  EXPECT_GT(ours->GetLastNumberOfHits(), 0);
  EXPECT_STREQ("host", ours->GetLastBackendUsed());
}

TEST(VolumeRayCastMapper, ReportsProgressAndHonoursAbort)
{
  VolumeScene scene(10000);
  vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
  ours->SetInputData(scene.Grid);
  scene.Volume->SetMapper(ours);
  scene.Look();
  std::vector<double> progress;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](vtkObject*, unsigned long, void* data, void* call)
    { static_cast<std::vector<double>*>(data)->push_back(*static_cast<double*>(call)); });
  ours->AddObserver(vtkCommand::ProgressEvent, onProgress);
  scene.View.RenderWindow->Render();
  ASSERT_GE(progress.size(), 3u);
  EXPECT_DOUBLE_EQ(1.0, progress.back());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  std::vector<float> rgba;
  int w = 0, h = 0;
  EXPECT_TRUE(ours->TraceImage(scene.View.Renderer, scene.Volume, {}, rgba, w, h));
  scene.View.RenderWindow->SetAbortRender(1);
  EXPECT_FALSE(ours->TraceImage(scene.View.Renderer, scene.Volume, {}, rgba, w, h));
  scene.View.RenderWindow->SetAbortRender(0);
}

//------------------------------------------------------------------------------
// vtkMatrixTreeRayCastImageFilter: the mappers as a filter, traced without a render.
namespace
{
// A point array `name` holding each point's coordinate along `axis`.
void AddCoordinateArray(vtkDataSet* data, const char* name, int axis)
{
  vtkNew<vtkDoubleArray> values;
  values->SetName(name);
  values->SetNumberOfTuples(data->GetNumberOfPoints());
  for (vtkIdType p = 0; p < data->GetNumberOfPoints(); ++p)
  {
    values->SetValue(p, data->GetPoint(p)[axis]);
  }
  data->GetPointData()->AddArray(values);
}
} // namespace

TEST(RayCastImageFilter, SurfaceImageIsTheSpheresDiscWithItsDepthAndColors)
{
  // A unit sphere seen from 5 away with a 30-degree view angle: its silhouette is a disc of
  // radius tan(asin(1/5)) / tan(15 degrees) = 0.7618 of the half height.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(256);
  sphere->SetPhiResolution(128);
  sphere->Update();
  vtkNew<vtkPolyData> colored;
  colored->ShallowCopy(sphere->GetOutput());
  AddCoordinateArray(colored, "height", 1);
  vtkNew<vtkMatrixTreeRayCastImageFilter> filter;
  filter->SetInputData(colored);
  filter->SetImageSize(200, 200);
  filter->AutomaticCameraOff();
  filter->SetCameraPosition(0.0, 0.0, 5.0);
  filter->SetCameraFocalPoint(0.0, 0.0, 0.0);
  filter->SetCameraViewUp(0.0, 1.0, 0.0);
  filter->SetViewAngle(30.0);
  filter->SetColorArrayName("height");
  filter->Update();
  ASSERT_EQ(0, filter->GetErrorCode());
  vtkImageData* image = filter->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(200, dims[0]);
  ASSERT_EQ(200, dims[1]);
  auto* rgba = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  auto* depth = vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("Depth"));
  ASSERT_TRUE(rgba && depth);
  ASSERT_EQ(4, rgba->GetNumberOfComponents());
  vtkIdType covered = 0;
  for (vtkIdType k = 0; k < rgba->GetNumberOfTuples(); ++k)
  {
    const bool hit = rgba->GetComponent(k, 3) > 0;
    covered += hit;
    EXPECT_EQ(hit, depth->GetValue(k) < 1.0f) << "pixel " << k;
  }
  const double radius =
    std::tan(std::asin(0.2)) / std::tan(vtkMath::RadiansFromDegrees(15.0)) * 100.0;
  const double disc = vtkMath::Pi() * radius * radius;
  std::printf("covered %lld pixels, the disc %.0f\n", static_cast<long long>(covered), disc);
  EXPECT_NEAR(disc, static_cast<double>(covered), 0.02 * disc);
  auto pixel = [&](int i, int j) { return static_cast<vtkIdType>(j) * 200 + i; };
  EXPECT_EQ(0, rgba->GetComponent(pixel(2, 2), 3)) << "a corner misses the sphere";
  EXPECT_LT(depth->GetValue(pixel(100, 100)), depth->GetValue(pixel(100, 170)))
    << "the centre is nearer than the rim";
  // Blue (low) at the bottom, red (high) at the top.
  const vtkIdType top = pixel(100, 165), bottom = pixel(100, 35);
  EXPECT_GT(rgba->GetComponent(top, 0), rgba->GetComponent(top, 2));
  EXPECT_GT(rgba->GetComponent(bottom, 2), rgba->GetComponent(bottom, 0));
}

TEST(RayCastImageFilter, VolumeImageCoversTheCubeAndBadInputIsAnError)
{
  vtkNew<vtkImageData> lattice;
  lattice->SetDimensions(9, 9, 9);
  lattice->SetSpacing(0.125, 0.125, 0.125);
  AddCoordinateArray(lattice, "x", 0);
  vtkNew<vtkDataSetTriangleFilter> tetrahedra;
  tetrahedra->SetInputData(lattice);
  tetrahedra->Update();
  vtkNew<vtkMatrixTreeRayCastImageFilter> filter;
  filter->SetInputConnection(tetrahedra->GetOutputPort());
  filter->SetModeToVolume();
  filter->SetImageSize(120, 90);
  filter->SetColorArrayName("x");
  filter->Update();
  ASSERT_EQ(0, filter->GetErrorCode());
  vtkUnsignedCharArray* rgba =
    vtkUnsignedCharArray::SafeDownCast(filter->GetOutput()->GetPointData()->GetScalars());
  ASSERT_TRUE(rgba);
  ASSERT_EQ(120 * 90, rgba->GetNumberOfTuples());
  EXPECT_EQ(nullptr, filter->GetOutput()->GetPointData()->GetArray("Depth"));
  EXPECT_GT(rgba->GetComponent(45 * 120 + 60, 3), 0) << "the cube covers the centre";
  EXPECT_EQ(0, rgba->GetComponent(0, 3)) << "and not the corner";
  for (int c = 0; c < 3; ++c)
  {
    for (vtkIdType k = 0; k < rgba->GetNumberOfTuples(); k += 17)
    {
      ASSERT_LE(rgba->GetComponent(k, c), rgba->GetComponent(k, 3)) << "premultiplied";
    }
  }

  // Bad input: an error, no image.
  vtkNew<mt::test::ErrorRecorder> errors;
  errors->Watch(filter);
  filter->SetColorArrayName("nope");
  filter->Update();
  EXPECT_NE(0, filter->GetErrorCode());
  EXPECT_EQ(0, filter->GetOutput()->GetNumberOfPoints());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("no point array \"nope\""))
    << errors->GetLastError();
  filter->SetColorArrayName(nullptr);
  filter->Update();
  EXPECT_NE(std::string::npos, errors->GetLastError().find("VOLUME mode needs ColorArrayName"))
    << errors->GetLastError();
  vtkNew<vtkSphereSource> sphere;
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetColorArrayName("Normals");
  filter->Update();
  EXPECT_NE(std::string::npos, errors->GetLastError().find("needs an unstructured grid"))
    << errors->GetLastError();
}
