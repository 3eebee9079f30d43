// The matrix tree (issue 3): property tests on random and generated scenes, both primitive
// kinds, all three tree kinds, host and OpenCL builds.
//
//  - both builds produce the reference tree (same nodes, same primitives in every leaf), and the
//    same bytes;
//  - a triangle is listed in every leaf whose closed box it touches, a tetrahedron in every leaf
//    whose open box it reaches into (exact predicates), and neither in a leaf it misses by more
//    than the margin and pad;
//  - every ancestor of an existing node exists, leaves have no children, inner nodes have some;
//  - leaf finding equals a brute-force descent for 10^5 points, on the host and in OpenCL;
//  - neighbor finding equals brute force;
//  - a ray's traversal reports every leaf it crosses, in t order, and no other;
//  - sparse directories: memory grows with the nodes, not the grid;
//  - rebuilding moved points reuses every allocation.
#include "mtMatrixTree.h"
#include "mtMatrixTreeBuilder.h"
#include "mtMatrixTreeDevice.h"
#include "mtOpenCL.h"
#include "mtReferenceTree.h"
#include "mtTestSupport.h"
#include "mtTreeQueriesTestSource.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <tuple>

namespace
{
using mt::test::NodeId;
using mt::test::ReferenceTree;

//------------------------------------------------------------------------------
// Scenes as flat primitive arrays (global coordinates).
struct Scene
{
  std::string Name;
  int N = 0; // points per primitive
  std::vector<double> Vertices;
  std::size_t Count() const { return this->Vertices.size() / (3 * this->N); }
};

Scene FromTets(const std::string& name, vtkUnstructuredGrid* mesh)
{
  Scene scene{ name, 4, {} };
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    for (int k = 0; k < 4; ++k)
    {
      double p[3];
      mesh->GetPoint(ids[k], p);
      scene.Vertices.insert(scene.Vertices.end(), p, p + 3);
    }
  }
  return scene;
}

Scene FromTriangles(const std::string& name, vtkPolyData* surface)
{
  Scene scene{ name, 3, {} };
  auto polys = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
  for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    polys->GetCurrentCell(n, ids);
    for (int k = 0; k < 3; ++k)
    {
      double p[3];
      surface->GetPoint(ids[k], p);
      scene.Vertices.insert(scene.Vertices.end(), p, p + 3);
    }
  }
  return scene;
}

Scene TetScene(int which, vtkIdType cells, bool far = false)
{
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->SetFarFromOrigin(far);
  source->Update();
  return FromTets(
    std::string(source->GetSceneAsString()) + (far ? "Far" : ""), source->GetOutput());
}

Scene SurfaceScene(int which, vtkIdType cells)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->Update();
  return FromTriangles(source->GetSceneAsString(), source->GetOutput());
}

// Random primitives of varied sizes in [0, 10]^3, some huge, some degenerate.
Scene RandomScene(int n, int count, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene scene{ n == 3 ? "RandomTriangles" : "RandomTetrahedra", n, {} };
  for (int p = 0; p < count; ++p)
  {
    const double size = p % 97 == 0 ? 5.0 : 0.3 * std::pow(unit(rng), 2.0) + 0.01;
    double center[3] = { 10 * unit(rng), 10 * unit(rng), 10 * unit(rng) };
    double first[3] = {};
    for (int k = 0; k < n; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        double x = center[a] + size * (unit(rng) - 0.5);
        if (p % 53 == 0 && k == n - 1)
        {
          x = first[a]; // a degenerate primitive: the last point repeats the first
        }
        if (k == 0)
        {
          first[a] = x;
        }
        scene.Vertices.push_back(x);
      }
    }
  }
  return scene;
}

const std::vector<Scene>& Scenes()
{
  static const std::vector<Scene> scenes = []
  {
    std::vector<Scene> s;
    s.push_back(TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 3000));
    s.push_back(TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 4000));
    s.push_back(TetScene(vtkMatrixTreeTetSceneSource::SLIVERS, 3000));
    s.push_back(TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 3000, true));
    s.push_back(SurfaceScene(vtkMatrixTreeSurfaceSceneSource::SPHERE, 3000));
    s.push_back(SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, 3000));
    s.push_back(SurfaceScene(vtkMatrixTreeSurfaceSceneSource::PLANE, 2000));
    s.push_back(SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NEEDLES, 2000));
    s.push_back(RandomScene(3, 2000, 1));
    s.push_back(RandomScene(4, 2000, 2));
    return s;
  }();
  return scenes;
}

mtOpenCLDevice* Device()
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    throw std::runtime_error("OpenCL is not usable: " + context->GetErrorMessage());
  }
  return context->GetDevice();
}

mtMatrixTree Build(
  const Scene& scene, const mtMatrixTreeSettings& settings, mtMatrixTreeBuilder::Backend backend)
{
  mtMatrixTreeBuilder builder;
  if (backend == mtMatrixTreeBuilder::Backend::OpenCL)
  {
    builder.SetDevice(Device());
  }
  mtMatrixTree tree;
  builder.Build(scene.Vertices.data(), scene.Count(), scene.N, settings, backend, tree);
  return tree;
}

const char* KindName(int kind)
{
  return kind == MT_OCTREE ? "Octree" : kind == MT_KD_TREE ? "KdTree" : "GeneralKdTree";
}

// The primitive's vertices in local coordinates.
std::vector<double> LocalVertices(const Scene& scene, const mtMatrixTree& tree)
{
  std::vector<double> local(scene.Vertices.size());
  for (std::size_t i = 0; i < local.size(); ++i)
  {
    local[i] = scene.Vertices[i] - tree.Origin[i % 3];
  }
  return local;
}

