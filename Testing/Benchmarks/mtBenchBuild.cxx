/*=============================================================================
  The build, per frame, and one-shot probes

  - Build: seconds (best of three), leaf items per cell and bytes of our locator (host, octree,
    defaults) on the 1M channel (a TetGen mesh), the RTAnalytic grid split into tetrahedra as it
    is and scaled and moved, and the 1M-triangle sphere; vtkStaticCellLocator's and
    vtkCellTreeLocator's build and bytes (heap growth) on the same meshes.
  - Per frame: the channel with every point moved each frame, rebuilt and then locating 1M
    random points, against vtkStaticCellLocator rebuilt and locating the same points over all
    cores; the sphere deforming, rebuilt and tracing 1024^2 primary rays, against Embree 3
    (its BVH rebuilt at RTC_BUILD_QUALITY_LOW in a dynamic scene and at MEDIUM, rtcIntersect1
    over all cores).
  - One-shot probes: vtkMatrixTreeProbeFilter (build + locate + interpolate) on 1M random points
    against vtkProbeFilter with vtkCellTreeLocator and with vtkStaticCellLocator, on the channel
    and on the aligned grid; the same again with the points moved (our locator is kept); and
    VTK's wheel (pip install vtk) probing the same files in its own process with the same
    thread count (MATRIXTREE_PIP_VTK_PYTHON, or the venv Testing/Benchmarks/pip_vtk_venv.sh
    makes).
=============================================================================*/
#include "mtBenchBuild.h"

#include "mtBenchEmbree.h"
#include "mtBenchFormat.h"

#include "vtkCellTreeLocator.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkRTAnalyticSource.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVersion.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkXMLUnstructuredGridWriter.h"
#include "vtksys/SystemTools.hxx"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using mt::bench::Bytes;
using mt::bench::Clock;
using mt::bench::Fixed;
using mt::bench::HeapInUse;
using mt::bench::MRate;
using mt::bench::Since;

// Random points in the bounds of a data set.
vtkSmartPointer<vtkPoints> RandomPoints(vtkDataSet* data, vtkIdType n, unsigned seed)
{
  double b[6];
  data->GetBounds(b);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, b[0] + unit(rng) * (b[1] - b[0]), b[2] + unit(rng) * (b[3] - b[2]),
      b[4] + unit(rng) * (b[5] - b[4]));
  }
  return points;
}

// Moves every point of `rest` into `points` for frame f: a smooth motion of amplitude
// `amplitude` times the bounds' size that vanishes on the bounding box (a mesh deforming in a
// fixed domain).
void Deform(vtkPoints* rest, vtkPoints* points, const double bounds[6], double amplitude, int f)
{
  vtkSMPTools::For(0, rest->GetNumberOfPoints(),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        double p[3];
        rest->GetPoint(i, p);
        double q[3];
        for (int a = 0; a < 3; ++a)
        {
          const double size = bounds[2 * a + 1] - bounds[2 * a];
          const double t = size > 0.0 ? (p[a] - bounds[2 * a]) / size : 0.0;
          q[a] = p[a] +
            amplitude * size * std::sin(3.14159265358979 * t) *
              std::sin(0.9 * f + 2.0 * p[(a + 1) % 3] / std::max(size, 1e-300));
        }
        points->SetPoint(i, q);
      }
    });
  points->Modified();
}

// A VTK locator's point queries over all cores (one vtkGenericCell per thread).
double LocateAll(vtkAbstractCellLocator* locator, vtkPoints* points)
{
  vtkSMPThreadLocalObject<vtkGenericCell> cells;
  const auto start = Clock::now();
  vtkSMPTools::For(0, points->GetNumberOfPoints(),
    [&](vtkIdType b, vtkIdType e)
    {
      vtkGenericCell* cell = cells.Local();
      double x[3], pcoords[3], weights[8];
      for (vtkIdType i = b; i < e; ++i)
      {
        points->GetPoint(i, x);
        locator->FindCell(x, 0.0, cell, pcoords, weights);
      }
    });
  return Since(start);
}

struct BuildFigures
{
  double Seconds = 0.0;
  double Bytes = 0.0;
};

// Best of `runs` builds of a fresh VTK locator; bytes from the first.
template <typename Locator>
BuildFigures BuildPeer(vtkDataSet* data, int runs)
{
  BuildFigures f;
  f.Seconds = 1e300;
  for (int r = 0; r < runs; ++r)
  {
    vtkNew<Locator> locator;
    locator->SetDataSet(data);
    const std::size_t before = HeapInUse();
    const auto start = Clock::now();
    locator->BuildLocator();
    f.Seconds = std::min(f.Seconds, Since(start));
    if (r == 0)
    {
      f.Bytes = static_cast<double>(HeapInUse() - before);
    }
  }
  return f;
}

