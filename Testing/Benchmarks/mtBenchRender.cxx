/*=============================================================================
  Rendering benchmarks

  Surfaces (triangles), one frame of W x H pixels from a fixed camera:
   - vtkMatrixTreeSurfaceRayCastMapper (host and OpenCL): first frame (tree build + trace +
     draw), warm frames (trace + draw), and the trace alone;
   - VTK's OpenGL vtkPolyDataMapper (Mesa llvmpipe here): first and warm frames;
   - Embree 3 primary rays on the same triangles and camera (rtcIntersect1 over all cores):
     BVH build and trace.
   Errors: the share of pixels where our silhouette differs from OpenGL's and from Embree's, and
   the share of covered pixels whose depths differ by more than 1e-3 of the scene's size.

  Volumes (tetrahedra, point scalars), one frame:
   - vtkMatrixTreeVolumeRayCastMapper, exact segments and fixed steps of three sizes;
   - vtkUnstructuredGridVolumeRayCastMapper (Bunyk), vtkUnstructuredGridVolumeZSweepMapper,
     vtkProjectedTetrahedraMapper.
   Errors: RMSE of the RGB image (0..1) against our exact segments.
=============================================================================*/
#include "mtBenchRender.h"
#include "mtBenchEmbree.h"
#include "mtBenchFormat.h"

#include "mtImageMeasures.h"

#include "mtBenchReport.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkMatrix4x4.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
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
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace
{
using mt::bench::Clock;
using mt::bench::Fixed;
using mt::bench::Since;

struct Window
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> RenderWindow;
  int Width, Height;
  Window(int width, int height)
    : Width(width)
    , Height(height)
  {
    this->RenderWindow->SetOffScreenRendering(1);
    this->RenderWindow->SetMultiSamples(0);
    this->RenderWindow->SetSize(width, height);
    this->RenderWindow->AddRenderer(this->Renderer);
  }
  // Renders and waits for the frame to finish; returns seconds.
  double Frame()
  {
    const auto start = Clock::now();
    this->RenderWindow->Render();
    this->RenderWindow->WaitForCompletion();
    return Since(start);
  }
  std::vector<float> Depth()
  {
    std::vector<float> z(static_cast<std::size_t>(this->Width) * this->Height);
    this->RenderWindow->GetZbufferData(0, 0, this->Width - 1, this->Height - 1, z.data());
    return z;
  }
  std::vector<float> Rgb()
  {
    vtkNew<vtkFloatArray> pixels;
    this->RenderWindow->GetRGBAPixelData(0, 0, this->Width - 1, this->Height - 1, 0, pixels);
    std::vector<float> rgb(3 * static_cast<std::size_t>(this->Width) * this->Height);
    for (std::size_t k = 0; k < rgb.size() / 3; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        rgb[3 * k + c] = pixels->GetValue(4 * k + c);
      }
    }
    return rgb;
  }
};

void View(vtkRenderer* renderer)
{
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Elevation(30.0);
  camera->Azimuth(35.0);
  renderer->ResetCamera();
  renderer->ResetCameraClippingRange();
}

using mt::test::CompareDepthImages;
using mt::test::Rmse;

std::string Percent(double share)
{
  return Fixed(100.0 * share, 3) + "%";
}

// Embree 3 primary rays for the renderer's camera: window depth per pixel (1 where no hit).
struct EmbreeResult
{
  double BuildSeconds = 0, TraceSeconds = 0;
  std::vector<float> Depth;
};

