// vtkMatrixTreeLocator (issue 4): VTK's locator interface, batch queries in OpenCL, exact
// answers.
//
//  - against brute force with exact predicates on every generated scene, the hard ones included
//    (points on shared vertices, edges and faces, one ulp off faces, in slivers, 1e6 from the
//    origin with cells of 1e-3, cells of aspect ratio 1e4): zero misses and zero wrong cells in
//    ADAPTIVE, both backends, all three tree kinds; host and OpenCL identical;
//  - VTK's own locator tests, re-written with the same cases;
//  - containment agreement with vtkStaticCellLocator and vtkCellTreeLocator;
//  - watertight rays; thread safety; bad input; MTime rules.
#include "mtExactPredicates.h"
#include "mtExactReference.h"
#include "mtMeshCheck.h"
#include "mtTestSupport.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellLocator.h"
#include "vtkCellTreeLocator.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkCylinderSource.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkMaskFields.h"
#include "vtkMath.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkStaticCellLocator.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkTransformPolyDataFilter.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <sstream>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <tuple>

namespace
{
using ExactReference = mt::test::ExactPointReference;

vtkSmartPointer<vtkUnstructuredGrid> TetScene(int which, vtkIdType cells, bool far = false)
{
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->SetFarFromOrigin(far);
  source->Update();
  return source->GetOutput();
}

// Query points: random in the bounds, and the hard ones: vertices, edge midpoints, face
// centroids (on shared faces), face centroids one ulp off the face on either side, centroids of
// the flattest cells.
std::vector<double> HardPoints(vtkUnstructuredGrid* mesh, int randomCount, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double bounds[6];
  mesh->GetBounds(bounds);
  std::vector<double> points;
  auto add = [&](const double p[3]) { points.insert(points.end(), p, p + 3); };
  for (int i = 0; i < randomCount; ++i)
  {
    // A little beyond the bounds too: points outside the mesh.
    const double p[3] = { bounds[0] + (1.1 * unit(rng) - 0.05) * (bounds[1] - bounds[0]),
      bounds[2] + (1.1 * unit(rng) - 0.05) * (bounds[3] - bounds[2]),
      bounds[4] + (1.1 * unit(rng) - 0.05) * (bounds[5] - bounds[4]) };
    add(p);
  }
  const vtkIdType cells = mesh->GetNumberOfCells();
  vtkNew<vtkIdList> ids;
  for (int i = 0; i < randomCount / 4; ++i)
  {
    const vtkIdType c = static_cast<vtkIdType>(unit(rng) * cells) % cells;
    mesh->GetCellPoints(c, ids);
    double v[4][3];
    for (int k = 0; k < 4; ++k)
    {
      mesh->GetPoint(ids->GetId(k), v[k]);
    }
    add(v[i % 4]); // a vertex
    double mid[3], face[3], center[3];
    for (int a = 0; a < 3; ++a)
    {
      mid[a] = 0.5 * (v[0][a] + v[1 + i % 3][a]);
      face[a] = (v[0][a] + v[1][a] + v[2][a]) / 3.0;
      center[a] = 0.25 * (v[0][a] + v[1][a] + v[2][a] + v[3][a]);
    }
    add(mid);
    add(face);
    add(center);
    // One ulp off the face, either way.
    double up[3], down[3];
    for (int a = 0; a < 3; ++a)
    {
      up[a] = std::nextafter(face[a], std::numeric_limits<double>::max());
      down[a] = std::nextafter(face[a], -std::numeric_limits<double>::max());
    }
    add(up);
    add(down);
  }
  return points;
}

vtkSmartPointer<vtkDoubleArray> AsArray(const std::vector<double>& points)
{
  vtkNew<vtkDoubleArray> array;
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(static_cast<vtkIdType>(points.size() / 3));
  std::copy(points.begin(), points.end(), array->GetPointer(0));
  return array;
}

struct SceneCase
{
  const char* Name;
  int Scene;
  vtkIdType Cells;
  bool Far;
};

const SceneCase Cases[] = {
  { "UnitCube", vtkMatrixTreeTetSceneSource::UNIT_CUBE, 4000, false },
  { "Channel", vtkMatrixTreeTetSceneSource::CHANNEL, 6000, false },
  { "Slivers", vtkMatrixTreeTetSceneSource::SLIVERS, 4000, false },
  { "UnitCubeFar", vtkMatrixTreeTetSceneSource::UNIT_CUBE, 4000, true },
  { "ChannelFar", vtkMatrixTreeTetSceneSource::CHANNEL, 6000, true },
  { "SliversFar", vtkMatrixTreeTetSceneSource::SLIVERS, 4000, true },
};

class LocatorScenes : public ::testing::TestWithParam<std::tuple<int, int>>
{
};

std::string CaseName(const ::testing::TestParamInfo<std::tuple<int, int>>& info)
{
  static const char* kinds[] = { "Octree", "KdTree", "GeneralKdTree" };
  return std::string(Cases[std::get<0>(info.param)].Name) + kinds[std::get<1>(info.param)];
}

TEST_P(LocatorScenes, AdaptiveAnswersEqualExactBruteForceOnBothBackends)
{
  const SceneCase& scene = Cases[std::get<0>(this->GetParam())];
  const int kind = std::get<1>(this->GetParam());
  auto mesh = TetScene(scene.Scene, scene.Cells, scene.Far);
  const ExactReference reference(mesh);
  const std::vector<double> points = HardPoints(mesh, 4000, 17);
  const vtkIdType n = static_cast<vtkIdType>(points.size() / 3);
  std::vector<vtkIdType> expected(n);
  vtkIdType inside = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    expected[i] = reference.Locate(&points[3 * i]);
    inside += expected[i] >= 0;
  }
  ASSERT_GT(inside, n / 2);
  ASSERT_LT(inside, n);

  auto array = AsArray(points);
  std::vector<std::vector<vtkIdType>> answers;
  for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
  {
    vtkNew<mt::test::ErrorRecorder> errors;
    vtkNew<vtkMatrixTreeLocator> locator;
    errors->Watch(locator);
    locator->SetDataSet(mesh);
    locator->SetTreeType(kind);
    locator->SetBackend(backend);
    locator->BuildLocator();
    ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
    vtkNew<vtkIdTypeArray> ids;
    vtkNew<vtkDoubleArray> pcoords;
    locator->FindCellsForPoints(array, ids, pcoords);
    std::vector<vtkIdType> got(ids->GetPointer(0), ids->GetPointer(0) + n);
    vtkIdType misses = 0, wrong = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      misses += expected[i] >= 0 && got[i] < 0;
      wrong += got[i] != expected[i];
    }
    std::printf("%s %s: %lld points (%lld inside), certified in float %lld, in double %lld, "
                "exactly %lld; misses %lld, wrong %lld\n",
      scene.Name, locator->GetLastBackendUsed(), static_cast<long long>(n),
      static_cast<long long>(inside), static_cast<long long>(locator->GetLastCertifiedFloat()),
      static_cast<long long>(locator->GetLastRedoneInDouble()),
      static_cast<long long>(locator->GetLastDecidedExactly()), static_cast<long long>(misses),
      static_cast<long long>(wrong));
    EXPECT_EQ(0, misses) << locator->GetLastBackendUsed();
    EXPECT_EQ(0, wrong) << locator->GetLastBackendUsed();
    EXPECT_EQ(n,
      locator->GetLastCertifiedFloat() + locator->GetLastRedoneInDouble() +
        locator->GetLastDecidedExactly() - (backend == vtkMatrixTreeLocator::OPENCL ? 0 : 0))
      << "every query is counted once on its path";
    EXPECT_GT(locator->GetLastDecidedExactly(), 0) << "points on faces need exact predicates";
    // The parametric coordinates reproduce the point.
    double worst = 0.0;
    for (vtkIdType i = 0; i < n; i += 7)
    {
      if (got[i] < 0)
      {
        continue;
      }
      vtkNew<vtkIdList> cellPoints;
      mesh->GetCellPoints(got[i], cellPoints);
      double v[4][3], r[3];
      for (int k = 0; k < 4; ++k)
      {
        mesh->GetPoint(cellPoints->GetId(k), v[k]);
      }
      pcoords->GetTuple(i, r);
      for (int a = 0; a < 3; ++a)
      {
        const double x = v[0][a] + r[0] * (v[1][a] - v[0][a]) + r[1] * (v[2][a] - v[0][a]) +
          r[2] * (v[3][a] - v[0][a]);
        worst = std::max(worst, std::abs(x - points[3 * i + a]));
      }
    }
    double bounds[6];
    mesh->GetBounds(bounds);
    EXPECT_LT(worst,
      1e-9 * std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] }) +
        1e-6 * (scene.Far ? 1.0 : 0.0));
    // The single-query interface agrees.
    vtkNew<vtkGenericCell> cell;
    vtkIdType singleWrong = 0;
    for (vtkIdType i = 0; i < n; i += 5)
    {
      double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
      singleWrong += locator->FindCell(x, 0.0, cell, pc, w) != expected[i];
    }
    EXPECT_EQ(0, singleWrong);
    answers.push_back(got);
  }
  EXPECT_TRUE(answers[0] == answers[1]) << "host and OpenCL answers differ";
}

std::vector<std::tuple<int, int>> LocatorCases()
{
  std::vector<std::tuple<int, int>> cases;
  for (int s = 0; s < static_cast<int>(sizeof(Cases) / sizeof(Cases[0])); ++s)
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      cases.emplace_back(s, kind);
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(HardScenes, LocatorScenes, ::testing::ValuesIn(LocatorCases()), CaseName);

// A triangle scene of vtkMatrixTreeSurfaceSceneSource with about `cells` triangles.
vtkSmartPointer<vtkPolyData> SurfaceScene(int which, vtkIdType cells)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetScene(which);
  source->SetTargetNumberOfCells(cells);
  source->Update();
  return source->GetOutput();
}

// Calls check(locator, kind, backend) for each tree kind and backend with an unbuilt locator on
// `data` of that kind and backend.
template <typename Check>
void ForEachKindAndBackend(vtkDataSet* data, Check&& check)
{
  for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE,
         vtkMatrixTreeLocator::GENERAL_KD_TREE })
  {
    for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
    {
      vtkNew<vtkMatrixTreeLocator> locator;
      locator->SetDataSet(data);
      locator->SetTreeType(kind);
      locator->SetBackend(backend);
      check(locator.GetPointer(), kind, backend);
    }
  }
}

// Calls check(locator, backend, kind, precision) with a locator built on `data` for each
// backend, tree kind and certified precision (ADAPTIVE, FLOAT64).
template <typename Check>
void ForEachCertifiedLocator(vtkDataSet* data, Check&& check)
{
  for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      for (int precision : { vtkMatrixTreeLocator::ADAPTIVE, vtkMatrixTreeLocator::FLOAT64 })
      {
        vtkNew<vtkMatrixTreeLocator> locator;
        locator->SetDataSet(data);
        locator->SetBackend(backend);
        locator->SetTreeType(kind);
        locator->SetPrecision(precision);
        locator->BuildLocator();
        check(locator.Get(), backend, kind, precision);
      }
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, PrecisionModesAreFastPathsOfTheSameAnswers)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 8000);
  const ExactReference reference(mesh);
  std::vector<double> points = HardPoints(mesh, 3000, 5);
  auto array = AsArray(points);
  const vtkIdType n = array->GetNumberOfTuples();
  for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::FLOAT64 })
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(mesh);
    locator->SetPrecision(precision);
    locator->BuildLocator();
    vtkNew<vtkIdTypeArray> ids;
    locator->FindCellsForPoints(array, ids);
    vtkIdType wrong = 0, randomWrong = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      const bool bad = ids->GetValue(i) != reference.Locate(&points[3 * i]);
      wrong += bad;
      randomWrong += bad && i < 3000;
    }
    // Plain arithmetic may err on the hard points (faces, vertices), rarely on random ones.
    std::printf("precision %d: %lld of %lld answers differ from the exact ones (%lld random)\n",
      precision, static_cast<long long>(wrong), static_cast<long long>(n),
      static_cast<long long>(randomWrong));
    EXPECT_LT(randomWrong, 3000 / 100);
    EXPECT_EQ(0, locator->GetLastDecidedExactly());
  }
}