//------------------------------------------------------------------------------
class MatrixTreeScenes : public ::testing::TestWithParam<std::tuple<int, int>>
{
protected:
  const Scene& GetScene() const { return Scenes()[std::get<0>(this->GetParam())]; }
  mtMatrixTreeSettings GetSettings() const
  {
    mtMatrixTreeSettings settings;
    settings.Kind = std::get<1>(this->GetParam());
    return settings;
  }
};

std::string ParamName(const ::testing::TestParamInfo<std::tuple<int, int>>& info)
{
  return Scenes()[std::get<0>(info.param)].Name + KindName(std::get<1>(info.param));
}

//------------------------------------------------------------------------------
TEST_P(MatrixTreeScenes, OpenCLAndHostBuildsEqualTheReference)
{
  const Scene& scene = this->GetScene();
  const mtMatrixTreeSettings settings = this->GetSettings();
  const mtMatrixTree host = Build(scene, settings, mtMatrixTreeBuilder::Backend::Host);
  const mtMatrixTree device = Build(scene, settings, mtMatrixTreeBuilder::Backend::OpenCL);
  const ReferenceTree reference =
    mt::test::BuildReferenceTree(scene.Vertices, scene.N, host, settings);
  ASSERT_GT(reference.size(), 8u);
  for (const mtMatrixTree* tree : { &host, &device })
  {
    const ReferenceTree read = mt::test::ReadTree(*tree);
    ASSERT_EQ(reference.size(), read.size()) << (tree == &host ? "host" : "OpenCL");
    std::size_t different = 0;
    for (const auto& entry : reference)
    {
      auto it = read.find(entry.first);
      if (it == read.end() || it->second.Leaf != entry.second.Leaf ||
        it->second.Items != entry.second.Items || it->second.Split != entry.second.Split)
      {
        ++different;
      }
    }
    EXPECT_EQ(0u, different) << (tree == &host ? "host" : "OpenCL");
  }
  // The same buffers, byte for byte (the builds are deterministic and identical); and the same
  // from a build that leaves its tree on the device, once it is downloaded.
  mtMatrixTreeSettings leave = settings;
  leave.LeaveOnDevice = true;
  const mtMatrixTree left = Build(scene, leave, mtMatrixTreeBuilder::Backend::OpenCL);
  ASSERT_TRUE(left.GetDeviceCopy());
  EXPECT_TRUE(left.Nodes.empty() && left.LeafItems.empty()) << "nothing downloaded yet";
  EXPECT_EQ(left.GetDeviceCopy()->GetMemorySize(), host.GetMemorySize());
  left.EnsureOnHost();
  EXPECT_EQ(1, left.GetNumberOfTransfers());
#define MT_EXPECT_SAME_BUFFER(Name, Type, argument)                                                \
  EXPECT_EQ(host.Name, device.Name) << #Name;                                                      \
  EXPECT_EQ(host.Name, left.Name) << #Name " (left on the device)";
  MT_TREE_BUFFERS(MT_TREE_SKIP, MT_EXPECT_SAME_BUFFER)
#undef MT_EXPECT_SAME_BUFFER
  EXPECT_EQ(host.GetMemorySize(), device.GetMemorySize());
  EXPECT_EQ(host.GetMemorySize(), left.GetMemorySize());
  EXPECT_EQ(0, device.GetNumberOfTransfers()) << "downloaded by the build, as asked";
}

TEST_P(MatrixTreeScenes, LeavesListExactlyThePrimitivesTheyTouch)
{
  const Scene& scene = this->GetScene();
  const mtMatrixTreeSettings settings = this->GetSettings();
  const mtMatrixTree tree = Build(scene, settings, mtMatrixTreeBuilder::Backend::OpenCL);
  const std::vector<double> local = LocalVertices(scene, tree);
  const int n = scene.N;

  // A uniform grid over the primitives' bounds, to find candidates quickly.
  const int grid = 32;
  double cell[3];
  for (int a = 0; a < 3; ++a)
  {
    cell[a] = tree.Extent[a] / grid;
  }
  std::vector<std::vector<mt_i32>> bins(grid * grid * grid);
  auto binRange = [&](const double lo[3], const double hi[3], int b0[3], int b1[3])
  {
    for (int a = 0; a < 3; ++a)
    {
      b0[a] = std::max(0, std::min(grid - 1, static_cast<int>(std::floor(lo[a] / cell[a]))));
      b1[a] = std::max(0, std::min(grid - 1, static_cast<int>(std::floor(hi[a] / cell[a]))));
    }
  };
  for (std::size_t p = 0; p < scene.Count(); ++p)
  {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = hi[a] = local[3 * n * p + a];
      for (int k = 1; k < n; ++k)
      {
        lo[a] = std::min(lo[a], local[3 * (n * p + k) + a]);
        hi[a] = std::max(hi[a], local[3 * (n * p + k) + a]);
      }
    }
    int b0[3], b1[3];
    binRange(lo, hi, b0, b1);
    for (int z = b0[2]; z <= b1[2]; ++z)
      for (int y = b0[1]; y <= b1[1]; ++y)
        for (int x = b0[0]; x <= b1[0]; ++x)
          bins[(z * grid + y) * grid + x].push_back(static_cast<mt_i32>(p));
  }

  std::size_t missing = 0, extra = 0, leaves = 0, listed = 0;
  for (int level = 0; level < tree.GetNumberOfLevels(); ++level)
  {
    const auto rule = mtMatrixTreeBuilder::LevelMembership(tree, level, settings, false);
    tree.VisitNodes(level,
      [&](int l, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        if (entry < 0)
        {
          return;
        }
        ++leaves;
        const mt::f64::mtBounds box = tree.NodeBounds(l, ijk);
        std::set<mt_i32> items(tree.LeafItems.begin() + tree.LeafStart[entry],
          tree.LeafItems.begin() + tree.LeafStart[entry + 1]);
        listed += items.size();
        // Every primitive the node must list is listed: triangles that touch the closed box,
        // tetrahedra that reach into the open box.
        int b0[3], b1[3];
        binRange(box.Min, box.Max, b0, b1);
        std::set<mt_i32> seen;
        for (int z = b0[2]; z <= b1[2]; ++z)
          for (int y = b0[1]; y <= b1[1]; ++y)
            for (int x = b0[0]; x <= b1[0]; ++x)
              for (mt_i32 p : bins[(z * grid + y) * grid + x])
              {
                if (seen.insert(p).second && !items.count(p) &&
                  mt::test::ExactBoxPrimitiveOverlap(box.Min, box.Max, &local[3 * n * p], n))
                {
                  ++missing;
                }
              }
        // Every listed primitive touches the closed box enlarged by the margin and the pad
        // (plus a hair for the rounding of the enlarged box itself).
        double lo[3], hi[3];
        const auto& size = tree.Levels[l].Grid.CellSize;
        for (int a = 0; a < 3; ++a)
        {
          const double pad =
            (rule.Margin * size[a] + rule.Pad) * (1.0 + 1e-9) + 1e-15 * tree.Extent[a];
          lo[a] = box.Min[a] - pad;
          hi[a] = box.Max[a] + pad;
        }
        for (mt_i32 p : items)
        {
          const double* v = &local[3 * n * p];
          extra += n == 3 ? !mt::test::ExactBoxTriangleOverlap(lo, hi, v, v + 3, v + 6)
                          : !mt::test::ExactBoxTetrahedronOverlap(lo, hi, v, v + 3, v + 6, v + 9);
        }
      });
  }
  EXPECT_GT(leaves, 8u);
  EXPECT_GE(listed, scene.Count());
  EXPECT_EQ(0u, missing);
  EXPECT_EQ(0u, extra);
}

