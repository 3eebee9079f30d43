/*=============================================================================
  The speed-against-error report

  For every scene and method, in one process and with the same thread count:
   - build: seconds (OpenCL cold compile reported apart) and bytes (ours: the tree's buffers,
     exactly; VTK's: heap growth during BuildLocator, mallinfo2);
   - point location (tetrahedra): queries per second for uniform random points and for
     coherent points (along streamlines of the channel's analytic velocity field), and the
     error of each method against exact predicates (mt::test::ExactPointReference): the share
     of points misclassified inside/outside, and of cells returned that do not hold the point;
   - first hits (triangles): rays per second for primary rays (a pinhole camera) and for
     incoherent rays, wrong first hits against an independent grid walk
     (mt::test::RayReference), leaks of rays aimed exactly at vertices and edge midpoints, and
     the error of the hit distance.
  Then the sweeps of the error axes (precision, leaf budget, height, VTK's tolerances), the
  hard cases, and a memory roofline (dependent random reads per second on this machine).
=============================================================================*/
#include "mtBenchReport.h"
#include "mtBenchBuild.h"
#include "mtBenchEmbree.h"
#include "mtBenchFormat.h"
#include "mtBenchOpen3D.h"

#include "mtBenchPlot.h"
#include "mtBenchRender.h"
#include "mtExactReference.h"

#include "vtkCellLocator.h"
#include "vtkCellTreeLocator.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkModifiedBSPTree.h"
#include "vtkNew.h"
#include "vtkOBBTree.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVersion.h"
#include "vtksys/SystemTools.hxx"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

namespace
{
using mt::bench::Bytes;
using mt::bench::Clock;
using mt::bench::Fixed;
using mt::bench::HeapInUse;
using mt::bench::MRate;
using mt::bench::Since;

std::string Sci(double value)
{
  if (value == 0.0)
  {
    return "0";
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2e", value);
  return buffer;
}

//------------------------------------------------------------------------------
// One row of the CSV and of the report's tables.
struct Row
{
  std::string Scene, Workload, Method;
  long long Cells = 0;
  double BuildSeconds = 0, Bytes = 0;
  double PointerTreeBytes = 0; // ours: a pointer-based tree with the same nodes and leaves
  long long Queries = 0;
  double Seconds = 0;    // for the queries
  double Rate = 0;       // queries per second
  double Errors = 0;     // share misclassified (points) or wrong first hits (rays)
  double WrongCells = 0; // points: share of returned cells that do not hold the point
  double Leaks = 0;      // rays: share of aimed rays that leak
  double DistanceError = 0;
  std::string Note;
};

//------------------------------------------------------------------------------
// Scenes.
struct Scene
{
  std::string Name;
  vtkSmartPointer<vtkUnstructuredGrid> Volume;
  vtkSmartPointer<vtkPolyData> Surface;
  bool Channel = false; // the analytic field applies (streamlines)
  int RaySide = 512;    // primary rays: RaySide^2, as many incoherent
};

// "channel 1e6": the scene's name with its cell count rounded to a power of ten.
std::string SizeLabel(const std::string& name, vtkIdType cells)
{
  const int power = static_cast<int>(std::lround(std::log10(std::max<double>(1.0, double(cells)))));
  return name + " 1e" + std::to_string(power);
}

// `sized`: the name gets the cell count ("channel 1e6").
Scene TetScene(
  const std::string& name, int which, vtkIdType cells, bool far = false, bool sized = true)
{
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->SetFarFromOrigin(far);
  source->Update();
  Scene s;
  s.Name = sized ? SizeLabel(name, source->GetOutput()->GetNumberOfCells()) : name;
  s.Volume = source->GetOutput();
  s.Channel = which == vtkMatrixTreeTetSceneSource::CHANNEL && !far;
  return s;
}

Scene SurfaceScene(const std::string& name, int which, vtkIdType cells, bool sized = true)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->Update();
  Scene s;
  s.Name = sized ? SizeLabel(name, source->GetOutput()->GetNumberOfCells()) : name;
  s.Surface = source->GetOutput();
  return s;
}

// A mesh the caller read (the CLI reads by extension): tetrahedra or a triangle surface.
bool ClassifyScene(const std::string& name, vtkDataSet* data, Scene& scene, std::string& error)
{
  scene.Name = name;
  scene.Volume = vtkUnstructuredGrid::SafeDownCast(data);
  scene.Surface = vtkPolyData::SafeDownCast(data);
  if ((!scene.Volume && !scene.Surface) || !data || data->GetNumberOfCells() == 0)
  {
    error = name + ": not an unstructured grid of tetrahedra or a polydata surface, or empty";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// Queries.
// The exact reference's cell of every point (-1 outside), over all cores.
std::vector<vtkIdType> ExactCells(
  const mt::test::ExactPointReference& reference, const std::vector<double>& points)
{
  const long long n = static_cast<long long>(points.size() / 3);
  std::vector<vtkIdType> cells(n);
  vtkSMPTools::For(0, n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        cells[i] = reference.Locate(&points[3 * i]);
      }
    });
  return cells;
}

std::vector<double> RandomPoints(vtkDataSet* data, long long n, unsigned seed)
{
  double b[6];
  data->GetBounds(b);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> p(3 * n);
  for (long long i = 0; i < n; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      p[3 * i + a] = b[2 * a] + unit(rng) * (b[2 * a + 1] - b[2 * a]);
    }
  }
  return p;
}

// Points along streamlines of the channel's analytic velocity field (RK4), in order.
std::vector<double> StreamlinePoints(long long n, unsigned seed)
{
  double bounds[6];
  vtkMatrixTreeTetSceneSource::GetChannelBounds(bounds);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> points;
  points.reserve(3 * n);
  const double h = 0.01;
  while (static_cast<long long>(points.size() / 3) < n)
  {
    double x[3] = { bounds[0] + 0.1, bounds[2] + 0.5 + unit(rng) * (bounds[3] - bounds[2] - 1.0),
      bounds[4] + 0.1 + unit(rng) * (bounds[5] - bounds[4] - 0.2) };
    for (int step = 0; step < 4000 && static_cast<long long>(points.size() / 3) < n; ++step)
    {
      auto velocity = [](const double p[3], double v[3])
      { vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(p, v); };
      double k1[3], k2[3], k3[3], k4[3], y[3];
      velocity(x, k1);
      for (int a = 0; a < 3; ++a)
      {
        y[a] = x[a] + 0.5 * h * k1[a];
      }
      velocity(y, k2);
      for (int a = 0; a < 3; ++a)
      {
        y[a] = x[a] + 0.5 * h * k2[a];
      }
      velocity(y, k3);
      for (int a = 0; a < 3; ++a)
      {
        y[a] = x[a] + h * k3[a];
      }
      velocity(y, k4);
      for (int a = 0; a < 3; ++a)
      {
        x[a] += h / 6.0 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a]);
      }
      if (x[0] > bounds[1] || k1[0] * k1[0] + k1[1] * k1[1] < 1e-12)
      {
        break;
      }
      points.insert(points.end(), x, x + 3);
    }
  }
  return points;
}

struct Rays
{
  std::vector<double> Origins, Directions; // direction: to the end point (t in [0, 1])
  // Aimed rays: whether the exact reference hits the surface by the aimed point (t <= 1). A ray
  // aimed at a vertex or edge that only grazes the surface (a needle's tip, the torus's
  // silhouette) may rightly miss: only the rays the reference hits can leak.
  std::vector<char> ReferenceHits;
  long long Count() const { return static_cast<long long>(this->Origins.size() / 3); }
};

void SceneSphere(vtkDataSet* data, double center[3], double& radius)
{
  double b[6];
  data->GetBounds(b);
  radius = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    center[a] = 0.5 * (b[2 * a] + b[2 * a + 1]);
    radius += 0.25 * (b[2 * a + 1] - b[2 * a]) * (b[2 * a + 1] - b[2 * a]);
  }
  radius = std::sqrt(radius);
}

// A pinhole camera looking at the scene from a diagonal, side x side pixels, rays 3 radii long.
Rays PrimaryRays(vtkDataSet* data, int side)
{
  double c[3], r;
  SceneSphere(data, c, r);
  const double eye[3] = { c[0] + 1.6 * r, c[1] + 1.1 * r, c[2] + 1.3 * r };
  double forward[3] = { c[0] - eye[0], c[1] - eye[1], c[2] - eye[2] };
  const double fl =
    std::sqrt(forward[0] * forward[0] + forward[1] * forward[1] + forward[2] * forward[2]);
  for (double& f : forward)
  {
    f /= fl;
  }
  double up[3] = { 0, 0, 1 }, right[3];
  right[0] = forward[1] * up[2] - forward[2] * up[1];
  right[1] = forward[2] * up[0] - forward[0] * up[2];
  right[2] = forward[0] * up[1] - forward[1] * up[0];
  const double rl = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
  for (double& v : right)
  {
    v /= rl;
  }
  up[0] = right[1] * forward[2] - right[2] * forward[1];
  up[1] = right[2] * forward[0] - right[0] * forward[2];
  up[2] = right[0] * forward[1] - right[1] * forward[0];
  const double half = std::tan(0.5 * 35.0 * 3.141592653589793 / 180.0);
  Rays rays;
  for (int j = 0; j < side; ++j)
  {
    for (int i = 0; i < side; ++i)
    {
      const double u = (2.0 * (i + 0.5) / side - 1.0) * half;
      const double v = (2.0 * (j + 0.5) / side - 1.0) * half;
      rays.Origins.insert(rays.Origins.end(), eye, eye + 3);
      for (int a = 0; a < 3; ++a)
      {
        rays.Directions.push_back(4.0 * r * (forward[a] + u * right[a] + v * up[a]));
      }
    }
  }
  return rays;
}