//------------------------------------------------------------------------------
// The tree crosses between host and device only when a query on the other side needs it: an
// OpenCL build is queried on the device as it was left there, and downloaded once for the first
// host query; a host build is uploaded once for the first device batch. Answers are the same.
TEST(MatrixTreeLocator, TheTreeCrossesToTheHostOrDeviceOnlyWhenAQueryNeedsIt)
{
  if (!vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
  {
    GTEST_SKIP() << "no OpenCL device";
  }
  for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::GENERAL_KD_TREE })
  {
    auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 6000);
    const std::vector<double> points = HardPoints(mesh, 2000, 11);
    auto array = AsArray(points);
    const vtkIdType n = array->GetNumberOfTuples();
    vtkNew<vtkMatrixTreeLocator> onHost, onDevice;
    vtkNew<vtkIdTypeArray> hostIds, deviceIds;
    for (vtkMatrixTreeLocator* locator : { onHost.Get(), onDevice.Get() })
    {
      locator->SetDataSet(mesh);
      locator->SetTreeType(kind);
    }
    onHost->SetBackend(vtkMatrixTreeLocator::HOST);
    onHost->BuildLocator();
    onHost->FindCellsForPoints(array, hostIds);
    EXPECT_EQ(0, onHost->GetNumberOfTreeTransfers());

    onDevice->SetBackend(vtkMatrixTreeLocator::OPENCL);
    onDevice->BuildLocator();
    ASSERT_TRUE(onDevice->GetBuiltWithOpenCL());
    EXPECT_EQ(0, onDevice->GetNumberOfTreeTransfers()) << "the build left the tree on the device";
    // Random points (the first 2000): decided on the device, in float or double.
    vtkNew<vtkDoubleArray> random;
    random->DeepCopy(array);
    random->SetNumberOfTuples(2000);
    onDevice->FindCellsForPoints(random, deviceIds);
    EXPECT_STREQ("OpenCL", onDevice->GetLastBackendUsed());
    EXPECT_EQ(0, onDevice->GetLastDecidedExactly());
    EXPECT_EQ(0, onDevice->GetNumberOfTreeTransfers()) << "the batch read it there";
    // The hard points: those decided exactly (on the host) need the tree there, once.
    onDevice->FindCellsForPoints(array, deviceIds);
    EXPECT_GT(onDevice->GetLastDecidedExactly(), 0);
    EXPECT_EQ(1, onDevice->GetNumberOfTreeTransfers());
    vtkIdType differ = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      differ += hostIds->GetValue(i) != deviceIds->GetValue(i);
    }
    EXPECT_EQ(0, differ);
    // Host queries: no more transfers, the same answers as the host-built tree's.
    double pcoords[3], weights[8];
    vtkNew<vtkGenericCell> cell;
    differ = 0;
    for (vtkIdType i = 0; i < n; i += 13)
    {
      double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
      differ += onDevice->FindCell(x, 0.0, cell, pcoords, weights) != hostIds->GetValue(i);
    }
    EXPECT_EQ(0, differ);
    EXPECT_EQ(1, onDevice->GetNumberOfTreeTransfers());
    EXPECT_EQ(onDevice->GetNumberOfNodes(), onHost->GetNumberOfNodes());
    EXPECT_EQ(onDevice->GetMemorySize(), onHost->GetMemorySize());
    onDevice->FindCellsForPoints(array, deviceIds);
    EXPECT_EQ(1, onDevice->GetNumberOfTreeTransfers());

    // A host build queried on the device: one upload.
    onHost->SetBackend(vtkMatrixTreeLocator::OPENCL); // a query setting: no rebuild
    onHost->FindCellsForPoints(array, deviceIds);
    EXPECT_EQ(1, onHost->GetNumberOfBuilds());
    EXPECT_STREQ("OpenCL", onHost->GetLastBackendUsed());
    EXPECT_EQ(1, onHost->GetNumberOfTreeTransfers());
    onHost->FindCellsForPoints(array, deviceIds);
    EXPECT_EQ(1, onHost->GetNumberOfTreeTransfers());
    differ = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      differ += hostIds->GetValue(i) != deviceIds->GetValue(i);
    }
    EXPECT_EQ(0, differ);
  }
}

//------------------------------------------------------------------------------
// VTK's TestCellLocator: rays from every point of a sphere of radius 1 inward, 0.200001 long,
// all hit a sphere of radius 0.8.
TEST(MatrixTreeLocator, RaysFromTheOuterSphereAllHitTheInnerOne)
{
  vtkNew<vtkSphereSource> outer;
  outer->SetThetaResolution(100);
  outer->SetPhiResolution(100);
  outer->SetRadius(1.0);
  outer->Update();
  vtkNew<vtkSphereSource> inner;
  inner->SetThetaResolution(100);
  inner->SetPhiResolution(100);
  inner->SetRadius(0.8);
  inner->Update();
  vtkDataArray* normals = outer->GetOutput()->GetPointData()->GetNormals();
  for (int kind = 0; kind < 3; ++kind)
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(inner->GetOutput());
    locator->SetTreeType(kind);
    locator->CacheCellBoundsOn();
    locator->BuildLocator();
    vtkNew<vtkGenericCell> cell;
    int hits = 0;
    const vtkIdType n = outer->GetOutput()->GetNumberOfPoints();
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    directions->SetNumberOfComponents(3);
    for (vtkIdType i = 0; i < n; ++i)
    {
      double source[3], normal[3], target[3];
      outer->GetOutput()->GetPoint(i, source);
      normals->GetTuple(i, normal);
      for (int a = 0; a < 3; ++a)
      {
        target[a] = source[a] - 0.200001 * normal[a];
      }
      double t, x[3], pcoords[3];
      int subId;
      vtkIdType cellId;
      hits += locator->IntersectWithLine(source, target, 0.001, t, x, pcoords, subId, cellId, cell);
      origins->InsertNextTuple(source);
      const double d[3] = { target[0] - source[0], target[1] - source[1], target[2] - source[2] };
      directions->InsertNextTuple(d);
    }
    EXPECT_EQ(n, hits);
    vtkNew<vtkIdTypeArray> ids;
    vtkNew<vtkDoubleArray> t;
    locator->IntersectRays(origins, directions, 1.0, ids, t);
    vtkIdType batchHits = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      batchHits += ids->GetValue(i) >= 0;
    }
    EXPECT_EQ(n, batchHits);
  }
}

// A batch of more rays than the host traces at once (2^16, in chunks that reuse their scratch)
// gets, ray for ray, the answers of small batches of the same rays; a float array of rays (read
// through a copy, not where it lies) gets them too, and so does a direction array that is also
// the output t (read before it is resized).
TEST(MatrixTreeLocator, ABatchLargerThanAChunkAnswersAsSmallBatchesDo)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(60);
  sphere->SetPhiResolution(60);
  sphere->SetRadius(1.0);
  sphere->Update();
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(sphere->GetOutput());
  locator->SetBackend(vtkMatrixTreeLocator::HOST);
  locator->BuildLocator();
  const vtkIdType n = 3 * 65536 / 2 + 17;
  vtkNew<vtkDoubleArray> origins, directions;
  vtkNew<vtkFloatArray> originsFloat, directionsFloat;
  for (vtkDataArray* array :
    std::initializer_list<vtkDataArray*>{ origins, directions, originsFloat, directionsFloat })
  {
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(n);
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    // dyadic coordinates: the float arrays hold the same rays exactly
    const double o[3] = { std::ldexp(std::round(unit(rng) * 1024), -10),
      std::ldexp(std::round(unit(rng) * 1024), -10), 2.5 };
    const double d[3] = { std::ldexp(std::round(unit(rng) * 1024), -12),
      std::ldexp(std::round(unit(rng) * 1024), -12), -1.0 };
    origins->SetTuple(i, o);
    directions->SetTuple(i, d);
    originsFloat->SetTuple(i, o);
    directionsFloat->SetTuple(i, d);
  }
  vtkNew<vtkIdTypeArray> ids, idsFloat;
  vtkNew<vtkDoubleArray> t, tFloat;
  locator->IntersectRays(origins, directions, 10.0, ids, t);
  locator->IntersectRays(originsFloat, directionsFloat, 10.0, idsFloat, tFloat);
  ASSERT_EQ(n, ids->GetNumberOfTuples());
  ASSERT_EQ(n, t->GetNumberOfTuples());
  vtkIdType hits = 0, differ = 0;
  const vtkIdType small = 1000;
  for (vtkIdType begin = 0; begin < n; begin += small)
  {
    const vtkIdType count = std::min(small, n - begin);
    vtkNew<vtkDoubleArray> o, d;
    o->SetNumberOfComponents(3);
    d->SetNumberOfComponents(3);
    for (vtkIdType i = begin; i < begin + count; ++i)
    {
      o->InsertNextTuple(origins->GetTuple(i));
      d->InsertNextTuple(directions->GetTuple(i));
    }
    vtkNew<vtkIdTypeArray> someIds;
    vtkNew<vtkDoubleArray> someT;
    locator->IntersectRays(o, d, 10.0, someIds, someT);
    for (vtkIdType k = 0; k < count; ++k)
    {
      hits += someIds->GetValue(k) >= 0;
      differ += someIds->GetValue(k) != ids->GetValue(begin + k) ||
        someT->GetValue(k) != t->GetValue(begin + k) ||
        someIds->GetValue(k) != idsFloat->GetValue(begin + k) ||
        someT->GetValue(k) != tFloat->GetValue(begin + k);
    }
  }
  EXPECT_EQ(0, differ);
  EXPECT_GT(hits, n / 2); // most rays aim at the unit sphere
  // The directions array is also the output t.
  vtkNew<vtkIdTypeArray> aliasIds;
  vtkNew<vtkDoubleArray> alias;
  alias->DeepCopy(directions);
  locator->IntersectRays(origins, alias, 10.0, aliasIds, alias);
  ASSERT_EQ(n, alias->GetNumberOfTuples());
  ASSERT_EQ(1, alias->GetNumberOfComponents());
  differ = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    differ += aliasIds->GetValue(i) != ids->GetValue(i) || alias->GetValue(i) != t->GetValue(i);
  }
  EXPECT_EQ(0, differ);
}

// VTK's TestStaticCellLocator: closest points on a capped cylinder, against vtkCellLocator.
TEST(MatrixTreeLocator, ClosestPointsOnACappedCylinderMatchVtkCellLocator)
{
  vtkNew<vtkCylinderSource> source;
  source->SetCapping(1);
  source->SetResolution(27);
  source->SetCenter(0.0, -1.0, 5.0);
  source->SetHeight(10.0);
  source->SetRadius(1.0);
  source->Update();
  vtkNew<vtkCellLocator> reference;
  reference->SetDataSet(source->GetOutput());
  reference->AutomaticOn();
  reference->BuildLocator();
  const double points[10][3] = { { 0, -1, 0 }, { 0, -2, 1 }, { -1.7, -1, 0 }, { 7.0, -2, 1 },
    { 0, -1, 10 }, { 0, 1, 13 }, { -4, -1, 10 }, { 3, 1, 13 }, { 0.9, -1, 5 }, { 0.2, -0.9, 6 } };
  for (int kind = 0; kind < 3; ++kind)
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(source->GetOutput());
    locator->SetTreeType(kind);
    locator->BuildLocator();
    vtkNew<vtkGenericCell> cell;
    for (const auto& point : points)
    {
      double p[3] = { point[0], point[1], point[2] };
      double ours[3], theirs[3], dist2, refDist2;
      vtkIdType id, refId;
      int subId;
      locator->FindClosestPoint(p, ours, cell, id, subId, dist2);
      reference->FindClosestPoint(p, theirs, cell, refId, subId, refDist2);
      EXPECT_NEAR(refDist2, dist2, 1e-12) << "point " << p[0] << " " << p[1] << " " << p[2];
      int inside, refInside;
      const vtkIdType found =
        locator->FindClosestPointWithinRadius(p, 5.0, ours, cell, id, subId, dist2, inside);
      const vtkIdType refFound = reference->FindClosestPointWithinRadius(
        p, 5.0, theirs, cell, refId, subId, refDist2, refInside);
      EXPECT_EQ(refFound, found);
      if (found && refFound)
      {
        EXPECT_NEAR(refDist2, dist2, 1e-12);
      }
    }
  }
}

// VTK's TestFindCellsAlongLine: a tilted, subdivided cube; the line crosses 4 cells.
TEST(MatrixTreeLocator, FindCellsAlongLineThroughATiltedCubeReturnsTheFourCellsItCrosses)
{
  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkMaskFields> bare;
  bare->SetInputConnection(cube->GetOutputPort());
  bare->CopyAllOff();
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(bare->GetOutputPort());
  vtkNew<vtkTransform> tilt;
  tilt->RotateX(6);
  tilt->RotateY(9);
  tilt->RotateZ(3);
  vtkNew<vtkTransformPolyDataFilter> transform;
  transform->SetInputConnection(clean->GetOutputPort());
  transform->SetTransform(tilt);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(transform->GetOutputPort());
  vtkNew<vtkLinearSubdivisionFilter> subdivide;
  subdivide->SetInputConnection(triangles->GetOutputPort());
  subdivide->SetNumberOfSubdivisions(4);
  subdivide->Update();
  const double p1[3] = { 0.897227, 0.0973691, 0.0389687 };
  const double p2[3] = { 0.342117, 0.492077, 0.423446 };
  vtkNew<vtkCellLocator> reference;
  reference->SetDataSet(subdivide->GetOutput());
  reference->BuildLocator();
  vtkNew<vtkIdList> theirs;
  reference->FindCellsAlongLine(p1, p2, 0.0, theirs);
  for (int kind = 0; kind < 3; ++kind)
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(subdivide->GetOutput());
    locator->SetTreeType(kind);
    locator->BuildLocator();
    vtkNew<vtkIdList> cells;
    locator->FindCellsAlongLine(p1, p2, 0.0, cells);
    ASSERT_EQ(4, cells->GetNumberOfIds());
    for (vtkIdType id : { 657, 856, 1885, 1887 })
    {
      EXPECT_NE(-1, cells->IsId(id)) << id;
    }
    EXPECT_EQ(theirs->GetNumberOfIds(), cells->GetNumberOfIds());
  }
}

