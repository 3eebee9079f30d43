#include "vtkMatrixTreeSurfaceRayCastMapper.h"

#include "mtCameraRays.h"
#include "mtImageBlit.h"
#include "mtMeshCheck.h"
#include "mtShading.h"

#include "vtkActor.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkTriangleFilter.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkMatrixTreeSurfaceRayCastMapper);

struct vtkMatrixTreeSurfaceRayCastMapper::Internals
{
  vtkNew<vtkMatrixTreeLocator> Locator;
  vtkNew<vtkTriangleFilter> Triangulate;
  vtkSmartPointer<vtkPolyData> Triangles;
  vtkMTimeType LastBuildStamp = 0;
  vtkPolyData* Checked = nullptr; // the input mtCheckMesh last saw, its MTime, what it said
  vtkMTimeType CheckedStamp = 0;
  std::string Problem;
  mtImageBlit Blit;
  std::vector<float> Rgba, Depth;
};

namespace
{
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A small deterministic hash for the ambient-occlusion directions (same image every frame).
inline double Hash01(std::uint64_t x)
{
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}
} // namespace

//------------------------------------------------------------------------------
vtkMatrixTreeSurfaceRayCastMapper::vtkMatrixTreeSurfaceRayCastMapper()
  : LocatorPrototype(vtkSmartPointer<vtkMatrixTreeLocator>::New())
  , Internal(new Internals)
{
  this->Internal->Triangulate->PassVertsOff();
  this->Internal->Triangulate->PassLinesOff();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeSurfaceRayCastMapper::SetLocatorPrototype(vtkMatrixTreeLocator* prototype)
{
  if (prototype && prototype == this->LocatorPrototype)
  {
    return;
  }
  this->LocatorPrototype =
    prototype ? prototype : vtkSmartPointer<vtkMatrixTreeLocator>::New().GetPointer();
  this->Modified();
}

vtkMatrixTreeLocator* vtkMatrixTreeSurfaceRayCastMapper::GetLocatorPrototype()
{
  return this->LocatorPrototype;
}

vtkMTimeType vtkMatrixTreeSurfaceRayCastMapper::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LocatorPrototype->GetMTime());
}

vtkMatrixTreeSurfaceRayCastMapper::~vtkMatrixTreeSurfaceRayCastMapper() = default;

vtkMatrixTreeLocator* vtkMatrixTreeSurfaceRayCastMapper::GetLocator()
{
  return this->Internal->Locator;
}

const char* vtkMatrixTreeSurfaceRayCastMapper::GetLastBackendUsed() const
{
  return this->Internal->Locator->GetLastBackendUsed();
}

//------------------------------------------------------------------------------
const std::string& vtkMatrixTreeSurfaceRayCastMapper::InputProblem(vtkPolyData* input)
{
  Internals& in = *this->Internal;
  if (input != in.Checked || input->GetMTime() != in.CheckedStamp)
  {
    in.Problem = mtCheckMesh(input);
    in.Checked = input;
    in.CheckedStamp = input->GetMTime();
    if (!in.Problem.empty())
    {
      vtkErrorMacro("Cannot ray cast this input: " << in.Problem); // once per change of input
    }
  }
  if (!in.Problem.empty())
  {
    this->SetErrorCode(vtkErrorCode::UserError);
  }
  return in.Problem;
}