// Incoherent rays: random points of a sphere around the scene to random points near its
// middle.
Rays IncoherentRays(vtkDataSet* data, long long n, unsigned seed)
{
  double c[3], r;
  SceneSphere(data, c, r);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Rays rays;
  for (long long k = 0; k < n; ++k)
  {
    double g[3] = { normal(rng), normal(rng), normal(rng) };
    const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int a = 0; a < 3; ++a)
    {
      const double o = c[a] + 1.5 * r * g[a] / gl;
      const double target = c[a] + 0.5 * r * unit(rng);
      rays.Origins.push_back(o);
      rays.Directions.push_back(2.0 * (target - o));
    }
  }
  return rays;
}

// Rays aimed exactly at vertices and edge midpoints from outside, roughly along the radius: on
// a convex surface they cross it there; elsewhere some only graze it (see the report's text).
Rays AimedRays(vtkPolyData* surface, long long n, unsigned seed)
{
  double c[3], r;
  SceneSphere(surface, c, r);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Rays rays;
  vtkNew<vtkIdList> ids;
  const vtkIdType cells = surface->GetNumberOfCells();
  for (long long k = 0; k < n; ++k)
  {
    const vtkIdType cell = static_cast<vtkIdType>((k * 7919) % cells);
    surface->GetCellPoints(cell, ids);
    double a[3], b[3], target[3];
    surface->GetPoint(ids->GetId(0), a);
    surface->GetPoint(ids->GetId(1), b);
    for (int d = 0; d < 3; ++d)
    {
      target[d] = k % 2 ? a[d] : 0.5 * (a[d] + b[d]);
    }
    double out[3];
    for (int d = 0; d < 3; ++d)
    {
      out[d] = target[d] - c[d];
    }
    const double ol = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]) + 1e-300;
    for (int d = 0; d < 3; ++d)
    {
      const double o = target[d] + 0.5 * r * (out[d] / ol + 0.3 * unit(rng));
      rays.Origins.push_back(o);
      rays.Directions.push_back(target[d] - o);
    }
  }
  return rays;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDoubleArray> Array3(const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / 3));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}

// VTK's locators, by name.
vtkSmartPointer<vtkAbstractCellLocator> MakePeer(const std::string& name)
{
  if (name == "vtkStaticCellLocator")
  {
    return vtkSmartPointer<vtkStaticCellLocator>::New();
  }
  if (name == "vtkCellTreeLocator")
  {
    return vtkSmartPointer<vtkCellTreeLocator>::New();
  }
  if (name == "vtkCellLocator")
  {
    return vtkSmartPointer<vtkCellLocator>::New();
  }
  if (name == "vtkModifiedBSPTree")
  {
    return vtkSmartPointer<vtkModifiedBSPTree>::New();
  }
  return vtkSmartPointer<vtkOBBTree>::New();
}

// VTK 9.1's vtkModifiedBSPTree::BuildLocator does nothing: the first query builds the tree.
bool BuildsAtFirstQuery(const std::string& name)
{
  return name == "vtkModifiedBSPTree";
}

// VTK 9.1's locators whose queries may not be shared across threads: vtkModifiedBSPTree's
// FindCell and IntersectWithLine crash (measured: segfault in FindCell under vtkSMPTools), and
// so does vtkCellTreeLocator's IntersectWithLine (a segfault in CI's `bench --quick`, incoherent
// rays; its point queries give wrong answers instead, which the report shows). Their SMP rows
// are left out and the report says why.
bool SharedQueriesCrash(const std::string& name, bool rays)
{
  return name == "vtkModifiedBSPTree" || (rays && name == "vtkCellTreeLocator");
}

// The error of point-location answers against the exact reference.
void PointErrors(const mt::test::ExactPointReference& reference, const std::vector<double>& points,
  const std::vector<vtkIdType>& expected, const std::vector<vtkIdType>& got, long long n, Row& row)
{
  long long misclassified = 0, wrong = 0, returned = 0;
  for (long long i = 0; i < n; ++i)
  {
    misclassified += (got[i] >= 0) != (expected[i] >= 0);
    if (got[i] >= 0)
    {
      ++returned;
      wrong += got[i] != expected[i] && !reference.Contains(got[i], &points[3 * i]);
    }
  }
  row.Errors = static_cast<double>(misclassified) / n;
  row.WrongCells = returned ? static_cast<double>(wrong) / returned : 0.0;
}

//------------------------------------------------------------------------------
struct Report
{
  const mtBenchOptions& Options;
  std::ostream& Log;
  std::vector<Row> Rows;
  std::ostringstream Hard;
  std::ostringstream Sweeps;
  std::string Roofline;
  double RooflineReadsPerSecond = 0;
  double CompileCold = 0;

  Report(const mtBenchOptions& o, std::ostream& log)
    : Options(o)
    , Log(log)
  {
  }

  long long Scaled(long long n) const
  {
    return this->Options.Quick ? std::max<long long>(1000, n / 100) : n;
  }

  // Locators built once per scene and setting, then queried by every workload: the cache is
  // cleared when a new scene starts.
  struct Built
  {
    vtkSmartPointer<vtkObject> Locator;
    double Seconds = 0, Bytes = 0;
    double PointerTreeBytes = 0; // ours: a pointer-based tree with the same nodes and leaves
    double Leaks = -1;           // rays: measured once per locator
  };
  std::map<std::string, Built> Cache;

  Built& Lookup(const std::string& scene, const std::string& key, bool& fresh)
  {
    // One locator at a time: the loops run every workload of one setting before the next,
    // so a miss frees the previous locator (a 1e6 scene's trees are large).
    const std::string full = scene + "|" + key;
    fresh = this->Cache.find(full) == this->Cache.end();
    if (fresh)
    {
      this->Cache.clear();
    }
    return this->Cache[full];
  }

  static std::string OurName(int kind, int precision, int backend)
  {
    return std::string("matrix ") + vtkMatrixTreeLocator::GetTreeTypeAsString(kind) + " " +
      vtkMatrixTreeLocator::GetPrecisionAsString(precision) + " " +
      (backend == vtkMatrixTreeLocator::OPENCL ? "OpenCL" : "host");
  }

  vtkMatrixTreeLocator* BuildOurs(
    Row& row, vtkDataSet* data, int kind, int precision, int backend, int budget, int height)
  {
    // FLOAT32 and ADAPTIVE query the same tree (precision is a query setting; only FLOAT64
    // builds without the float margin), so they share one build.
    const std::string shape = std::to_string(kind) + " " + std::to_string(backend) + " " +
      std::to_string(precision == vtkMatrixTreeLocator::FLOAT64) + " " + std::to_string(budget) +
      " " + std::to_string(height);
    bool fresh = false;
    Built& b = this->Lookup(row.Scene, shape, fresh);
    if (!fresh)
    {
      vtkMatrixTreeLocator* shared = vtkMatrixTreeLocator::SafeDownCast(b.Locator);
      shared->SetPrecision(precision);
      const vtkMTimeType builds = shared->GetBuildTime();
      shared->BuildLocator(); // no rebuild: the structure settings are unchanged
      if (shared->GetBuildTime() != builds)
      {
        b.Seconds = shared->GetLastBuildTime();
      }
    }
    else
    {
      auto locator = vtkSmartPointer<vtkMatrixTreeLocator>::New();
      locator->SetDataSet(data);
      locator->SetTreeType(kind);
      locator->SetPrecision(precision);
      locator->SetBackend(backend);
      locator->SetLeafBudget(budget);
      locator->SetMaxHeight(height);
      const auto t0 = Clock::now();
      locator->BuildLocator();
      b.Seconds = Since(t0);
      b.Bytes = static_cast<double>(locator->GetMemorySize());
      b.PointerTreeBytes = static_cast<double>(locator->GetPointerTreeMemorySize());
      b.Locator = locator;
    }
    row.BuildSeconds = b.Seconds;
    row.Bytes = b.Bytes;
    row.PointerTreeBytes = b.PointerTreeBytes;
    return vtkMatrixTreeLocator::SafeDownCast(b.Locator);
  }

  // VTK's bytes: heap growth during BuildLocator.
  vtkAbstractCellLocator* BuildPeer(
    Row& row, vtkDataSet* data, const std::string& name, double tolerance)
  {
    bool fresh = false;
    Built& b = this->Lookup(row.Scene, name + " " + std::to_string(tolerance), fresh);
    if (fresh)
    {
      auto locator = MakePeer(name);
      locator->SetDataSet(data);
      if (tolerance >= 0)
      {
        locator->SetTolerance(tolerance);
      }
      const std::size_t before = HeapInUse();
      const auto t0 = Clock::now();
      locator->BuildLocator();
      if (BuildsAtFirstQuery(name))
      {
        double center[3];
        data->GetCenter(center);
        vtkNew<vtkGenericCell> cell;
        double pcoords[3], weights[32];
        locator->FindCell(center, 0.0, cell, pcoords, weights);
      }
      b.Seconds = Since(t0);
      b.Bytes = static_cast<double>(HeapInUse() - before);
      b.Locator = locator;
    }
    row.BuildSeconds = b.Seconds;
    row.Bytes = b.Bytes;
    if (BuildsAtFirstQuery(name))
    {
      row.Note = "build: BuildLocator and one query (VTK 9.1 builds it at the first query)";
    }
    return vtkAbstractCellLocator::SafeDownCast(b.Locator);
  }