// A short line with tolerance 1e-15 against a fine surface finds its cell.
TEST(MatrixTreeLocator, AShortLineWithATinyToleranceFindsItsCell)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(400);
  sphere->SetPhiResolution(400);
  sphere->SetRadius(1.0);
  sphere->Update();
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(sphere->GetOutput());
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  vtkPolyData* surface = sphere->GetOutput();
  vtkNew<vtkIdList> ids;
  int found = 0, right = 0;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells() && c < 200 * 397; c += 397)
  {
    // A segment of length 2e-6 through the centroid of cell c, along its radius.
    surface->GetCellPoints(c, ids);
    double centroid[3] = { 0, 0, 0 };
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double p[3];
      surface->GetPoint(ids->GetId(k), p);
      for (int a = 0; a < 3; ++a)
      {
        centroid[a] += p[a] / ids->GetNumberOfIds();
      }
    }
    double p1[3], p2[3];
    for (int a = 0; a < 3; ++a)
    {
      p1[a] = centroid[a] * (1.0 - 1e-6);
      p2[a] = centroid[a] * (1.0 + 1e-6);
    }
    double t, x[3], pcoords[3];
    int subId;
    vtkIdType cellId;
    found += locator->IntersectWithLine(p1, p2, 1e-15, t, x, pcoords, subId, cellId, cell);
    right += cellId == c;
  }
  EXPECT_EQ(200, found);
  EXPECT_EQ(200, right);
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, ContainmentAgreesWithVtkStaticAndCellTreeLocators)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 20000);
  const ExactReference reference(mesh);
  vtkNew<vtkMatrixTreeLocator> ours;
  ours->SetDataSet(mesh);
  ours->BuildLocator();
  vtkNew<vtkStaticCellLocator> staticLocator;
  staticLocator->SetDataSet(mesh);
  staticLocator->BuildLocator();
  vtkNew<vtkCellTreeLocator> cellTree;
  cellTree->SetDataSet(mesh);
  cellTree->BuildLocator();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double bounds[6];
  mesh->GetBounds(bounds);
  vtkNew<vtkGenericCell> cell;
  int ourErrors = 0, disagreeStatic = 0, disagreeCellTree = 0, staticWrong = 0, cellTreeWrong = 0;
  for (int i = 0; i < 20000; ++i)
  {
    double x[3] = { bounds[0] + unit(rng) * (bounds[1] - bounds[0]),
      bounds[2] + unit(rng) * (bounds[3] - bounds[2]),
      bounds[4] + unit(rng) * (bounds[5] - bounds[4]) };
    double pcoords[3], weights[8];
    const vtkIdType exact = reference.Locate(x);
    const vtkIdType a = ours->FindCell(x, 0.0, cell, pcoords, weights);
    const vtkIdType b = staticLocator->FindCell(x, 0.0, cell, pcoords, weights);
    const vtkIdType c = cellTree->FindCell(x, 0.0, cell, pcoords, weights);
    // Containment, not ids: VTK breaks ties its own way. A VTK answer is right when its cell
    // holds the point exactly, or when it says -1 and no cell does.
    auto right = [&](vtkIdType id) { return id >= 0 ? reference.Contains(id, x) : exact < 0; };
    ourErrors += a != exact;
    staticWrong += !right(b);
    cellTreeWrong += !right(c);
    disagreeStatic += right(b) && (a >= 0) != (b >= 0);
    disagreeCellTree += right(c) && (a >= 0) != (c >= 0);
  }
  std::printf("vtkStaticCellLocator wrong on %d, vtkCellTreeLocator on %d of 20000 random points "
              "(exact reference; ours wrong on %d)\n",
    staticWrong, cellTreeWrong, ourErrors);
  EXPECT_EQ(0, ourErrors);
  // Wherever VTK's locators are right, they agree with ours.
  EXPECT_EQ(0, disagreeStatic);
  EXPECT_EQ(0, disagreeCellTree);
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, RaysThroughSharedVerticesAndEdgesOfAClosedMeshNeverMiss)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetSceneToSphere();
  source->SetTargetNumberOfCells(5000);
  source->Update();
  vtkPolyData* sphere = source->GetOutput();
  // Rays from outside aimed exactly at each vertex and at the midpoint of each edge, crossing
  // the surface there (within 45 degrees of the inward radius: a ray that only grazes a
  // silhouette vertex may rightly miss). A gap in the surface lets the ray through to the far
  // side, so a hit must come at the aimed point (t = 1), not later.
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto aim = [&](const double target[3])
  {
    double o[3];
    for (int a = 0; a < 3; ++a)
    {
      o[a] = 2.5 * target[a] + 0.5 * unit(rng);
    }
    origins->InsertNextTuple(o);
    const double d[3] = { target[0] - o[0], target[1] - o[1], target[2] - o[2] };
    directions->InsertNextTuple(d);
  };
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    double p[3];
    sphere->GetPoint(i, p);
    aim(p);
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < sphere->GetNumberOfCells(); c += 3)
  {
    sphere->GetCellPoints(c, ids);
    double a[3], b[3], m[3];
    sphere->GetPoint(ids->GetId(0), a);
    sphere->GetPoint(ids->GetId(1), b);
    for (int k = 0; k < 3; ++k)
    {
      m[k] = 0.5 * (a[k] + b[k]);
    }
    aim(m);
  }
  // Axis-parallel rays through vertices (zero direction components are ordinary), where they
  // cross the surface.
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    double p[3];
    sphere->GetPoint(i, p);
    if (std::abs(p[2]) < 0.7)
    {
      continue;
    }
    const double o[3] = { p[0], p[1], p[2] > 0 ? 5.0 : -5.0 };
    origins->InsertNextTuple(o);
    const double d[3] = { 0.0, 0.0, p[2] - o[2] };
    directions->InsertNextTuple(d);
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
  {
    for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::ADAPTIVE })
    {
      vtkNew<vtkMatrixTreeLocator> locator;
      locator->SetDataSet(sphere);
      locator->SetBackend(backend);
      locator->SetPrecision(precision);
      locator->BuildLocator();
      vtkNew<vtkIdTypeArray> cells;
      vtkNew<vtkDoubleArray> t;
      locator->IntersectRays(origins, directions, 2.0, cells, t);
      vtkIdType misses = 0;
      for (vtkIdType i = 0; i < n; ++i)
      {
        misses += cells->GetValue(i) < 0 || t->GetValue(i) > 1.0 + 1e-6;
      }
      EXPECT_EQ(0, misses) << "backend " << backend << " precision " << precision;
      EXPECT_GT(n, sphere->GetNumberOfPoints());
    }
  }
}

//------------------------------------------------------------------------------
// Host rays test a box over each four triangles of a leaf before the triangles. On a flat grid
// parallel to the axes those boxes are flat, and their sides lie on the triangles' edges, so a
// ray aimed at a vertex or an edge meets the boxes only on their boundaries: only a box test
// that allows for its rounding keeps the triangles there. Rays steep and grazing (down to a
// slope of 1e-3) aimed at every interior vertex and edge midpoint must hit at the aimed point.
TEST(MatrixTreeLocator, RaysAimedAtTheEdgesOfAFlatAxisAlignedGridNeverMiss)
{
  const int cellsPerSide = 40;
  // Dyadic coordinates: the boxes are exact in float, with no outward rounding to spare.
  const double lo = 0.125, size = 1.0 / 64.0, height = 0.3125;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int j = 0; j <= cellsPerSide; ++j)
  {
    for (int i = 0; i <= cellsPerSide; ++i)
    {
      points->InsertNextPoint(lo + i * size, lo + j * size, height);
    }
  }
  vtkNew<vtkCellArray> triangles;
  auto id = [&](int i, int j) { return static_cast<vtkIdType>(j * (cellsPerSide + 1) + i); };
  for (int j = 0; j < cellsPerSide; ++j)
  {
    for (int i = 0; i < cellsPerSide; ++i)
    {
      const vtkIdType a[3] = { id(i, j), id(i + 1, j), id(i + 1, j + 1) };
      const vtkIdType b[3] = { id(i, j), id(i + 1, j + 1), id(i, j + 1) };
      triangles->InsertNextCell(3, a);
      triangles->InsertNextCell(3, b);
    }
  }
  vtkNew<vtkPolyData> grid;
  grid->SetPoints(points);
  grid->SetPolys(triangles);

  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double slopes[3] = { 1.0, 0.05, 1e-3 };
  int aimed = 0;
  auto aim = [&](double x, double y)
  {
    const double target[3] = { x, y, height };
    const double slope = slopes[aimed++ % 3];
    double d[3] = { unit(rng), unit(rng), 0.0 };
    const double length = std::hypot(d[0], d[1]);
    d[0] /= length;
    d[1] /= length;
    d[2] = -slope * (aimed % 2 ? 1.0 : -1.0);
    // From 0.2 away along the ray, above or below the grid.
    const double o[3] = { x - 0.2 * d[0], y - 0.2 * d[1], height - 0.2 * d[2] };
    origins->InsertNextTuple(o);
    const double dir[3] = { target[0] - o[0], target[1] - o[1], target[2] - o[2] };
    directions->InsertNextTuple(dir);
  };
  for (int j = 1; j < cellsPerSide; ++j)
  {
    for (int i = 1; i < cellsPerSide; ++i)
    {
      const double x = lo + i * size, y = lo + j * size;
      aim(x, y);                           // a vertex
      aim(x + 0.5 * size, y);              // a horizontal edge
      aim(x, y + 0.5 * size);              // a vertical edge
      aim(x + 0.5 * size, y + 0.5 * size); // a diagonal edge
    }
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  for (int kind : { vtkMatrixTreeLocator::OCTREE, vtkMatrixTreeLocator::KD_TREE })
  {
    for (int precision : { vtkMatrixTreeLocator::FLOAT32, vtkMatrixTreeLocator::ADAPTIVE })
    {
      vtkNew<vtkMatrixTreeLocator> locator;
      locator->SetDataSet(grid);
      locator->SetBackend(vtkMatrixTreeLocator::HOST);
      locator->SetTreeType(kind);
      locator->SetPrecision(precision);
      locator->BuildLocator();
      const vtkIdType geometryBefore = locator->GetGeometryMemorySize();
      vtkNew<vtkIdTypeArray> cells;
      vtkNew<vtkDoubleArray> t;
      locator->IntersectRays(origins, directions, 2.0, cells, t);
      // The first host rays made the boxes (6 floats per four leaf items or fewer).
      EXPECT_GE(locator->GetGeometryMemorySize() - geometryBefore,
        static_cast<vtkIdType>(6 * sizeof(float)) * (locator->GetNumberOfLeafItems() / 4));
      // FLOAT32's t on a ray of slope 1e-3 carries the float rounding over the slope.
      const double tolerance = precision == vtkMatrixTreeLocator::FLOAT32 ? 1e-3 : 1e-6;
      vtkIdType misses = 0;
      for (vtkIdType i = 0; i < n; ++i)
      {
        misses += cells->GetValue(i) < 0 || std::abs(t->GetValue(i) - 1.0) > tolerance;
      }
      EXPECT_EQ(0, misses) << "kind " << kind << " precision " << precision << " of " << n;
    }
  }
}