EmbreeResult EmbreePrimaryRays(vtkPolyData* triangles, vtkRenderer* renderer, int width, int height)
{
  EmbreeResult result;
  mtEmbreeScene embree;
  result.BuildSeconds = embree.Build(triangles);

  // The same rays as the mappers: near plane to far plane of the composite projection.
  vtkCamera* camera = renderer->GetActiveCamera();
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(double(width) / height, -1, 1);
  double toClip[16], toWorld[16];
  vtkMatrix4x4::DeepCopy(toClip, m);
  vtkMatrix4x4::Invert(toClip, toWorld);
  auto unproject = [&](double x, double y, double z, double out[3])
  {
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] =
        toWorld[4 * r] * x + toWorld[4 * r + 1] * y + toWorld[4 * r + 2] * z + toWorld[4 * r + 3];
    }
    for (int a = 0; a < 3; ++a)
    {
      out[a] = h[a] / h[3];
    }
  };
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<double> org(3 * pixels), dir(3 * pixels);
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const double x = 2.0 * (i + 0.5) / width - 1.0, y = 2.0 * (j + 0.5) / height - 1.0;
      const std::size_t k = static_cast<std::size_t>(j) * width + i;
      double e[3];
      unproject(x, y, -1.0, &org[3 * k]);
      unproject(x, y, 1.0, e);
      for (int a = 0; a < 3; ++a)
      {
        dir[3 * k + a] = e[a] - org[3 * k + a];
      }
    }
  }
  std::vector<long long> cells;
  std::vector<float> t;
  result.TraceSeconds = embree.Trace(org.data(), dir.data(), pixels, 1.0, cells, t);
  result.Depth.assign(pixels, 1.0f);
  for (std::size_t k = 0; k < pixels; ++k)
  {
    if (cells[k] >= 0)
    {
      double p[3];
      for (int a = 0; a < 3; ++a)
      {
        p[a] = org[3 * k + a] + t[k] * dir[3 * k + a];
      }
      const double z = toClip[8] * p[0] + toClip[9] * p[1] + toClip[10] * p[2] + toClip[11];
      const double w = toClip[12] * p[0] + toClip[13] * p[1] + toClip[14] * p[2] + toClip[15];
      result.Depth[k] = static_cast<float>(0.5 * z / w + 0.5);
    }
  }
  return result;
}