  // Our locator on point queries.
  Row OursPoints(const Scene& s, const std::string& workload, int kind, int precision, int backend,
    const std::vector<double>& points, const std::vector<vtkIdType>& expected,
    const mt::test::ExactPointReference& reference, int budget = 0, int height = 0)
  {
    Row row;
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Volume->GetNumberOfCells();
    row.Method = OurName(kind, precision, backend);
    vtkMatrixTreeLocator* locator =
      this->BuildOurs(row, s.Volume, kind, precision, backend, budget, height);
    const long long n = static_cast<long long>(points.size() / 3);
    auto array = Array3(points);
    vtkNew<vtkIdTypeArray> ids;
    locator->FindCellsForPoints(array, ids); // warm (device copies, caches)
    const auto t1 = Clock::now();
    locator->FindCellsForPoints(array, ids);
    row.Seconds = Since(t1);
    row.Queries = n;
    row.Rate = n / row.Seconds;
    std::vector<vtkIdType> got(ids->GetPointer(0), ids->GetPointer(0) + n);
    PointErrors(reference, points, expected, got, n, row);
    row.Note = "fast " + std::to_string(locator->GetLastCertifiedFloat()) + ", double " +
      std::to_string(locator->GetLastRedoneInDouble()) + ", exact " +
      std::to_string(locator->GetLastDecidedExactly()) + "; tests/query " +
      Fixed(double(locator->GetLastPrimitiveTests()) / n, 1) + ", lookups/query " +
      Fixed(double(locator->GetLastNodeLookups()) / n, 1) + ", leaf items/cell " +
      Fixed(double(locator->GetNumberOfLeafItems()) / s.Volume->GetNumberOfCells(), 2) +
      ", height " + std::to_string(locator->GetTreeHeight());
    return row;
  }

  // Runs queries [0, cap) in chunks, serially or over all cores, until done or the time box
  // (Options.PeerSeconds) is spent; returns how many ran (a prefix). Slow peers are measured
  // on fewer queries, their rate per query is what the report compares.
  template <typename Body>
  long long TimeBoxed(long long cap, bool smp, Body&& body) const
  {
    const auto start = Clock::now();
    long long done = 0;
    long long chunk = 256;
    while (done < cap)
    {
      const long long end = std::min(cap, done + chunk);
      if (smp)
      {
        vtkSMPTools::For(done, end, body);
      }
      else
      {
        body(done, end);
      }
      done = end;
      if (Since(start) > this->Options.PeerSeconds)
      {
        break;
      }
      chunk = std::min<long long>(chunk * 2, 65536);
    }
    return done;
  }

  // A VTK locator on point queries, serial or over all cores.
  Row PeerPoints(const Scene& s, const std::string& workload, const std::string& name, bool smp,
    const std::vector<double>& points, const std::vector<vtkIdType>& expected,
    const mt::test::ExactPointReference& reference, double tolerance = -1, double tol2 = 0)
  {
    Row row;
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Volume->GetNumberOfCells();
    row.Method = name + (smp ? " SMP" : " serial");
    vtkAbstractCellLocator* locator = this->BuildPeer(row, s.Volume, name, tolerance);
    const long long cap =
      std::min<long long>(static_cast<long long>(points.size() / 3), this->Options.PeerPoints);
    std::vector<vtkIdType> got(cap, -1);
    vtkSMPThreadLocalObject<vtkGenericCell> cells;
    const auto t1 = Clock::now();
    const long long n = this->TimeBoxed(cap, smp,
      [&](vtkIdType b, vtkIdType e)
      {
        vtkGenericCell* cell = cells.Local();
        double pcoords[3], weights[32];
        for (vtkIdType i = b; i < e; ++i)
        {
          double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
          got[i] = locator->FindCell(x, tol2, cell, pcoords, weights);
        }
      });
    row.Seconds = Since(t1);
    got.resize(n);
    row.Queries = n;
    row.Rate = n / row.Seconds;
    PointErrors(reference, points, expected, got, n, row);
    this->CompareWithSerial(smp, got, row);
    return row;
  }

  // A VTK locator's answers over all cores should be its serial answers: where they differ the
  // locator is not thread-safe in this VTK, and the row says so.
  std::vector<vtkIdType> SerialAnswers;
  void CompareWithSerial(bool smp, const std::vector<vtkIdType>& got, Row& row)
  {
    if (!smp)
    {
      this->SerialAnswers = got;
      return;
    }
    long long differ = 0;
    for (std::size_t i = 0; i < got.size() && i < this->SerialAnswers.size(); ++i)
    {
      differ += got[i] != this->SerialAnswers[i];
    }
    if (differ)
    {
      row.Note = std::to_string(differ) + " answers differ from the serial run (not thread-safe)";
    }
  }

  // Ray errors against the reference: wrong first hits and the largest distance error.
  void RayErrors(const Rays& rays, const std::vector<vtkIdType>& expected,
    const std::vector<double>& expectedT, const std::vector<vtkIdType>& got,
    const std::vector<double>& gotT, double scale, long long n, Row& row)
  {
    long long wrong = 0;
    double worst = 0;
    for (long long i = 0; i < n; ++i)
    {
      // A different triangle at the same distance (a ray through a shared edge or vertex) is
      // a tie, not an error; the distance error is measured on every hit.
      const double* d = &rays.Directions[3 * i];
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const bool bothHit = got[i] >= 0 && expected[i] >= 0;
      const double error = bothHit ? std::abs(gotT[i] - expectedT[i]) * len / scale : 0.0;
      wrong +=
        (got[i] >= 0) != (expected[i] >= 0) || (bothHit && got[i] != expected[i] && error > 1e-6);
      worst = std::max(worst, error);
    }
    row.Errors = static_cast<double>(wrong) / n;
    row.DistanceError = worst;
  }

  // A leak: the reference hits by the aimed point, the method misses or hits beyond it.
  static bool Leaks(const Rays& aimed, long long i, bool hit, double t)
  {
    return aimed.ReferenceHits[i] && (!hit || t > 1.0 + 1e-9);
  }
  static double LeakShare(
    const Rays& aimed, const std::vector<vtkIdType>& got, const std::vector<double>& t)
  {
    long long leaks = 0, crossing = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
    {
      crossing += aimed.ReferenceHits[i];
      leaks += Leaks(aimed, static_cast<long long>(i), got[i] >= 0, t[i]);
    }
    return crossing ? static_cast<double>(leaks) / crossing : 0.0;
  }

  Row OursRays(const Scene& s, const std::string& workload, int kind, int precision, int backend,
    const Rays& rays, const std::vector<vtkIdType>& expected, const std::vector<double>& expectedT,
    const Rays& aimed)
  {
    Row row;
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Surface->GetNumberOfCells();
    row.Method = OurName(kind, precision, backend);
    vtkMatrixTreeLocator* locator = this->BuildOurs(row, s.Surface, kind, precision, backend, 0, 0);
    auto origins = Array3(rays.Origins), directions = Array3(rays.Directions);
    vtkNew<vtkIdTypeArray> ids;
    vtkNew<vtkDoubleArray> t;
    locator->IntersectRays(origins, directions, 1.0, ids, t); // warm
    const auto t1 = Clock::now();
    locator->IntersectRays(origins, directions, 1.0, ids, t);
    row.Seconds = Since(t1);
    const long long n = rays.Count();
    row.Queries = n;
    row.Rate = n / row.Seconds;
    std::vector<vtkIdType> got(ids->GetPointer(0), ids->GetPointer(0) + n);
    std::vector<double> gotT(t->GetPointer(0), t->GetPointer(0) + n);
    double c[3], r;
    SceneSphere(s.Surface, c, r);
    this->RayErrors(rays, expected, expectedT, got, gotT, r, n, row);
    row.Note = "tests/ray " + Fixed(double(locator->GetLastPrimitiveTests()) / n, 1) +
      ", lookups/ray " + Fixed(double(locator->GetLastNodeLookups()) / n, 1) +
      ", redone in double " + std::to_string(locator->GetLastRedoneInDouble()) +
      ", leaf items/cell " +
      Fixed(double(locator->GetNumberOfLeafItems()) / s.Surface->GetNumberOfCells(), 2) +
      ", height " + std::to_string(locator->GetTreeHeight());
    // Leaks on rays aimed at vertices and edges.
    auto ao = Array3(aimed.Origins), ad = Array3(aimed.Directions);
    locator->IntersectRays(ao, ad, 2.0, ids, t);
    std::vector<vtkIdType> aimedGot(ids->GetPointer(0), ids->GetPointer(0) + aimed.Count());
    std::vector<double> aimedT(t->GetPointer(0), t->GetPointer(0) + aimed.Count());
    row.Leaks = LeakShare(aimed, aimedGot, aimedT);
    return row;
  }

