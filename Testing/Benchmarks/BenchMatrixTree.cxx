// BenchMatrixTree — the matrix tree build beside VTK's locators (a benchmark, not a test).
//
//   BenchMatrixTree [--sizes 1e4,1e5,1e6] [--rays N] [--markdown FILE]
//
// For each scene (the CFD channel's tetrahedra, the sphere's triangles) and size, and each tree
// kind, prints: the build time split into the poster's nine steps (OpenCL, warm: the programs
// are compiled before timing; the cold compile is printed apart), the total beside the host
// backend's, vtkStaticCellLocator's and vtkCellTreeLocator's builds of the same input in the
// same run; the bytes of the structure beside theirs (heap growth during BuildLocator) and beside
// a conventional pointer-based tree of the same leaves; the height; and, for random rays
// through the scene, node visits per ray beside the number of leaves crossed.
#include "mtMatrixTree.h"
#include "mtMatrixTreeBuilder.h"
#include "mtOpenCL.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::size_t HeapInUse()
{
  return mallinfo2().uordblks;
}

struct Input
{
  std::string Name;
  int N = 0;
  vtkSmartPointer<vtkDataSet> Data;
  std::vector<double> Vertices;
};

Input MakeInput(bool tets, vtkIdType size)
{
  Input input;
  input.N = tets ? 4 : 3;
  if (tets)
  {
    vtkNew<vtkMatrixTreeTetSceneSource> source;
    source->SetSceneToChannel();
    source->SetTargetNumberOfCells(size);
    source->Update();
    input.Data = source->GetOutput();
    input.Name = "channel tets";
  }
  else
  {
    vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
    source->SetSceneToSphere();
    source->SetTargetNumberOfCells(size);
    source->Update();
    input.Data = source->GetOutput();
    input.Name = "sphere triangles";
  }
  const vtkIdType cells = input.Data->GetNumberOfCells();
  input.Vertices.resize(static_cast<std::size_t>(cells) * 3 * input.N);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    input.Data->GetCellPoints(c, ids);
    for (int k = 0; k < input.N; ++k)
    {
      input.Data->GetPoint(ids->GetId(k), &input.Vertices[3 * (input.N * c + k)]);
    }
  }
  return input;
}

// Builds a VTK locator; returns seconds and heap growth.
template <typename Locator>
std::pair<double, std::size_t> BuildVTK(vtkDataSet* data)
{
  vtkNew<Locator> locator;
  locator->SetDataSet(data);
  const std::size_t before = HeapInUse();
  const auto start = Clock::now();
  locator->BuildLocator();
  const double seconds = Seconds(start);
  return { seconds, HeapInUse() - before };
}

struct RayFigures
{
  double Steps = 0, Leaves = 0, Lookups = 0;
};

// Random rays from outside the domain through random points of it.
RayFigures TraceRays(const mtMatrixTree& tree, int rays)
{
  const mt::f64::mtTreeView view = tree.View();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RayFigures figures;
  for (int r = 0; r < rays; ++r)
  {
    double org[3], dir[3], inv[3];
    for (int a = 0; a < 3; ++a)
    {
      const double target = unit(rng) * tree.Extent[a];
      org[a] = (2.0 * unit(rng) - 0.5) * tree.Extent[a];
      dir[a] = target - org[a];
      inv[a] = 1.0 / dir[a];
    }
    mt::f64::mtRayTraversal ray;
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    if (mt::f64::mtRayTraversalBegin(&view, org, dir, inv, 0.0, 1e30, &ray))
    {
      mt::f64::mtNodeRef node;
      mt::f64::mtBounds box;
      double t0, t1;
      while (mt::f64::mtRayTraversalNext(&view, &ray, &node, &box, &t0, &t1, &c) != MT_FOUND_NONE)
      {
      }
    }
    figures.Steps += c.Steps;
    figures.Leaves += c.Leaves;
    figures.Lookups += c.Lookups;
  }
  figures.Steps /= rays;
  figures.Leaves /= rays;
  figures.Lookups /= rays;
  return figures;
}

std::vector<vtkIdType> ParseSizes(const std::string& text)
{
  std::vector<vtkIdType> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    sizes.push_back(static_cast<vtkIdType>(std::stod(item)));
  }
  return sizes;
}
} // namespace