//------------------------------------------------------------------------------
// Rays from cameras far from a small sphere (radius 5e-4, 120 x 120, in double, 1e6 from the
// origin), aimed at edge midpoints. Traced from the camera, the float stage's origin rounded by
// more than the smallest leaves once the camera was some 1e5 extents away; its traversal stepped
// past leaves the ray crosses, no triangle there was tested and the miss passed as certified
// (ADAPTIVE, 10,000 rays each: 3-8 misses 200 away, 6,700-7,500 1e4 away, 8,478 1e6 away),
// and the double stage's origin rounded enough to hit the neighbour across the edge (FLOAT64:
// 8 wrong 1e4 away, 992 1e6 away, 3,331 1e8 away). Every ray that crosses the interior of the aimed
// triangle or of its neighbour across the aimed edge (decided exactly) must hit that triangle
// first, at the aimed point.
TEST(MatrixTreeLocator, FarCamerasAimedAtEdgeMidpointsNeverMissACrossing)
{
  const double center[3] = { 1e6, 1e6, 1e6 };
  vtkNew<vtkSphereSource> source;
  source->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  source->SetCenter(center[0], center[1], center[2]);
  source->SetRadius(5e-4);
  source->SetThetaResolution(120);
  source->SetPhiResolution(120);
  source->Update();
  vtkPolyData* sphere = source->GetOutput();
  sphere->BuildLinks();
  const vtkIdType cells = sphere->GetNumberOfCells();

  // From 2e5 to 1e11 extents away.
  const int numberOfDistances = 4;
  const double distances[numberOfDistances] = { 200.0, 1e4, 1e6, 1e8 };
  const int perDistance = 10000;
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  std::vector<std::array<vtkIdType, 2>> aimed; // the aimed cell and its neighbour
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal;
  vtkNew<vtkIdList> ids, neighbors;
  for (double distance : distances)
  {
    for (int k = 0; k < perDistance; ++k)
    {
      const vtkIdType cell = static_cast<vtkIdType>((7919LL * k) % cells);
      sphere->GetCellPoints(cell, ids);
      const vtkIdType p0 = ids->GetId(0), p1 = ids->GetId(1);
      double a[3], b[3], target[3], out[3], w[3];
      sphere->GetPoint(p0, a);
      sphere->GetPoint(p1, b);
      const double g[3] = { normal(rng), normal(rng), normal(rng) };
      const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      for (int c = 0; c < 3; ++c)
      {
        target[c] = 0.5 * (a[c] + b[c]);
        out[c] = target[c] - center[c];
      }
      const double ol = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
      for (int c = 0; c < 3; ++c)
      {
        out[c] /= ol;
        w[c] = out[c] + 0.5 * g[c] / gl;
      }
      const double wl = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      // Within about 80 degrees of the outward normal: the aimed point is the entry.
      const bool steep = (w[0] * out[0] + w[1] * out[1] + w[2] * out[2]) / wl > 0.2;
      double o[3], d[3];
      for (int c = 0; c < 3; ++c)
      {
        o[c] = center[c] + distance * (steep ? w[c] / wl : out[c]);
        d[c] = target[c] - o[c];
      }
      origins->InsertNextTuple(o);
      directions->InsertNextTuple(d);
      sphere->GetCellEdgeNeighbors(cell, p0, p1, neighbors);
      ASSERT_EQ(1, neighbors->GetNumberOfIds()); // a closed, manifold sphere
      aimed.push_back({ cell, neighbors->GetId(0) });
    }
  }
  const vtkIdType n = origins->GetNumberOfTuples();

  // The exact decision, once per ray: the cell whose interior it crosses (-1: neither, the
  // aimed point lies on the edge exactly; -2: both, which a ray this steep cannot do).
  std::vector<vtkIdType> crossed(n, -1);
  vtkIdType crossing = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double o[3], d[3];
    origins->GetTuple(i, o);
    directions->GetTuple(i, d);
    for (vtkIdType cell : aimed[i])
    {
      sphere->GetCellPoints(cell, ids);
      double v[3][3];
      for (int k = 0; k < 3; ++k)
      {
        sphere->GetPoint(ids->GetId(k), v[k]);
      }
      if (mt::test::RationalRayCrossesTriangleInterior(o, d, v[0], v[1], v[2], 2.0))
      {
        crossed[i] = crossed[i] == -1 ? cell : -2;
      }
    }
    ASSERT_NE(-2, crossed[i]);
    crossing += crossed[i] >= 0;
  }
  // Most aimed midpoints round off the edge, into one of its two triangles (the others lie on
  // it exactly and are not counted).
  EXPECT_GT(crossing, n / 2);

  ForEachCertifiedLocator(sphere,
    [&](vtkMatrixTreeLocator* locator, int backend, int kind, int precision)
    {
      vtkNew<vtkIdTypeArray> hit;
      vtkNew<vtkDoubleArray> t;
      locator->IntersectRays(origins, directions, 2.0, hit, t);
      vtkNew<vtkIdTypeArray> any;
      locator->IntersectRaysAny(origins, directions, 1.0 + 1e-6, any);
      // A miss: no hit, or a hit beyond the aimed point (on the far side); wrong: another
      // cell hit first. Occlusion up to the aimed point must see a hit too.
      vtkIdType misses[numberOfDistances] = {}, wrong[numberOfDistances] = {},
                unoccluded[numberOfDistances] = {};
      for (vtkIdType i = 0; i < n; ++i)
      {
        if (crossed[i] >= 0)
        {
          const bool missed = hit->GetValue(i) < 0 || t->GetValue(i) > 1.0 + 1e-6;
          misses[i / perDistance] += missed;
          unoccluded[i / perDistance] += any->GetValue(i) < 0;
          wrong[i / perDistance] += !missed && hit->GetValue(i) != crossed[i];
        }
      }
      for (int k = 0; k < numberOfDistances; ++k)
      {
        EXPECT_EQ(0, misses[k]) << "camera " << distances[k] << " away, backend " << backend
                                << ", tree " << kind << ", precision " << precision;
        EXPECT_EQ(0, unoccluded[k]) << "camera " << distances[k] << " away, backend " << backend
                                    << ", tree " << kind << ", precision " << precision;
        EXPECT_EQ(0, wrong[k]) << "camera " << distances[k] << " away, backend " << backend
                               << ", tree " << kind << ", precision " << precision;
      }
    });
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, EightThreadsGetTheSerialAnswers)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 10000);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->BuildLocator();
  const std::vector<double> points = HardPoints(mesh, 4000, 77);
  const vtkIdType n = static_cast<vtkIdType>(points.size() / 3);
  std::vector<vtkIdType> serial(n);
  vtkNew<vtkGenericCell> cell;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
    serial[i] = locator->FindCell(x, 0.0, cell, pc, w);
  }
  std::vector<vtkIdType> parallel(n, -7);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        vtkNew<vtkGenericCell> own;
        for (vtkIdType i = t; i < n; i += 8)
        {
          double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
          parallel[i] = locator->FindCell(x, 0.0, own, pc, w);
          double closest[3], dist2;
          vtkIdType id;
          int subId;
          locator->FindClosestPoint(x, closest, own, id, subId, dist2);
        }
      });
  }
  for (auto& thread : threads)
  {
    thread.join();
  }
  EXPECT_TRUE(serial == parallel);
}

//------------------------------------------------------------------------------
// Racing patterns (issue 11), each 100 times: threads that all find the mesh modified rebuild it
// once and get the serial answers; the first OpenCL batches of a fresh locator on several
// threads prepare the device copies once.
namespace
{
template <class Work>
void OnThreads(int count, Work work)
{
  std::atomic<int> waiting(count);
  std::vector<std::thread> threads;
  for (int t = 0; t < count; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        --waiting;
        while (waiting.load() > 0)
        {
          std::this_thread::yield(); // start together
        }
        work(t);
      });
  }
  for (auto& thread : threads)
  {
    thread.join();
  }
}
} // namespace

TEST(MatrixTreeLocator, ThreadsThatFindTheMeshModifiedRebuildItOnceAndAgree)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 3000);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->BuildLocator();
  const std::vector<double> points = HardPoints(mesh, 200, 5);
  const vtkIdType n = static_cast<vtkIdType>(points.size() / 3);
  std::vector<vtkIdType> serial(n);
  vtkNew<vtkGenericCell> cell;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
    serial[i] = locator->FindCell(x, 0.0, cell, pc, w);
  }
  for (int repetition = 0; repetition < 100; ++repetition)
  {
    mesh->Modified();
    const vtkIdType builds = locator->GetNumberOfBuilds();
    std::vector<std::vector<vtkIdType>> found(8, std::vector<vtkIdType>(n, -7));
    OnThreads(8,
      [&](int t)
      {
        vtkNew<vtkGenericCell> own;
        for (vtkIdType i = 0; i < n; ++i)
        {
          double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
          found[t][i] = locator->FindCell(x, 0.0, own, pc, w);
        }
      });
    ASSERT_EQ(builds + 1, locator->GetNumberOfBuilds()) << "repetition " << repetition;
    for (int t = 0; t < 8; ++t)
    {
      ASSERT_TRUE(found[t] == serial) << "thread " << t << ", repetition " << repetition;
    }
  }
}

TEST(MatrixTreeLocator, FirstOpenCLBatchesOnSeveralThreadsAgree)
{
  if (!vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
  {
    GTEST_SKIP() << "no OpenCL device";
  }
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 2000);
  const std::vector<double> points = HardPoints(mesh, 500, 9);
  vtkNew<vtkDoubleArray> query;
  query->SetNumberOfComponents(3);
  for (std::size_t i = 0; i < points.size(); i += 3)
  {
    query->InsertNextTuple(&points[i]);
  }
  vtkNew<vtkIdTypeArray> expected;
  {
    vtkNew<vtkMatrixTreeLocator> host;
    host->SetBackend(vtkMatrixTreeLocator::HOST);
    host->SetDataSet(mesh);
    host->FindCellsForPoints(query, expected);
  }
  for (int repetition = 0; repetition < 100; ++repetition)
  {
    vtkNew<vtkMatrixTreeLocator> locator; // fresh: no device copies yet
    locator->SetBackend(vtkMatrixTreeLocator::OPENCL);
    locator->SetDataSet(mesh);
    locator->BuildLocator();
    std::vector<vtkSmartPointer<vtkIdTypeArray>> found(4);
    OnThreads(4,
      [&](int t)
      {
        found[t] = vtkSmartPointer<vtkIdTypeArray>::New();
        locator->FindCellsForPoints(query, found[t]);
      });
    for (int t = 0; t < 4; ++t)
    {
      ASSERT_EQ(expected->GetNumberOfTuples(), found[t]->GetNumberOfTuples());
      for (vtkIdType i = 0; i < expected->GetNumberOfTuples(); ++i)
      {
        ASSERT_EQ(expected->GetValue(i), found[t]->GetValue(i))
          << "point " << i << ", thread " << t << ", repetition " << repetition;
      }
    }
    EXPECT_STREQ("OpenCL", locator->GetLastBackendUsed());
  }
}

//------------------------------------------------------------------------------
// Coordinates from 1e-300 to 1e300 (issue 11): answers equal to an independent referee in exact
// rationals wherever the locator builds (batches on both backends, single queries), and a clear
// error where the extent lies outside what it handles, never a wrong "outside".
namespace
{
vtkSmartPointer<vtkUnstructuredGrid> Scaled(vtkUnstructuredGrid* mesh, const double scale[3])
{
  auto copy = vtkSmartPointer<vtkUnstructuredGrid>::New();
  copy->DeepCopy(mesh);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3];
    mesh->GetPoint(i, x);
    points->SetPoint(i, x[0] * scale[0], x[1] * scale[1], x[2] * scale[2]);
  }
  copy->SetPoints(points);
  return copy;
}

// Every point against the referee: the batch on each backend, and single queries.
void ExpectRefereeAnswers(vtkUnstructuredGrid* mesh, const std::vector<double>& points)
{
  const mt::test::RationalPointReference referee(mesh);
  vtkNew<vtkDoubleArray> query;
  query->SetNumberOfComponents(3);
  std::vector<vtkIdType> expected;
  for (std::size_t i = 0; i < points.size(); i += 3)
  {
    query->InsertNextTuple(&points[i]);
    expected.push_back(referee.Locate(&points[i]));
  }
  const auto inside =
    std::count_if(expected.begin(), expected.end(), [](vtkIdType c) { return c >= 0; });
  EXPECT_GT(inside, 0); // the referee sees cells: the comparison means something
  EXPECT_LT(inside, static_cast<long>(expected.size()));
  std::vector<int> backends = { vtkMatrixTreeLocator::HOST };
  if (vtkMatrixTreeOpenCLContext::GetDefault()->IsUsable())
  {
    backends.push_back(vtkMatrixTreeLocator::OPENCL);
  }
  for (int backend : backends)
  {
    vtkNew<mt::test::ErrorRecorder> errors;
    vtkNew<vtkMatrixTreeLocator> locator;
    errors->Watch(locator);
    locator->SetBackend(backend);
    locator->SetDataSet(mesh);
    vtkNew<vtkIdTypeArray> found;
    locator->FindCellsForPoints(query, found);
    ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
    int wrong = 0;
    for (std::size_t i = 0; i < expected.size(); ++i)
    {
      wrong += found->GetValue(static_cast<vtkIdType>(i)) != expected[i];
      if (backend == vtkMatrixTreeLocator::HOST)
      {
        double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
        wrong += locator->FindCell(x) != expected[i];
      }
    }
    EXPECT_EQ(0, wrong) << "backend " << backend << " of " << expected.size() << " points";
  }
}
} // namespace

// mtOrient3d's sign for every finite double: simplices scaled by powers of two from 2^-1073 to
// 2^1000 keep the unit simplex's sign (the filter, the scaled expansions), and a simplex whose
// coordinates span more than 2^200 gets its sign from rationals.
TEST(MatrixTreeLocator, ExactPredicatesKeepTheirSignAtEveryScale)
{
  const double a[3] = { 1.0, 0.0, 0.0 }, b[3] = { 0.0, 1.0, 0.0 }, c[3] = { 0.0, 0.0, 1.0 };
  const double below[3] = { 0.0, 0.0, 0.0 }, on[3] = { 0.5, 0.5, 0.0 };
  const double unitSign = mtOrient3d(a, b, c, below) > 0.0 ? 1.0 : -1.0;
  for (int k = -1073; k <= 1000; k += 7) // 0.5 * 2^k representable
  {
    double sa[3], sb[3], sc[3], sd[3], so[3], sn[3];
    for (int i = 0; i < 3; ++i)
    {
      sa[i] = std::ldexp(a[i], k);
      sb[i] = std::ldexp(b[i], k);
      sc[i] = std::ldexp(c[i], k);
      sd[i] = std::ldexp(below[i], k);
      so[i] = std::ldexp(on[i], k);
      sn[i] = std::ldexp(a[i] + b[i], k); // (1, 1, 0): across the plane x + y + z = 1
    }
    ASSERT_EQ(unitSign, mtOrient3d(sa, sb, sc, sd) > 0.0 ? 1.0 : -1.0) << "2^" << k;
    ASSERT_EQ(0.0, mtOrient3d(sa, sb, sc, so)) << "2^" << k << ": coplanar";
    ASSERT_EQ(-unitSign, mtOrient3d(sa, sb, sc, sn) > 0.0 ? 1.0 : -1.0) << "2^" << k;
  }
  // Coordinates 2^1000 apart in magnitude: d a subnormal away from the plane through a, b, c.
  const double big = 0x1p500;
  const double A[3] = { big, 0.0, 0.0 }, B[3] = { 0.0, big, 0.0 }, C[3] = { 0.0, 0.0, 0.0 };
  const double above[3] = { 1.0, 1.0, std::numeric_limits<double>::denorm_min() };
  const double under[3] = { 1.0, 1.0, -std::numeric_limits<double>::denorm_min() };
  const double level[3] = { 1.0, 1.0, 0.0 };
  EXPECT_LT(mtOrient3d(A, B, C, above) * mtOrient3d(A, B, C, under), 0.0);
  EXPECT_EQ(0.0, mtOrient3d(A, B, C, level));
  const double a2[2] = { big, 0.0 }, b2[2] = { 0.0, big },
               c2[2] = { std::numeric_limits<double>::denorm_min(), 0.0 };
  EXPECT_GT(mtOrient2d(a2, b2, c2) * mtOrient2d(a2, b2, c2), 0.0);
}