  Row PeerRays(const Scene& s, const std::string& workload, const std::string& name, bool smp,
    const Rays& rays, const std::vector<vtkIdType>& expected, const std::vector<double>& expectedT,
    const Rays& aimed, double tolerance = 0.0)
  {
    Row row;
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Surface->GetNumberOfCells();
    row.Method = name + (smp ? " SMP" : " serial");
    vtkAbstractCellLocator* locator = this->BuildPeer(row, s.Surface, name, -1);
    const long long cap = std::min<long long>(rays.Count(), this->Options.PeerPoints / 4);
    std::vector<vtkIdType> got(cap, -1);
    std::vector<double> gotT(cap, 1.0);
    auto cast = [&](vtkIdType i, vtkGenericCell* cell)
    {
      const double* o = &rays.Origins[3 * i];
      const double* d = &rays.Directions[3 * i];
      const double end[3] = { o[0] + d[0], o[1] + d[1], o[2] + d[2] };
      double t, x[3], pcoords[3];
      int subId;
      vtkIdType cellId = -1;
      if (locator->IntersectWithLine(o, end, tolerance, t, x, pcoords, subId, cellId, cell))
      {
        got[i] = cellId;
        gotT[i] = t;
      }
    };
    vtkSMPThreadLocalObject<vtkGenericCell> cells;
    const auto t1 = Clock::now();
    const long long n = this->TimeBoxed(cap, smp,
      [&](vtkIdType b, vtkIdType e)
      {
        vtkGenericCell* cell = cells.Local();
        for (vtkIdType i = b; i < e; ++i)
        {
          cast(i, cell);
        }
      });
    row.Seconds = Since(t1);
    got.resize(n);
    gotT.resize(n);
    row.Queries = n;
    row.Rate = n / row.Seconds;
    double c[3], r;
    SceneSphere(s.Surface, c, r);
    this->RayErrors(rays, expected, expectedT, got, gotT, r, n, row);
    this->CompareWithSerial(smp, got, row);
    // Leaks (serially: a few thousand rays, once per locator).
    Built& built = this->Cache.begin()->second;
    if (built.Leaks >= 0)
    {
      row.Leaks = built.Leaks;
      return row;
    }
    vtkNew<vtkGenericCell> cell;
    long long leaks = 0, m = 0, crossing = 0;
    const long long cap2 = std::min<long long>(aimed.Count(), 4000);
    const auto t2 = Clock::now();
    for (long long i = 0; i < cap2 && (i < 64 || Since(t2) < this->Options.PeerSeconds); ++i, ++m)
    {
      const double* o = &aimed.Origins[3 * i];
      const double* d = &aimed.Directions[3 * i];
      const double end[3] = { o[0] + 2 * d[0], o[1] + 2 * d[1], o[2] + 2 * d[2] };
      double t, x[3], pcoords[3];
      int subId;
      vtkIdType cellId = -1;
      const int hit =
        locator->IntersectWithLine(o, end, tolerance, t, x, pcoords, subId, cellId, cell);
      crossing += aimed.ReferenceHits[i];
      leaks += Leaks(aimed, i, hit != 0, 2.0 * t);
    }
    row.Leaks = crossing ? static_cast<double>(leaks) / crossing : 0.0;
    built.Leaks = row.Leaks;
    return row;
  }

  // Embree 3 on the same rays (rtcIntersect1 over all cores, float BVH, no certificate): build,
  // trace (the second of two), errors against the reference, leaks on the aimed rays.
  Row EmbreeRays(const Scene& s, const std::string& workload, const Rays& rays,
    const std::vector<vtkIdType>& expected, const std::vector<double>& expectedT, const Rays& aimed)
  {
    Row row;
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Surface->GetNumberOfCells();
    row.Method = "Embree 3 rtcIntersect1 (all cores)";
    mtEmbreeScene embree;
    row.BuildSeconds = embree.Build(s.Surface);
    const long long n = rays.Count();
    std::vector<long long> cells;
    std::vector<float> tf;
    embree.Trace(rays.Origins.data(), rays.Directions.data(), n, 1.0, cells, tf);
    row.Seconds = embree.Trace(rays.Origins.data(), rays.Directions.data(), n, 1.0, cells, tf);
    row.Queries = n;
    row.Rate = n / row.Seconds;
    const std::vector<vtkIdType> got(cells.begin(), cells.end());
    const std::vector<double> gotT(tf.begin(), tf.end());
    double c[3], r;
    SceneSphere(s.Surface, c, r);
    this->RayErrors(rays, expected, expectedT, got, gotT, r, n, row);
    embree.Trace(aimed.Origins.data(), aimed.Directions.data(), aimed.Count(), 2.0, cells, tf);
    row.Leaks = LeakShare(aimed, std::vector<vtkIdType>(cells.begin(), cells.end()),
      std::vector<double>(tf.begin(), tf.end()));
    row.Note = "float BVH, first hits uncertified; bytes not reported by Embree";
    return row;
  }

  // Open3D's RaycastingScene on the same rays in its own process (mtOpen3DTrace): build (the
  // triangles added and a first query), trace (best of two), errors, leaks on the aimed rays.
  // False, with a log line, when it cannot run.
  bool Open3DRays(const Scene& s, const std::string& python, const std::string& workload,
    const Rays& rays, const std::vector<vtkIdType>& expected, const std::vector<double>& expectedT,
    const Rays& aimed, Row& row)
  {
    row.Scene = s.Name;
    row.Workload = workload;
    row.Cells = s.Surface->GetNumberOfCells();
    row.Method = "Open3D RaycastingScene (own process)";
    std::vector<long long> cells;
    std::vector<double> t;
    std::string why;
    double aimedBuild = 0.0, aimedTrace = 0.0;
    if (!mtOpen3DTrace(python, s.Surface, rays.Origins, rays.Directions, 1.0, 2, row.BuildSeconds,
          row.Seconds, cells, t, why) ||
      !mtOpen3DTrace(python, s.Surface, aimed.Origins, aimed.Directions, 2.0, 1, aimedBuild,
        aimedTrace, this->Open3DAimed, this->Open3DAimedT, why))
    {
      this->Log << "  " << s.Name << " | " << workload << " | Open3D not run: " << why << "\n";
      return false;
    }
    const long long n = rays.Count();
    row.Queries = n;
    row.Rate = n / row.Seconds;
    double c[3], r;
    SceneSphere(s.Surface, c, r);
    this->RayErrors(
      rays, expected, expectedT, std::vector<vtkIdType>(cells.begin(), cells.end()), t, r, n, row);
    row.Leaks =
      LeakShare(aimed, std::vector<vtkIdType>(this->Open3DAimed.begin(), this->Open3DAimed.end()),
        this->Open3DAimedT);
    row.Note = "Embree inside (float), open3d-cpu wheel; build includes the first query";
    return true;
  }
  std::vector<long long> Open3DAimed;
  std::vector<double> Open3DAimedT;

  void Add(const Row& row)
  {
    this->Log << "  " << row.Scene << " | " << row.Workload << " | " << row.Method << ": "
              << MRate(row.Rate) << " M/s, build " << Fixed(row.BuildSeconds, 3) << " s, errors "
              << Sci(row.Errors) << " " << row.Note << "\n";
    this->Log.flush();
    this->Rows.push_back(row);
  }