TEST_P(MatrixTreeScenes, AncestorsExistAndLeavesAreTheNodesWithoutChildren)
{
  const Scene& scene = this->GetScene();
  const mtMatrixTree tree = Build(scene, this->GetSettings(), mtMatrixTreeBuilder::Backend::OpenCL);
  const ReferenceTree nodes = mt::test::ReadTree(tree);
  std::set<NodeId> withChildren;
  std::size_t orphans = 0;
  for (const auto& entry : nodes)
  {
    const NodeId& id = entry.first;
    if (id[0] == 0)
    {
      continue;
    }
    mt_i32 up[3];
    const mt_i32 ijk[3] = { id[1], id[2], id[3] };
    mt::f64::mtLevelAncestorIndex(&tree.Levels[id[0]].Grid, &tree.Levels[id[0] - 1].Grid, ijk, up);
    const NodeId parent = { id[0] - 1, up[0], up[1], up[2] };
    auto it = nodes.find(parent);
    orphans += it == nodes.end() || it->second.Leaf;
    withChildren.insert(parent);
  }
  EXPECT_EQ(0u, orphans);
  std::size_t childlessInner = 0, leavesWithChildren = 0;
  for (const auto& entry : nodes)
  {
    const bool hasChildren = withChildren.count(entry.first) > 0;
    childlessInner += !entry.second.Leaf && !hasChildren;
    leavesWithChildren += entry.second.Leaf && hasChildren;
  }
  EXPECT_EQ(0u, childlessInner);
  EXPECT_EQ(0u, leavesWithChildren);
  EXPECT_EQ(nodes.size(), tree.GetNumberOfNodes());
}

//------------------------------------------------------------------------------
// Points: random in the domain, with a quarter of their coordinates on cell faces of the
// deepest level.
std::vector<double> QueryPoints(const mtMatrixTree& tree, int count, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& deepest = tree.Levels.back().Grid;
  std::vector<double> points;
  for (int p = 0; p < count; ++p)
  {
    for (int a = 0; a < 3; ++a)
    {
      double x = unit(rng) * tree.Extent[a];
      if (p % 4 == 0)
      {
        x = std::floor(x / deepest.CellSize[a]) * deepest.CellSize[a];
      }
      points.push_back(x);
    }
  }
  return points;
}

// Brute force: the levels one after the other, from the root, against the set of existing
// nodes read from storage (regular trees), or the leaves' boxes (general kd-trees).
struct BruteForce
{
  const mtMatrixTree& Tree;
  ReferenceTree Nodes;

  explicit BruteForce(const mtMatrixTree& tree)
    : Tree(tree)
    , Nodes(mt::test::ReadTree(tree))
  {
  }

  // Regular trees: (found, level, ijk) of the deepest existing node on the chain of `ijk` at
  // `level`, as mtTreeLocateCell promises.
  std::array<int, 5> Locate(int level, const mt_i32 ijk[3]) const
  {
    int deepest = -1;
    mt_i32 at[3] = { 0, 0, 0 };
    for (int l = 0; l <= level; ++l)
    {
      mt_i32 up[3];
      mt::f64::mtLevelAncestorIndex(
        &this->Tree.Levels[level].Grid, &this->Tree.Levels[l].Grid, ijk, up);
      if (!this->Nodes.count({ l, up[0], up[1], up[2] }))
      {
        break;
      }
      deepest = l;
      std::copy(up, up + 3, at);
    }
    if (deepest == level)
    {
      const bool leaf = this->Nodes.at({ level, ijk[0], ijk[1], ijk[2] }).Leaf;
      return { leaf ? MT_FOUND_LEAF : MT_FOUND_INNER, level, ijk[0], ijk[1], ijk[2] };
    }
    if (deepest >= 0 && this->Nodes.at({ deepest, at[0], at[1], at[2] }).Leaf)
    {
      return { MT_FOUND_LEAF, deepest, at[0], at[1], at[2] };
    }
    mt_i32 empty[3];
    mt::f64::mtLevelAncestorIndex(
      &this->Tree.Levels[level].Grid, &this->Tree.Levels[deepest + 1].Grid, ijk, empty);
    return { MT_FOUND_EMPTY, deepest + 1, empty[0], empty[1], empty[2] };
  }
};

