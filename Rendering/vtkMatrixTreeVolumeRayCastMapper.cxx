#include "vtkMatrixTreeVolumeRayCastMapper.h"

#include "mtCameraRays.h"
#include "mtImageBlit.h"
#include "mtTetMesh.h"

#include "vtkCellArray.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkMatrixTreeVolumeRayCastMapper);

namespace
{
using Clock = std::chrono::steady_clock;

// Where a walk that left the mesh resumes: this far past the face it left, in ray fractions.
constexpr double ResumeOffset = 1e-7;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The transfer functions tabulated at Nodes + 1 evenly spaced scalars over the data's range:
// piecewise linear between nodes, so a segment splits at node crossings into linear pieces.
struct TransferTable
{
  static constexpr int Nodes = 1024;
  double Lo = 0, Hi = 1, Scale = 1;
  std::vector<double> Rgb, Tau, Opacity; // (Nodes + 1) x 3, x 1, x 1

  void Build(vtkVolumeProperty* property, const double range[2])
  {
    this->Lo = range[0];
    this->Hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
    this->Scale = Nodes / (this->Hi - this->Lo);
    this->Rgb.resize(3 * (Nodes + 1));
    this->Tau.resize(Nodes + 1);
    this->Opacity.resize(Nodes + 1);
    const double unit = property->GetScalarOpacityUnitDistance(0) > 0.0
      ? property->GetScalarOpacityUnitDistance(0)
      : 1.0;
    vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
    const bool gray = property->GetColorChannels(0) == 1;
    vtkPiecewiseFunction* grayFunction = gray ? property->GetGrayTransferFunction(0) : nullptr;
    vtkColorTransferFunction* color = gray ? nullptr : property->GetRGBTransferFunction(0);
    for (int k = 0; k <= Nodes; ++k)
    {
      const double s = this->Lo + k / this->Scale;
      if (gray)
      {
        this->Rgb[3 * k] = this->Rgb[3 * k + 1] = this->Rgb[3 * k + 2] = grayFunction->GetValue(s);
      }
      else
      {
        color->GetColor(s, &this->Rgb[3 * k]);
      }
      this->Opacity[k] = opacity->GetValue(s);
      this->Tau[k] =
        this->Opacity[k] / unit; // attenuation per unit length, as VTK's linear integrator
    }
  }

  double Position(double s) const
  {
    return std::min<double>(Nodes, std::max(0.0, (s - this->Lo) * this->Scale));
  }

  // rgb, tau and opacity at scalar s.
  void Evaluate(double s, double rgb[3], double& tau, double& opacity) const
  {
    const double u = this->Position(s);
    const int k = std::min(Nodes - 1, static_cast<int>(u));
    const double f = u - k;
    for (int a = 0; a < 3; ++a)
    {
      rgb[a] = (1 - f) * this->Rgb[3 * k + a] + f * this->Rgb[3 * (k + 1) + a];
    }
    tau = (1 - f) * this->Tau[k] + f * this->Tau[k + 1];
    opacity = (1 - f) * this->Opacity[k] + f * this->Opacity[k + 1];
  }
};

// Front-to-back state of one ray.
struct RayState
{
  double Color[3] = { 0, 0, 0 }; // premultiplied
  double Transmittance = 1.0;
  double MaxScalar = -VTK_DOUBLE_MAX;
  bool Any = false;
  double FirstT = -1.0; // where the ray first entered (FIXED_STEP's sample grid)
};

constexpr double Opaque = 1.0 / 4096.0; // transmittance below which a ray stops

// Emission-absorption over a piece of length `length` where the attenuation and color are
// linear from (c0, tau0) to (c1, tau1): Gauss-Legendre on sub-pieces of optical depth <= 1/4,
// the optical depth itself exact.
void IntegratePiece(
  const double c0[3], double tau0, const double c1[3], double tau1, double length, RayState& ray)
{
  static const double nodes[3] = { 0.1127016653792583, 0.5, 0.8872983346207417 };
  static const double weights[3] = { 5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0 };
  const double depth = 0.5 * (tau0 + tau1) * length;
  if (depth <= 0.0)
  {
    return;
  }
  // Pieces of at most a quarter of an optical depth each (the quadrature's error then stays far
  // below a color step), 64 at most: a segment that opaque is black after a few of them anyway.
  const int pieces =
    std::min(64, std::max(1, static_cast<int>(std::ceil(4.0 * std::max(tau0, tau1) * length))));
  const double h = 1.0 / pieces;
  for (int p = 0; p < pieces; ++p)
  {
    const double a = p * h;
    for (int q = 0; q < 3; ++q)
    {
      const double x = a + nodes[q] * h; // fraction along the piece
      const double tau = tau0 + (tau1 - tau0) * x;
      const double d = length * (tau0 * x + 0.5 * (tau1 - tau0) * x * x);
      const double w = weights[q] * h * length * tau * std::exp(-d) * ray.Transmittance;
      for (int c = 0; c < 3; ++c)
      {
        ray.Color[c] += w * (c0[c] + (c1[c] - c0[c]) * x);
      }
    }
  }
  ray.Transmittance *= std::exp(-depth);
}
} // namespace

