// BenchRays — first hits of primary rays beside Embree 3, in one run (a benchmark, not a test).
//
//   BenchRays [--side N] [--repeat N] [--leaf-budget N] [--max-height N] (0: automatic)
//             [--scenes sphere1e5,sphere1e6,torus1e5,needles1e4] [--open3d PYTHON]
//             [--no-shadows] (primary rays only: for profiles)
//
// For each scene: side x side rays from a pinhole camera on the diagonal (the per-frame
// section's camera of matrixtree-bench), traced by vtkMatrixTreeLocator::IntersectRays (host,
// each tree kind, ADAPTIVE and FLOAT32, over all cores) and by Embree 3's rtcIntersect1 over all
// cores (when the benchmark was built with libembree-dev). Prints build seconds (a fresh
// locator's BuildLocator and first ray, or a fresh Embree scene's build) and trace seconds (best
// of --repeat), Mrays/s, the ratio to Embree's trace, node lookups and triangle tests per ray,
// and how many first hits differ from ADAPTIVE octree's. Then shadow rays: from each primary hit
// (a hair off its triangle, on the camera's side) to a point light, first hits
// (IntersectRays) against occlusion (IntersectRaysAny), and Embree's rtcIntersect1 against
// rtcOccluded1, on the same rays; "differ" counts rays whose occlusion differs from our
// first hits'. With --open3d PYTHON (a Python with open3d: Testing/Benchmarks/open3d_venv.sh),
// Open3D's RaycastingScene casts the same primary rays in its own process
// (open3d_raycast.py, the rays and the mesh handed over in files, its answers compared).
#include "mtBenchBuild.h"
#include "mtBenchEmbree.h"
#include "mtBenchOpen3D.h"

#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Scene
{
  std::string Name;
  int Kind;
  vtkIdType Cells;
};