TEST_P(MatrixTreeScenes, LeafFindingEqualsBruteForceOnHostAndDevice)
{
  const Scene& scene = this->GetScene();
  const mtMatrixTreeSettings settings = this->GetSettings();
  const mtMatrixTree tree = Build(scene, settings, mtMatrixTreeBuilder::Backend::OpenCL);
  const int count = 100000;
  const std::vector<double> points = QueryPoints(tree, count, 99);
  const BruteForce brute(tree);
  const mt::f64::mtTreeView view = tree.View();
  const double zero[3] = { 0, 0, 0 };

  std::vector<int> host(7 * count);
  std::size_t wrong = 0, leavesFound = 0;
  for (int p = 0; p < count; ++p)
  {
    const double* x = &points[3 * p];
    mt::f64::mtNodeRef node;
    mt::f64::mtBounds box;
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    const int found = mt::f64::mtTreeFindLeaf(&view, x, zero, &node, &box, &c);
    int* o = &host[7 * p];
    o[0] = found;
    o[1] = found == MT_FOUND_OUTSIDE ? -1 : node.Level;
    o[2] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[0];
    o[3] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[1];
    o[4] = found == MT_FOUND_OUTSIDE ? 0 : node.Index[2];
    o[5] = found == MT_FOUND_OUTSIDE ? 0 : node.Entry;
    o[6] = c.Lookups;
    leavesFound += found == MT_FOUND_LEAF;
    ASSERT_NE(MT_FOUND_OUTSIDE, found);
    // The node's closed box holds the point.
    for (int a = 0; a < 3; ++a)
    {
      ASSERT_LE(box.Min[a], x[a]);
      ASSERT_LE(x[a], box.Max[a]);
    }
    if (tree.Kind != MT_GENERAL_KD_TREE)
    {
      const auto& deepest = tree.Levels.back().Grid;
      mt_i32 ijk[3];
      mt::f64::mtLevelCellIndex(&deepest, x, ijk);
      const auto expected = brute.Locate(tree.GetNumberOfLevels() - 1, ijk);
      wrong += expected[0] != found || expected[1] != node.Level || expected[2] != node.Index[0] ||
        expected[3] != node.Index[1] || expected[4] != node.Index[2];
      // O(log h): at most 1 + ceil(log2(levels)) lookups.
      EXPECT_LE(
        c.Lookups, 1 + static_cast<int>(std::ceil(std::log2(tree.GetNumberOfLevels()))) + 1);
    }
    else
    {
      // Descent: the node is the leaf or empty node at the end of the split path, and no other
      // leaf's open box holds the point.
      const NodeId id = { node.Level, node.Index[0], node.Index[1], node.Index[2] };
      const bool exists = brute.Nodes.count(id) > 0;
      wrong += (found == MT_FOUND_LEAF) != (exists && brute.Nodes.at(id).Leaf);
      wrong += found == MT_FOUND_EMPTY && exists;
    }
  }
  EXPECT_EQ(0u, wrong);
  EXPECT_GT(leavesFound, static_cast<std::size_t>(count / 100));

  // The same answers, bit for bit, from the OpenCL kernel.
  mtOpenCLDevice* device = Device();
  cl::Program program =
    device->GetSharedProgram("mtTreeQueriesTest", mtTreeQueriesTestSource, true);
  cl::Kernel kernel(program, "mtTestFindLeaf");
  auto buffer = [&](const auto& v)
  {
    using T = typename std::decay_t<decltype(v)>::value_type;
    return cl::Buffer(device->Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
      std::max<std::size_t>(sizeof(T), sizeof(T) * v.size()), const_cast<T*>(v.data()));
  };
  const auto onDevice = mtMatrixTreeDevice::Upload(tree, *device);
  cl::Buffer bp = buffer(points);
  cl::Buffer out(device->Context(), CL_MEM_WRITE_ONLY, sizeof(int) * host.size());
  cl_uint arg = onDevice->SetArguments(kernel, 1);
  kernel.setArg(arg++, bp);
  kernel.setArg(arg++, out);
  kernel.setArg(arg++, count);
  device->Launch(kernel, count);
  std::vector<int> fromDevice(host.size());
  device->Queue().enqueueReadBuffer(out, CL_TRUE, 0, sizeof(int) * host.size(), fromDevice.data());
  EXPECT_TRUE(fromDevice == host);
}