//------------------------------------------------------------------------------
void SurfaceSection(const mtBenchOptions& options, std::ostream& log, std::ostream& md)
{
  const int width = options.Quick ? 160 : 640, height = options.Quick ? 120 : 480;
  md << "### Surfaces: primary rays, " << width << " x " << height << " pixels\n\n"
     << "Frame times in seconds: first frame (ours: tree build + trace + draw; OpenGL: upload + "
        "draw), warm frame (the same camera again; ours traces again, the tree is kept). Errors "
        "against VTK's OpenGL rendering of the same polydata: pixels whose coverage differs, and "
        "covered pixels whose depths differ by more than 1e-3 of the scene's size.\n\n";
  md << "| scene | triangles | method | first frame s | warm frame s | trace s | silhouette "
        "differs | depth differs | notes |\n"
        "|---|---:|---|---:|---:|---:|---:|---:|---|\n";
  struct SceneSpec
  {
    const char* Name;
    int Which;
    vtkIdType Cells;
  };
  std::vector<SceneSpec> scenes = { { "sphere", vtkMatrixTreeSurfaceSceneSource::SPHERE, 100000 },
    { "torus", vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, 100000 },
    { "sphere", vtkMatrixTreeSurfaceSceneSource::SPHERE, 1000000 } };
  for (SceneSpec& spec : scenes)
  {
    if (options.Quick)
    {
      spec.Cells /= 100;
    }
    vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
    source->SetScene(spec.Which);
    source->SetTargetNumberOfCells(spec.Cells);
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputConnection(source->GetOutputPort());
    normals->SplittingOff();
    normals->Update();
    vtkPolyData* surface = normals->GetOutput();
    const vtkIdType triangles = surface->GetNumberOfCells();
    log << "render surfaces: " << spec.Name << " " << triangles << " triangles\n";
    double bounds[6];
    surface->GetBounds(bounds);
    const double size =
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });

    Window window(width, height);
    vtkNew<vtkActor> actor;
    window.Renderer->AddActor(actor);
    // OpenGL first: the reference images.
    vtkNew<vtkPolyDataMapper> gl;
    gl->SetInputData(surface);
    actor->SetMapper(gl);
    View(window.Renderer);
    const double glFirst = window.Frame();
    double glWarm = 0;
    for (int k = 0; k < 3; ++k)
    {
      glWarm += window.Frame() / 3;
    }
    const std::vector<float> glDepth = window.Depth();
    vtkCamera* camera = window.Renderer->GetActiveCamera();
    md << "| " << spec.Name << " | " << triangles << " | VTK OpenGL vtkPolyDataMapper (llvmpipe) | "
       << Fixed(glFirst, 3) << " | " << Fixed(glWarm, 3) << " | - | reference | reference | |\n";
    for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
    {
      if (backend == vtkMatrixTreeLocator::OPENCL &&
        !vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
      {
        continue;
      }
      vtkNew<vtkMatrixTreeSurfaceRayCastMapper> ours;
      ours->SetInputData(surface);
      ours->GetLocatorPrototype()->SetBackend(backend);
      actor->SetMapper(ours);
      const double first = window.Frame();
      double warm = 0, trace = 0;
      for (int k = 0; k < 3; ++k)
      {
        warm += window.Frame() / 3;
        trace += ours->GetLastTraceSeconds() / 3;
      }
      const mt::test::DepthImageDifference e =
        CompareDepthImages(camera, glDepth, window.Depth(), 1e-3 * size);
      md << "| " << spec.Name << " | " << triangles << " | matrix tree ray cast ("
         << ours->GetLastBackendUsed() << ") | " << Fixed(first, 3) << " | " << Fixed(warm, 3)
         << " | " << Fixed(trace, 3) << " | " << Percent(e.Silhouette) << " | " << Percent(e.Depth)
         << " | build " << Fixed(ours->GetLocator()->GetLastBuildTime(), 3) << " s, "
         << ours->GetLastNumberOfHits() << " hits |\n";
      if (backend == vtkMatrixTreeLocator::HOST && spec.Cells <= 100000)
      {
        // A deforming surface: same triangles, moved points, a rebuild every frame.
        vtkNew<vtkPolyData> moving;
        moving->DeepCopy(surface);
        ours->SetInputData(moving);
        window.Frame();
        double build = 0, traceOnly = 0, frameTime = 0;
        const int frames = 3;
        for (int f = 0; f < frames; ++f)
        {
          vtkPoints* pts = moving->GetPoints();
          for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p)
          {
            double x[3];
            pts->GetPoint(p, x);
            x[2] += 0.02 * size * std::sin(8.0 * x[0] / size + f);
            pts->SetPoint(p, x);
          }
          pts->Modified();
          frameTime += window.Frame() / frames;
          build += ours->GetLastBuildSeconds() / frames;
          traceOnly += ours->GetLastTraceSeconds() / frames;
        }
        md << "| " << spec.Name << " | " << triangles
           << " | matrix tree ray cast (host), deforming: rebuild every frame | - | "
           << Fixed(frameTime, 3) << " | " << Fixed(traceOnly, 3) << " | - | - | per frame: build "
           << Fixed(build, 3) << " s + trace " << Fixed(traceOnly, 3) << " s |\n";
        ours->SetInputData(surface);
      }
      if (backend == vtkMatrixTreeLocator::HOST)
      {
        // Shadows and ambient occlusion: more rays through the same tree.
        ours->ShadowsOn();
        ours->AmbientOcclusionOn();
        ours->SetAmbientOcclusionSamples(4);
        const double shaded = window.Frame();
        md << "| " << spec.Name << " | " << triangles
           << " | matrix tree ray cast (host) + shadows + 4 AO rays | - | " << Fixed(shaded, 3)
           << " | " << Fixed(ours->GetLastTraceSeconds(), 3)
           << " | - | - | 1 + 1 + 4 rays per hit |\n";
      }
      actor->SetMapper(gl);
    }
    if (mtEmbreeScene::Available())
    {
      const EmbreeResult embree = EmbreePrimaryRays(surface, window.Renderer, width, height);
      const mt::test::DepthImageDifference e =
        CompareDepthImages(camera, glDepth, embree.Depth, 1e-3 * size);
      md << "| " << spec.Name << " | " << triangles << " | Embree 3 rtcIntersect1 (all cores) | "
         << Fixed(embree.BuildSeconds + embree.TraceSeconds, 3) << " | "
         << Fixed(embree.TraceSeconds, 3) << " | " << Fixed(embree.TraceSeconds, 3) << " | "
         << Percent(e.Silhouette) << " | " << Percent(e.Depth) << " | BVH build "
         << Fixed(embree.BuildSeconds, 3) << " s; rays only, no shading or drawing |\n";
    }
    else
    {
      md << "| " << spec.Name << " | " << triangles
         << " | Embree 3 | - | - | - | - | - | not built: libembree-dev missing |\n";
    }
  }
  md << "\n";
}

