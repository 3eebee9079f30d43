// BenchRays — first hits of primary rays beside Embree 3, in one run (a benchmark, not a test).
//
//   BenchRays [--side N] [--repeat N] [--scenes sphere1e5,sphere1e6,torus1e5,needles1e4]
//
// For each scene: side x side rays from a pinhole camera on the diagonal (the per-frame
// section's camera of matrixtree-bench), traced by vtkMatrixTreeLocator::IntersectRays (host,
// each tree kind, ADAPTIVE and FLOAT32, over all cores) and by Embree 3's rtcIntersect1 over all
// cores (when the benchmark was built with libembree-dev). Prints build and trace seconds (best
// of --repeat), Mrays/s, the ratio to Embree's trace, node lookups and triangle tests per ray,
// and how many first hits differ from ADAPTIVE octree's.
#include "mtBenchEmbree.h"

#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

// side x side rays from a pinhole camera on the diagonal, each 2 radii past the center long
// (tMax 1), as matrixtree-bench's per-frame section casts them.
void PinholeRays(vtkPolyData* surface, int side, std::vector<double>& org, std::vector<double>& dir)
{
  double bounds[6];
  surface->GetBounds(bounds);
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  const double radius = 0.5 * (bounds[1] - bounds[0]);
  const double eye[3] = { center[0] + 3 * radius, center[1] + 2 * radius,
    center[2] + 2.5 * radius };
  org.clear();
  dir.clear();
  for (int j = 0; j < side; ++j)
  {
    for (int i = 0; i < side; ++i)
    {
      const double u = (2.0 * (i + 0.5) / side - 1.0) * 1.2 * radius;
      const double v = (2.0 * (j + 0.5) / side - 1.0) * 1.2 * radius;
      const double target[3] = { center[0] + 0.6 * u, center[1] - 0.8 * u + 0.4 * v,
        center[2] - 0.7 * v };
      for (int a = 0; a < 3; ++a)
      {
        org.push_back(eye[a]);
        dir.push_back(2.0 * (target[a] - eye[a]));
      }
    }
  }
}
} // namespace

int main(int argc, char* argv[])
{
  int side = 1024, repeat = 3;
  std::string only = "sphere1e5,sphere1e6,torus1e5,needles1e4";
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
    else if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc)
    {
      only = argv[++i];
    }
    else
    {
      std::fprintf(stderr,
        "usage: BenchRays [--side N] [--repeat N] [--scenes sphere1e5,sphere1e6,torus1e5,"
        "needles1e4]\n");
      return 2;
    }
  }
  if (side < 1 || repeat < 1)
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
    PinholeRays(surface, side, org, dir);
    const vtkIdType n = static_cast<vtkIdType>(org.size() / 3);
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    origins->SetArray(org.data(), 3 * n, 1);
    directions->SetNumberOfComponents(3);
    directions->SetArray(dir.data(), 3 * n, 1);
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
    for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
    {
      for (int precision : { vtkMatrixTreeLocator::ADAPTIVE, vtkMatrixTreeLocator::FLOAT32 })
      {
        double build = 1e30, trace = 1e30;
        vtkNew<vtkMatrixTreeLocator> locator;
        locator->SetDataSet(surface);
        locator->SetBackend(vtkMatrixTreeLocator::HOST);
        locator->SetTreeType(kind);
        locator->SetPrecision(precision);
        for (int r = 0; r < repeat; ++r)
        {
          locator->Modified();
          const auto start = Clock::now();
          locator->BuildLocator();
          build = std::min(build, Since(start));
        }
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
        }
        for (vtkIdType i = 0; i < n; ++i)
        {
          hits += cells->GetValue(i) >= 0;
          differ += cells->GetValue(i) != reference->GetValue(i);
        }
        std::ostringstream ratio;
        if (embreeTrace > 0.0)
        {
          char text[32];
          std::snprintf(text, sizeof(text), "%.2fx", embreeTrace / trace);
          ratio << text;
        }
        else
        {
          ratio << "-";
        }
        std::printf(
          "| %s | ours %s %s host | %.3f | %.4f | %.2f | %s | %.1f | %.1f | %lld | %lld |\n",
          name.c_str(), locator->GetTreeTypeAsString(), locator->GetPrecisionAsString(), build,
          trace, n / trace * 1e-6, ratio.str().c_str(),
          static_cast<double>(locator->GetLastNodeLookups()) / n,
          static_cast<double>(locator->GetLastPrimitiveTests()) / n, static_cast<long long>(hits),
          static_cast<long long>(differ));
      }
    }
    std::fflush(stdout);
  }
  return 0;
}