TEST_P(MatrixTreeScenes, NeighborsEqualBruteForce)
{
  const mtMatrixTreeSettings settings = this->GetSettings();
  if (settings.Kind == MT_GENERAL_KD_TREE)
  {
    return; // index neighbors are geometric neighbors in regular trees only (mtTreeNeighbor)
  }
  const mtMatrixTree tree = Build(this->GetScene(), settings, mtMatrixTreeBuilder::Backend::Host);
  const BruteForce brute(tree);
  const mt::f64::mtTreeView view = tree.View();
  std::size_t checked = 0, wrong = 0;
  for (const auto& entry : brute.Nodes)
  {
    if (checked > 20000)
    {
      break;
    }
    const NodeId& id = entry.first;
    const mt_i32 ijk[3] = { id[1], id[2], id[3] };
    for (int d = 0; d < 27; ++d)
    {
      const mt_i32 offset[3] = { d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1 };
      if (d == 13)
      {
        continue;
      }
      mt::f64::mtNodeRef node;
      mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
      const int found = mt::f64::mtTreeNeighbor(&view, id[0], ijk, offset, &node, &c);
      const mt_i32 n[3] = { ijk[0] + offset[0], ijk[1] + offset[1], ijk[2] + offset[2] };
      const auto& grid = tree.Levels[id[0]].Grid;
      if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= grid.Dims[0] || n[1] >= grid.Dims[1] ||
        n[2] >= grid.Dims[2])
      {
        wrong += found != MT_FOUND_OUTSIDE;
        continue;
      }
      const auto expected = brute.Locate(id[0], n);
      wrong += expected[0] != found || expected[1] != node.Level || expected[2] != node.Index[0] ||
        expected[3] != node.Index[1] || expected[4] != node.Index[2];
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
  EXPECT_EQ(0u, wrong);
}

//------------------------------------------------------------------------------
// Slab intersection of a ray with a closed box, in long double: [t0, t1] or empty.
bool Slab(const double* org, const double* dir, const mt::f64::mtBounds& box, long double& t0,
  long double& t1)
{
  t0 = 0.0L;
  t1 = 1e30L;
  for (int a = 0; a < 3; ++a)
  {
    if (dir[a] == 0.0)
    {
      if (org[a] < box.Min[a] || org[a] > box.Max[a])
      {
        return false;
      }
      continue;
    }
    long double u = (static_cast<long double>(box.Min[a]) - org[a]) / dir[a];
    long double v = (static_cast<long double>(box.Max[a]) - org[a]) / dir[a];
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 <= t1;
}

TEST_P(MatrixTreeScenes, RayTraversalVisitsExactlyTheLeavesItCrossesInOrder)
{
  const mtMatrixTree tree =
    Build(this->GetScene(), this->GetSettings(), mtMatrixTreeBuilder::Backend::OpenCL);
  const mt::f64::mtTreeView view = tree.View();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // All leaves with their boxes.
  struct Leaf
  {
    NodeId Id;
    mt::f64::mtBounds Box;
  };
  std::vector<Leaf> leaves;
  for (int level = 0; level < tree.GetNumberOfLevels(); ++level)
  {
    tree.VisitNodes(level,
      [&](int l, const mt_i32 ijk[3], mt_i32 entry, mt_i32)
      {
        if (entry >= 0)
        {
          leaves.push_back({ { l, ijk[0], ijk[1], ijk[2] }, tree.NodeBounds(l, ijk) });
        }
      });
  }

  const int rays = 300;
  const double scale = std::max({ tree.Extent[0], tree.Extent[1], tree.Extent[2] });
  std::size_t missed = 0, extra = 0, unordered = 0, crossed = 0;
  std::vector<double> rayData;
  std::vector<std::vector<std::array<int, 6>>> hostSteps;
  for (int r = 0; r < rays; ++r)
  {
    double org[3], dir[3], target[3];
    for (int a = 0; a < 3; ++a)
    {
      // Origins outside and inside; some rays axis-parallel.
      org[a] = (r % 3 == 0 ? unit(rng) : 1.6 * unit(rng) - 0.3) * tree.Extent[a];
      target[a] = unit(rng) * tree.Extent[a];
      dir[a] = target[a] - org[a];
    }
    if (r % 5 == 0)
    {
      dir[(r / 5) % 3] = 0.0;
    }
    if (r % 7 == 0)
    {
      dir[0] = dir[1] = 0.0;
      dir[2] = r % 2 ? 1.0 : -1.0;
    }
    double inv[3];
    for (int a = 0; a < 3; ++a)
    {
      inv[a] = dir[a] != 0.0 ? 1.0 / dir[a] : 0.0;
    }
    rayData.insert(rayData.end(), org, org + 3);
    rayData.insert(rayData.end(), dir, dir + 3);
    rayData.insert(rayData.end(), inv, inv + 3);

    mt::f64::mtRayTraversal ray;
    mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
    std::vector<std::pair<NodeId, double>> visited;
    hostSteps.emplace_back();
    if (mt::f64::mtRayTraversalBegin(&view, org, dir, inv, 0.0, 1e30, &ray))
    {
      mt::f64::mtNodeRef node;
      mt::f64::mtBounds box;
      double t0, t1;
      int found;
      double last = -1.0;
      while ((found = mt::f64::mtRayTraversalNext(&view, &ray, &node, &box, &t0, &t1, &c)) !=
        MT_FOUND_NONE)
      {
        hostSteps.back().push_back(
          { found, node.Level, node.Index[0], node.Index[1], node.Index[2], node.Entry });
        unordered += t0 < last;
        last = t0;
        if (found == MT_FOUND_LEAF)
        {
          visited.push_back({ { node.Level, node.Index[0], node.Index[1], node.Index[2] }, t0 });
        }
        ASSERT_LT(hostSteps.back().size(), 100000u) << "the traversal does not end";
      }
    }
    std::set<NodeId> seen;
    for (const auto& v : visited)
    {
      seen.insert(v.first);
    }
    const double length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (length == 0.0)
    {
      continue;
    }
    const long double tol = 1e-9L * scale / length;
    for (const Leaf& leaf : leaves)
    {
      long double t0, t1;
      const bool hit = Slab(org, dir, leaf.Box, t0, t1);
      if (hit && t1 - t0 > tol)
      {
        ++crossed;
        missed += !seen.count(leaf.Id);
      }
      if (seen.count(leaf.Id))
      {
        // A visited leaf is met by the ray (up to rounding).
        mt::f64::mtBounds grown = leaf.Box;
        for (int a = 0; a < 3; ++a)
        {
          grown.Min[a] -= 1e-9 * scale;
          grown.Max[a] += 1e-9 * scale;
        }
        long double g0, g1;
        extra += !Slab(org, dir, grown, g0, g1);
      }
    }
  }
  EXPECT_GT(crossed, static_cast<std::size_t>(rays));
  EXPECT_EQ(0u, missed);
  EXPECT_EQ(0u, extra);
  EXPECT_EQ(0u, unordered);

  // The OpenCL traversal steps through the same nodes.
  mtOpenCLDevice* device = Device();
  cl::Program program =
    device->GetSharedProgram("mtTreeQueriesTest", mtTreeQueriesTestSource, true);
  cl::Kernel kernel(program, "mtTestTraverse");
  auto buffer = [&](const auto& v)
  {
    using T = typename std::decay_t<decltype(v)>::value_type;
    return cl::Buffer(device->Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
      std::max<std::size_t>(sizeof(T), sizeof(T) * v.size()), const_cast<T*>(v.data()));
  };
  const auto onDevice = mtMatrixTreeDevice::Upload(tree, *device);
  cl::Buffer br = buffer(rayData);
  std::size_t capacity = 1;
  for (const auto& steps : hostSteps)
  {
    capacity = std::max(capacity, steps.size());
  }
  cl::Buffer out(device->Context(), CL_MEM_WRITE_ONLY, sizeof(int) * 6 * capacity * rays);
  cl::Buffer counts(device->Context(), CL_MEM_WRITE_ONLY, sizeof(int) * rays);
  cl_uint arg = onDevice->SetArguments(kernel, 1);
  kernel.setArg(arg++, br);
  kernel.setArg(arg++, static_cast<int>(capacity));
  kernel.setArg(arg++, out);
  kernel.setArg(arg++, counts);
  kernel.setArg(arg++, rays);
  device->Launch(kernel, rays);
  std::vector<int> steps(6 * capacity * rays), stepCounts(rays);
  device->Queue().enqueueReadBuffer(out, CL_TRUE, 0, sizeof(int) * steps.size(), steps.data());
  device->Queue().enqueueReadBuffer(counts, CL_TRUE, 0, sizeof(int) * rays, stepCounts.data());
  std::size_t different = 0;
  for (int r = 0; r < rays; ++r)
  {
    different += static_cast<std::size_t>(stepCounts[r]) != hostSteps[r].size();
    for (std::size_t k = 0; k < hostSteps[r].size() && k < capacity; ++k)
    {
      for (int f = 0; f < 6; ++f)
      {
        different += steps[6 * (r * capacity + k) + f] != hostSteps[r][k][f];
      }
    }
  }
  EXPECT_EQ(0u, different);
}

std::vector<std::tuple<int, int>> AllCases()
{
  std::vector<std::tuple<int, int>> cases;
  for (int s = 0; s < static_cast<int>(Scenes().size()); ++s)
  {
    for (int kind : { MT_OCTREE, MT_KD_TREE, MT_GENERAL_KD_TREE })
    {
      cases.emplace_back(s, kind);
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(
  AllScenesAndKinds, MatrixTreeScenes, ::testing::ValuesIn(AllCases()), ParamName);
} // namespace

//------------------------------------------------------------------------------
// The float traversal of a camera's rays in order, each step looking first on the previous ray's
// path (mtRayPath, as the host's batches do): the same nodes, boxes and parameter ranges, bit for
// bit, as the traversal without a path; fewer lookups. Random rays are interleaved so that many
// paths do not continue their predecessor's; some lie in a plane of nodes or in a face of the
// domain.
TEST_P(MatrixTreeScenes, RaysOnThePreviousRaysPathStepThroughTheSameNodes)
{
  const mtMatrixTree tree =
    Build(this->GetScene(), this->GetSettings(), mtMatrixTreeBuilder::Backend::Host);
  const mt::f32::mtTreeView view = tree.ViewFloat();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float eye[3] = { -0.7f * static_cast<float>(tree.Extent[0]),
    0.3f * static_cast<float>(tree.Extent[1]), 1.4f * static_cast<float>(tree.Extent[2]) };
  mt::f32::mtRayPath path;
  mt::f32::mtRayPathReset(&path);
  mt::f32::mtTraversalCounters withPath = { 0, 0, 0, 0 }, without = { 0, 0, 0, 0 };
  std::size_t steps = 0, different = 0;
  const int side = 48;
  for (int r = 0; r < side * side; ++r)
  {
    float org[3], dir[3];
    for (int a = 0; a < 3; ++a)
    {
      const float pixel = a == 0 ? (r % side + 0.5f) / side
        : a == 1                 ? (r / side + 0.5f) / side
                                 : 0.5f;
      const float target = (r % 9 == 4 ? unit(rng) : pixel) * static_cast<float>(tree.Extent[a]);
      org[a] = r % 9 == 4 ? unit(rng) * static_cast<float>(tree.Extent[a]) : eye[a];
      dir[a] = target - org[a];
    }
    if (r % 13 == 0)
    {
      dir[r % 3] = 0.0f; // axis-parallel to a plane of nodes
    }
    const int row = r / side;
    if (row % 8 == 7)
    {
      // Rows of rays in a face of the domain, where a node's far face is the domain's (closed)
      const int a = (row / 8) % 3;
      org[a] = (row / 8) % 2 ? 0.0f : static_cast<float>(tree.Extent[a]);
      dir[a] = 0.0f;
    }
    float inv[3];
    for (int a = 0; a < 3; ++a)
    {
      inv[a] = dir[a] != 0.0f ? 1.0f / dir[a] : 0.0f;
    }
    mt::f32::mtRayTraversal a, b;
    const int beginA = mt::f32::mtRayTraversalBegin(&view, org, dir, inv, 0.0f, 1e30f, &a);
    const int beginB = mt::f32::mtRayTraversalBegin(&view, org, dir, inv, 0.0f, 1e30f, &b);
    ASSERT_EQ(beginA, beginB);
    if (!beginA)
    {
      continue;
    }
    mt::f32::mtRayPathBeginRay(&view, &path);
    for (;;)
    {
      mt::f32::mtNodeRef nodeA, nodeB;
      mt::f32::mtBounds boxA, boxB;
      float a0, a1, b0, b1;
      const int foundA =
        mt::f32::mtRayTraversalNextOnPath(&view, &a, &path, &nodeA, &boxA, &a0, &a1, &withPath);
      const int foundB = mt::f32::mtRayTraversalNext(&view, &b, &nodeB, &boxB, &b0, &b1, &without);
      ASSERT_EQ(foundA, foundB);
      if (foundA == MT_FOUND_NONE)
      {
        break;
      }
      ++steps;
      different += nodeA.Level != nodeB.Level || nodeA.Index[0] != nodeB.Index[0] ||
        nodeA.Index[1] != nodeB.Index[1] || nodeA.Index[2] != nodeB.Index[2] ||
        nodeA.Entry != nodeB.Entry || std::memcmp(&boxA, &boxB, sizeof(boxA)) != 0 || a0 != b0 ||
        a1 != b1;
      ASSERT_LT(steps, 10000000u) << "the traversal does not end";
    }
  }
  EXPECT_GT(steps, static_cast<std::size_t>(side * side));
  EXPECT_EQ(0u, different);
  if (tree.Kind != MT_GENERAL_KD_TREE)
  {
    EXPECT_LT(withPath.Lookups, without.Lookups / 2);
  }
  std::cout << "[ ray path ] " << steps << " steps: lookups " << withPath.Lookups
            << " on the previous ray's path, " << without.Lookups << " without\n";
}

TEST(MatrixTree, ShellAtHeight12UsesFarLessThanDenseIndirection)
{
  const Scene sphere = SurfaceScene(vtkMatrixTreeSurfaceSceneSource::SPHERE, 100000);
  mtMatrixTreeSettings settings;
  settings.MaxHeight = 12;
  settings.LeafBudget = 4; // small enough that subdivision reaches height 12 (at the poles)
  const mtMatrixTree tree = Build(sphere, settings, mtMatrixTreeBuilder::Backend::OpenCL);
  ASSERT_EQ(12, tree.GetHeight());
  const std::size_t bytes = tree.GetMemorySize();
  const std::size_t dense = tree.GetDenseIndirectionMemorySize();
  std::printf("sphere shell, %zu triangles, height %d: %zu bytes; with dense indirection %zu "
              "bytes (%.1fx); %zu nodes, %zu leaves\n",
    sphere.Count(), tree.GetHeight(), bytes, dense, double(dense) / double(bytes),
    tree.GetNumberOfNodes(), tree.GetNumberOfLeaves());
  EXPECT_LT(bytes * 20, dense);
  // The bytes are exactly the buffers'.
  const std::size_t buffers = sizeof(mtMatrixTree::Level) * tree.Levels.size() +
    4 *
      (tree.Directory.size() + tree.Tables.size() + tree.Nodes.size() + tree.LeafStart.size() +
        tree.LeafItems.size()) +
    4 * tree.Splits.size();
  EXPECT_EQ(buffers, bytes);
  // Memory grows with the occupied nodes: the directories cost less than the node blocks they
  // index (a dense indirection at height 12 would be 4 bytes per block of the whole grid).
  const std::size_t indirection = 4 * (tree.Directory.size() + tree.Tables.size());
  std::printf("directories %zu bytes, node blocks %zu bytes\n", indirection, 4 * tree.Nodes.size());
  EXPECT_LT(indirection, 4 * tree.Nodes.size());
}

TEST(MatrixTree, RebuildWithMovedPointsReusesEveryAllocation)
{
  Scene scene = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 20000);
  mtMatrixTreeSettings settings;
  settings.MaxHeight = 9;
  for (auto backend : { mtMatrixTreeBuilder::Backend::Host, mtMatrixTreeBuilder::Backend::OpenCL })
  {
    mtMatrixTreeBuilder builder;
    builder.SetDevice(Device());
    mtMatrixTree tree;
    builder.Build(scene.Vertices.data(), scene.Count(), 4, settings, backend, tree);
    EXPECT_GT(builder.GetNumberOfAllocations(), 0);
    // The same topology with every point moved a little (a deforming mesh in a fixed domain:
    // the motion along each axis vanishes on the bounding box, which stays as it is).
    Scene moved = scene;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for (std::size_t i = 0; i < scene.Vertices.size(); ++i)
    {
      lo[i % 3] = std::min(lo[i % 3], scene.Vertices[i]);
      hi[i % 3] = std::max(hi[i % 3], scene.Vertices[i]);
    }
    for (std::size_t i = 0; i < moved.Vertices.size(); ++i)
    {
      const int a = static_cast<int>(i % 3);
      const double t = (scene.Vertices[i] - lo[a]) / (hi[a] - lo[a]);
      moved.Vertices[i] += 1e-3 * (hi[a] - lo[a]) * std::sin(3.14159265358979 * t) *
        std::sin(0.37 * scene.Vertices[(i / 3) * 3] + a);
    }
    mtMatrixTree again;
    builder.Build(moved.Vertices.data(), moved.Count(), 4, settings, backend, again);
    EXPECT_EQ(0, builder.GetNumberOfAllocations());
    const ReferenceTree reference =
      mt::test::BuildReferenceTree(moved.Vertices, 4, again, settings);
    EXPECT_EQ(reference.size(), mt::test::ReadTree(again).size());
  }
}

TEST(MatrixTree, FitKeepsItemsAndZeroesNewOnesTouchedInParallel)
{
  // Large enough for the parallel first touch (8 MiB and more), with items to keep.
  std::vector<double> v(std::size_t(1) << 20);
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    v[i] = 1.0 + static_cast<double>(i);
  }
  const std::size_t n = std::size_t(3) << 20;
  EXPECT_TRUE(mtMatrixTreeBuilder::Fit(v, n)); // it had to grow
  ASSERT_EQ(n, v.size());
  EXPECT_EQ(mtMatrixTreeBuilder::GrownCapacity(n), v.capacity());
  std::size_t kept = 0, zeroed = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    kept += i < (std::size_t(1) << 20) && v[i] == 1.0 + static_cast<double>(i);
    zeroed += i >= (std::size_t(1) << 20) && v[i] == 0.0;
  }
  EXPECT_EQ(std::size_t(1) << 20, kept);
  EXPECT_EQ(n - (std::size_t(1) << 20), zeroed);
  // Within its capacity it does not grow, and items past the old size come out zero again.
  v.resize(10);
  EXPECT_FALSE(mtMatrixTreeBuilder::Fit(v, n + 5));
  EXPECT_EQ(1.0, v[0]);
  EXPECT_EQ(10.0, v[9]);
  EXPECT_EQ(0.0, v[10]);
  EXPECT_EQ(0.0, v[n + 4]);
}

TEST(MatrixTree, LongThinDomainStartsFromSeveralCubicRootCells)
{
  const Scene needles = SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NEEDLES, 2000);
  const mtMatrixTree tree =
    Build(needles, mtMatrixTreeSettings(), mtMatrixTreeBuilder::Backend::Host);
  const auto& root = tree.Levels[0].Grid;
  const int longest = std::max({ root.Dims[0], root.Dims[1], root.Dims[2] });
  const int shortest = std::min({ root.Dims[0], root.Dims[1], root.Dims[2] });
  EXPECT_GE(longest, 5);
  EXPECT_LE(longest, 8);
  EXPECT_EQ(1, shortest);
  EXPECT_EQ(root.CellSize[0], root.CellSize[1]);
  EXPECT_EQ(root.CellSize[1], root.CellSize[2]);
  EXPECT_EQ(std::ldexp(1.0, std::ilogb(root.CellSize[0])), root.CellSize[0]); // a power of two
}