struct vtkMatrixTreeVolumeRayCastMapper::Internals
{
  mtTetMesh Mesh;
  vtkNew<vtkMatrixTreeLocator> Locator;
  vtkUnstructuredGrid* Input = nullptr;
  vtkMTimeType CellsStamp = 0, PointsStamp = 0, BuildStamp = 0;
  vtkIdType Cells = -1;
  bool Valid = false;
  mtImageBlit Blit;
  std::vector<float> Rgba, Depth;
};

//------------------------------------------------------------------------------
vtkMatrixTreeVolumeRayCastMapper::vtkMatrixTreeVolumeRayCastMapper()
  : LocatorPrototype(vtkSmartPointer<vtkMatrixTreeLocator>::New())
  , Internal(new Internals)
{
}

//------------------------------------------------------------------------------
void vtkMatrixTreeVolumeRayCastMapper::SetLocatorPrototype(vtkMatrixTreeLocator* prototype)
{
  if (prototype && prototype == this->LocatorPrototype)
  {
    return;
  }
  this->LocatorPrototype =
    prototype ? prototype : vtkSmartPointer<vtkMatrixTreeLocator>::New().GetPointer();
  this->Modified();
}

vtkMatrixTreeLocator* vtkMatrixTreeVolumeRayCastMapper::GetLocatorPrototype()
{
  return this->LocatorPrototype;
}

vtkMTimeType vtkMatrixTreeVolumeRayCastMapper::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LocatorPrototype->GetMTime());
}

vtkMatrixTreeVolumeRayCastMapper::~vtkMatrixTreeVolumeRayCastMapper() = default;