int main(int argc, char* argv[])
{
  std::vector<vtkIdType> sizes = { 10000, 100000, 1000000 };
  int rays = 2000;
  std::string markdown;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--sizes" && i + 1 < argc)
    {
      sizes = ParseSizes(argv[++i]);
    }
    else if (arg == "--rays" && i + 1 < argc)
    {
      rays = std::atoi(argv[++i]);
    }
    else if (arg == "--markdown" && i + 1 < argc)
    {
      markdown = argv[++i];
    }
    else
    {
      std::fprintf(
        stderr, "usage: %s [--sizes 1e4,1e5,1e6] [--rays N] [--markdown FILE]\n", argv[0]);
      return 2;
    }
  }

  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    std::fprintf(stderr, "no OpenCL device: %s\n", context->GetErrorMessage().c_str());
    return 1;
  }
  std::ostringstream out;
  out << "Device: " << context->GetDescription() << "\n";
  out << "Host threads (vtkSMPTools " << vtkSMPTools::GetBackend()
      << "): " << vtkSMPTools::GetEstimatedNumberOfThreads() << "\n\n";

  // Cold compile: the first build compiles the build programs (PoCL also caches binaries in
  // ~/.cache/pocl: set POCL_CACHE_DIR to an empty directory to see a truly cold figure).
  {
    const Input warmup = MakeInput(true, 2000);
    mtMatrixTreeBuilder builder;
    builder.SetDevice(context->GetDevice());
    mtMatrixTree tree;
    const double compileBefore = context->GetCompileSeconds();
    const auto start = Clock::now();
    builder.Build(warmup.Vertices.data(), warmup.Vertices.size() / 12, 4, mtMatrixTreeSettings(),
      mtMatrixTreeBuilder::Backend::OpenCL, tree);
    out << "Cold first OpenCL build (2000 tets, program compile included): " << Seconds(start)
        << " s, of which clBuildProgram " << context->GetCompileSeconds() - compileBefore
        << " s\n\n";
  }

  out << "| scene | cells | tree | height | nodes | leaves | ";
  for (int s = 0; s < mtBuildTimes::NumberOfSteps; ++s)
  {
    out << "s" << s + 1 << " ms | ";
  }
  out << "build ms (OpenCL) | build ms (host) | vtkStatic ms | vtkCellTree ms | ours / Static | "
         "bytes | vtkStatic bytes | vtkCellTree bytes | pointer tree bytes | ours / CellTree | "
         "ours / pointer | visits/ray | leaves/ray | lookups/ray |\n";
  out << "|---|---:|---|---:|---:|---:|";
  for (int s = 0; s < mtBuildTimes::NumberOfSteps; ++s)
  {
    out << "---:|";
  }
  out << "---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::printf("%s", out.str().c_str());
  std::fflush(stdout);
  std::ostringstream rows;

  for (bool tets : { true, false })
  {
    for (vtkIdType size : sizes)
    {
      const Input input = MakeInput(tets, size);
      const std::size_t cells = input.Vertices.size() / (3 * input.N);
      const auto staticFigures = BuildVTK<vtkStaticCellLocator>(input.Data);
      const auto cellTreeFigures = BuildVTK<vtkCellTreeLocator>(input.Data);
      for (int kind = 0; kind < 3; ++kind)
      {
        mtMatrixTreeSettings settings;
        settings.Kind = kind;
        mtMatrixTreeBuilder builder;
        builder.SetDevice(context->GetDevice());
        mtMatrixTree tree;
        // Warm: one build to compile and allocate, then the timed one.
        builder.Build(input.Vertices.data(), cells, input.N, settings,
          mtMatrixTreeBuilder::Backend::OpenCL, tree);
        builder.Build(input.Vertices.data(), cells, input.N, settings,
          mtMatrixTreeBuilder::Backend::OpenCL, tree);
        const mtBuildTimes device = tree.Times;
        mtMatrixTreeBuilder hostBuilder;
        mtMatrixTree hostTree;
        hostBuilder.Build(input.Vertices.data(), cells, input.N, settings,
          mtMatrixTreeBuilder::Backend::Host, hostTree);
        const double host = hostTree.Times.Total;
        const RayFigures figures = TraceRays(tree, rays);

        std::ostringstream row;
        row << "| " << input.Name << " | " << cells << " | " << mtTreeKindName(kind) << " | "
            << tree.GetHeight() << " | " << tree.GetNumberOfNodes() << " | "
            << tree.GetNumberOfLeaves() << " | ";
        char buffer[64];
        for (int s = 0; s < mtBuildTimes::NumberOfSteps; ++s)
        {
          std::snprintf(buffer, sizeof(buffer), "%.1f | ", 1e3 * device.Step[s]);
          row << buffer;
        }
        std::snprintf(buffer, sizeof(buffer), "%.1f | %.1f | %.1f | %.1f | %.2f | ",
          1e3 * device.Total, 1e3 * host, 1e3 * staticFigures.first, 1e3 * cellTreeFigures.first,
          device.Total / staticFigures.first);
        row << buffer;
        row << tree.GetMemorySize() << " | " << staticFigures.second << " | "
            << cellTreeFigures.second << " | " << tree.GetPointerTreeMemorySize() << " | ";
        std::snprintf(buffer, sizeof(buffer), "%.2f | %.2f | %.1f | %.1f | %.1f |\n",
          double(tree.GetMemorySize()) / double(std::max<std::size_t>(1, cellTreeFigures.second)),
          double(tree.GetMemorySize()) / double(tree.GetPointerTreeMemorySize()), figures.Steps,
          figures.Leaves, figures.Lookups);
        row << buffer;
        std::printf("%s", row.str().c_str());
        std::fflush(stdout);
        rows << row.str();
      }
    }
  }
  if (!markdown.empty())
  {
    std::ofstream file(markdown);
    file << out.str() << rows.str();
  }
  return 0;
}