void vtkMatrixTreeSurfaceRayCastMapper::ComputeBounds()
{
  vtkPolyData* input = this->GetInput();
  if (!input || !this->InputProblem(input).empty())
  {
    vtkMath::UninitializeBounds(this->Bounds);
    return;
  }
  this->Superclass::ComputeBounds();
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeSurfaceRayCastMapper::UpdateTriangles()
{
  vtkPolyData* input = this->GetInput();
  if (!input || input->GetNumberOfPolys() + input->GetNumberOfStrips() == 0)
  {
    return false;
  }
  Internals& in = *this->Internal;
  // Before vtkTriangleFilter, which trusts the connectivity it is given.
  if (!this->InputProblem(input).empty())
  {
    return false;
  }
  in.Triangulate->SetInputData(input);
  in.Triangulate->Update();
  in.Triangles = in.Triangulate->GetOutput();
  if (in.Triangles->GetNumberOfCells() == 0)
  {
    return false;
  }
  in.Locator->SetDataSet(in.Triangles);
  in.Locator->CopySettings(this->LocatorPrototype);
  const auto start = Clock::now();
  in.Locator->BuildLocator(); // rebuilds only when the triangles or the structure changed
  if (in.Locator->GetBuildTime() != in.LastBuildStamp)
  {
    in.LastBuildStamp = in.Locator->GetBuildTime();
    this->LastBuildSeconds = Since(start);
    ++this->NumberOfBuilds;
  }
  else
  {
    this->LastBuildSeconds = 0.0;
  }
  if (in.Locator->GetNumberOfNodes() == 0)
  {
    this->SetErrorCode(vtkErrorCode::UserError); // the locator said why
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeSurfaceRayCastMapper::TraceImage(vtkRenderer* renderer, vtkActor* actor,
  std::vector<float>& rgba, std::vector<float>& depth, int& width, int& height)
{
  const std::string problem =
    vtkMatrixTreeLocator::GetBackendProblem(this->LocatorPrototype->GetBackend());
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem); // the mapper's own error: its locator is not built at all
    this->SetErrorCode(vtkErrorCode::UserError);
    return false;
  }
  mtCameraRays camera;
  if (!renderer || !camera.Setup(renderer))
  {
    return false;
  }
  width = camera.Width;
  height = camera.Height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  rgba.assign(4 * pixels, 0.0f);
  depth.assign(pixels, 1.0f);
  if (!this->UpdateTriangles())
  {
    return this->GetErrorCode() == vtkErrorCode::NoError; // else nothing to draw
  }
  const auto start = Clock::now();
  Internals& in = *this->Internal;
  vtkPolyData* triangles = in.Triangles;
  vtkPoints* points = triangles->GetPoints();
  double bounds[6];
  triangles->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));

  // Colors: the mapper's scalars through its lookup table, per point or per cell.
  int cellFlag = 0;
  vtkUnsignedCharArray* colors = this->MapScalars(triangles, 1.0, cellFlag);
  vtkDataArray* normals = triangles->GetPointData()->GetNormals();
  mtSurfaceMaterial material(actor->GetProperty());
  const std::vector<mtLight> lights = mtCollectLights(renderer);

  // Primary rays in bands of rows: progress and abort between bands.
  std::vector<double> origins, directions;
  camera.AllRays(origins, directions);
  std::vector<vtkIdType> hitCell(pixels, -1);
  std::vector<double> hitT(pixels, 1.0);
  const int bands = std::max(1, std::min(height, 8)); // 8: progress in steps of an eighth
  vtkNew<vtkIdTypeArray> ids;
  vtkNew<vtkDoubleArray> ts;
  for (int b = 0; b < bands; ++b)
  {
    const std::size_t first = static_cast<std::size_t>(height) * b / bands * width;
    const std::size_t last = static_cast<std::size_t>(height) * (b + 1) / bands * width;
    std::vector<double> o(origins.begin() + 3 * first, origins.begin() + 3 * last);
    std::vector<double> d(directions.begin() + 3 * first, directions.begin() + 3 * last);
    in.Locator->IntersectRays(mtWrapTriples(o), mtWrapTriples(d), 1.0, ids, ts);
    std::copy(ids->GetPointer(0), ids->GetPointer(0) + (last - first), hitCell.begin() + first);
    std::copy(ts->GetPointer(0), ts->GetPointer(0) + (last - first), hitT.begin() + first);
    this->UpdateProgress(0.8 * (b + 1) / bands);
    if (renderer->GetRenderWindow() && renderer->GetRenderWindow()->CheckAbortStatus())
    {
      return false;
    }
  }

  // Hit points, interpolation weights and shading normals (facing the viewer). GetCellPoints
  // builds the cell table on first use, not thread safe: built before the parallel loop.
  if (triangles->NeedToBuildCells())
  {
    triangles->BuildCells();
  }
  std::vector<mtSurfaceHit> hits(pixels);
  vtkSMPTools::For(0, static_cast<vtkIdType>(pixels),
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkNew<vtkIdList> cellPoints;
      for (vtkIdType k = begin; k < end; ++k)
      {
        if (hitCell[k] < 0)
        {
          continue;
        }
        mtSurfaceHit& h = hits[k];
        triangles->GetCellPoints(hitCell[k], cellPoints);
        double v[3][3];
        for (int c = 0; c < 3; ++c)
        {
          h.Points[c] = cellPoints->GetId(c);
          points->GetPoint(h.Points[c], v[c]);
        }
        mtInitializeHit(h, hitCell[k], &origins[3 * k], &directions[3 * k], hitT[k], v, normals);
      }
    });

  // Shadow rays (each hit toward each light) and ambient-occlusion rays, in one batch each: any
  // hit occludes (IntersectRaysAny).
  const double offset = 1e-6 * diagonal;
  std::vector<unsigned char> lit(pixels * std::max<std::size_t>(1, lights.size()), 1);
  if (this->Shadows && !lights.empty())
  {
    std::vector<double> so(3 * pixels * lights.size()), sd(3 * pixels * lights.size());
    std::vector<std::size_t> which;
    which.reserve(pixels * lights.size());
    std::size_t n = 0;
    for (std::size_t k = 0; k < pixels; ++k)
    {
      if (hits[k].Cell < 0)
      {
        continue;
      }
      for (std::size_t l = 0; l < lights.size(); ++l)
      {
        double toLight[3];
        mtLightVector(lights[l], hits[k].Position, 2.0 * diagonal, toLight);
        for (int a = 0; a < 3; ++a)
        {
          so[3 * n + a] = hits[k].Position[a] + offset * hits[k].Normal[a];
          sd[3 * n + a] = toLight[a];
        }
        which.push_back(k * lights.size() + l);
        ++n;
      }
    }
    so.resize(3 * n);
    sd.resize(3 * n);
    if (n)
    {
      in.Locator->IntersectRaysAny(mtWrapTriples(so), mtWrapTriples(sd), 1.0, ids);
      for (std::size_t r = 0; r < n; ++r)
      {
        lit[which[r]] = ids->GetValue(static_cast<vtkIdType>(r)) < 0;
      }
    }
  }
  std::vector<float> visibility(pixels, 1.0f);
  if (this->AmbientOcclusion)
  {
    const int samples = this->AmbientOcclusionSamples;
    const double radius = this->AmbientOcclusionRadius * diagonal;
    std::vector<std::size_t> hitPixels;
    for (std::size_t k = 0; k < pixels; ++k)
    {
      if (hits[k].Cell >= 0)
      {
        hitPixels.push_back(k);
      }
    }
    std::vector<double> ao(3 * hitPixels.size() * samples), ad(3 * hitPixels.size() * samples);
    vtkSMPTools::For(0, static_cast<vtkIdType>(hitPixels.size()),
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType q = begin; q < end; ++q)
        {
          const mtSurfaceHit& h = hits[hitPixels[q]];
          for (int s = 0; s < samples; ++s)
          {
            const std::size_t r = static_cast<std::size_t>(q) * samples + s;
            const double u1 = Hash01(2 * (hitPixels[q] * 977 + s) + 1);
            const double u2 = Hash01(2 * (hitPixels[q] * 977 + s) + 2);
            double dir[3];
            mtCosineHemisphere(h.Normal, u1, u2, dir);
            for (int a = 0; a < 3; ++a)
            {
              ao[3 * r + a] = h.Position[a] + offset * h.Normal[a];
              ad[3 * r + a] = radius * dir[a];
            }
          }
        }
      });
    if (!hitPixels.empty())
    {
      in.Locator->IntersectRaysAny(mtWrapTriples(ao), mtWrapTriples(ad), 1.0, ids);
      for (std::size_t q = 0; q < hitPixels.size(); ++q)
      {
        int open = 0;
        for (int s = 0; s < samples; ++s)
        {
          open += ids->GetValue(static_cast<vtkIdType>(q * samples + s)) < 0;
        }
        visibility[hitPixels[q]] = static_cast<float>(open) / samples;
      }
    }
  }
  this->UpdateProgress(0.9);

  // Shade.
  const std::size_t lightCount = lights.size();
  vtkSMPTools::For(0, static_cast<vtkIdType>(pixels),
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType k = begin; k < end; ++k)
      {
        const mtSurfaceHit& h = hits[k];
        if (h.Cell < 0)
        {
          continue;
        }
        double base[3];
        const bool colored = colors != nullptr;
        if (colored)
        {
          mtHitColor(h, colors, cellFlag == 1, base);
        }
        double color[3];
        mtShade(material, colored ? base : nullptr, lights,
          lightCount ? &lit[k * lightCount] : nullptr, visibility[k], h, color);
        for (int a = 0; a < 3; ++a)
        {
          rgba[4 * k + a] = static_cast<float>(std::min(1.0, std::max(0.0, color[a])));
        }
        rgba[4 * k + 3] = 1.0f;
        depth[k] = static_cast<float>(camera.Depth(h.Position));
      }
    });
  this->LastNumberOfRays = static_cast<vtkIdType>(pixels);
  this->LastNumberOfHits = static_cast<vtkIdType>(
    std::count_if(hitCell.begin(), hitCell.end(), [](vtkIdType c) { return c >= 0; }));
  this->LastTraceSeconds = Since(start);
  this->UpdateProgress(1.0);
  return true;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeSurfaceRayCastMapper::RenderPiece(vtkRenderer* renderer, vtkActor* actor)
{
  this->SetErrorCode(vtkErrorCode::NoError);
  vtkPolyData* input = this->GetInput();
  if (!input)
  {
    vtkErrorMacro("No input.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return;
  }
  this->InvokeEvent(vtkCommand::StartEvent, nullptr);
  if (!this->Static)
  {
    this->GetInputAlgorithm()->Update();
  }
  this->InvokeEvent(vtkCommand::EndEvent, nullptr);
  Internals& in = *this->Internal;
  int width = 0, height = 0;
  if (!this->TraceImage(renderer, actor, in.Rgba, in.Depth, width, height) || width == 0)
  {
    return;
  }
  in.Blit.Draw(renderer, width, height, in.Rgba.data(), in.Depth.data(), false);
}

void vtkMatrixTreeSurfaceRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Internal->Blit.ReleaseGraphicsResources(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkMatrixTreeSurfaceRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LocatorPrototype: " << this->LocatorPrototype->GetTreeTypeAsString() << ", "
     << this->LocatorPrototype->GetPrecisionAsString() << ", "
     << this->LocatorPrototype->GetBackendAsString() << "\n";
  os << indent << "Shadows: " << this->Shadows << "\n";
  os << indent << "AmbientOcclusion: " << this->AmbientOcclusion << " ("
     << this->AmbientOcclusionSamples << " samples, radius " << this->AmbientOcclusionRadius
     << ")\n";
  os << indent << "NumberOfBuilds: " << this->NumberOfBuilds << "\n";
  os << indent << "LastBuildSeconds: " << this->LastBuildSeconds << "\n";
  os << indent << "LastTraceSeconds: " << this->LastTraceSeconds << "\n";
}