// a / b as "N.NNx", or "-" without a peer.
std::string Ratio(double peer, double ours)
{
  if (!(peer > 0.0))
  {
    return "-";
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%.2fx", peer / ours);
  return text;
}

// Shadow rays from the primary hits (cells, t) toward a point light above and beside the
// camera: ours first-hit and any-hit (octree and kd-tree, ADAPTIVE, host), Embree's intersect
// and occluded, on the same rays.
void ShadowRays(vtkPolyData* surface, const std::vector<double>& org,
  const std::vector<double>& dir, vtkIdTypeArray* cells, vtkDoubleArray* t, int repeat,
  const std::string& name)
{
  double bounds[6];
  surface->GetBounds(bounds);
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  const double radius = 0.5 * (bounds[1] - bounds[0]);
  const double light[3] = { center[0] - 2 * radius, center[1] + 3 * radius,
    center[2] + 4 * radius };
  std::vector<double> so, sd;
  vtkNew<vtkIdList> ids;
  for (vtkIdType i = 0; i < cells->GetNumberOfTuples(); ++i)
  {
    const vtkIdType c = cells->GetValue(i);
    if (c < 0)
    {
      continue;
    }
    double v[3][3];
    surface->GetCellPoints(c, ids);
    for (int k = 0; k < 3; ++k)
    {
      surface->GetPoint(ids->GetId(k), v[k]);
    }
    double e1[3], e2[3], normal[3];
    for (int a = 0; a < 3; ++a)
    {
      e1[a] = v[1][a] - v[0][a];
      e2[a] = v[2][a] - v[0][a];
    }
    vtkMath::Cross(e1, e2, normal);
    vtkMath::Normalize(normal);
    if (vtkMath::Dot(normal, &dir[3 * i]) > 0.0)
    {
      vtkMath::MultiplyScalar(normal, -1.0); // the camera's side
    }
    const double ti = t->GetValue(i);
    for (int a = 0; a < 3; ++a)
    {
      const double x = org[3 * i + a] + ti * dir[3 * i + a] + 1e-6 * radius * normal[a];
      so.push_back(x);
      sd.push_back(light[a] - x);
    }
  }
  const vtkIdType n = static_cast<vtkIdType>(so.size() / 3);
  if (n == 0)
  {
    return;
  }
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  origins->SetArray(so.data(), 3 * n, 1);
  directions->SetNumberOfComponents(3);
  directions->SetArray(sd.data(), 3 * n, 1);
  double embreeFirst = 0.0, embreeAny = 0.0;
  std::vector<char> embreeOccluded;
  if (mtEmbreeScene::Available())
  {
    mtEmbreeScene embree;
    embree.Build(surface);
    std::vector<long long> hits;
    std::vector<float> ts;
    embreeFirst = embreeAny = 1e30;
    for (int r = 0; r < repeat; ++r)
    {
      embreeFirst = std::min(embreeFirst, embree.Trace(so.data(), sd.data(), n, 1.0, hits, ts));
      embreeAny =
        std::min(embreeAny, embree.Occluded(so.data(), sd.data(), n, 1.0, embreeOccluded));
    }
  }
  std::vector<char> occludedFirst;
  for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(surface);
    locator->SetBackend(vtkMatrixTreeLocator::HOST);
    locator->SetTreeType(kind);
    locator->BuildLocator();
    vtkNew<vtkIdTypeArray> first, any;
    vtkNew<vtkDoubleArray> ft;
    double firstTime = 1e30, anyTime = 1e30;
    for (int r = 0; r < repeat; ++r)
    {
      auto start = Clock::now();
      locator->IntersectRays(origins, directions, 1.0, first, ft);
      firstTime = std::min(firstTime, Since(start));
    }
    const double firstTests = static_cast<double>(locator->GetLastPrimitiveTests()) / n;
    const double firstLookups = static_cast<double>(locator->GetLastNodeLookups()) / n;
    for (int r = 0; r < repeat; ++r)
    {
      auto start = Clock::now();
      locator->IntersectRaysAny(origins, directions, 1.0, any);
      anyTime = std::min(anyTime, Since(start));
    }
    vtkIdType occluded = 0, differ = 0, differEmbree = 0;
    if (occludedFirst.empty())
    {
      occludedFirst.resize(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        occludedFirst[i] = first->GetValue(i) >= 0;
      }
    }
    for (vtkIdType i = 0; i < n; ++i)
    {
      const bool o = any->GetValue(i) >= 0;
      occluded += o;
      differ += o != static_cast<bool>(occludedFirst[i]);
      differEmbree += !embreeOccluded.empty() && o != static_cast<bool>(embreeOccluded[i]);
    }
    std::printf(
      "| %s shadows | ours %s first hits | - | %.4f | %.2f | %s | %.1f | %.1f | %lld | - |\n",
      name.c_str(), locator->GetTreeTypeAsString(), firstTime, n / firstTime * 1e-6,
      Ratio(embreeFirst, firstTime).c_str(), firstLookups, firstTests,
      static_cast<long long>(std::count(occludedFirst.begin(), occludedFirst.end(), 1)));
    std::printf("| %s shadows | ours %s any hit (%.2fx first hits) | - | %.4f | %.2f | %s | %.1f | "
                "%.1f | %lld | %lld |\n",
      name.c_str(), locator->GetTreeTypeAsString(), firstTime / anyTime, anyTime,
      n / anyTime * 1e-6, Ratio(embreeAny, anyTime).c_str(),
      static_cast<double>(locator->GetLastNodeLookups()) / n,
      static_cast<double>(locator->GetLastPrimitiveTests()) / n, static_cast<long long>(occluded),
      static_cast<long long>(differ));
    if (kind == vtkMatrixTreeLocator::OCTREE && !embreeOccluded.empty())
    {
      std::printf(
        "| %s shadows | Embree 3 rtcIntersect1 | - | %.4f | %.2f | 1.00x | - | - | - | - |\n",
        name.c_str(), embreeFirst, n / embreeFirst * 1e-6);
      std::printf("| %s shadows | Embree 3 rtcOccluded1 | - | %.4f | %.2f | 1.00x | - | - | %lld | "
                  "%lld |\n",
        name.c_str(), embreeAny, n / embreeAny * 1e-6,
        static_cast<long long>(std::count(embreeOccluded.begin(), embreeOccluded.end(), 1)),
        static_cast<long long>(differEmbree));
    }
  }
}

} // namespace

