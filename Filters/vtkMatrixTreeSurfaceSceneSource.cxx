// The triangle scenes: VTK's sources where one fits (vtkSphereSource, vtkParametricTorus through
// vtkParametricFunctionSource and vtkCleanPolyData, vtkPlaneSource through vtkTriangleFilter),
// written out by hand for NEEDLES (fanned caps). Every scene ends as bare geometry: double
// points and one cell array of triangles, then the optional FarFromOrigin transform.
#include "vtkMatrixTreeSurfaceSceneSource.h"

#include "mtSceneMesh.h"

#include "vtkCellArray.h"
#include "vtkCleanPolyData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkParametricFunctionSource.h"
#include "vtkParametricTorus.h"
#include "vtkPlaneSource.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkTriangleFilter.h"

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreeSurfaceSceneSource);

//==============================================================================
namespace
{
constexpr double TorusRingRadius = 1.0;
constexpr double TorusTubeRadius = 0.35;
constexpr int TorusBumps = 3;       // seeded sine waves on the tube radius
constexpr double PlaneJitter = 0.2; // in grid spacings: small enough to keep every triangle
constexpr double NeedleLength = 100.0;
constexpr double NeedleRadius = 1.0;
constexpr double FarCenter = 1.0e6;
constexpr double FarMeanEdgeLength = 1.0e-3;

//------------------------------------------------------------------------------
// Points (double) and triangles.
struct TriangleMesh : mtSceneMesh
{
  TriangleMesh()
    : mtSceneMesh(3)
  {
  }
};

// The triangles of `data` (which has no other cells) and its points.
TriangleMesh FromPolyData(vtkPolyData* data)
{
  TriangleMesh mesh;
  mesh.Points.resize(3 * data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    data->GetPoint(i, mesh.GetPoint(i));
  }
  vtkCellArray* polys = data->GetPolys();
  mesh.Cells.reserve(3 * polys->GetNumberOfCells());
  vtkIdType n;
  const vtkIdType* ids;
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    mesh.Cells.insert(mesh.Cells.end(), ids, ids + n);
  }
  return mesh;
}

// Six times the signed volume enclosed (divergence theorem; positive for outward normals).
double SignedVolume6(const TriangleMesh& mesh)
{
  long double sum = 0.0L;
  for (vtkIdType t = 0; t < mesh.GetNumberOfCells(); ++t)
  {
    const double* a = mesh.GetPoint(mesh.Cells[3 * t]);
    const double* b = mesh.GetPoint(mesh.Cells[3 * t + 1]);
    const double* c = mesh.GetPoint(mesh.Cells[3 * t + 2]);
    double bxc[3];
    vtkMath::Cross(b, c, bxc);
    sum += vtkMath::Dot(a, bxc);
  }
  return static_cast<double>(sum);
}

//------------------------------------------------------------------------------
TriangleMesh Sphere(vtkIdType target)
{
  // 2 T (P - 2) triangles (P counts the poles), with T about 2 (P - 2) for near-square cells at
  // the equator.
  const double n = static_cast<double>(target);
  const int phi = std::max(3, static_cast<int>(std::lround(2.0 + std::sqrt(n / 4.0))));
  const int theta = std::max(3, static_cast<int>(std::lround(n / (2.0 * (phi - 2)))));
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetCenter(0.0, 0.0, 0.0);
  sphere->SetThetaResolution(theta);
  sphere->SetPhiResolution(phi);
  sphere->LatLongTessellationOff();
  sphere->GenerateNormalsOff();
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->Update();
  return FromPolyData(sphere->GetOutput());
}