TEST(MatrixTreeLocator, ExtremeScalesAnswerExactlyOrRefuseClearly)
{
  auto unit = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 150);
  const std::vector<double> unitPoints = HardPoints(unit, 60, 3);
  for (double s : { 1e-300, 1e-200, 1e-110, 1e-75, 1e-60, 1e-38, 1e-20, 1e-9, 1.0, 1e13, 1e20, 1e39,
         1e60, 1e90, 1e100, 1e150, 1e300 })
  {
    SCOPED_TRACE(s);
    const double scale[3] = { s, s, s };
    auto mesh = Scaled(unit, scale);
    std::vector<double> points(unitPoints);
    for (double& x : points)
    {
      x *= s;
    }
    double bounds[6];
    mesh->GetBounds(bounds);
    const double extent =
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    if (extent < 0x1p-250 || extent > 0x1p300)
    {
      vtkNew<mt::test::ErrorRecorder> errors;
      vtkNew<vtkMatrixTreeLocator> locator;
      errors->Watch(locator);
      locator->SetDataSet(mesh);
      EXPECT_EQ(-1, locator->FindCell(&points[0]));
      EXPECT_NE(std::string::npos, errors->GetLastError().find("Scale the mesh first"))
        << errors->GetLastError();
      continue;
    }
    ExpectRefereeAnswers(mesh, points);
  }

  // Subnormal coordinates: a grid scaled 1e-4 in z, points one subnormal ulp outside its face
  // at x = 0 (outside), and on it (inside).
  const double flat[3] = { 1.0, 1.0, 1e-4 };
  auto mesh = Scaled(unit, flat);
  std::vector<double> points;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unitInterval(0.05, 0.95);
  for (int i = 0; i < 40; ++i)
  {
    const double y = unitInterval(rng), z = 1e-4 * unitInterval(rng);
    const double outside[3] = { -std::numeric_limits<double>::denorm_min(), y, z };
    const double on[3] = { 0.0, y, z };
    points.insert(points.end(), outside, outside + 3);
    points.insert(points.end(), on, on + 3);
  }
  ExpectRefereeAnswers(mesh, points);
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, BadInputGetsAClearErrorAndNoCrash)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreeLocator> locator;
  errors->Watch(locator);
  double x[3] = { 0.5, 0.5, 0.5 };

  // No data set.
  locator->BuildLocator();
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_EQ(-1, locator->FindCell(x));

  // Empty data set.
  errors->Clear();
  vtkNew<vtkUnstructuredGrid> empty;
  locator->SetDataSet(empty);
  EXPECT_EQ(-1, locator->FindCell(x));
  EXPECT_NE(std::string::npos, errors->GetLastError().find("empty")) << errors->GetLastError();

  // NaN and Inf coordinates.
  for (double bad :
    { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    errors->Clear();
    auto mesh = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 200);
    mesh->GetPoints()->SetPoint(7, 0.1, bad, 0.3);
    locator->SetDataSet(mesh);
    EXPECT_EQ(-1, locator->FindCell(x));
    EXPECT_NE(std::string::npos, errors->GetLastError().find("Point 7")) << errors->GetLastError();
  }

  // Unsupported cells: a vtkImageData, and a quadratic tetrahedron in an unstructured grid.
  errors->Clear();
  vtkNew<vtkImageData> image;
  image->SetDimensions(3, 3, 3);
  locator->SetDataSet(image);
  EXPECT_EQ(-1, locator->FindCell(x));
  EXPECT_NE(std::string::npos, errors->GetLastError().find("vtkImageData"))
    << errors->GetLastError();

  errors->Clear();
  auto mixed = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 200);
  const vtkIdType quadratic[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  mixed->InsertNextCell(VTK_QUADRATIC_TETRA, 10, quadratic);
  locator->SetDataSet(mixed);
  EXPECT_EQ(-1, locator->FindCell(x));
  EXPECT_NE(std::string::npos, errors->GetLastError().find("vtkQuadraticTetra"))
    << errors->GetLastError();
  EXPECT_NE(std::string::npos,
    errors->GetLastError().find("Cell " + std::to_string(mixed->GetNumberOfCells() - 1)))
    << errors->GetLastError();

  // A degenerate (zero-volume) tetrahedron.
  errors->Clear();
  auto flat = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 200);
  vtkNew<vtkIdList> ids;
  flat->GetCellPoints(3, ids);
  double a[3], b[3];
  flat->GetPoint(ids->GetId(0), a);
  flat->GetPoint(ids->GetId(1), b);
  const vtkIdType mid = flat->GetPoints()->InsertNextPoint(
    0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
  const vtkIdType degenerate[4] = { ids->GetId(0), ids->GetId(1), mid, ids->GetId(2) };
  const vtkIdType flatCell = flat->InsertNextCell(VTK_TETRA, 4, degenerate);
  locator->SetDataSet(flat);
  // Skipped with one warning naming it; the rest of the mesh answers, and the flat cell is never
  // returned, not even for its own points.
  EXPECT_GE(locator->FindCell(x), 0);
  EXPECT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
  EXPECT_NE(std::string::npos, errors->GetLastWarning().find("Skipped 1 of"))
    << errors->GetLastWarning();
  EXPECT_NE(std::string::npos,
    errors->GetLastWarning().find("the first is cell " + std::to_string(flatCell)))
    << errors->GetLastWarning();
  EXPECT_EQ(1, locator->GetNumberOfSkippedCells());
  for (vtkIdType p : { ids->GetId(0), ids->GetId(1), mid, ids->GetId(2) })
  {
    double y[3];
    flat->GetPoint(p, y);
    EXPECT_NE(flatCell, locator->FindCell(y));
    EXPECT_GE(locator->FindCell(y), 0) << "its points lie in the closure of other cells";
  }
  std::ostringstream printed;
  locator->PrintSelf(printed, vtkIndent());
  EXPECT_NE(std::string::npos, printed.str().find("Skipped Cells: 1")) << printed.str();
  EXPECT_EQ(1, errors->GetNumberOfWarnings()) << "one warning per build, not per query";
  // Only degenerate cells: an error.
  errors->Clear();
  vtkNew<vtkUnstructuredGrid> allFlat;
  allFlat->SetPoints(flat->GetPoints());
  allFlat->InsertNextCell(VTK_TETRA, 4, degenerate);
  locator->SetDataSet(allFlat);
  EXPECT_EQ(-1, locator->FindCell(x));
  EXPECT_NE(std::string::npos, errors->GetLastError().find("Every cell (1) is degenerate"))
    << errors->GetLastError();

  // Bad batch arrays.
  errors->Clear();
  auto good = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 200);
  locator->SetDataSet(good);
  vtkNew<vtkDoubleArray> twoComponents;
  twoComponents->SetNumberOfComponents(2);
  twoComponents->SetNumberOfTuples(4);
  vtkNew<vtkIdTypeArray> out;
  locator->FindCellsForPoints(twoComponents, out);
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_EQ(0, out->GetNumberOfTuples());

  // Non-finite query points: -1 and a warning.
  errors->Clear();
  vtkNew<vtkDoubleArray> query;
  query->SetNumberOfComponents(3);
  query->InsertNextTuple3(0.5, 0.5, 0.5);
  query->InsertNextTuple3(std::numeric_limits<double>::quiet_NaN(), 0.5, 0.5);
  locator->FindCellsForPoints(query, out);
  EXPECT_GE(out->GetValue(0), 0);
  EXPECT_EQ(-1, out->GetValue(1));
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, ARefusedMeshIsCheckedOnceUntilItChanges)
{
  // A mesh the locator refuses (a point id out of range): one error, then every query answers
  // "not found" at once, without checking or logging again, until the mesh changes.
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreeLocator> locator;
  errors->Watch(locator);
  auto mesh = mt::test::BadTetrahedralMeshes()[0].Data;
  locator->SetDataSet(mesh);
  double x[3] = { 0.25, 0.25, 0.25 };
  vtkNew<vtkGenericCell> cell;
  double pcoords[3], weights[4];
  for (int q = 0; q < 2000; ++q)
  {
    ASSERT_EQ(-1, locator->FindCell(x, 0.0, cell, pcoords, weights));
  }
  vtkNew<vtkDoubleArray> points;
  points->SetNumberOfComponents(3);
  points->InsertNextTuple(x);
  vtkNew<vtkIdTypeArray> cells;
  locator->FindCellsForPoints(points, cells);
  EXPECT_EQ(-1, cells->GetValue(0));
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_EQ(1, locator->GetNumberOfBuilds());
  // A change is looked at again (and refused again).
  mesh->Modified();
  EXPECT_EQ(-1, locator->FindCell(x));
  EXPECT_EQ(2, errors->GetNumberOfErrors());
  EXPECT_EQ(2, locator->GetNumberOfBuilds());
}

TEST(MatrixTreeLocator, DegenerateTrianglesAreSkippedAndNeverHit)
{
  // A sphere plus two flat triangles (three collinear points; a repeated point) in its middle
  // and across its surface: skipped with one warning, never returned by rays or FindCell.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(12);
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->Update();
  vtkNew<vtkPolyData> surface;
  surface->DeepCopy(sphere->GetOutput());
  surface->GetPointData()->Initialize(); // the added points have no normals
  vtkPoints* points = surface->GetPoints();
  const vtkIdType a = points->InsertNextPoint(-1, 0, 0), b = points->InsertNextPoint(0, 0, 0),
                  c = points->InsertNextPoint(1, 0, 0);
  const vtkIdType collinear[3] = { a, b, c };
  const vtkIdType repeated[3] = { 0, 0, 1 };
  const vtkIdType first = surface->InsertNextCell(VTK_TRIANGLE, 3, collinear);
  const vtkIdType second = surface->InsertNextCell(VTK_TRIANGLE, 3, repeated);
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreeLocator> locator;
  errors->Watch(locator);
  locator->SetDataSet(surface);
  locator->BuildLocator();
  EXPECT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
  EXPECT_NE(std::string::npos,
    errors->GetLastWarning().find("Skipped 2 of " + std::to_string(surface->GetNumberOfCells())))
    << errors->GetLastWarning();
  EXPECT_EQ(2, locator->GetNumberOfSkippedCells());
  // Rays along the flat triangle's line and through the sphere: they hit the sphere.
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  for (int k = 0; k < 50; ++k)
  {
    origins->InsertNextTuple3(-3.0, 0.0, 0.0);
    directions->InsertNextTuple3(1.0, 0.0, 0.02 * (k - 25) / 25.0);
    origins->InsertNextTuple3(0.016 * (k - 25), 0.0, -3.0); // inside the silhouette
    directions->InsertNextTuple3(0.0, 0.0, 1.0);
  }
  vtkNew<vtkIdTypeArray> hits;
  vtkNew<vtkDoubleArray> t;
  locator->IntersectRays(origins, directions, 10.0, hits, t);
  for (vtkIdType r = 0; r < hits->GetNumberOfTuples(); ++r)
  {
    EXPECT_GE(hits->GetValue(r), 0);
    EXPECT_NE(first, hits->GetValue(r));
    EXPECT_NE(second, hits->GetValue(r));
  }
  double closest[3], dist2;
  vtkIdType cellId;
  int subId;
  const double center[3] = { 0.0, 0.0, 0.0 };
  locator->FindClosestPoint(center, closest, cellId, subId, dist2);
  EXPECT_NE(first, cellId);
  EXPECT_NE(second, cellId);
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
}

//------------------------------------------------------------------------------
// Connectivity is checked before anything reads through it (mtCheckMesh): an id out of range or
// a cell with the wrong number of ids is an error naming the cell, never a crash or a tree built
// on garbage.
TEST(MatrixTreeLocator, BadConnectivityIsRefusedBeforeAnyRead)
{
  std::vector<mt::test::BadMesh> meshes = mt::test::BadTetrahedralMeshes();
  for (const auto& surface : mt::test::BadSurfaces())
  {
    meshes.push_back(surface);
  }
  for (const auto& bad : meshes)
  {
    SCOPED_TRACE(bad.Name);
    const std::string problem = mtCheckMesh(bad.Data);
    EXPECT_NE(std::string::npos, problem.find(bad.Says)) << problem;
    vtkNew<mt::test::ErrorRecorder> errors;
    vtkNew<vtkMatrixTreeLocator> locator;
    errors->Watch(locator);
    locator->SetDataSet(bad.Data);
    double x[3] = { 0.2, 0.3, 0.1 };
    EXPECT_EQ(-1, locator->FindCell(x));
    EXPECT_EQ(0, locator->GetNumberOfNodes());
    ASSERT_GE(errors->GetNumberOfErrors(), 1);
    EXPECT_NE(std::string::npos, errors->GetLastError().find(bad.Says)) << errors->GetLastError();
  }
  // The same checks pass good meshes.
  EXPECT_EQ("", mtCheckMesh(TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 2000)));
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  EXPECT_EQ("", mtCheckMesh(sphere->GetOutput()));
}