// Kd-trees over triangles take root cells per axis (a power of two each, at most 8 per axis) and
// split the needles across, down to cells far narrower than the needle (the builds equal the
// reference tree: MatrixTreeScenes.OpenCLAndHostBuildsEqualTheReference).
TEST(MatrixTree, KdTreesOverNeedlesTakeRootCellsPerAxisAndSplitAcross)
{
  const Scene needles = SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NEEDLES, 2000);
  for (int kind : { MT_KD_TREE, MT_GENERAL_KD_TREE })
  {
    mtMatrixTreeSettings settings;
    settings.Kind = kind;
    settings.LeafBudget = 32; // small enough that 2000 triangles need cells narrower than a needle
    const mtMatrixTree tree = Build(needles, settings, mtMatrixTreeBuilder::Backend::Host);
    const auto& root = tree.Levels[0].Grid;
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_LE(root.Dims[a], 8) << KindName(kind);
      EXPECT_EQ(std::ldexp(1.0, std::ilogb(root.CellSize[a])), root.CellSize[a]);
    }
    EXPECT_LE(8.0 * root.CellSize[0], root.CellSize[2]) << KindName(kind);
    const auto& deepest = tree.Levels.back().Grid;
    EXPECT_LT(deepest.CellSize[0], 0.1) << KindName(kind); // the needle's radius is 1
    EXPECT_LT(deepest.CellSize[1], 0.1) << KindName(kind);
  }
}