vtkMatrixTreeLocator* vtkMatrixTreeVolumeRayCastMapper::GetLocator()
{
  return this->Internal->Locator;
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeVolumeRayCastMapper::UpdateStructure()
{
  Internals& in = *this->Internal;
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("The input must be a vtkUnstructuredGrid of linear tetrahedra.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return false;
  }
  const auto start = Clock::now();
  double seconds = 0.0;
  const vtkMTimeType cellsStamp = grid->GetCells() ? grid->GetCells()->GetMTime() : 0;
  const vtkMTimeType pointsStamp = grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0;
  if (grid != in.Input || cellsStamp != in.CellsStamp || grid->GetNumberOfCells() != in.Cells ||
    !in.Valid)
  {
    std::string error;
    in.Valid = in.Mesh.Build(grid, error);
    in.Input = grid;
    in.CellsStamp = cellsStamp;
    in.PointsStamp = pointsStamp;
    in.Cells = grid->GetNumberOfCells();
    if (!in.Valid)
    {
      vtkErrorMacro("Cannot ray cast this input: " << error);
      this->SetErrorCode(vtkErrorCode::UserError);
      return false;
    }
    ++this->NumberOfTopologyBuilds;
  }
  else if (pointsStamp != in.PointsStamp)
  {
    in.Mesh.UpdatePoints(grid);
    in.PointsStamp = pointsStamp;
  }
  in.Locator->SetDataSet(in.Mesh.GetBoundary());
  in.Locator->CopySettings(this->LocatorPrototype);
  in.Locator->BuildLocator();
  if (in.Locator->GetNumberOfNodes() == 0)
  {
    this->SetErrorCode(vtkErrorCode::UserError); // the locator said why
    return false;
  }
  if (in.Locator->GetBuildTime() != in.BuildStamp)
  {
    in.BuildStamp = in.Locator->GetBuildTime();
    ++this->NumberOfBuilds;
    seconds = Since(start);
  }
  else if (this->NumberOfTopologyBuilds > 0 && seconds == 0.0)
  {
    seconds = 0.0;
  }
  this->LastBuildSeconds = seconds;
  return true;
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeVolumeRayCastMapper::TraceImage(vtkRenderer* renderer, vtkVolume* volume,
  const std::vector<float>& depth, std::vector<float>& rgba, int& width, int& height)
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
  if (!renderer || !volume || !camera.Setup(renderer))
  {
    return false;
  }
  width = camera.Width;
  height = camera.Height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  rgba.assign(4 * pixels, 0.0f);
  if (!this->UpdateStructure())
  {
    return false;
  }
  Internals& in = *this->Internal;
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    in.Input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars || cellFlag > 1)
  {
    vtkErrorMacro("The input has no point or cell scalars to render (set the scalar mode and "
                  "array, or give the grid active scalars).");
    this->SetErrorCode(vtkErrorCode::UserError);
    return false;
  }
  const bool cellScalars = cellFlag == 1;
  const auto start = Clock::now();
  double range[2];
  scalars->GetRange(range, 0);
  TransferTable table;
  table.Build(volume->GetProperty(), range);
  std::vector<double> scalar(scalars->GetNumberOfTuples());
  for (vtkIdType k = 0; k < scalars->GetNumberOfTuples(); ++k)
  {
    scalar[k] = scalars->GetComponent(k, 0);
  }
  double bounds[6];
  in.Input->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  // The default step: 500 samples across the mesh's diagonal, as VTK's volume mappers' default
  // sample distances are a fraction of the bounds.
  const double step = this->StepSize > 0.0 ? this->StepSize : diagonal / 500.0;
  const bool sampled = this->IntegrationMode == FIXED_STEP;
  const bool mip = this->BlendMode == 1;

  std::vector<double> origins, directions;
  camera.AllRays(origins, directions);
  std::vector<double> tMax(pixels, 1.0);
  if (depth.size() == pixels)
  {
    for (int j = 0; j < height; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        const std::size_t k = static_cast<std::size_t>(j) * width + i;
        if (depth[k] < 1.0f)
        {
          tMax[k] = std::min(1.0, std::max(0.0, camera.ParameterOfDepth(i, j, depth[k])));
        }
      }
    }
  }
  std::vector<RayState> rays(pixels);
  std::atomic<vtkIdType> segments(0), lost(0);

  // One segment's contribution to its ray.
  auto integrate = [&](RayState& ray, const mtTetMesh::Segment& s, double length)
  {
    const vtkIdType* v = in.Mesh.Tet(s.Tet);
    double s0, s1;
    if (cellScalars)
    {
      s0 = s1 = scalar[in.Mesh.CellOfTet(s.Tet)];
    }
    else
    {
      s0 = s1 = 0.0;
      for (int f = 0; f < 4; ++f)
      {
        s0 += s.W0[f] * scalar[v[f]];
        s1 += s.W1[f] * scalar[v[f]];
      }
    }
    ray.Any = true;
    if (mip)
    {
      ray.MaxScalar = std::max(ray.MaxScalar, std::max(s0, s1));
      return;
    }
    const double segmentLength = (s.T1 - s.T0) * length;
    if (sampled)
    {
      // Samples at FirstT + (k + 1/2) step along the ray.
      const double dt = step / length;
      double k = std::ceil((s.T0 - ray.FirstT) / dt - 0.5);
      for (double t = ray.FirstT + (k + 0.5) * dt; t < s.T1; t += dt)
      {
        if (t < s.T0)
        {
          continue;
        }
        const double f = (t - s.T0) / (s.T1 - s.T0);
        double rgb[3], tau, opacity;
        table.Evaluate(s0 + f * (s1 - s0), rgb, tau, opacity);
        const double alpha = 1.0 - std::exp(-tau * step);
        for (int c = 0; c < 3; ++c)
        {
          ray.Color[c] += ray.Transmittance * alpha * rgb[c];
        }
        ray.Transmittance *= 1.0 - alpha;
      }
      return;
    }
    // Exact: split where the scalar crosses table nodes, each piece linear.
    const double u0 = table.Position(s0), u1 = table.Position(s1);
    double fractions[2 + 2 * TransferTable::Nodes];
    int count = 0;
    fractions[count++] = 0.0;
    if (u0 != u1)
    {
      const int lo = static_cast<int>(std::floor(std::min(u0, u1))) + 1;
      const int hi = static_cast<int>(std::ceil(std::max(u0, u1))) - 1;
      const int total = std::max(0, hi - lo + 1);
      for (int q = 0; q < total; ++q)
      {
        const int node = u1 > u0 ? lo + q : hi - q;
        fractions[count++] = (node - u0) / (u1 - u0);
      }
    }
    fractions[count++] = 1.0;
    double cPrev[3], tauPrev, opacity;
    table.Evaluate(s0, cPrev, tauPrev, opacity);
    for (int q = 1; q < count && ray.Transmittance > Opaque; ++q)
    {
      double cNext[3], tauNext;
      table.Evaluate(s0 + fractions[q] * (s1 - s0), cNext, tauNext, opacity);
      IntegratePiece(
        cPrev, tauPrev, cNext, tauNext, (fractions[q] - fractions[q - 1]) * segmentLength, ray);
      std::copy(cNext, cNext + 3, cPrev);
      tauPrev = tauNext;
    }
  };

  // Bands of rows: progress and abort between bands. In each band, passes of first hits on
  // the boundary (batched through the tree) and walks; rays that leave a non-convex mesh
  // search again from where they left.
  const int bands = std::max(1, std::min(height, 8));
  vtkNew<vtkIdTypeArray> ids;
  vtkNew<vtkDoubleArray> ts;
  vtkIdType walked = 0;
  for (int b = 0; b < bands; ++b)
  {
    const std::size_t first = static_cast<std::size_t>(height) * b / bands * width;
    const std::size_t last = static_cast<std::size_t>(height) * (b + 1) / bands * width;
    std::vector<std::size_t> active;
    std::vector<double> from;
    for (std::size_t k = first; k < last; ++k)
    {
      active.push_back(k);
      from.push_back(0.0);
    }
    for (int pass = 0; pass < 64 && !active.empty(); ++pass)
    {
      std::vector<double> o(3 * active.size()), d(3 * active.size());
      for (std::size_t q = 0; q < active.size(); ++q)
      {
        const std::size_t k = active[q];
        const double span = tMax[k] - from[q];
        for (int a = 0; a < 3; ++a)
        {
          o[3 * q + a] = origins[3 * k + a] + from[q] * directions[3 * k + a];
          d[3 * q + a] = span * directions[3 * k + a];
        }
      }
      in.Locator->IntersectRays(mtWrapTriples(o), mtWrapTriples(d), 1.0, ids, ts);
      std::vector<double> again(active.size(), -1.0);
      vtkSMPTools::For(0, static_cast<vtkIdType>(active.size()),
        [&](vtkIdType qb, vtkIdType qe)
        {
          vtkIdType localSegments = 0;
          for (vtkIdType q = qb; q < qe; ++q)
          {
            const vtkIdType triangle = ids->GetValue(q);
            if (triangle < 0)
            {
              continue;
            }
            const std::size_t k = active[q];
            RayState& ray = rays[k];
            const double* org = &origins[3 * k];
            const double* dir = &directions[3 * k];
            const double length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
            const double tIn = from[q] + ts->GetValue(q) * (tMax[k] - from[q]);
            if (ray.FirstT < 0.0)
            {
              ray.FirstT = tIn;
            }
            const vtkIdType face = in.Mesh.BoundaryFace(triangle);
            bool left = false;
            const double stopped =
              in.Mesh.Walk(org, dir, tIn, tMax[k], face / 4, static_cast<int>(face % 4), left,
                [&](const mtTetMesh::Segment& s)
                {
                  ++localSegments;
                  integrate(ray, s, length);
                  return mip || ray.Transmittance > Opaque;
                });
            if (left && stopped < tMax[k] && (mip || ray.Transmittance > Opaque))
            {
              // past the face it left (t is a fraction of the ray: 1e-7 of it, far below a cell
              // and far above the rounding of t)
              again[q] = std::max(stopped, from[q]) + ResumeOffset;
            }
            else if (!left && stopped < tMax[k] && (mip || ray.Transmittance > Opaque))
            {
              ++lost; // a degenerate crossing: search on from where the walk stopped
              again[q] = std::max(stopped, from[q]) + ResumeOffset;
            }
          }
          segments += localSegments;
        });
      std::vector<std::size_t> nextActive;
      std::vector<double> nextFrom;
      for (std::size_t q = 0; q < active.size(); ++q)
      {
        if (again[q] >= 0.0 && again[q] < tMax[active[q]])
        {
          nextActive.push_back(active[q]);
          nextFrom.push_back(again[q]);
        }
      }
      active.swap(nextActive);
      from.swap(nextFrom);
    }
    walked += static_cast<vtkIdType>(last - first);
    this->UpdateProgress(static_cast<double>(walked) / pixels);
    if (renderer->GetRenderWindow() && renderer->GetRenderWindow()->CheckAbortStatus())
    {
      return false;
    }
  }

  vtkSMPTools::For(0, static_cast<vtkIdType>(pixels),
    [&](vtkIdType kb, vtkIdType ke)
    {
      for (vtkIdType k = kb; k < ke; ++k)
      {
        const RayState& ray = rays[k];
        if (!ray.Any)
        {
          continue;
        }
        if (mip)
        {
          double rgb[3], tau, opacity;
          table.Evaluate(ray.MaxScalar, rgb, tau, opacity);
          for (int c = 0; c < 3; ++c)
          {
            rgba[4 * k + c] = static_cast<float>(opacity * rgb[c]);
          }
          rgba[4 * k + 3] = static_cast<float>(opacity);
          continue;
        }
        for (int c = 0; c < 3; ++c)
        {
          rgba[4 * k + c] = static_cast<float>(std::min(1.0, ray.Color[c]));
        }
        rgba[4 * k + 3] = static_cast<float>(1.0 - ray.Transmittance);
      }
    });
  this->LastNumberOfSegments = segments;
  this->LastNumberOfLostRays = lost;
  this->LastTraceSeconds = Since(start);
  return true;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeVolumeRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!this->GetInput())
  {
    vtkErrorMacro("No input.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return;
  }
  this->GetInputAlgorithm()->Update();
  Internals& in = *this->Internal;
  mtCameraRays camera;
  if (!camera.Setup(renderer))
  {
    return;
  }
  // The depth of the opaque geometry drawn so far: rays stop there.
  in.Depth.assign(static_cast<std::size_t>(camera.Width) * camera.Height, 1.0f);
  renderer->GetRenderWindow()->GetZbufferData(camera.OriginX, camera.OriginY,
    camera.OriginX + camera.Width - 1, camera.OriginY + camera.Height - 1, in.Depth.data());
  int width = 0, height = 0;
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const bool ok = this->TraceImage(renderer, volume, in.Depth, in.Rgba, width, height);
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  if (ok && width > 0)
  {
    in.Blit.Draw(renderer, width, height, in.Rgba.data(), nullptr, true);
  }
}

void vtkMatrixTreeVolumeRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Internal->Blit.ReleaseGraphicsResources(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkMatrixTreeVolumeRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMode: "
     << (this->IntegrationMode == EXACT_SEGMENTS ? "EXACT_SEGMENTS" : "FIXED_STEP") << "\n";
  os << indent << "StepSize: " << this->StepSize << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "LocatorPrototype: " << this->LocatorPrototype->GetTreeTypeAsString() << ", "
     << this->LocatorPrototype->GetPrecisionAsString() << ", "
     << this->LocatorPrototype->GetBackendAsString() << "\n";
  os << indent << "NumberOfBuilds: " << this->NumberOfBuilds << " (topology "
     << this->NumberOfTopologyBuilds << ")\n";
  os << indent << "LastBuildSeconds: " << this->LastBuildSeconds << "\n";
  os << indent << "LastTraceSeconds: " << this->LastTraceSeconds << "\n";
}