// A deforming mesh, frame after frame: every point of `rest` moved into `points` (Deform), our
// locator rebuilt and queried (ours()), the peer rebuilt and queried (peer(), returning its
// rebuild and query seconds); then the two rows of the per-frame table.
// A peer of the per-frame table: its name and a frame (rebuild, then queries), returning its
// rebuild and query seconds.
struct FramePeer
{
  std::string Name;
  std::function<std::pair<double, double>()> Frame;
};

// A deforming mesh, frame after frame: every point of `rest` moved into `points` (Deform), our
// locator rebuilt and queried (ours()), each peer rebuilt and queried; then the rows of the
// per-frame table, each peer's ratio its frame over ours.
template <typename Ours>
void PerFrame(const std::string& mesh, const std::vector<FramePeer>& peers, int frames,
  vtkMatrixTreeLocator* locator, vtkPoints* rest, vtkPoints* points, double amplitude, Ours&& ours,
  std::ostream& md)
{
  double bounds[6];
  rest->GetBounds(bounds);
  double oursBuild = 0, oursQuery = 0;
  std::vector<double> peerBuild(peers.size(), 0.0), peerQuery(peers.size(), 0.0);
  int allocations = 0;
  for (int f = 1; f <= frames; ++f)
  {
    Deform(rest, points, bounds, amplitude, f);
    auto start = Clock::now();
    locator->BuildLocator();
    oursBuild += Since(start);
    allocations += locator->GetLastBuildAllocations();
    start = Clock::now();
    ours();
    oursQuery += Since(start);
    for (std::size_t k = 0; k < peers.size(); ++k)
    {
      const std::pair<double, double> theirs = peers[k].Frame();
      peerBuild[k] += theirs.first;
      peerQuery[k] += theirs.second;
    }
  }
  const double oursFrame = (oursBuild + oursQuery) / frames;
  std::ostringstream rows;
  for (std::size_t k = 0; k < peers.size(); ++k)
  {
    const double peerFrame = (peerBuild[k] + peerQuery[k]) / frames;
    if (!(peerFrame > 0.0))
    {
      rows << "| | " << peers[k].Name << " | - | - | - | - | not built: libembree-dev missing |\n";
      continue;
    }
    rows << "| | " << peers[k].Name << " | " << Fixed(peerBuild[k] / frames, 3) << " | "
         << Fixed(peerQuery[k] / frames, 3) << " | " << Fixed(peerFrame, 3) << " | "
         << Fixed(peerFrame / oursFrame, 2) << "x | - |\n";
  }
  md << "| " << mesh << " | ours (host) | " << Fixed(oursBuild / frames, 3) << " | "
     << Fixed(oursQuery / frames, 3) << " | " << Fixed(oursFrame, 3) << " | 1.00x | " << allocations
     << " |\n"
     << rows.str();
}

// The pip wheel's interpreter, if there is one.
std::string PipVtkPython()
{
  return mt::bench::PeerPython("MATRIXTREE_PIP_VTK_PYTHON", "matrixtree-pip-vtk");
}