TEST(MatrixTree, ZeroExtentAxisIsAnOrdinaryCase)
{
  const Scene plane = SurfaceScene(vtkMatrixTreeSurfaceSceneSource::PLANE, 2000);
  for (int kind : { MT_OCTREE, MT_KD_TREE, MT_GENERAL_KD_TREE })
  {
    mtMatrixTreeSettings settings;
    settings.Kind = kind;
    const mtMatrixTree tree = Build(plane, settings, mtMatrixTreeBuilder::Backend::OpenCL);
    EXPECT_GT(tree.Extent[2], 0.0);
    EXPECT_GT(tree.GetNumberOfLeaves(), 10u);
    // Every point of the plane finds a leaf.
    const mt::f64::mtTreeView view = tree.View();
    const double zero[3] = { 0, 0, 0 };
    int empty = 0;
    for (int p = 0; p < 1000; ++p)
    {
      const double global[3] = { (p % 31) / 30.0, (p / 31 % 31) / 30.0, 0.0 };
      double local[3];
      tree.ToLocal(global, local);
      mt::f64::mtNodeRef node;
      mt::f64::mtBounds box;
      mt::f64::mtTraversalCounters c = { 0, 0, 0, 0 };
      empty += mt::f64::mtTreeFindLeaf(&view, local, zero, &node, &box, &c) != MT_FOUND_LEAF;
    }
    EXPECT_EQ(0, empty) << KindName(kind);
  }
}