  //----------------------------------------------------------------------------
  void PointLocation(const Scene& s)
  {
    this->Log << "scene " << s.Name << " (" << s.Volume->GetNumberOfCells() << " tetrahedra)\n";
    const mt::test::ExactPointReference reference(s.Volume);
    struct Workload
    {
      std::string Name;
      std::vector<double> Points;
      std::vector<vtkIdType> Expected;
    };
    std::vector<Workload> workloads;
    workloads.push_back(
      { "points random", RandomPoints(s.Volume, this->Scaled(this->Options.Points), 1), {} });
    if (s.Channel)
    {
      workloads.push_back(
        { "points coherent", StreamlinePoints(this->Scaled(this->Options.Points), 2), {} });
    }
    for (Workload& w : workloads)
    {
      w.Expected = ExactCells(reference, w.Points);
    }
    // Every setting runs all workloads on one build; FLOAT32 and ADAPTIVE share the build.
    // On the largest scenes FLOAT64 (its own build, without the float margin) runs for the
    // octree only, to keep the report within its time; the smaller scenes have every kind.
    const bool largest = s.Volume->GetNumberOfCells() > 500000;
    for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
    {
      for (int kind = 0; kind < 3; ++kind)
      {
        for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::ADAPTIVE,
               vtkMatrixTreeLocator::FLOAT64 })
        {
          if (largest && kind != 0 && precision == vtkMatrixTreeLocator::FLOAT64)
          {
            continue;
          }
          for (const Workload& w : workloads)
          {
            this->Add(this->OursPoints(
              s, w.Name, kind, precision, backend, w.Points, w.Expected, reference));
          }
        }
      }
    }
    for (const char* peer :
      { "vtkStaticCellLocator", "vtkCellTreeLocator", "vtkCellLocator", "vtkModifiedBSPTree" })
    {
      for (const Workload& w : workloads)
      {
        for (bool smp : { false, true })
        {
          if (!smp || !SharedQueriesCrash(peer, false))
          {
            this->Add(this->PeerPoints(s, w.Name, peer, smp, w.Points, w.Expected, reference));
          }
        }
      }
    }
  }

  void FirstHits(const Scene& s)
  {
    this->Log << "scene " << s.Name << " (" << s.Surface->GetNumberOfCells() << " triangles)\n";
    const mt::test::RayReference reference(s.Surface);
    Rays aimed = AimedRays(s.Surface, this->Scaled(20000), 3);
    aimed.ReferenceHits.assign(aimed.Count(), 0);
    vtkSMPTools::For(0, aimed.Count(),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          double t = 2.0;
          const vtkIdType hit =
            reference.FirstHit(&aimed.Origins[3 * i], &aimed.Directions[3 * i], 2.0, t);
          aimed.ReferenceHits[i] = hit >= 0 && t <= 1.0 + 1e-9;
        }
      });
    struct Workload
    {
      std::string Name;
      Rays R;
      std::vector<vtkIdType> Expected;
      std::vector<double> ExpectedT;
    };
    std::vector<Workload> workloads;
    const int side = this->Options.Quick ? 48 : s.RaySide;
    workloads.push_back({ "rays primary", PrimaryRays(s.Surface, side), {}, {} });
    workloads.push_back({ "rays incoherent", IncoherentRays(s.Surface, side * side, 4), {}, {} });
    for (Workload& w : workloads)
    {
      const long long n = w.R.Count();
      w.Expected.resize(n);
      w.ExpectedT.assign(n, 1.0);
      vtkSMPTools::For(0, n,
        [&](vtkIdType b, vtkIdType e)
        {
          for (vtkIdType i = b; i < e; ++i)
          {
            w.Expected[i] =
              reference.FirstHit(&w.R.Origins[3 * i], &w.R.Directions[3 * i], 1.0, w.ExpectedT[i]);
          }
        });
    }
    for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
    {
      for (int kind = 0; kind < 3; ++kind)
      {
        for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::ADAPTIVE })
        {
          for (const Workload& w : workloads)
          {
            this->Add(this->OursRays(
              s, w.Name, kind, precision, backend, w.R, w.Expected, w.ExpectedT, aimed));
          }
        }
      }
    }
    if (mtEmbreeScene::Available())
    {
      for (const Workload& w : workloads)
      {
        this->Add(this->EmbreeRays(s, w.Name, w.R, w.Expected, w.ExpectedT, aimed));
      }
    }
    // Not in quick runs: a smoke test starts no other process.
    const std::string open3d = this->Options.Quick ? std::string() : mtOpen3DPython();
    for (const Workload& w : workloads)
    {
      Row row;
      if (!open3d.empty() &&
        this->Open3DRays(s, open3d, w.Name, w.R, w.Expected, w.ExpectedT, aimed, row))
      {
        this->Add(row);
      }
    }
    for (const char* peer : { "vtkOBBTree", "vtkModifiedBSPTree", "vtkStaticCellLocator",
           "vtkCellTreeLocator", "vtkCellLocator" })
    {
      for (const Workload& w : workloads)
      {
        for (bool smp : { false, true })
        {
          if (smp && SharedQueriesCrash(peer, true))
          {
            continue;
          }
          this->Add(this->PeerRays(s, w.Name, peer, smp, w.R, w.Expected, w.ExpectedT, aimed));
        }
      }
    }
  }

  //----------------------------------------------------------------------------
  // The error axes swept on one scene: leaf budget, height, VTK's tolerances.
  void SweepAxes(const Scene& s)
  {
    this->Log << "sweeps on " << s.Name << "\n";
    const mt::test::ExactPointReference reference(s.Volume);
    const std::vector<double> points =
      RandomPoints(s.Volume, this->Scaled(this->Options.Points / 2), 5);
    const long long n = static_cast<long long>(points.size() / 3);
    const std::vector<vtkIdType> expected = ExactCells(reference, points);
    this->Sweeps << "### Leaf budget and height (" << s.Name << ", octree, host, " << n
                 << " random points)\n\n| precision | leaf budget | max height | height | build s "
                    "| bytes | Mqueries/s | misclassified | wrong cells | tests/query "
                    "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::ADAPTIVE })
    {
      for (int budget : { 8, 16, 32, 64 })
      {
        Row row = this->OursPoints(s, "sweep", 0, precision, vtkMatrixTreeLocator::HOST, points,
          expected, reference, budget, 0);
        this->SweepRow(precision, budget, 0, row);
      }
      vtkNew<vtkMatrixTreeLocator> probe;
      probe->SetDataSet(s.Volume);
      probe->BuildLocator();
      const int automatic = probe->GetTreeHeight();
      for (int height : { automatic - 2, automatic - 1, automatic + 1, automatic + 2 })
      {
        if (height < 1)
        {
          continue;
        }
        Row row = this->OursPoints(s, "sweep", 0, precision, vtkMatrixTreeLocator::HOST, points,
          expected, reference, 0, height);
        this->SweepRow(precision, 0, height, row);
      }
    }
    this->Sweeps << "\n### VTK's tolerances (" << s.Name << ", "
                 << std::min<long long>(n, this->Options.PeerPoints)
                 << " random points, serial)\n\n| locator | vtkLocator tolerance | FindCell tol2 | "
                    "Mqueries/s | misclassified | wrong cells |\n|---|---:|---:|---:|---:|---:|\n";
    for (const char* peer : { "vtkStaticCellLocator", "vtkCellTreeLocator" })
    {
      for (double tolerance : { 0.0, 1e-6, 1e-3 })
      {
        for (double tol2 : { 0.0, 1e-12, 1e-6 })
        {
          Row row =
            this->PeerPoints(s, "sweep", peer, false, points, expected, reference, tolerance, tol2);
          this->Sweeps << "| " << peer << " | " << Sci(tolerance) << " | " << Sci(tol2) << " | "
                       << MRate(row.Rate) << " | " << Sci(row.Errors) << " | "
                       << Sci(row.WrongCells) << " |\n";
        }
      }
    }
    this->Sweeps << "\n";
  }

  void SweepRow(int precision, int budget, int height, const Row& row)
  {
    static const char* precisions[] = { "float32", "float64", "adaptive" };
    const std::size_t heightAt = row.Note.find("height ");
    this->Sweeps << "| " << precisions[precision] << " | "
                 << (budget ? std::to_string(budget) : "auto") << " | "
                 << (height ? std::to_string(height) : "auto") << " | "
                 << (heightAt != std::string::npos ? row.Note.substr(heightAt + 7) : "?") << " | "
                 << Fixed(row.BuildSeconds, 3) << " | " << Bytes(row.Bytes) << " | "
                 << MRate(row.Rate) << " | " << Sci(row.Errors) << " | " << Sci(row.WrongCells)
                 << " | "
                 << row.Note.substr(row.Note.find("tests/query ") + 12,
                      row.Note.find(',', row.Note.find("tests/query")) -
                        row.Note.find("tests/query ") - 12)
                 << " |\n";
    this->Log << "  sweep budget " << budget << " height " << height << ": " << MRate(row.Rate)
              << " M/s\n";
  }

  //----------------------------------------------------------------------------
  // Hard cases: points on shared vertices, edges and faces, one ulp off faces, in slivers, far
  // from the origin, in cells of aspect ratio 1e4; misses and wrong cells of every method.
  void HardCases(const std::vector<Scene>& scenes)
  {
    // One row per scene and query kind, one column per method: "misses / wrong cells".
    std::vector<std::string> methods;
    std::vector<std::pair<std::string, std::map<std::string, std::string>>> rows;
    for (const Scene& s : scenes)
    {
      this->Log << "hard cases on " << s.Name << "\n";
      const mt::test::ExactPointReference reference(s.Volume);
      std::map<std::string, std::vector<double>> kinds;
      std::mt19937_64 rng(31);
      const vtkIdType cells = s.Volume->GetNumberOfCells();
      vtkNew<vtkIdList> ids;
      const long long samples = this->Options.Quick ? 300 : 20000;
      for (long long k = 0; k < samples; ++k)
      {
        const vtkIdType c = static_cast<vtkIdType>(rng() % cells);
        s.Volume->GetCellPoints(c, ids);
        double v[4][3];
        for (int j = 0; j < 4; ++j)
        {
          s.Volume->GetPoint(ids->GetId(j), v[j]);
        }
        double mid[3], face[3], up[3], down[3], center[3];
        for (int a = 0; a < 3; ++a)
        {
          mid[a] = 0.5 * (v[0][a] + v[1][a]);
          face[a] = (v[0][a] + v[1][a] + v[2][a]) / 3.0;
          up[a] = std::nextafter(face[a], 1e300);
          down[a] = std::nextafter(face[a], -1e300);
          center[a] = 0.25 * (v[0][a] + v[1][a] + v[2][a] + v[3][a]);
        }
        kinds["shared vertices"].insert(kinds["shared vertices"].end(), v[k % 4], v[k % 4] + 3);
        kinds["edge midpoints"].insert(kinds["edge midpoints"].end(), mid, mid + 3);
        kinds["face centroids"].insert(kinds["face centroids"].end(), face, face + 3);
        kinds["one ulp off faces"].insert(kinds["one ulp off faces"].end(), up, up + 3);
        kinds["one ulp off faces"].insert(kinds["one ulp off faces"].end(), down, down + 3);
        kinds["cell centers"].insert(kinds["cell centers"].end(), center, center + 3);
      }
      // Our locators are built once per scene and precision.
      std::vector<std::pair<std::string, vtkSmartPointer<vtkMatrixTreeLocator>>> ours;
      for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::FLOAT64,
             vtkMatrixTreeLocator::ADAPTIVE })
      {
        for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
        {
          auto locator = vtkSmartPointer<vtkMatrixTreeLocator>::New();
          locator->SetDataSet(s.Volume);
          locator->SetPrecision(precision);
          locator->SetBackend(backend);
          locator->BuildLocator();
          ours.emplace_back(OurName(0, precision, backend).substr(7), locator);
        }
      }
      std::vector<std::pair<std::string, vtkSmartPointer<vtkAbstractCellLocator>>> peers;
      for (const char* peer :
        { "vtkStaticCellLocator", "vtkCellTreeLocator", "vtkCellLocator", "vtkModifiedBSPTree" })
      {
        auto locator = MakePeer(peer);
        locator->SetDataSet(s.Volume);
        locator->BuildLocator();
        peers.emplace_back(peer, locator);
      }
      for (const auto& kind : kinds)
      {
        const std::vector<double>& points = kind.second;
        const long long n = static_cast<long long>(points.size() / 3);
        const std::vector<vtkIdType> expected = ExactCells(reference, points);
        rows.emplace_back(s.Name + " | " + kind.first + " | " + std::to_string(n),
          std::map<std::string, std::string>());
        auto& cellsOf = rows.back().second;
        // `done`: the queries a time-boxed peer answered (a prefix; the kinds are interleaved
        // over random cells, so a prefix is a fair sample).
        auto tally = [&](
                       const std::string& method, const std::vector<vtkIdType>& got, long long done)
        {
          long long misses = 0, wrong = 0;
          for (long long i = 0; i < done; ++i)
          {
            misses += expected[i] >= 0 && got[i] < 0;
            wrong += got[i] >= 0 && !reference.Contains(got[i], &points[3 * i]);
          }
          if (std::find(methods.begin(), methods.end(), method) == methods.end())
          {
            methods.push_back(method);
          }
          cellsOf[method] = std::to_string(misses) + " / " + std::to_string(wrong) +
            (done < n ? " (of " + std::to_string(done) + ", time box)" : "");
          if (method.find("adaptive") != std::string::npos && (misses || wrong))
          {
            this->AdaptiveHardFailures += misses + wrong;
          }
        };
        for (const auto& entry : ours)
        {
          vtkNew<vtkIdTypeArray> out;
          entry.second->FindCellsForPoints(Array3(points), out);
          tally(entry.first, std::vector<vtkIdType>(out->GetPointer(0), out->GetPointer(0) + n), n);
        }
        for (const auto& entry : peers)
        {
          // Peers are time-boxed: vtkCellTreeLocator takes minutes on the far copy (its
          // buckets degenerate there).
          std::vector<vtkIdType> got(n);
          vtkNew<vtkGenericCell> cell;
          double pcoords[3], weights[32];
          const auto begin = Clock::now();
          const double box = 5.0 * this->Options.PeerSeconds;
          long long done = 0;
          for (; done < n; ++done)
          {
            if (done % 256 == 255 && Since(begin) > box)
            {
              break;
            }
            double x[3] = { points[3 * done], points[3 * done + 1], points[3 * done + 2] };
            got[done] = entry.second->FindCell(x, 0.0, cell, pcoords, weights);
          }
          tally(entry.first, got, done);
        }
      }
    }
    this->Hard << "Each cell: misses / wrong cells. Ours: octree, "
               << "host and OpenCL.\n\n| scene | query kind | queries |";
    for (const std::string& m : methods)
    {
      this->Hard << " " << m << " |";
    }
    this->Hard << "\n|---|---|---:|";
    for (std::size_t k = 0; k < methods.size(); ++k)
    {
      this->Hard << "---:|";
    }
    this->Hard << "\n";
    for (const auto& row : rows)
    {
      this->Hard << "| " << row.first << " |";
      for (const std::string& m : methods)
      {
        const auto at = row.second.find(m);
        this->Hard << " " << (at != row.second.end() ? at->second : "-") << " |";
      }
      this->Hard << "\n";
    }
  }
  long long AdaptiveHardFailures = 0;

  //----------------------------------------------------------------------------
  // Dependent random reads per second (pointer chasing over a random cycle of 256 MiB), on one
  // thread and on all.
  void MemoryRoofline()
  {
    const std::size_t count = this->Options.Quick ? (1u << 20) : (32u << 20); // 8-byte entries
    std::vector<std::uint64_t> next(count);
    std::iota(next.begin(), next.end(), 0);
    std::mt19937_64 rng(7);
    // Sattolo's algorithm: one cycle through every entry.
    for (std::size_t i = count - 1; i > 0; --i)
    {
      const std::size_t j = rng() % i;
      std::swap(next[i], next[j]);
    }
    const std::size_t steps = this->Options.Quick ? 200000 : 20000000;
    auto chase = [&](std::size_t start)
    {
      std::uint64_t at = start;
      for (std::size_t s = 0; s < steps; ++s)
      {
        at = next[at];
      }
      return at;
    };
    auto t0 = Clock::now();
    volatile std::uint64_t sink = chase(0);
    const double single = steps / Since(t0);
    const int threads = vtkSMPTools::GetEstimatedNumberOfThreads();
    t0 = Clock::now();
    vtkSMPTools::For(0, threads, 1,
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType k = b; k < e; ++k)
        {
          sink = chase(static_cast<std::size_t>(k) * 1234567u % count);
        }
      });
    const double all = threads * steps / Since(t0);
    (void)sink;
    this->RooflineReadsPerSecond = all;
    std::ostringstream os;
    os << "Dependent random 8-byte reads over " << Bytes(8.0 * count) << ": "
       << Fixed(single / 1e6, 1) << " M/s on one thread (" << Fixed(1e9 / single, 0)
       << " ns each), " << Fixed(all / 1e6, 1) << " M/s on " << threads << " threads.\n";
    this->Roofline = os.str();
    this->Log << this->Roofline;
  }

  //----------------------------------------------------------------------------
  void WriteCsv(const std::string& file) const
  {
    std::ofstream out(file);
    out << "scene,cells,workload,method,build_s,bytes,queries,seconds,rate_per_s,error_share,wrong_"
           "cell_share,leak_share,distance_error,note\n";
    for (const Row& r : this->Rows)
    {
      out << r.Scene << "," << r.Cells << "," << r.Workload << "," << r.Method << ","
          << r.BuildSeconds << "," << r.Bytes << "," << r.Queries << "," << r.Seconds << ","
          << r.Rate << "," << r.Errors << "," << r.WrongCells << "," << r.Leaks << ","
          << r.DistanceError << ",\"" << r.Note << "\"\n";
    }
  }

  // The best VTK peer of a (scene, workload), serial or SMP.
  double BestPeer(const std::string& scene, const std::string& workload, const std::string& suffix,
    std::string& name) const
  {
    double best = 0;
    for (const Row& r : this->Rows)
    {
      // A peer whose answers over all cores differ from its serial ones is not a valid peer.
      if (r.Scene == scene && r.Workload == workload && r.Method.rfind("vtk", 0) == 0 &&
        r.Note.find("not thread-safe") == std::string::npos && r.Method.size() >= suffix.size() &&
        r.Method.compare(r.Method.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        r.Rate > best)
      {
        best = r.Rate;
        name = r.Method;
      }
    }
    return best;
  }

  const Row* Find(
    const std::string& scene, const std::string& workload, const std::string& method) const
  {
    for (const Row& r : this->Rows)
    {
      if (r.Scene == scene && r.Workload == workload && r.Method == method)
      {
        return &r;
      }
    }
    return nullptr;
  }

  void Tables(std::ostream& md, const std::string& prefix) const
  {
    std::vector<std::pair<std::string, std::string>> groups;
    for (const Row& r : this->Rows)
    {
      if (r.Workload.rfind(prefix, 0) == 0 &&
        std::find(groups.begin(), groups.end(), std::make_pair(r.Scene, r.Workload)) ==
          groups.end())
      {
        groups.emplace_back(r.Scene, r.Workload);
      }
    }
    const bool rays = prefix == "rays";
    for (const auto& g : groups)
    {
      std::string serialName, smpName;
      const double serial = this->BestPeer(g.first, g.second, " serial", serialName);
      const double smp = this->BestPeer(g.first, g.second, " SMP", smpName);
      long long cells = 0;
      for (const Row& r : this->Rows)
      {
        if (r.Scene == g.first && r.Workload == g.second)
        {
          cells = r.Cells;
        }
      }
      md << "#### " << g.first << " (" << cells << (rays ? " triangles" : " tetrahedra") << "), "
         << g.second << "\n\n";
      md << "Best VTK peer: " << serialName << " " << MRate(serial) << " M/s serially, " << smpName
         << " " << MRate(smp) << " M/s over all cores.\n\n";
      if (rays)
      {
        md << "| method | build s | bytes | Mrays/s | vs best serial | vs best SMP | wrong first "
              "hits | leaks (aimed rays) | max distance error (/radius) | notes "
              "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
      }
      else
      {
        md << "| method | build s | bytes | Mqueries/s | vs best serial | vs best SMP | "
              "misclassified | wrong cells | notes "
              "|\n|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
      }
      for (const Row& r : this->Rows)
      {
        if (r.Scene != g.first || r.Workload != g.second)
        {
          continue;
        }
        md << "| " << r.Method << " | " << Fixed(r.BuildSeconds, 3) << " | "
           << (r.Bytes > 0 ? Bytes(r.Bytes) : std::string("-")) << " | " << MRate(r.Rate) << " | "
           << Fixed(serial > 0 ? r.Rate / serial : 0, 2) << "x | "
           << Fixed(smp > 0 ? r.Rate / smp : 0, 2) << "x | " << Sci(r.Errors) << " | ";
        if (rays)
        {
          md << Sci(r.Leaks) << " | " << Sci(r.DistanceError) << " | " << r.Note << " |\n";
        }
        else
        {
          md << Sci(r.WrongCells) << " | " << r.Note << " |\n";
        }
      }
      md << "\n";
    }
  }

  void Plots(const std::string& directory, std::ostream& md) const
  {
    std::vector<std::string> workloads;
    for (const Row& r : this->Rows)
    {
      if (r.Workload != "sweep" &&
        std::find(workloads.begin(), workloads.end(), r.Workload) == workloads.end())
      {
        workloads.push_back(r.Workload);
      }
    }
    static const unsigned char palette[][3] = { { 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 },
      { 214, 39, 40 }, { 148, 103, 189 }, { 140, 86, 75 }, { 227, 119, 194 }, { 127, 127, 127 },
      { 188, 189, 34 }, { 23, 190, 207 } };
    for (const std::string& w : workloads)
    {
      // One series per method family: ours per backend, each VTK locator (serial and SMP).
      std::map<std::string, mtPlotSeries> series;
      for (const Row& r : this->Rows)
      {
        if (r.Workload != w)
        {
          continue;
        }
        std::string family = r.Method;
        if (family.rfind("matrix", 0) == 0)
        {
          family = std::string("matrix tree ") +
            (family.find("OpenCL") != std::string::npos ? "OpenCL" : "host") + " " +
            family.substr(family.find(' ', 7) + 1, family.rfind(' ') - family.find(' ', 7) - 1);
        }
        mtPlotSeries& s = series[family];
        s.Name = family;
        // Errors of zero are drawn at 1e-7 on the log axis.
        const double error =
          r.Workload.rfind("rays", 0) == 0 ? std::max(r.Errors, r.Leaks) : r.Errors + r.WrongCells;
        s.X.push_back(std::max(error, 1e-7));
        s.Y.push_back(r.Rate / 1e6);
      }
      std::vector<mtPlotSeries> list;
      int k = 0;
      for (auto& entry : series)
      {
        mtPlotSeries s = entry.second;
        const unsigned char* c = palette[k % 10];
        s.Color[0] = c[0];
        s.Color[1] = c[1];
        s.Color[2] = c[2];
        s.Marker = 1 + (k / 10) % 4;
        list.push_back(s);
        ++k;
      }
      std::string file = w;
      std::replace(file.begin(), file.end(), ' ', '-');
      file = "plots/" + file + ".png";
      std::string error;
      if (mtWriteScatterPlot(directory + "/" + file, "Throughput against error: " + w,
            "error rate (misclassified + wrong cells; rays: wrong first hits or leaks); 0 drawn at "
            "1e-7",
            "million queries per second", list, true, true, error))
      {
        md << "![" << w << "](" << file << ")\n\n";
      }
      else
      {
        md << "(plot for " << w << " not drawn: " << error << ")\n\n";
      }
    }
  }
};