int main(int argc, char* argv[])
{
  int side = 1024, repeat = 3, leafBudget = 0, maxHeight = 0;
  std::string only = "sphere1e5,sphere1e6,torus1e5,needles1e4";
  std::string open3d;
  bool shadows = true;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--side") && i + 1 < argc)
    {
      side = std::atoi(argv[++i]);
    }
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
    {
      repeat = std::atoi(argv[++i]);
    }
    else if (!std::strcmp(argv[i], "--leaf-budget") && i + 1 < argc)
    {
      leafBudget = std::atoi(argv[++i]);
    }
    else if (!std::strcmp(argv[i], "--max-height") && i + 1 < argc)
    {
      maxHeight = std::atoi(argv[++i]);
    }
    else if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc)
    {
      only = argv[++i];
    }
    else if (!std::strcmp(argv[i], "--open3d") && i + 1 < argc)
    {
      open3d = argv[++i];
    }
    else if (!std::strcmp(argv[i], "--no-shadows"))
    {
      shadows = false;
    }
    else
    {
      std::fprintf(stderr,
        "usage: BenchRays [--side N] [--repeat N] [--leaf-budget N] [--max-height N] [--scenes "
        "sphere1e5,sphere1e6,torus1e5,"
        "needles1e4] [--open3d PYTHON] [--no-shadows]\n");
      return 2;
    }
  }
  if (side < 1 || repeat < 1 || leafBudget < 0 || maxHeight < 0)
  {
    std::fprintf(stderr, "BenchRays: --side and --repeat must be positive\n");
    return 2;
  }
  const Scene scenes[] = { { "sphere1e5", vtkMatrixTreeSurfaceSceneSource::SPHERE, 100000 },
    { "sphere1e6", vtkMatrixTreeSurfaceSceneSource::SPHERE, 1000000 },
    { "torus1e5", vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, 100000 },
    { "needles1e4", vtkMatrixTreeSurfaceSceneSource::NEEDLES, 10000 } };
  std::printf("%d x %d primary rays, %d threads (%s), best of %d\n\n", side, side,
    vtkSMPTools::GetEstimatedNumberOfThreads(), vtkSMPTools::GetBackend(), repeat);
  std::printf("| scene | method | build s | trace s | Mrays/s | vs Embree | lookups/ray | "
              "tests/ray | hits | differ |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Scene& scene : scenes)
  {
    if (("," + only + ",").find("," + scene.Name + ",") == std::string::npos)
    {
      continue;
    }
    vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
    source->SetScene(scene.Kind);
    source->SetTargetNumberOfCells(scene.Cells);
    source->Update();
    vtkPolyData* surface = source->GetOutput();
    std::vector<double> org, dir;
    mtPinholeCameraRays(surface, side, org, dir);
    const vtkIdType n = static_cast<vtkIdType>(org.size() / 3);
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    origins->SetArray(org.data(), 3 * n, 1);
    directions->SetNumberOfComponents(3);
    directions->SetArray(dir.data(), 3 * n, 1);
    vtkNew<vtkDoubleArray> oneOrigin, oneDirection;
    oneOrigin->SetNumberOfComponents(3);
    oneOrigin->SetArray(org.data(), 3, 1);
    oneDirection->SetNumberOfComponents(3);
    oneDirection->SetArray(dir.data(), 3, 1);
    const std::string name = scene.Name + " (" + std::to_string(surface->GetNumberOfCells()) + ")";

    double embreeTrace = 0.0;
    if (mtEmbreeScene::Available())
    {
      mtEmbreeScene embree;
      double build = 1e30, trace = 1e30;
      std::vector<long long> cells;
      std::vector<float> t;
      for (int r = 0; r < repeat; ++r)
      {
        mtEmbreeScene fresh;
        build = std::min(build, fresh.Build(surface));
      }
      embree.Build(surface);
      for (int r = 0; r < repeat; ++r)
      {
        trace = std::min(trace, embree.Trace(org.data(), dir.data(), n, 1.0, cells, t));
      }
      embreeTrace = trace;
      const auto hits =
        std::count_if(cells.begin(), cells.end(), [](long long c) { return c >= 0; });
      std::printf(
        "| %s | Embree 3 rtcIntersect1 | %.3f | %.4f | %.2f | 1.00x | - | - | %lld | - |\n",
        name.c_str(), build, trace, n / trace * 1e-6, static_cast<long long>(hits));
    }

    vtkNew<vtkIdTypeArray> reference;
    vtkNew<vtkDoubleArray> referenceT;
    for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
    {
      for (int precision : { vtkMatrixTreeLocator::ADAPTIVE, vtkMatrixTreeLocator::FLOAT32 })
      {
        double build = 1e30, trace = 1e30;
        auto configure = [&](vtkMatrixTreeLocator* locator)
        {
          locator->SetDataSet(surface);
          locator->SetBackend(vtkMatrixTreeLocator::HOST);
          locator->SetTreeType(kind);
          locator->SetPrecision(precision);
          locator->SetLeafBudget(leafBudget);
          locator->SetMaxHeight(maxHeight);
        };
        vtkNew<vtkIdTypeArray> oneCell;
        vtkNew<vtkDoubleArray> oneT;
        for (int r = 0; r < repeat; ++r)
        {
          // A fresh locator each time, as Embree's fresh scene above: a rebuild of the same one
          // reuses its arrays and skips their page faults (the per-frame case of
          // matrixtree-bench), which a one-shot pipeline pays.
          vtkNew<vtkMatrixTreeLocator> fresh;
          configure(fresh);
          const auto start = Clock::now();
          fresh->BuildLocator();
          // The first host rays after a build make the boxes over each leaf's triangles: one
          // ray here counts them in the build.
          fresh->IntersectRays(oneOrigin, oneDirection, 1.0, oneCell, oneT);
          build = std::min(build, Since(start));
        }
        vtkNew<vtkMatrixTreeLocator> locator;
        configure(locator);
        locator->BuildLocator();
        locator->IntersectRays(oneOrigin, oneDirection, 1.0, oneCell, oneT);
        vtkNew<vtkIdTypeArray> cells;
        vtkNew<vtkDoubleArray> t;
        for (int r = 0; r < repeat; ++r)
        {
          const auto start = Clock::now();
          locator->IntersectRays(origins, directions, 1.0, cells, t);
          trace = std::min(trace, Since(start));
        }
        vtkIdType hits = 0, differ = 0;
        if (reference->GetNumberOfTuples() == 0)
        {
          reference->DeepCopy(cells);
          referenceT->DeepCopy(t);
        }
        for (vtkIdType i = 0; i < n; ++i)
        {
          hits += cells->GetValue(i) >= 0;
          differ += cells->GetValue(i) != reference->GetValue(i);
        }
        std::printf(
          "| %s | ours %s %s host | %.3f | %.4f | %.2f | %s | %.1f | %.1f | %lld | %lld |\n",
          name.c_str(), locator->GetTreeTypeAsString(), locator->GetPrecisionAsString(), build,
          trace, n / trace * 1e-6, Ratio(embreeTrace, trace).c_str(),
          static_cast<double>(locator->GetLastNodeLookups()) / n,
          static_cast<double>(locator->GetLastPrimitiveTests()) / n, static_cast<long long>(hits),
          static_cast<long long>(differ));
      }
    }
    if (!open3d.empty())
    {
      double build = 0.0, trace = 0.0;
      std::vector<long long> cells;
      std::vector<double> t;
      std::string why;
      if (!mtOpen3DTrace(open3d, surface, org, dir, 1.0, repeat, build, trace, cells, t, why))
      {
        std::fprintf(stderr, "BenchRays: %s\n", why.c_str());
      }
      else
      {
        vtkIdType hits = 0, differ = 0;
        for (vtkIdType i = 0; i < n; ++i)
        {
          hits += cells[i] >= 0;
          differ += cells[i] != reference->GetValue(i);
        }
        std::printf("| %s | Open3D RaycastingScene (own process) | %.3f | %.4f | %.2f | %s | - | - "
                    "| %lld | %lld |\n",
          name.c_str(), build, trace, n / trace * 1e-6, Ratio(embreeTrace, trace).c_str(),
          static_cast<long long>(hits), static_cast<long long>(differ));
      }
    }
    if (shadows)
    {
      ShadowRays(surface, org, dir, reference, referenceT, repeat, name);
    }
    std::fflush(stdout);
  }
  return 0;
}