// Runs pip_vtk_probe.py on the mesh and points with the wheel's interpreter: per method, the
// seconds of a one-shot probe (build included). Empty when not run (`why` says why).
std::vector<std::pair<std::string, double>> PipVtkProbe(
  vtkUnstructuredGrid* mesh, vtkPoints* points, const std::string& tag, std::string& why)
{
  std::vector<std::pair<std::string, double>> rows;
  const std::string python = PipVtkPython();
  const std::string script = MATRIXTREE_SOURCE_DIR "/Testing/Benchmarks/pip_vtk_probe.py";
  if (python.empty())
  {
    why = "not run: no VTK wheel (make one with Testing/Benchmarks/pip_vtk_venv.sh, or set "
          "MATRIXTREE_PIP_VTK_PYTHON)";
    return rows;
  }
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp ? tmp : "/tmp") + "/matrixtree-bench-pip-vtk";
  vtksys::SystemTools::MakeDirectory(dir);
  const std::string meshFile = dir + "/" + tag + ".vtu",
                    pointsFile = dir + "/" + tag + "-points.vtp";
  vtkNew<vtkXMLUnstructuredGridWriter> meshWriter;
  meshWriter->SetInputData(mesh);
  meshWriter->SetFileName(meshFile.c_str());
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  vtkNew<vtkXMLPolyDataWriter> pointsWriter;
  pointsWriter->SetInputData(cloud);
  pointsWriter->SetFileName(pointsFile.c_str());
  if (!meshWriter->Write() || !pointsWriter->Write())
  {
    why = "not run: cannot write the files for it in " + dir;
    return rows;
  }
  const std::string command = "'" + python + "' '" + script + "' '" + meshFile + "' '" +
    pointsFile + "' " + std::to_string(vtkSMPTools::GetEstimatedNumberOfThreads()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
  {
    why = "not run: cannot start " + python;
    return rows;
  }
  char line[512];
  std::string output;
  while (std::fgets(line, sizeof(line), pipe))
  {
    output += line;
    char name[256];
    double seconds;
    if (std::sscanf(line, "PROBE %255[^|]| %lf", name, &seconds) == 2)
    {
      std::string trimmed(name);
      trimmed.erase(trimmed.find_last_not_of(' ') + 1);
      rows.emplace_back(trimmed, seconds);
    }
  }
  const int status = pclose(pipe);
  vtksys::SystemTools::RemoveFile(meshFile);
  vtksys::SystemTools::RemoveFile(pointsFile);
  if (status != 0 || rows.empty())
  {
    why = "failed: " + output.substr(0, 300);
    rows.clear();
  }
  return rows;
}
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkUnstructuredGrid> mtRTAnalyticTetrahedra(bool quick, bool shifted)
{
  vtkNew<vtkRTAnalyticSource> source;
  const int half = quick ? 5 : 20;
  source->SetWholeExtent(-half, half - 1, -half, half - 1, -half, half - 1);
  vtkNew<vtkTransform> transform;
  if (shifted)
  {
    transform->Translate(0.123, 0.456, 0.789);
    transform->Scale(1.37, 1.37, 1.37);
  }
  vtkNew<vtkTransformFilter> move;
  move->SetTransform(transform);
  move->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  move->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize;
  tetrahedralize->SetInputConnection(move->GetOutputPort());
  tetrahedralize->Update();
  return tetrahedralize->GetOutput();
}