//------------------------------------------------------------------------------
TEST(MatrixTreeLocator, RebuildsOnlyWhenTheLocatorOrTheDataChanged)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 500);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->BuildLocator();
  const vtkMTimeType first = locator->GetBuildTime();
  double x[3] = { 0.3, 0.4, 0.5 };
  locator->FindCell(x);
  locator->BuildLocator();
  EXPECT_EQ(first, locator->GetBuildTime());
  mesh->Modified();
  locator->FindCell(x);
  EXPECT_GT(locator->GetBuildTime(), first);
  const vtkMTimeType second = locator->GetBuildTime();
  locator->SetTreeTypeToKdTree();
  locator->FindCell(x);
  EXPECT_GT(locator->GetBuildTime(), second);
  const vtkMTimeType third = locator->GetBuildTime();
  // Settings that only change how queries run need no rebuild; a FLOAT64 tree has a smaller
  // margin (no float queries to cover), so switching to it rebuilds.
  locator->SetPrecisionToFloat32();
  locator->SetBackendToHost();
  locator->SetChunkSize(4096);
  locator->FindCell(x);
  EXPECT_EQ(third, locator->GetBuildTime());
  locator->SetPrecisionToFloat64();
  locator->FindCell(x);
  EXPECT_GT(locator->GetBuildTime(), third);
  locator->SetPrecisionToAdaptive();
  locator->FindCell(x);
  const vtkMTimeType fourth = locator->GetBuildTime();
  EXPECT_GT(fourth, third);
  // Modified() on the locator itself rebuilds, as vtkLocator's contract says.
  locator->Modified();
  locator->FindCell(x);
  const vtkMTimeType fifth = locator->GetBuildTime();
  EXPECT_GT(fifth, fourth);
  locator->UseExistingSearchStructureOn();
  mesh->Modified();
  locator->FindCell(x);
  EXPECT_EQ(fifth, locator->GetBuildTime());
  // ... but not for another data set, whose cells the structure does not name: a rebuild and a
  // warning, instead of ids out of range.
  vtkNew<mt::test::ErrorRecorder> errors;
  errors->Watch(locator);
  auto other = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 300);
  locator->SetDataSet(other);
  double inChannel[3];
  vtkNew<vtkGenericCell> cell;
  double pc[3], w[4];
  {
    int subId = 0;
    double center[3];
    other->GetCell(7)->GetParametricCenter(pc);
    other->GetCell(7)->EvaluateLocation(subId, pc, center, w);
    std::copy(center, center + 3, inChannel);
  }
  EXPECT_EQ(7, locator->FindCell(inChannel, 0.0, cell, pc, w));
  EXPECT_GT(locator->GetBuildTime(), fifth);
  EXPECT_EQ(1, errors->GetNumberOfWarnings());
}

// A leaf budget below the number of cells that meet at a vertex cannot be met: the build stops
// with a clear error once the pairs would list every cell 256 times over, instead of
// multiplying them level after level until memory runs out (issue 11: 24 GB, killed).
TEST(MatrixTreeLocator, AnUnreachableLeafBudgetFailsEarlyWithAClearError)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 20000);
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreeLocator> locator;
  errors->Watch(locator);
  locator->SetDataSet(mesh);
  locator->SetLeafBudget(1);
  locator->SetMaxHeight(16);
  locator->BuildLocator();
  EXPECT_EQ(0, locator->GetNumberOfNodes());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("Raise the leaf budget"))
    << errors->GetLastError();
  // A reachable budget on the same locator builds.
  locator->SetLeafBudget(16);
  locator->BuildLocator();
  EXPECT_GT(locator->GetNumberOfNodes(), 0);
}

// NaN and infinite single queries find nothing (they returned every cell of a box query, or a
// hit at t = -0 on a line).
TEST(MatrixTreeLocator, NonFiniteSingleQueriesFindNothing)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto volume = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 500);
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  for (vtkDataSet* data :
    { static_cast<vtkDataSet*>(volume), static_cast<vtkDataSet*>(sphere->GetOutput()) })
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->SetDataSet(data);
    locator->BuildLocator();
    vtkNew<vtkGenericCell> cell;
    vtkNew<vtkIdList> cells;
    for (double bad : { nan, inf, -inf })
    {
      double x[3] = { 0.1, bad, 0.2 }, pc[3], w[8], closest[3], t, dist2;
      const double inside[3] = { 0.3, 0.3, 0.3 };
      int subId, in;
      vtkIdType id = 0;
      EXPECT_EQ(-1, locator->FindCell(x, 0.0, cell, pc, w));
      EXPECT_EQ(
        0, locator->FindClosestPointWithinRadius(x, 1.0, closest, cell, id, subId, dist2, in));
      EXPECT_EQ(0, locator->IntersectWithLine(inside, x, 0.0, t, closest, pc, subId, id, cell));
      EXPECT_EQ(-1, id);
      double box[6] = { 0.0, 1.0, nan, 1.0, 0.0, 1.0 };
      locator->FindCellsWithinBounds(box, cells);
      EXPECT_EQ(0, cells->GetNumberOfIds());
      locator->FindCellsAlongLine(inside, x, 0.0, cells);
      EXPECT_EQ(0, cells->GetNumberOfIds());
      locator->FindCellsAlongPlane(inside, x, 0.0, cells);
      EXPECT_EQ(0, cells->GetNumberOfIds());
    }
  }
}

// CacheCellBounds: the bounds the locator caches are freed with it (LSan in the sanitizer
// suite sees the leak this used to be: 48 bytes per cell per destroyed locator).
TEST(MatrixTreeLocator, CachedCellBoundsAreUsedAndFreed)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::UNIT_CUBE, 500);
  for (int repetition = 0; repetition < 3; ++repetition)
  {
    vtkNew<vtkMatrixTreeLocator> locator;
    locator->CacheCellBoundsOn();
    locator->SetDataSet(mesh);
    locator->BuildLocator();
    double x[3] = { 0.3, 0.4, 0.5 };
    const vtkIdType c = locator->FindCell(x);
    ASSERT_GE(c, 0);
    EXPECT_TRUE(locator->InsideCellBounds(x, c));
  }
}

TEST(MatrixTreeLocator, StatisticsDescribeTheStructure)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 5000);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->BuildLocator();
  EXPECT_GT(locator->GetMemorySize(), 0);
  EXPECT_GT(locator->GetNumberOfNodes(), locator->GetNumberOfLeaves());
  EXPECT_GT(locator->GetTreeHeight(), 1);
  EXPECT_GT(locator->GetLastBuildTime(), 0.0);
  EXPECT_GT(locator->GetGeometryMemorySize(), 0);
  vtkNew<vtkPolyData> representation;
  locator->GenerateRepresentation(-1, representation);
  EXPECT_EQ(6 * locator->GetNumberOfLeaves(), representation->GetNumberOfCells());
  locator->GenerateRepresentation(0, representation);
  EXPECT_GT(representation->GetNumberOfCells(), 0);
  // Cells within bounds and along a plane: supersets checked against the cells' bounds.
  double box[6] = { 4.0, 6.0, 3.0, 5.0, 1.0, 3.0 };
  vtkNew<vtkIdList> cells;
  locator->FindCellsWithinBounds(box, cells);
  ASSERT_GT(cells->GetNumberOfIds(), 0);
  vtkIdType expected = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    double b[6];
    mesh->GetCellBounds(c, b);
    expected += b[1] >= box[0] && b[0] <= box[1] && b[3] >= box[2] && b[2] <= box[3] &&
      b[5] >= box[4] && b[4] <= box[5];
  }
  EXPECT_EQ(expected, cells->GetNumberOfIds());
  const double origin[3] = { 5.0, 4.0, 2.0 }, normal[3] = { 0.0, 0.0, 1.0 };
  locator->FindCellsAlongPlane(origin, normal, 0.0, cells);
  vtkIdType crossing = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    double b[6];
    mesh->GetCellBounds(c, b);
    crossing += b[4] <= 2.0 && b[5] >= 2.0;
  }
  EXPECT_EQ(crossing, cells->GetNumberOfIds());
}