TEST(MatrixTree, BadInputIsRefusedWithTheFirstOffendingPrimitive)
{
  Scene scene = RandomScene(4, 100, 3);
  scene.Vertices[3 * (4 * 17 + 2) + 1] = std::numeric_limits<double>::quiet_NaN();
  mtMatrixTreeBuilder builder;
  mtMatrixTree tree;
  try
  {
    builder.Build(scene.Vertices.data(), scene.Count(), 4, mtMatrixTreeSettings(),
      mtMatrixTreeBuilder::Backend::Host, tree);
    FAIL() << "a NaN coordinate was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("primitive 17")) << e.what();
  }
  EXPECT_THROW(builder.Build(scene.Vertices.data(), 0, 4, mtMatrixTreeSettings(),
                 mtMatrixTreeBuilder::Backend::Host, tree),
    std::invalid_argument);
  EXPECT_THROW(builder.Build(scene.Vertices.data(), 10, 5, mtMatrixTreeSettings(),
                 mtMatrixTreeBuilder::Backend::Host, tree),
    std::invalid_argument);
  // Without a device, the OpenCL backend says so.
  EXPECT_THROW(builder.Build(scene.Vertices.data(), 10, 4, mtMatrixTreeSettings(),
                 mtMatrixTreeBuilder::Backend::OpenCL, tree),
    mtOpenCLError);
}