//------------------------------------------------------------------------------
TriangleMesh Torus(vtkIdType target, int seed)
{
  // 2 U V triangles, U about 3 V (the ring is about 3 times the tube's circumference).
  const double n = static_cast<double>(target);
  const int v = std::max(3, static_cast<int>(std::lround(std::sqrt(n / 6.0))));
  const int u = std::max(3, static_cast<int>(std::lround(n / (2.0 * v))));
  vtkNew<vtkParametricTorus> torus;
  torus->SetRingRadius(TorusRingRadius);
  torus->SetCrossSectionRadius(TorusTubeRadius);
  vtkNew<vtkParametricFunctionSource> source;
  source->SetParametricFunction(torus);
  source->SetUResolution(u + 1); // points along u, the seam's twice
  source->SetVResolution(v + 1);
  source->GenerateTextureCoordinatesOff();
  source->GenerateNormalsOff();
  source->SetScalarModeToNone();
  source->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  // The parametrization repeats the seam points (u = 0 and 2 pi agree only to rounding).
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(source->GetOutputPort());
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(1e-9);
  clean->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  clean->Update();
  TriangleMesh mesh = FromPolyData(clean->GetOutput());

  // Bumps: scale each point's offset from the tube's center line by 1 + sum of seeded waves
  // a sin(m u + k v + phase) in the torus angles u (around z) and v (around the tube). The
  // offset stays in the point's meridian plane, so the surface cannot intersect itself.
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  double amplitude[TorusBumps], phase[TorusBumps];
  int m[TorusBumps], k[TorusBumps];
  for (int b = 0; b < TorusBumps; ++b)
  {
    amplitude[b] = random->GetNextRangeValue(0.03, 0.065);
    phase[b] = random->GetNextRangeValue(0.0, 2.0 * vtkMath::Pi());
    m[b] = 2 + static_cast<int>(random->GetNextRangeValue(0.0, 5.0)); // 2..6
    k[b] = 1 + static_cast<int>(random->GetNextRangeValue(0.0, 3.0)); // 1..3
  }
  for (vtkIdType i = 0; i < mesh.GetNumberOfPoints(); ++i)
  {
    double* p = mesh.GetPoint(i);
    const double rho = std::hypot(p[0], p[1]);
    const double angleU = std::atan2(p[1], p[0]);
    const double angleV = std::atan2(p[2], rho - TorusRingRadius);
    double factor = 1.0;
    for (int b = 0; b < TorusBumps; ++b)
    {
      factor += amplitude[b] * std::sin(m[b] * angleU + k[b] * angleV + phase[b]);
    }
    const double newRho = TorusRingRadius + (rho - TorusRingRadius) * factor;
    p[0] *= newRho / rho;
    p[1] *= newRho / rho;
    p[2] *= factor;
  }
  return mesh;
}

//------------------------------------------------------------------------------
TriangleMesh Plane(vtkIdType target, int seed)
{
  const int n =
    std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(target) / 2.0))));
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(0.0, 0.0, 0.0);
  plane->SetPoint1(1.0, 0.0, 0.0);
  plane->SetPoint2(0.0, 1.0, 0.0);
  plane->SetResolution(n, n);
  plane->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(plane->GetOutputPort());
  triangles->Update();
  TriangleMesh mesh = FromPolyData(triangles->GetOutput());

  // Move the interior points by up to PlaneJitter spacings in x and y: no vertex can then
  // cross the opposite edge of any of its triangles (each stays over 0.7 spacings away).
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  const double h = 1.0 / n;
  for (vtkIdType i = 0; i < mesh.GetNumberOfPoints(); ++i)
  {
    double* p = mesh.GetPoint(i);
    const double dx = random->GetNextRangeValue(-PlaneJitter * h, PlaneJitter * h);
    const double dy = random->GetNextRangeValue(-PlaneJitter * h, PlaneJitter * h);
    if (p[0] > 0.0 && p[0] < 1.0 && p[1] > 0.0 && p[1] < 1.0)
    {
      p[0] += dx;
      p[1] += dy;
    }
    p[2] = 0.0;
  }
  return mesh;
}