std::string ReadFirstLine(const std::string& file, const std::string& key)
{
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
  {
    if (line.rfind(key, 0) == 0)
    {
      return line.substr(line.find(':') + 1);
    }
  }
  return "?";
}
} // namespace

//------------------------------------------------------------------------------
bool mtParseBenchArguments(
  const std::vector<std::string>& args, mtBenchOptions& options, std::string& error)
{
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&](long long& out)
    {
      if (i + 1 >= args.size())
      {
        error = a + " needs a value";
        return false;
      }
      char* end = nullptr;
      out = std::strtoll(args[++i].c_str(), &end, 10);
      if (!end || *end || out <= 0)
      {
        error = a + " needs a positive integer, got '" + args[i] + "'";
        return false;
      }
      return true;
    };
    if (a == "--out" && i + 1 < args.size())
    {
      options.OutputDirectory = args[++i];
    }
    else if (a == "--quick")
    {
      options.Quick = true;
    }
    else if (a == "--no-render")
    {
      options.SkipRendering = true;
    }
    else if (a == "--scenes" && i + 1 < args.size())
    {
      std::istringstream names(args[++i]);
      for (std::string name; std::getline(names, name, ',');)
      {
        if (!name.empty())
        {
          options.Scenes.push_back(name);
        }
      }
    }
    else if (a == "--points")
    {
      if (!value(options.Points))
      {
        return false;
      }
    }
    else if (a == "--peer-points")
    {
      if (!value(options.PeerPoints))
      {
        return false;
      }
    }
    else if (!a.empty() && a[0] == '-')
    {
      error = "unknown option '" + a + "'";
      return false;
    }
    else
    {
      if (!vtksys::SystemTools::FileExists(a, true))
      {
        error = "no such file: " + a;
        return false;
      }
      options.Files.push_back(a);
    }
  }
  return true;
}