//------------------------------------------------------------------------------
void VolumeSection(const mtBenchOptions& options, std::ostream& log, std::ostream& md)
{
  const int width = options.Quick ? 120 : 400, height = options.Quick ? 90 : 300;
  md << "### Volumes: tetrahedral meshes, " << width << " x " << height << " pixels\n\n"
     << "The channel's pressure through one color and opacity transfer function; frame times in "
        "seconds (first frame with every structure built, then a warm frame); RMSE of the RGB "
        "image (0..1) against our exact per-tetrahedron segments.\n\n";
  md << "| tetrahedra | method | first frame s | warm frame s | RMSE vs exact | notes "
        "|\n|---:|---|---:|---:|---:|---|\n";
  std::vector<vtkIdType> sizes = { 100000, 1000000 };
  if (options.Quick)
  {
    sizes = { 2000 };
  }
  for (vtkIdType cells : sizes)
  {
    vtkNew<vtkMatrixTreeTetSceneSource> source;
    source->SetSceneToChannel();
    source->SetTargetNumberOfCells(cells);
    source->Update();
    vtkUnstructuredGrid* grid = source->GetOutput();
    grid->GetPointData()->SetActiveScalars("pressure");
    double range[2];
    grid->GetPointData()->GetScalars()->GetRange(range);
    double bounds[6];
    grid->GetBounds(bounds);
    log << "render volumes: " << grid->GetNumberOfCells() << " tetrahedra\n";
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(range[0], 0.1, 0.2, 1.0);
    color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.2, 1.0, 0.3);
    color->AddRGBPoint(range[1], 1.0, 0.3, 0.1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(range[0], 0.8);
    opacity->AddPoint(0.5 * (range[0] + range[1]), 0.02);
    opacity->AddPoint(range[1], 0.3);
    vtkNew<vtkVolumeProperty> property;
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetScalarOpacityUnitDistance(0.05 * (bounds[1] - bounds[0]));
    property->ShadeOff();
    property->SetInterpolationTypeToLinear();
    vtkNew<vtkVolume> volume;
    volume->SetProperty(property);
    Window window(width, height);
    window.Renderer->AddVolume(volume);

    vtkNew<vtkMatrixTreeVolumeRayCastMapper> ours;
    ours->SetInputData(grid);
    volume->SetMapper(ours);
    View(window.Renderer);
    const double first = window.Frame();
    const double firstBuild = ours->GetLastBuildSeconds();
    const double warm = window.Frame();
    const std::vector<float> exact = window.Rgb();
    md << "| " << grid->GetNumberOfCells() << " | matrix tree, exact segments | " << Fixed(first, 3)
       << " | " << Fixed(warm, 3) << " | reference | first frame: build " << Fixed(firstBuild, 3)
       << " s; warm: " << ours->GetLastNumberOfSegments() << " segments, trace "
       << Fixed(ours->GetLastTraceSeconds(), 3) << " s |\n";
    if (cells <= 100000)
    {
      // A deforming mesh: same cells, moved points; the tree is rebuilt, the adjacency kept.
      vtkNew<vtkUnstructuredGrid> moving;
      moving->DeepCopy(grid);
      ours->SetInputData(moving);
      window.Frame();
      const int topologyBefore = ours->GetNumberOfTopologyBuilds();
      double build = 0, trace = 0, frameTime = 0;
      const int frames = 3;
      for (int f = 0; f < frames; ++f)
      {
        vtkPoints* pts = moving->GetPoints();
        for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p)
        {
          double x[3];
          pts->GetPoint(p, x);
          x[1] += 0.01 * (bounds[3] - bounds[2]) * std::sin(x[0] + f);
          pts->SetPoint(p, x);
        }
        pts->Modified();
        frameTime += window.Frame() / frames;
        build += ours->GetLastBuildSeconds() / frames;
        trace += ours->GetLastTraceSeconds() / frames;
      }
      md << "| " << grid->GetNumberOfCells()
         << " | matrix tree, exact, deforming mesh (rebuild every frame) | - | "
         << Fixed(frameTime, 3) << " | - | per frame: build " << Fixed(build, 3) << " s + trace "
         << Fixed(trace, 3) << " s; adjacency rebuilt "
         << ours->GetNumberOfTopologyBuilds() - topologyBefore << " times |\n";
      ours->SetInputData(grid);
      window.Frame();
    }
    ours->SetIntegrationModeToFixedStep();
    const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
      (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    for (double fraction : { 1.0 / 100, 1.0 / 300, 1.0 / 1000 })
    {
      ours->SetStepSize(fraction * diagonal);
      const double frame = window.Frame();
      md << "| " << grid->GetNumberOfCells() << " | matrix tree, fixed step diagonal/"
         << Fixed(1.0 / fraction, 0) << " | - | " << Fixed(frame, 3) << " | "
         << Fixed(Rmse(window.Rgb(), exact), 5) << " | trace "
         << Fixed(ours->GetLastTraceSeconds(), 3) << " s |\n";
    }
    // VTK's unstructured volume mappers (each a fresh volume: they keep their own state).
    struct Peer
    {
      const char* Name;
      vtkSmartPointer<vtkUnstructuredGridVolumeMapper> Mapper;
    };
    std::vector<Peer> peers;
    auto bunyk = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    bunyk->SetImageSampleDistance(1.0);
    bunyk->AutoAdjustSampleDistancesOff();
    peers.push_back({ "vtkUnstructuredGridVolumeRayCastMapper (Bunyk)", bunyk });
    auto zsweep = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
    zsweep->SetImageSampleDistance(1.0);
    zsweep->AutoAdjustSampleDistancesOff();
    peers.push_back({ "vtkUnstructuredGridVolumeZSweepMapper", zsweep });
    peers.push_back(
      { "vtkProjectedTetrahedraMapper", vtkSmartPointer<vtkProjectedTetrahedraMapper>::New() });
    for (Peer& peer : peers)
    {
      peer.Mapper->SetInputData(grid);
      volume->SetMapper(peer.Mapper);
      const double peerFirst = window.Frame();
      // A slow peer on the largest mesh gets one frame only (the report's time budget).
      const bool again = peerFirst < 20.0;
      const double peerWarm = again ? window.Frame() : 0.0;
      md << "| " << grid->GetNumberOfCells() << " | " << peer.Name << " | " << Fixed(peerFirst, 3)
         << " | " << (again ? Fixed(peerWarm, 3) : std::string("-")) << " | "
         << Fixed(Rmse(window.Rgb(), exact), 5) << " | |\n";
      log << "  " << peer.Name << ": " << Fixed(peerFirst, 2) << " s\n";
    }
  }
  md << "\n";
}
} // namespace

bool mtRenderBenchmarks(const mtBenchOptions& options, std::ostream& log, std::ostream& md)
{
  md << "## Rendering\n\n";
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    md << "Not run: no X display (run the benchmark under xvfb-run).\n\n";
    return false;
  }
  SurfaceSection(options, log, md);
  VolumeSection(options, log, md);
  return true;
}