//------------------------------------------------------------------------------
// First hits against an independent reference (a uniform grid walk, double watertight test):
// the same cells, the same distances, for every tree kind and backend. On the needles (triangles
// spanning the domain's length) the kd-trees split across them, into leaves of a fraction of the
// octree's items, and behind the boxes over a leaf's triangles (mtRayGroups, host and kernels)
// a ray tests few triangles in every tree, even in the octree's leaves of thousands.
TEST(MatrixTreeLocator, FirstHitsEqualAnIndependentGridWalk)
{
  for (int scene : { vtkMatrixTreeSurfaceSceneSource::SPHERE,
         vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, vtkMatrixTreeSurfaceSceneSource::NEEDLES })
  {
    vtkSmartPointer<vtkPolyData> surface = SurfaceScene(scene, 8000);
    const mt::test::RayReference reference(surface);
    double bounds[6];
    surface->GetBounds(bounds);
    const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    const double radius = 0.5 *
      std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
        (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
        (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    std::mt19937_64 rng(scene + 1);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    directions->SetNumberOfComponents(3);
    const int n = 4000;
    for (int r = 0; r < n; ++r)
    {
      double o[3], target[3];
      const double g[3] = { normal(rng), normal(rng), normal(rng) };
      const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      for (int a = 0; a < 3; ++a)
      {
        o[a] = center[a] + 1.5 * radius * g[a] / len;
        target[a] = center[a] + 0.5 * radius * unit(rng);
      }
      origins->InsertNextTuple(o);
      const double d[3] = { target[0] - o[0], target[1] - o[1], target[2] - o[2] };
      directions->InsertNextTuple(d);
    }
    double testsPerRay[3][2] = {}; // per kind, on the host and in the kernels
    double itemsPerLeaf[3] = {};
    ForEachKindAndBackend(surface,
      [&](vtkMatrixTreeLocator* locator, int kind, int backend)
      {
        locator->BuildLocator();
        vtkNew<vtkIdTypeArray> ids;
        vtkNew<vtkDoubleArray> t;
        locator->IntersectRays(origins, directions, 3.0, ids, t);
        testsPerRay[kind][backend == vtkMatrixTreeLocator::HOST ? 0 : 1] =
          static_cast<double>(locator->GetLastPrimitiveTests()) / n;
        itemsPerLeaf[kind] = static_cast<double>(locator->GetNumberOfLeafItems()) /
          static_cast<double>(locator->GetNumberOfLeaves());
        int wrong = 0, hits = 0;
        double worst = 0.0;
        for (int r = 0; r < n; ++r)
        {
          double o[3], d[3], tr;
          origins->GetTuple(r, o);
          directions->GetTuple(r, d);
          const vtkIdType expected = reference.FirstHit(o, d, 3.0, tr);
          wrong += expected != ids->GetValue(r);
          hits += expected >= 0;
          if (expected >= 0 && expected == ids->GetValue(r))
          {
            worst = std::max(worst, std::abs(tr - t->GetValue(r)));
          }
        }
        EXPECT_GT(hits, n / 40); // the needles are thin: most rays miss them
        EXPECT_EQ(0, wrong) << "scene " << scene << " tree " << kind << " backend " << backend;
        EXPECT_LT(worst, 1e-12 * radius); // ADAPTIVE: the hit's distance again in double
      });
    std::cout << "[ first hits ] scene " << scene
              << ": triangle tests per ray (host, kernels) and items per leaf, octree "
              << testsPerRay[0][0] << ", " << testsPerRay[0][1] << ", " << itemsPerLeaf[0]
              << "; kd-tree " << testsPerRay[1][0] << ", " << testsPerRay[1][1] << ", "
              << itemsPerLeaf[1] << "; general kd-tree " << testsPerRay[2][0] << ", "
              << testsPerRay[2][1] << ", " << itemsPerLeaf[2] << "\n";
    if (scene == vtkMatrixTreeSurfaceSceneSource::NEEDLES)
    {
      EXPECT_LT(itemsPerLeaf[1], itemsPerLeaf[0] / 10.0);
      EXPECT_LT(itemsPerLeaf[2], itemsPerLeaf[0] / 10.0);
      for (int kind = 0; kind < 3; ++kind)
      {
        EXPECT_LT(testsPerRay[kind][0], 2.0) << kind;
        EXPECT_LT(testsPerRay[kind][1], 2.0) << kind;
      }
    }
  }
}

// The needles scene (1e4 triangles), its exact ray reference, and an eye close by (as the
// benchmarks' pinhole camera sees it).
struct NeedlesCloseBy
{
  vtkSmartPointer<vtkPolyData> Surface =
    SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NEEDLES, 10000);
  const mt::test::RayReference Reference{ Surface };
  double Center[3];
  double Radius;
  double Eye[3];
  NeedlesCloseBy()
  {
    double b[6];
    this->Surface->GetBounds(b);
    for (int a = 0; a < 3; ++a)
    {
      this->Center[a] = 0.5 * (b[2 * a] + b[2 * a + 1]);
    }
    this->Radius = 0.5 * (b[1] - b[0]);
    const double offset[3] = { 3.0, 2.0, 2.5 };
    for (int a = 0; a < 3; ++a)
    {
      this->Eye[a] = this->Center[a] + offset[a] * this->Radius;
    }
  }
};

// A camera close to the needles (as the benchmarks' pinhole camera sees them: 1024^2 rays, this
// window of them): the side triangles are 100 long and 0.0025 wide, so in float their hits' t
// carry errors of a few percent and the near side's hit can come out behind the far side's. The
// certified float stage must see that (the t error bound) and decide those rays in double:
// ADAPTIVE gives the exact reference's first hits, while plain FLOAT32 gets some wrong.
TEST(MatrixTreeLocator, NeedlesSeenFromCloseByGetTheExactFirstHits)
{
  const NeedlesCloseBy scene;
  vtkPolyData* surface = scene.Surface;
  const mt::test::RayReference& reference = scene.Reference;
  const double* center = scene.Center;
  const double radius = scene.Radius;
  const double* eye = scene.Eye;
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  const int side = 1024;
  for (int j = 640; j < 768; ++j)
  {
    for (int i = 960; i < 1024; ++i)
    {
      const double u = (2.0 * (i + 0.5) / side - 1.0) * 1.2 * radius;
      const double v = (2.0 * (j + 0.5) / side - 1.0) * 1.2 * radius;
      const double target[3] = { center[0] + 0.6 * u, center[1] - 0.8 * u + 0.4 * v,
        center[2] - 0.7 * v };
      origins->InsertNextTuple(eye);
      const double d[3] = { 2.0 * (target[0] - eye[0]), 2.0 * (target[1] - eye[1]),
        2.0 * (target[2] - eye[2]) };
      directions->InsertNextTuple(d);
    }
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  std::vector<vtkIdType> expected(n);
  for (vtkIdType r = 0; r < n; ++r)
  {
    double t;
    expected[r] = reference.FirstHit(origins->GetTuple3(r), directions->GetTuple3(r), 1.0, t);
  }
  ForEachKindAndBackend(surface,
    [&](vtkMatrixTreeLocator* locator, int kind, int backend)
    {
      for (int precision : { vtkMatrixTreeLocator::ADAPTIVE, vtkMatrixTreeLocator::FLOAT32 })
      {
        locator->SetPrecision(precision);
        vtkNew<vtkIdTypeArray> ids;
        vtkNew<vtkDoubleArray> t;
        locator->IntersectRays(origins, directions, 1.0, ids, t);
        vtkIdType wrong = 0, hits = 0;
        for (vtkIdType r = 0; r < n; ++r)
        {
          wrong += ids->GetValue(r) != expected[r];
          hits += expected[r] >= 0;
        }
        EXPECT_GT(hits, n / 4);
        if (precision == vtkMatrixTreeLocator::ADAPTIVE)
        {
          EXPECT_EQ(0, wrong) << "tree " << kind << " backend " << backend;
        }
        else if (kind == vtkMatrixTreeLocator::OCTREE)
        {
          EXPECT_GT(wrong, 0) << "float32 alone is expected to misorder some hits here";
        }
        std::cout << "[ needles ] tree " << kind << " backend " << backend << " "
                  << locator->GetPrecisionAsString() << ": " << wrong << " of " << n
                  << " first hits differ from the exact reference, "
                  << locator->GetLastRedoneInDouble() << " redone in double\n";
      }
    });
}

// A shadow ray from a needle's side (BenchRays' shadow workload, ray 773318) to the light: it
// crosses the side of the needle beside it 2e-3 away. In float that triangle's det lies within
// its rounding (t came out 12.7 for 4e-4) and its edge functions within theirs of zero, so the
// test missed it; the certified stage took that for a clear miss, since the float t lay out of
// range. It was right before only because another near miss in the same leaf sent the ray to
// double, and the boxes over four triangles skipped that one. An unbounded t is a plane crossing
// that may lie in range: the near miss sends the ray to double, which finds the exact first hit.
// Rays aimed beside the long edges of a needle's side triangles (0.0025 wide, 100 long), from a
// hundredth of the width to either side down to a millionth, against the exact reference.
// - A hundredth or a three-hundredth: float cannot rule out the triangle beside the one it finds
//   hit, and the certified cast keeps the few triangles it could not rule out (mtRayHit's
//   candidates) for the certified double test, which decides nearly all these rays without
//   tracing them again.
// - A millionth: too close to the edge for float (mtRayHitNeedsDouble); traced again in double.
TEST(MatrixTreeLocator, RaysBesideANeedlesEdgesGetTheExactFirstHit)
{
  const NeedlesCloseBy scene;
  vtkPolyData* surface = scene.Surface;
  const double* eye = scene.Eye;
  for (const std::vector<double>& besides :
    { std::vector<double>{ -1e-2, -3e-3, 3e-3, 1e-2 }, std::vector<double>{ -1e-6, 1e-6 } })
  {
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    directions->SetNumberOfComponents(3);
    vtkNew<vtkIdList> points;
    for (vtkIdType cell = 0; cell < surface->GetNumberOfCells(); cell += 11)
    {
      surface->GetCellPoints(cell, points);
      double v[3][3];
      for (int k = 0; k < 3; ++k)
      {
        surface->GetPoint(points->GetId(k), v[k]);
      }
      // The longest edge (p, q) and the third vertex r.
      int longest = 0;
      double best = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        const double length = vtkMath::Distance2BetweenPoints(v[k], v[(k + 1) % 3]);
        if (length > best)
        {
          best = length;
          longest = k;
        }
      }
      if (best < 100.0) // a cap's triangle
      {
        continue;
      }
      const double* p = v[longest];
      const double* q = v[(longest + 1) % 3];
      const double* r = v[(longest + 2) % 3];
      for (double along : { 0.3, 0.5, 0.7 })
      {
        for (double beside : besides)
        {
          double target[3];
          for (int a = 0; a < 3; ++a)
          {
            const double m = p[a] + along * (q[a] - p[a]);
            target[a] = m + beside * (r[a] - m);
          }
          origins->InsertNextTuple(eye);
          const double d[3] = { 2.0 * (target[0] - eye[0]), 2.0 * (target[1] - eye[1]),
            2.0 * (target[2] - eye[2]) };
          directions->InsertNextTuple(d);
        }
      }
    }
    const vtkIdType n = origins->GetNumberOfTuples();
    ASSERT_GT(n, 1000);
    std::vector<vtkIdType> expected(n);
    vtkIdType hits = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      double t;
      expected[i] =
        scene.Reference.FirstHit(origins->GetTuple3(i), directions->GetTuple3(i), 1.0, t);
      hits += expected[i] >= 0;
    }
    EXPECT_EQ(n, hits); // every ray meets the needle (its near side, or the aimed edge)
    const bool nearEdge = besides[0] == -1e-6;
    ForEachKindAndBackend(surface,
      [&](vtkMatrixTreeLocator* locator, int kind, int backend)
      {
        vtkNew<vtkIdTypeArray> ids;
        vtkNew<vtkDoubleArray> t;
        locator->IntersectRays(origins, directions, 1.0, ids, t);
        vtkIdType wrong = 0;
        for (vtkIdType i = 0; i < n; ++i)
        {
          wrong += ids->GetValue(i) != expected[i];
        }
        EXPECT_EQ(0, wrong) << "tree " << kind << " backend " << backend;
        if (!nearEdge && backend == vtkMatrixTreeLocator::HOST)
        {
          // Traced again in double without the candidates: nearly all (as the kernels, which
          // keep none, still are).
          EXPECT_LT(locator->GetLastRedoneInDouble(), n / 10) << "tree " << kind;
        }
        std::cout << "[ needle edges ] " << (nearEdge ? "1e-6" : "1e-2 and 3e-3") << " tree "
                  << kind << " backend " << backend << ": " << wrong << " of " << n << " wrong, "
                  << locator->GetLastRedoneInDouble() << " redone in double\n";
      });
  }
}

namespace
{
// One ray's first hit (cell and t) and any hit, cast through the batch API.
struct OneRayAnswer
{
  vtkIdType FirstHit;
  double T;
  vtkIdType AnyHit;
};

OneRayAnswer CastOneRay(
  vtkMatrixTreeLocator* locator, const double org[3], const double dir[3], double tMax)
{
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  origins->InsertNextTuple(org);
  directions->InsertNextTuple(dir);
  vtkNew<vtkIdTypeArray> first, any;
  vtkNew<vtkDoubleArray> t;
  locator->IntersectRays(origins, directions, tMax, first, t);
  locator->IntersectRaysAny(origins, directions, tMax, any);
  return { first->GetValue(0), t->GetValue(0), any->GetValue(0) };
}
} // namespace

// A ray nearly in the plane of a triangle whose third vertex lies 1e-9 above the other two's
// plane y = 1: in local float coordinates (the domain is 1 high) the vertex and the ray's origin
// round into that plane, every edge function comes out 0, and the certified float test had
// taken that for a clear miss. The ray crosses the triangle's interior (decided in rationals in
// the test); ADAPTIVE must find it on every tree kind and backend, first hit and any hit.
TEST(MatrixTreeLocator, ARayThatFloatRoundsIntoATrianglesPlaneStillHitsIt)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double v[6][3] = { { 0, 1, 0 }, { 1, 1, 0 }, { 0, 1 + 1e-9, 1 }, // the triangle
    { 5, 0, 0 }, { 6, 0, 0 }, { 5, 0.5, 1 } }; // another, which makes the domain 1 high
  for (const auto& p : v)
  {
    points->InsertNextPoint(p);
  }
  vtkNew<vtkCellArray> cells;
  const vtkIdType ids[2][3] = { { 0, 1, 2 }, { 3, 4, 5 } };
  for (const auto& c : ids)
  {
    cells->InsertNextCell(3, c);
  }
  vtkNew<vtkPolyData> surface;
  surface->SetPoints(points);
  surface->SetPolys(cells);
  const double org[3] = { 0.2, 1 + 0.5e-9, -1 };
  const double dir[3] = { 0, 0, 1 };
  ASSERT_TRUE(mt::test::RationalRayCrossesTriangleInterior(org, dir, v[0], v[1], v[2], 10.0));
  ForEachKindAndBackend(surface,
    [&](vtkMatrixTreeLocator* locator, int kind, int backend)
    {
      const OneRayAnswer answer = CastOneRay(locator, org, dir, 10.0);
      EXPECT_EQ(0, answer.FirstHit) << "tree " << kind << " backend " << backend;
      EXPECT_NEAR(1.5, answer.T, 1e-6) << "tree " << kind << " backend " << backend;
      EXPECT_EQ(0, answer.AnyHit) << "tree " << kind << " backend " << backend;
    });
}

TEST(MatrixTreeLocator, AShadowRayFromANeedleFindsTheNeedleBesideIt)
{
  vtkSmartPointer<vtkPolyData> surface =
    SurfaceScene(vtkMatrixTreeSurfaceSceneSource::NEEDLES, 10000);
  const double org[3] = { 0x1.4b31f69add854p-1, 0x1.8674295dcddd3p-1, 0x1.461d4b710ef80p-4 };
  const double dir[3] = { -0x1.52cc7da6b7615p+1, 0x1.1e62f5a88c88bp+1, 0x1.f5cf15a477884p+1 };
  // Decided exactly: the first cell crossed, and where.
  vtkNew<vtkIdList> ids;
  auto crosses = [&](vtkIdType cell, double tMax)
  {
    surface->GetCellPoints(cell, ids);
    double v[3][3];
    for (int k = 0; k < 3; ++k)
    {
      surface->GetPoint(ids->GetId(k), v[k]);
    }
    return mt::test::RationalRayCrossesTriangleInterior(org, dir, v[0], v[1], v[2], tMax);
  };
  const vtkIdType blocker = 1380;
  ASSERT_TRUE(crosses(blocker, 4.12e-4));
  ASSERT_FALSE(crosses(blocker, 4.11e-4));
  for (vtkIdType cell = 0; cell < surface->GetNumberOfCells(); ++cell)
  {
    ASSERT_FALSE(cell != blocker && crosses(cell, 4.12e-4)) << "cell " << cell;
  }
  ForEachKindAndBackend(surface,
    [&](vtkMatrixTreeLocator* locator, int kind, int backend)
    {
      locator->SetPrecision(vtkMatrixTreeLocator::ADAPTIVE);
      const OneRayAnswer answer = CastOneRay(locator, org, dir, 1.0);
      EXPECT_EQ(blocker, answer.FirstHit) << "tree " << kind << " backend " << backend;
      EXPECT_NEAR(4.115e-4, answer.T, 1e-6) << "tree " << kind << " backend " << backend;
      EXPECT_GE(answer.AnyHit, 0) << "tree " << kind << " backend " << backend;
    });
}