//------------------------------------------------------------------------------
void mtBuildBenchmarks(const mtBenchOptions& options, vtkUnstructuredGrid* channel,
  vtkPolyData* sphere, std::ostream& log, std::ostream& md)
{
  auto aligned = mtRTAnalyticTetrahedra(options.Quick, false);
  auto shifted = mtRTAnalyticTetrahedra(options.Quick, true);
  const char* alignedName = "RTAnalytic tetrahedra, aligned";
  const char* shiftedName = "RTAnalytic tetrahedra, scaled 1.37 and moved";

  //--------------------------------------------------------------------------
  log << "bench: build and leaves\n";
  md << "## Build: time, leaf items per cell, bytes\n\n"
     << "Our locator on the host (what AUTO picks here), octree, default settings; best of "
        "three builds. VTK's locators built in the same process (best of three), bytes as the "
        "heap growth of their build. Leaf items per cell: the entries of all leaf lists over the "
        "number of cells (a cell listed in k leaves counts k times). The pointer-based octree "
        "has the same nodes and leaves (8 child pointers, an item offset and count per node).\n\n"
     << "| mesh | cells | ours build s | vtkStaticCellLocator build s | ratio | "
        "vtkCellTreeLocator build s | leaf items per cell | ours bytes | pointer-based octree | "
        "ratio | vtkCellTreeLocator bytes | ratio |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  struct Mesh
  {
    std::string Name;
    vtkDataSet* Data;
  };
  const Mesh meshes[] = { { "channel (TetGen)", channel }, { alignedName, aligned },
    { shiftedName, shifted }, { "sphere (triangles)", sphere } };
  for (const Mesh& mesh : meshes)
  {
    vtkNew<vtkMatrixTreeLocator> ours;
    ours->SetDataSet(mesh.Data);
    double seconds = 1e300;
    for (int r = 0; r < 3; ++r)
    {
      const auto start = Clock::now();
      ours->ForceBuildLocator();
      seconds = std::min(seconds, Since(start));
    }
    const BuildFigures staticPeer = BuildPeer<vtkStaticCellLocator>(mesh.Data, 3);
    const BuildFigures cellTree = BuildPeer<vtkCellTreeLocator>(mesh.Data, 3);
    const double cells = static_cast<double>(mesh.Data->GetNumberOfCells());
    const double bytes = static_cast<double>(ours->GetMemorySize());
    const double pointer = static_cast<double>(ours->GetPointerTreeMemorySize());
    md << "| " << mesh.Name << " | " << mesh.Data->GetNumberOfCells() << " | " << Fixed(seconds, 3)
       << " | " << Fixed(staticPeer.Seconds, 3) << " | "
       << (seconds <= staticPeer.Seconds ? Fixed(staticPeer.Seconds / seconds, 2) + "x faster"
                                         : Fixed(seconds / staticPeer.Seconds, 1) + "x slower")
       << " | " << Fixed(cellTree.Seconds, 3) << " | "
       << Fixed(static_cast<double>(ours->GetNumberOfLeafItems()) / cells, 2) << " | "
       << Bytes(bytes) << " | " << Bytes(pointer) << " | " << Fixed(bytes / pointer, 2) << "x | "
       << Bytes(cellTree.Bytes) << " | " << Fixed(bytes / cellTree.Bytes, 2) << "x |\n";
  }
  md << "\n";

  //--------------------------------------------------------------------------
  log << "bench: per frame\n";
  const int frames = 3;
  md << "## Per frame: deforming meshes rebuilt every frame\n\n"
     << "Every frame moves every point of the mesh (a smooth motion of 1e-4 of the mesh's size "
        "that keeps its bounding box), rebuilds the search structure and then queries it; "
        "mean of "
     << frames
     << " frames after a first build. Ours rebuilds in place (the allocations column counts "
        "the arrays that had to grow in those frames); the ratio is the peer's frame over ours. "
        "Queries: "
     << (options.Quick ? "10^4" : "10^6") << " random points, or "
     << (options.Quick ? "64^2" : "1024^2") << " primary rays from a pinhole camera.\n\n"
     << "| mesh | method | rebuild s | queries s | frame s | ratio | allocations |\n"
     << "|---|---|---:|---:|---:|---:|---:|\n";
  {
    vtkNew<vtkUnstructuredGrid> mesh;
    mesh->DeepCopy(channel);
    vtkSmartPointer<vtkPoints> query = RandomPoints(channel, options.Quick ? 10000 : 1000000, 7);
    vtkNew<vtkMatrixTreeLocator> ours;
    ours->SetDataSet(mesh);
    ours->BuildLocator();
    vtkNew<vtkStaticCellLocator> peer;
    peer->SetDataSet(mesh);
    peer->BuildLocator();
    vtkNew<vtkIdTypeArray> ids;
    const std::vector<FramePeer> peers = { { "vtkStaticCellLocator, queries over all cores",
      [&]
      {
        const auto start = Clock::now();
        peer->BuildLocator();
        const double build = Since(start);
        return std::make_pair(build, LocateAll(peer, query));
      } } };
    PerFrame(
      "channel " + std::to_string(channel->GetNumberOfCells()) + " tetrahedra", peers, frames, ours,
      channel->GetPoints(), mesh->GetPoints(), 1e-4,
      [&] { ours->FindCellsForPoints(query->GetData(), ids); }, md);
  }
  {
    vtkNew<vtkPolyData> mesh;
    mesh->DeepCopy(sphere);
    const int side = options.Quick ? 64 : 1024;
    std::vector<double> org, dir;
    mtPinholeCameraRays(sphere, side, org, dir);
    const vtkIdType rays = static_cast<vtkIdType>(org.size() / 3);
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    origins->SetArray(org.data(), 3 * rays, 1);
    directions->SetNumberOfComponents(3);
    directions->SetArray(dir.data(), 3 * rays, 1);
    vtkNew<vtkMatrixTreeLocator> ours;
    ours->SetDataSet(mesh);
    ours->BuildLocator();
    vtkNew<vtkIdTypeArray> ids;
    vtkNew<vtkDoubleArray> t;
    std::vector<long long> hits;
    std::vector<float> ts;
    std::vector<FramePeer> peers;
    std::vector<std::unique_ptr<mtEmbreeScene>> embree;
    for (mtEmbreeScene::Quality quality : { mtEmbreeScene::LOW, mtEmbreeScene::MEDIUM })
    {
      embree.emplace_back(new mtEmbreeScene(quality));
      mtEmbreeScene* scene = embree.back().get();
      scene->Build(mesh);
      peers.push_back({ std::string("Embree 3 (BVH rebuilt, RTC_BUILD_QUALITY_") +
          mtEmbreeScene::QualityName(quality) +
          (quality == mtEmbreeScene::LOW ? ", dynamic scene" : "") +
          "; rtcIntersect1 over all cores)",
        [&, scene]
        {
          const double build = scene->Build(mesh);
          return std::make_pair(
            build, scene->Trace(org.data(), dir.data(), org.size() / 3, 1.0, hits, ts));
        } });
    }
    PerFrame(
      "sphere " + std::to_string(sphere->GetNumberOfCells()) + " triangles, " +
        std::to_string(side) + "^2 rays",
      peers, frames, ours, sphere->GetPoints(), mesh->GetPoints(), 1e-2,
      [&] { ours->IntersectRays(origins, directions, 1.0, ids, t); }, md);
  }
  md << "\n";

  //--------------------------------------------------------------------------
  log << "bench: one-shot probes\n";
  md << "## One-shot probes: build + locate + interpolate\n\n"
     << "A new filter probes " << (options.Quick ? "10^4" : "10^6")
     << " random points (in the mesh's bounds) through the mesh: ours is vtkMatrixTreeProbeFilter "
        "(host, ADAPTIVE), VTK's is vtkProbeFilter with a cell locator prototype; seconds from "
        "Update to output, the locator's build included. Then the points move and the same "
        "filter updates again (ours keeps its locator; vtkProbeFilter builds its locator in "
        "every update). VTK's wheel (pip install vtk) runs the same probe on the same files in "
        "its own process with "
     << vtkSMPTools::GetEstimatedNumberOfThreads()
     << " threads (vtkSMPTools STDThread); the ratio is its time over ours.\n\n"
     << "| mesh | method | one-shot s | ratio | points moved s | ratio |\n"
     << "|---|---|---:|---:|---:|---:|\n";
  const Mesh probed[] = { { "channel", channel }, { alignedName, aligned } };
  for (const Mesh& mesh : probed)
  {
    vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(mesh.Data);
    const vtkIdType n = options.Quick ? 10000 : 1000000;
    vtkSmartPointer<vtkPoints> points = RandomPoints(grid, n, 11);
    vtkSmartPointer<vtkPoints> moved = RandomPoints(grid, n, 12);
    vtkNew<vtkPolyData> cloud;
    vtkNew<vtkPoints> cloudPoints;
    cloudPoints->DeepCopy(points);
    cloud->SetPoints(cloudPoints);
    auto again = [&](vtkAlgorithm* filter)
    {
      cloudPoints->DeepCopy(moved);
      cloudPoints->Modified();
      const auto start = Clock::now();
      filter->Update();
      const double seconds = Since(start);
      cloudPoints->DeepCopy(points);
      cloudPoints->Modified();
      return seconds;
    };
    double oursOne = 0, oursMoved = 0;
    {
      vtkNew<vtkMatrixTreeProbeFilter> probe;
      probe->SetInputData(cloud);
      probe->SetSourceData(grid);
      const auto start = Clock::now();
      probe->Update();
      oursOne = Since(start);
      oursMoved = again(probe);
    }
    md << "| " << mesh.Name << " " << grid->GetNumberOfCells() << " | vtkMatrixTreeProbeFilter | "
       << Fixed(oursOne, 3) << " | 1.00x | " << Fixed(oursMoved, 3) << " | 1.00x |\n";
    struct Peer
    {
      const char* Name;
      vtkSmartPointer<vtkAbstractCellLocator> Prototype;
    };
    const Peer peers[] = { { "vtkProbeFilter + vtkCellTreeLocator",
                             vtkSmartPointer<vtkCellTreeLocator>::New() },
      { "vtkProbeFilter + vtkStaticCellLocator", vtkSmartPointer<vtkStaticCellLocator>::New() } };
    for (const Peer& peer : peers)
    {
      vtkNew<vtkProbeFilter> probe;
      probe->SetInputData(cloud);
      probe->SetSourceData(grid);
      probe->SetCellLocatorPrototype(peer.Prototype);
      const auto start = Clock::now();
      probe->Update();
      const double one = Since(start);
      const double movedSeconds = again(probe);
      md << "| | VTK " << vtkVersion::GetVTKVersion() << " " << peer.Name << " | " << Fixed(one, 3)
         << " | " << Fixed(one / oursOne, 2) << "x | " << Fixed(movedSeconds, 3) << " | "
         << Fixed(movedSeconds / oursMoved, 2) << "x |\n";
    }
    std::string why;
    const auto wheel = PipVtkProbe(grid, points, mesh.Data == channel ? "channel" : "aligned", why);
    for (const auto& row : wheel)
    {
      md << "| | " << row.first << " (own process) | " << Fixed(row.second, 3) << " | "
         << Fixed(row.second / oursOne, 2) << "x | - | - |\n";
    }
    if (wheel.empty())
    {
      md << "| | VTK wheel (pip install vtk) | " << why << " | | | |\n";
    }
  }
  md << "\n";
}

//------------------------------------------------------------------------------
void mtPinholeCameraRays(
  vtkPolyData* surface, int side, std::vector<double>& org, std::vector<double>& dir)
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
      // The image plane through the center, spanned by two directions normal to the view.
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