//------------------------------------------------------------------------------
TriangleMesh Needles(vtkIdType target)
{
  const int k = std::max(3, static_cast<int>(std::lround(static_cast<double>(target) / 4.0)));
  TriangleMesh mesh;
  const double z0 = -0.5 * NeedleLength;
  const double z1 = 0.5 * NeedleLength;
  // Points: bottom rim 0..k-1, top rim k..2k-1, bottom center 2k, top center 2k+1.
  mesh.Points.resize(3 * (2 * k + 2));
  for (int i = 0; i < k; ++i)
  {
    const double theta = 2.0 * vtkMath::Pi() * i / k;
    const double x = NeedleRadius * std::cos(theta);
    const double y = NeedleRadius * std::sin(theta);
    double* bottom = mesh.GetPoint(i);
    double* top = mesh.GetPoint(k + i);
    bottom[0] = top[0] = x;
    bottom[1] = top[1] = y;
    bottom[2] = z0;
    top[2] = z1;
  }
  const vtkIdType bottomCenter = 2 * k;
  const vtkIdType topCenter = 2 * k + 1;
  double* center = mesh.GetPoint(bottomCenter);
  center[0] = center[1] = 0.0;
  center[2] = z0;
  center = mesh.GetPoint(topCenter);
  center[0] = center[1] = 0.0;
  center[2] = z1;
  // Outward windings: sides (b_i, b_i+1, t_i+1), (b_i, t_i+1, t_i); caps fanned.
  mesh.Cells.reserve(12 * k);
  for (vtkIdType i = 0; i < k; ++i)
  {
    const vtkIdType next = (i + 1) % k;
    mesh.Cells.insert(mesh.Cells.end(), { i, next, k + next });
    mesh.Cells.insert(mesh.Cells.end(), { i, k + next, k + i });
    mesh.Cells.insert(mesh.Cells.end(), { bottomCenter, next, i });
    mesh.Cells.insert(mesh.Cells.end(), { topCenter, k + i, k + next });
  }
  return mesh;
}

//------------------------------------------------------------------------------
// FarFromOrigin, in place.
} // namespace

//==============================================================================
vtkMatrixTreeSurfaceSceneSource::vtkMatrixTreeSurfaceSceneSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
const char* vtkMatrixTreeSurfaceSceneSource::GetSceneAsString()
{
  switch (this->Scene)
  {
    case SPHERE:
      return "Sphere";
    case NON_CONVEX:
      return "NonConvex";
    case PLANE:
      return "Plane";
    case NEEDLES:
      return "Needles";
    default:
      return "Unknown";
  }
}

//------------------------------------------------------------------------------
int vtkMatrixTreeSurfaceSceneSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  output->Initialize();
  this->UpdateProgress(0.0);

  TriangleMesh mesh;
  switch (this->Scene)
  {
    case SPHERE:
      mesh = Sphere(this->TargetNumberOfCells);
      break;
    case NON_CONVEX:
      mesh = Torus(this->TargetNumberOfCells, this->Seed);
      break;
    case PLANE:
      mesh = Plane(this->TargetNumberOfCells, this->Seed);
      break;
    case NEEDLES:
    default:
      mesh = Needles(this->TargetNumberOfCells);
      break;
  }
  this->UpdateProgress(0.7);
  if (mesh.GetNumberOfCells() == 0 || mesh.Cells.size() % 3 != 0)
  {
    vtkErrorMacro("Generating the " << this->GetSceneAsString() << " scene produced no triangles.");
    return 0;
  }

  // Closed scenes face outward (the parametric torus's winding is inward, for one).
  if (this->Scene != PLANE && SignedVolume6(mesh) < 0.0)
  {
    for (vtkIdType t = 0; t < mesh.GetNumberOfCells(); ++t)
    {
      std::swap(mesh.Cells[3 * t + 1], mesh.Cells[3 * t + 2]);
    }
  }
  if (this->FarFromOrigin)
  {
    mesh.ComputeFarTransform(FarMeanEdgeLength, FarCenter)
      .Apply(mesh.Points.data(), mesh.GetNumberOfPoints());
  }
  this->UpdateProgress(0.9);

  output->SetPoints(mesh.NewPoints());
  output->SetPolys(mesh.NewCells());
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeSurfaceSceneSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->GetSceneAsString() << "\n";
  os << indent << "Target Number Of Cells: " << this->TargetNumberOfCells << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "Far From Origin: " << (this->FarFromOrigin ? "On" : "Off") << "\n";
}