//------------------------------------------------------------------------------
int mtRunBenchmarkReport(const mtBenchOptions& options, std::ostream& log)
{
  const auto start = Clock::now();
  const std::string out = options.OutputDirectory;
  vtksys::SystemTools::MakeDirectory(out + "/plots");
  Report report(options, log);
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();

  // Cold and warm OpenCL compiles apart: the first build in this process compiles the build and
  // query programs (PoCL also caches binaries in ~/.cache/pocl).
  double coldCompile = 0.0, coldFirstBuild = 0.0;
  if (context->IsUsable())
  {
    Scene warm = TetScene("warm-up", vtkMatrixTreeTetSceneSource::UNIT_CUBE, 2000, false, false);
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(warm.Volume);
    locator->SetBackendToOpenCL();
    const double before = context->GetCompileSeconds();
    const auto t0 = Clock::now();
    locator->BuildLocator();
    vtkNew<vtkIdTypeArray> ids;
    locator->FindCellsForPoints(Array3(RandomPoints(warm.Volume, 100, 9)), ids);
    coldFirstBuild = Since(t0);
    coldCompile = context->GetCompileSeconds() - before;
  }

  const vtkIdType large = options.Quick ? 5000 : 1000000;
  const vtkIdType medium = options.Quick ? 2000 : 100000;
  const vtkIdType small = options.Quick ? 1000 : 10000;
  std::vector<Scene> volumes, surfaces;
  volumes.push_back(TetScene("channel", vtkMatrixTreeTetSceneSource::CHANNEL, small));
  volumes.push_back(TetScene("channel", vtkMatrixTreeTetSceneSource::CHANNEL, medium));
  volumes.push_back(TetScene("channel", vtkMatrixTreeTetSceneSource::CHANNEL, large));
  volumes.push_back(TetScene("unit cube", vtkMatrixTreeTetSceneSource::UNIT_CUBE, medium));
  // Tetrahedralized structured grids (vtkDataSetTriangleFilter), faces on node planes and off.
  for (bool shifted : { false, true })
  {
    Scene grid;
    grid.Volume = mtRTAnalyticTetrahedra(options.Quick, shifted);
    grid.Name = SizeLabel(shifted ? "RTAnalytic tets moved" : "RTAnalytic tets aligned",
      grid.Volume->GetNumberOfCells());
    volumes.push_back(grid);
  }
  surfaces.push_back(SurfaceScene("sphere", vtkMatrixTreeSurfaceSceneSource::SPHERE, small));
  surfaces.push_back(SurfaceScene("sphere", vtkMatrixTreeSurfaceSceneSource::SPHERE, medium));
  surfaces.push_back(SurfaceScene("sphere", vtkMatrixTreeSurfaceSceneSource::SPHERE, large));
  surfaces.push_back(SurfaceScene("torus", vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, medium));
  // Needles span the domain: no split separates them (see the analysis), so a small scene.
  surfaces.push_back(SurfaceScene("needles", vtkMatrixTreeSurfaceSceneSource::NEEDLES, small));
  surfaces.back().RaySide = 256; // ~1000 triangle tests per ray
  for (const auto& mesh : options.Meshes)
  {
    Scene s;
    std::string error;
    if (!ClassifyScene(mesh.first, mesh.second, s, error))
    {
      log << "bench: " << error << "\n";
      return 1;
    }
    (s.Volume ? volumes : surfaces).push_back(s);
  }

  // Quick runs make small scenes whose rounded sizes can coincide: names must stay unique.
  for (std::vector<Scene>* list : { &volumes, &surfaces })
  {
    for (std::size_t i = 0; i < list->size(); ++i)
    {
      for (std::size_t j = 0; j < i; ++j)
      {
        if ((*list)[j].Name == (*list)[i].Name)
        {
          vtkDataSet* data =
            (*list)[i].Volume ? static_cast<vtkDataSet*>((*list)[i].Volume) : (*list)[i].Surface;
          (*list)[i].Name += " (" + std::to_string(data->GetNumberOfCells()) + ")";
        }
      }
    }
  }
  if (!options.Scenes.empty())
  {
    // Only the named scenes' tables: a quick look at one scene beside VTK's locators.
    const auto named = [&](const Scene& s)
    {
      return std::any_of(options.Scenes.begin(), options.Scenes.end(),
        [&](const std::string& name) { return s.Name.compare(0, name.size(), name) == 0; });
    };
    std::ostringstream md;
    md << "# MatrixTree: the scenes " << options.Command << " names\n\n";
    for (const Scene& s : volumes)
    {
      if (named(s))
      {
        report.PointLocation(s);
      }
    }
    for (const Scene& s : surfaces)
    {
      if (named(s))
      {
        report.FirstHits(s);
      }
    }
    report.Tables(md, "points");
    report.Tables(md, "rays");
    std::ofstream file(out + "/benchmarks.md");
    file << md.str();
    log << "bench: tables written to " << out << "/benchmarks.md in " << Fixed(Since(start), 0)
        << " s\n";
    return file ? 0 : 1;
  }
  for (const Scene& s : volumes)
  {
    report.PointLocation(s);
  }
  for (const Scene& s : surfaces)
  {
    report.FirstHits(s);
  }
  report.SweepAxes(volumes[1]);
  std::vector<Scene> hard;
  hard.push_back(TetScene("channel (boundary layer, aspect 1e4)",
    vtkMatrixTreeTetSceneSource::CHANNEL, medium, false, false));
  hard.push_back(TetScene("slivers", vtkMatrixTreeTetSceneSource::SLIVERS, medium, false, false));
  hard.push_back(TetScene(
    "channel far (1e6, cells 1e-3)", vtkMatrixTreeTetSceneSource::CHANNEL, medium, true, false));
  hard.push_back(TetScene("unit cube far (1e6, cells 1e-3)", vtkMatrixTreeTetSceneSource::UNIT_CUBE,
    medium, true, false));
  hard.push_back(TetScene(
    "slivers far (1e6, cells 1e-3)", vtkMatrixTreeTetSceneSource::SLIVERS, medium, true, false));
  report.HardCases(hard);
  report.MemoryRoofline();
  std::ostringstream build;
  mtBuildBenchmarks(options, volumes[2].Volume, surfaces[2].Surface, log, build);

  //--------------------------------------------------------------------------
  // The report.
  report.WriteCsv(out + "/benchmarks.csv");
  // Written at the end: the first line states the whole run's time, rendering included.
  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  md << "# MatrixTree: speed against error\n\n";
  const std::string timePlaceholder = "@MINUTES@";
  md << "Regenerate (" << timePlaceholder << " here):\n\n```sh\n" << options.Command << "\n```\n\n";
  md << "Generated " << date
     << " by `matrixtree-bench`. Analysis: [benchmarks-analysis.md](benchmarks-analysis.md). "
     << "CSV: [benchmarks.csv](benchmarks.csv).\n\n";
  md << "## Machine\n\n";
  md << "- CPU:" << ReadFirstLine("/proc/cpuinfo", "model name") << ", "
     << vtkSMPTools::GetEstimatedNumberOfThreads() << " threads (vtkSMPTools "
     << vtkSMPTools::GetBackend() << ")\n";
  md << "- Memory:" << ReadFirstLine("/proc/meminfo", "MemTotal") << "\n";
  md << "- OpenCL: " << context->GetDescription() << "\n";
  md << "- VTK " << vtkVersion::GetVTKVersion()
     << "; every method runs in this process with the same thread count.\n";
  md << "- OpenCL programs, cold: first OpenCL build and batch " << Fixed(coldFirstBuild, 3)
     << " s, of which clBuildProgram " << Fixed(coldCompile, 3)
     << " s (PoCL adds its own compile at first launch; its cache in ~/.cache/pocl makes later "
        "runs warm). "
        "All build times below are warm.\n\n";
  md << "Methods: our vtkMatrixTreeLocator (octree, kd-tree, general kd-tree; float32, float64, "
        "adaptive; host and OpenCL), and VTK's vtkStaticCellLocator, vtkCellTreeLocator, "
        "vtkCellLocator, "
        "vtkModifiedBSPTree (and vtkOBBTree for rays), serially and over all cores (vtkSMPTools, "
        "one "
        "vtkGenericCell per thread; not vtkModifiedBSPTree over all cores, nor "
        "vtkCellTreeLocator's rays: their shared queries crash in VTK 9.1). Our batches take "
     << options.Points << " queries per scene, each VTK "
     << "peer " << options.PeerPoints << " points (" << options.PeerPoints / 4
     << " rays); rates are per query. "
        "Errors are against exact references: exact predicates (orient3d) for points, an "
        "independent grid walk "
        "with the double watertight test for rays.\n\n";

  // Headline ratios.
  md << "## Headline\n\n";
  {
    const std::string scene = volumes[2].Name;
    std::string serialName, smpName;
    const double serial = report.BestPeer(scene, "points random", " serial", serialName);
    const double smp = report.BestPeer(scene, "points random", " SMP", smpName);
    const Row* ours = report.Find(scene, "points random", "matrix octree adaptive host");
    const Row* cellTree = report.Find(scene, "points random", "vtkCellTreeLocator serial");
    const Row* staticRow = report.Find(scene, "points random", "vtkStaticCellLocator serial");
    const Row* cellTreeBytes = cellTree;
    if (ours && cellTree && staticRow)
    {
      md << "On " << scene << ", uniform random points, octree, adaptive, host:\n\n";
      md << "| figure | ours | peer | ratio | target |\n|---|---:|---:|---:|---|\n";
      md << "| point location vs vtkCellTreeLocator serial | " << Fixed(ours->Rate / 1e6, 2)
         << " M/s | " << Fixed(cellTree->Rate / 1e6, 2) << " M/s | "
         << Fixed(ours->Rate / cellTree->Rate, 1) << "x | >= 20x |\n";
      md << "| point location vs best VTK peer over all cores (" << smpName << ") | "
         << Fixed(ours->Rate / 1e6, 2) << " M/s | " << Fixed(smp / 1e6, 2) << " M/s | "
         << Fixed(ours->Rate / smp, 1) << "x | >= 5x |\n";
      md << "| build vs vtkStaticCellLocator | " << Fixed(ours->BuildSeconds, 3) << " s | "
         << Fixed(staticRow->BuildSeconds, 3) << " s | "
         << Fixed(ours->BuildSeconds / staticRow->BuildSeconds, 1) << "x slower | no slower |\n";
      md << "| bytes vs vtkCellTreeLocator | " << Bytes(ours->Bytes) << " | "
         << Bytes(cellTreeBytes->Bytes) << " | " << Fixed(ours->Bytes / cellTreeBytes->Bytes, 1)
         << "x | <= 1x |\n";
      md << "| bytes vs a pointer-based octree of the same nodes and leaves | "
         << Bytes(ours->Bytes) << " | " << Bytes(ours->PointerTreeBytes) << " | "
         << Fixed(ours->Bytes / ours->PointerTreeBytes, 2) << "x | <= 0.5x |\n";
      (void)serial;
    }
    const std::string raysScene = surfaces[2].Name;
    const double raySmp = report.BestPeer(raysScene, "rays primary", " SMP", smpName);
    const Row* oursRays = report.Find(raysScene, "rays primary", "matrix octree adaptive host");
    if (oursRays && raySmp > 0)
    {
      md << "| primary rays vs best VTK peer over all cores (" << smpName << ", " << raysScene
         << ") | " << Fixed(oursRays->Rate / 1e6, 2) << " M/s | " << MRate(raySmp) << " M/s | "
         << Fixed(oursRays->Rate / raySmp, 1) << "x | >= 50x |\n";
    }
    md << "\n";
  }

  md << build.str();
  md << "## Point location\n\n";
  report.Tables(md, "points");
  md << "## First hits of rays\n\n"
     << "Leaks: rays aimed exactly at a vertex or an edge midpoint, from outside and roughly "
        "along the radius from the scene's center, that the exact reference (the grid walk with "
        "the double watertight test, in global coordinates) hits by the aimed point, while the "
        "method misses or hits farther. On the sphere every such ray crosses the surface there. "
        "On the torus and the needles some only graze it (a silhouette vertex, a needle's tip): "
        "whether a grazing ray touches is decided by rounding, in our local coordinates and in "
        "the reference's global ones alike, so those rows count grazing rays too and are an upper "
        "bound on true leaks. Embree 3 (Debian's libembree-dev, in this process, the same rays "
        "over all cores) is the ray-tracing peer beside VTK's locators; its ratios use the same "
        "best VTK peers. Open3D's RaycastingScene (the open3d-cpu wheel, Embree inside, in its "
        "own process on the same rays; MATRIXTREE_OPEN3D_PYTHON or the venv "
        "Testing/Benchmarks/open3d_venv.sh makes) is the peer Python users reach for; its build "
        "includes the first query, when it builds its BVH.\n\n";
  report.Tables(md, "rays");
  md << "## Error axes\n\n" << report.Sweeps.str();
  md
    << "## Hard cases\n\nPoints on shared vertices, edge midpoints and face centroids (in the "
       "closure of "
       "several cells), one ulp off faces (either side), cell centers; in the graded boundary "
       "layer (aspect "
       "ratio 1e4), among slivers, and 1e6 from the origin with cells of 1e-3. A miss is a point "
       "in the closure "
       "of the mesh reported outside; a wrong cell is a returned cell that does not hold its point "
       "(exact predicates decide both). Rays aimed exactly at vertices and edges: see the leaks "
       "column "
       "above.\n\n"
    << report.Hard.str()
    << "\nMisses and wrong cells of our ADAPTIVE precision over every hard case above (host and "
       "OpenCL): "
    << report.AdaptiveHardFailures << ".\n\n";
  md << "## Memory roofline\n\n" << report.Roofline;
  {
    const Row* ours = report.Find(volumes[2].Name, "points random", "matrix octree adaptive host");
    if (ours && report.RooflineReadsPerSecond > 0)
    {
      md << "\nOur point location on " << volumes[2].Name
         << " (random points, octree, adaptive, host) ran " << Fixed(ours->Rate / 1e6, 2)
         << " M queries/s: " << Fixed(100.0 * ours->Rate / report.RooflineReadsPerSecond, 1)
         << "% of the latency-bound rate of one dependent random read per query on all threads, "
            "that is "
         << Fixed(report.RooflineReadsPerSecond / ours->Rate, 1) << " read latencies per query ("
         << ours->Note
         << "; each lookup and each tetrahedron's face planes are dependent reads).\n";
    }
  }
  md << "\n## Plots\n\n";
  report.Plots(out, md);
  if (!options.SkipRendering)
  {
    mtRenderBenchmarks(options, log, md);
  }
  std::string text = md.str();
  const double minutes = Since(start) / 60.0;
  text.replace(text.find(timePlaceholder), timePlaceholder.size(),
    minutes < 1.0 ? std::string("under a minute") : "about " + Fixed(minutes, 1) + " minutes");
  std::ofstream file(out + "/benchmarks.md");
  file << text;
  if (!file)
  {
    log << "bench: cannot write " << out << "/benchmarks.md\n";
    return 1;
  }
  log << "bench: report written to " << out << "/benchmarks.md in " << Fixed(Since(start), 0)
      << " s\n";
  return 0;
}