// Occlusion: IntersectRaysAny finds a hit exactly where IntersectRays finds a first hit, and the
// cell it names is crossed by the ray within its range (decided exactly). The rays run from
// outside, and from points just off the surface along random directions (shadow rays), their
// lengths random (tMax is in units of the direction's length), so many end before a hit.
TEST(MatrixTreeLocator, AnyHitsOccludeExactlyWhereFirstHitsDo)
{
  for (int scene : { vtkMatrixTreeSurfaceSceneSource::SPHERE,
         vtkMatrixTreeSurfaceSceneSource::NON_CONVEX, vtkMatrixTreeSurfaceSceneSource::NEEDLES })
  {
    vtkSmartPointer<vtkPolyData> surface = SurfaceScene(scene, 8000);
    double bounds[6];
    surface->GetBounds(bounds);
    const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    const double radius = 0.5 * (bounds[1] - bounds[0]);
    std::mt19937_64 rng(scene + 7);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    vtkNew<vtkDoubleArray> origins, directions;
    origins->SetNumberOfComponents(3);
    directions->SetNumberOfComponents(3);
    vtkNew<vtkIdList> ids;
    const int n = 6000;
    for (int r = 0; r < n; ++r)
    {
      double o[3], d[3];
      const double g[3] = { normal(rng), normal(rng), normal(rng) };
      const double h[3] = { normal(rng), normal(rng), normal(rng) };
      const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      const double length = (0.1 + 3.0 * unit(rng)) * radius;
      if (r % 2 == 0)
      {
        // From outside toward a point inside the bounds.
        for (int a = 0; a < 3; ++a)
        {
          o[a] = center[a] + 2.0 * radius * g[a] / gl;
          d[a] = center[a] + 0.6 * radius * h[a] - o[a];
        }
      }
      else
      {
        // From just off a triangle's centroid, along a random direction.
        surface->GetCellPoints(
          static_cast<vtkIdType>((7919LL * r) % surface->GetNumberOfCells()), ids);
        double v[3][3];
        for (int k = 0; k < 3; ++k)
        {
          surface->GetPoint(ids->GetId(k), v[k]);
        }
        for (int a = 0; a < 3; ++a)
        {
          o[a] = (v[0][a] + v[1][a] + v[2][a]) / 3.0 + 1e-6 * radius * g[a] / gl;
          d[a] = h[a];
        }
      }
      const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int a = 0; a < 3; ++a)
      {
        d[a] *= length / dl;
      }
      origins->InsertNextTuple(o);
      directions->InsertNextTuple(d);
    }
    ForEachCertifiedLocator(surface,
      [&](vtkMatrixTreeLocator* locator, int backend, int kind, int precision)
      {
        vtkNew<vtkIdTypeArray> first, any;
        vtkNew<vtkDoubleArray> t;
        locator->IntersectRays(origins, directions, 1.0, first, t);
        const vtkIdType firstTests = locator->GetLastPrimitiveTests();
        locator->IntersectRaysAny(origins, directions, 1.0, any);
        const vtkIdType anyTests = locator->GetLastPrimitiveTests();
        ASSERT_EQ(n, any->GetNumberOfTuples());
        int disagree = 0, notCrossed = 0, hits = 0;
        for (int r = 0; r < n; ++r)
        {
          const vtkIdType c = any->GetValue(r);
          disagree += (c >= 0) != (first->GetValue(r) >= 0);
          if (c < 0)
          {
            continue;
          }
          ++hits;
          double o[3], d[3], v[3][3];
          origins->GetTuple(r, o);
          directions->GetTuple(r, d);
          surface->GetCellPoints(c, ids);
          for (int k = 0; k < 3; ++k)
          {
            surface->GetPoint(ids->GetId(k), v[k]);
          }
          notCrossed += !mt::test::RationalRayCrossesTriangleInterior(o, d, v[0], v[1], v[2], 1.0);
        }
        const std::string what = "scene " + std::to_string(scene) + ", backend " +
          std::to_string(backend) + ", tree " + std::to_string(kind) + ", precision " +
          std::to_string(precision);
        EXPECT_GT(hits, n / 20) << what;
        EXPECT_LT(hits, n) << what;
        EXPECT_EQ(0, disagree) << what;
        EXPECT_EQ(0, notCrossed) << what;
        EXPECT_LE(anyTests, firstTests) << what;
      });
  }
}

// A float32 ray passing a hair from a node's edge used to step back and forth between two
// nodes forever: rounding put its exit point just outside the node it left, on the side it
// came from. The exit point is now kept on the node's box (and every traversal has a step
// budget). The ray below (found by the benchmark on the sphere of 1e5 triangles) and the
// incoherent rays around it must finish and agree with the grid walk, on every tree kind.
TEST(MatrixTreeLocator, Float32RaysGrazingNodeEdgesTerminateAndAgree)
{
  vtkNew<vtkMatrixTreeSurfaceSceneSource> source;
  source->SetSceneToSphere();
  source->SetTargetNumberOfCells(100000);
  source->Update();
  vtkPolyData* surface = source->GetOutput();
  const mt::test::RayReference reference(surface);
  double bounds[6];
  surface->GetBounds(bounds);
  double center[3], radius = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    center[a] = 0.5 * (bounds[2 * a] + bounds[2 * a + 1]);
    radius += 0.25 * (bounds[2 * a + 1] - bounds[2 * a]) * (bounds[2 * a + 1] - bounds[2 * a]);
  }
  radius = std::sqrt(radius);
  vtkNew<vtkDoubleArray> origins, directions;
  origins->SetNumberOfComponents(3);
  directions->SetNumberOfComponents(3);
  const double grazingOrigin[3] = { -1.5399175305493051, -0.94282057882847004,
    -1.8679679263556919 };
  const double grazingDirection[3] = { 4.6162700934526884, 1.3995184401872121, 4.6473504797604077 };
  origins->InsertNextTuple(grazingOrigin);
  directions->InsertNextTuple(grazingDirection);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int r = 0; r < 30000; ++r)
  {
    const double g[3] = { normal(rng), normal(rng), normal(rng) };
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double o[3], d[3];
    for (int a = 0; a < 3; ++a)
    {
      o[a] = center[a] + 1.5 * radius * g[a] / len;
      d[a] = 2.0 * (center[a] + 0.5 * radius * unit(rng) - o[a]);
    }
    origins->InsertNextTuple(o);
    directions->InsertNextTuple(d);
  }
  const vtkIdType n = origins->GetNumberOfTuples();
  std::vector<vtkIdType> expected(n);
  std::vector<double> expectedT(n);
  for (vtkIdType r = 0; r < n; ++r)
  {
    expected[r] =
      reference.FirstHit(origins->GetTuple3(r), directions->GetTuple3(r), 1.0, expectedT[r]);
  }
  ASSERT_GE(expected[0], 0) << "the grazing ray hits the sphere";
  ForEachKindAndBackend(surface,
    [&](vtkMatrixTreeLocator* locator, int kind, int backend)
    {
      locator->SetPrecision(vtkMatrixTreeLocator::FLOAT32);
      vtkNew<vtkIdTypeArray> ids;
      vtkNew<vtkDoubleArray> t;
      locator->IntersectRays(origins, directions, 1.0, ids, t);
      int wrong = 0;
      for (vtkIdType r = 0; r < n; ++r)
      {
        // float32 distances: a different triangle at the same distance is a tie on an edge.
        const bool tie = expected[r] >= 0 && ids->GetValue(r) >= 0 &&
          std::abs(t->GetValue(r) - expectedT[r]) < 1e-5;
        wrong += expected[r] != ids->GetValue(r) && !tie;
      }
      EXPECT_EQ(expected[0], ids->GetValue(0)) << "kind " << kind << " backend " << backend;
      EXPECT_EQ(0, wrong) << "kind " << kind << " backend " << backend;
    });
}

//------------------------------------------------------------------------------
namespace
{
// A structured grid of n^3 voxels split into tetrahedra by vtkDataSetTriangleFilter, as users
// get it from image data: the image spans [0, n] with spacing 1, so for n = 16 the domain's
// cells are powers of two on the same integers and the tetrahedra's faces lie on node planes;
// `shifted` scales it by 1.37 and moves it off them.
vtkSmartPointer<vtkTransform> GridTransform(bool shifted)
{
  vtkNew<vtkTransform> transform;
  if (shifted)
  {
    transform->Translate(0.123, 0.456, 0.789);
    transform->Scale(1.37, 1.37, 1.37);
  }
  return transform;
}

vtkSmartPointer<vtkUnstructuredGrid> TetrahedralizedGrid(int n, bool shifted)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n + 1, n + 1, n + 1);
  vtkNew<vtkTransformFilter> move;
  move->SetTransform(GridTransform(shifted));
  move->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  move->SetInputData(image);
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize;
  tetrahedralize->SetInputConnection(move->GetOutputPort());
  tetrahedralize->Update();
  return tetrahedralize->GetOutput();
}

// The grid's vertices, edge midpoints, face centers and voxel centers (the points a probe of the
// same grid asks for: on node planes when the grid is aligned), and random points.
std::vector<double> GridPoints(int n, bool shifted, int randomCount)
{
  vtkSmartPointer<vtkTransform> transform = GridTransform(shifted);
  std::vector<double> points;
  for (int z = 0; z <= 2 * n; ++z)
  {
    for (int y = 0; y <= 2 * n; ++y)
    {
      for (int x = 0; x <= 2 * n; ++x)
      {
        if ((x + 3 * y + 7 * z) % 5 == 0) // a fifth of them, every kind
        {
          double p[3] = { 0.5 * x, 0.5 * y, 0.5 * z };
          transform->TransformPoint(p, p);
          points.insert(points.end(), p, p + 3);
        }
      }
    }
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-0.05, 1.05);
  for (int i = 0; i < randomCount; ++i)
  {
    double p[3] = { n * unit(rng), n * unit(rng), n * unit(rng) };
    transform->TransformPoint(p, p);
    points.insert(points.end(), p, p + 3);
  }
  return points;
}
} // namespace

TEST(MatrixTreeLocator, TetrahedralizedGridsOnAndOffNodePlanesAreExactAndLean)
{
  const int n = 16;
  double itemsPerCell[2] = { 0.0, 0.0 };
  for (bool shifted : { false, true })
  {
    auto mesh = TetrahedralizedGrid(n, shifted);
    ASSERT_EQ(5 * n * n * n, mesh->GetNumberOfCells());
    const ExactReference reference(mesh);
    const std::vector<double> points = GridPoints(n, shifted, 5000);
    const vtkIdType count = static_cast<vtkIdType>(points.size() / 3);
    std::vector<vtkIdType> expected(count);
    for (vtkIdType i = 0; i < count; ++i)
    {
      expected[i] = reference.Locate(&points[3 * i]);
    }
    auto array = AsArray(points);
    for (int backend : { vtkMatrixTreeLocator::HOST, vtkMatrixTreeLocator::OPENCL })
    {
      vtkNew<mt::test::ErrorRecorder> errors;
      vtkNew<vtkMatrixTreeLocator> locator;
      errors->Watch(locator);
      locator->SetDataSet(mesh);
      locator->SetBackend(backend);
      locator->BuildLocator();
      ASSERT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
      vtkNew<vtkIdTypeArray> ids;
      locator->FindCellsForPoints(array, ids);
      vtkIdType wrong = 0;
      for (vtkIdType i = 0; i < count; ++i)
      {
        wrong += ids->GetValue(i) != expected[i];
      }
      EXPECT_EQ(0, wrong) << (shifted ? "shifted " : "aligned ") << locator->GetLastBackendUsed();
      vtkNew<vtkGenericCell> cell;
      vtkIdType singleWrong = 0;
      for (vtkIdType i = 0; i < count; i += 7)
      {
        double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] }, pc[3], w[4];
        singleWrong += locator->FindCell(x, 0.0, cell, pc, w) != expected[i];
      }
      EXPECT_EQ(0, singleWrong) << (shifted ? "shifted" : "aligned");
      itemsPerCell[shifted] = static_cast<double>(locator->GetNumberOfLeafItems()) /
        static_cast<double>(mesh->GetNumberOfCells());
    }
  }
  std::printf(
    "leaf items per cell: aligned %.2f, shifted %.2f\n", itemsPerCell[0], itemsPerCell[1]);
  // A tetrahedron that only touches a node's face is not listed there: the aligned grid, whose
  // faces all lie on node planes, is listed no more often than the shifted one (with a margin
  // around every box it was listed four times as often).
  EXPECT_LT(itemsPerCell[0], 1.5 * itemsPerCell[1]);
}

TEST(MatrixTreeLocator, ADeformingMeshRebuildsInTheSameArraysAndStaysExact)
{
  auto mesh = TetScene(vtkMatrixTreeTetSceneSource::CHANNEL, 20000);
  vtkNew<vtkPoints> rest;
  rest->DeepCopy(mesh->GetPoints());
  double bounds[6];
  mesh->GetBounds(bounds);
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(mesh);
  locator->SetBackendToHost();
  locator->BuildLocator();
  EXPECT_GT(locator->GetLastBuildAllocations(), 0);
  for (int frame = 1; frame <= 3; ++frame)
  {
    // Every point moves, the bounding box stays (the motion along an axis vanishes on it).
    for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
    {
      double p[3];
      rest->GetPoint(i, p);
      double q[3];
      for (int a = 0; a < 3; ++a)
      {
        const double size = bounds[2 * a + 1] - bounds[2 * a];
        const double t = (p[a] - bounds[2 * a]) / size;
        q[a] = p[a] + 1e-3 * size * std::sin(3.14159265358979 * t) * std::sin(0.7 * frame + a);
      }
      mesh->GetPoints()->SetPoint(i, q);
    }
    mesh->GetPoints()->Modified();
    locator->BuildLocator();
    EXPECT_EQ(0, locator->GetLastBuildAllocations()) << "frame " << frame;
    const ExactReference reference(mesh);
    const std::vector<double> points = HardPoints(mesh, 2000, 30 + frame);
    const vtkIdType count = static_cast<vtkIdType>(points.size() / 3);
    vtkNew<vtkIdTypeArray> ids;
    locator->FindCellsForPoints(AsArray(points), ids);
    vtkIdType wrong = 0;
    for (vtkIdType i = 0; i < count; ++i)
    {
      wrong += ids->GetValue(i) != reference.Locate(&points[3 * i]);
    }
    EXPECT_EQ(0, wrong) << "frame " << frame;
  }
}
