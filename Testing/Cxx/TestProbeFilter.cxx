// vtkMatrixTreeProbeFilter against a linear field (to rounding), against vtkProbeFilter
// (wherever its chosen cell really holds the point) and the channel's analytic field, on the
// channel and on a far-offset copy; composite sources; the pipeline rebuilds the locator only
// when the source changes; clear errors. vtkMatrixTreeRepresentation's boxes and counts.
#include "mtExactReference.h"
#include "mtTestSupport.h"

#include "vtkCallbackCommand.h"
#include "vtkCellLocatorInterpolatedVelocityField.h"
#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkMatrixTreeRepresentation.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkStaticCellLocator.h"
#include "vtkStreamTracer.h"
#include "vtkStringOutputWindow.h"
#include "vtkTrivialProducer.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
vtkSmartPointer<vtkUnstructuredGrid> Channel(vtkIdType cells, bool far = false)
{
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetSceneToChannel();
  source->SetTargetNumberOfCells(cells);
  source->SetFarFromOrigin(far);
  source->Update();
  return source->GetOutput();
}

// A linear field f(x) = c + g . x on the grid's points (double), and an integer copy.
void AddLinearField(vtkUnstructuredGrid* grid, const double c, const double g[3])
{
  vtkNew<vtkDoubleArray> f;
  f->SetName("linear");
  vtkNew<vtkDoubleArray> v;
  v->SetName("linearVector");
  v->SetNumberOfComponents(3);
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    const double* x = grid->GetPoint(p);
    const double value = c + g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
    f->InsertNextValue(value);
    v->InsertNextTuple3(value, -value, 2.0 * value);
  }
  grid->GetPointData()->AddArray(f);
  grid->GetPointData()->AddArray(v);
  vtkNew<vtkIntArray> cellIndex;
  cellIndex->SetName("cellIndex");
  for (vtkIdType k = 0; k < grid->GetNumberOfCells(); ++k)
  {
    cellIndex->InsertNextValue(static_cast<int>(k));
  }
  grid->GetCellData()->AddArray(cellIndex);
}

vtkSmartPointer<vtkPolyData> RandomCloud(
  vtkDataSet* grid, vtkIdType n, unsigned seed, double grow = 0.02)
{
  double b[6];
  grid->GetBounds(b);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-grow, 1.0 + grow);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->InsertNextPoint(b[0] + unit(rng) * (b[1] - b[0]), b[2] + unit(rng) * (b[3] - b[2]),
      b[4] + unit(rng) * (b[5] - b[4]));
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}
} // namespace

TEST(ProbeFilter, ReproducesALinearFieldToRoundingNearAndFar)
{
  for (bool far : { false, true })
  {
    auto grid = Channel(40000, far);
    double b[6];
    grid->GetBounds(b);
    const double g[3] = { 0.7, -1.3, 2.1 };
    const double c = far ? -1.0e6 : 3.0;
    AddLinearField(grid, c, g);
    auto cloud = RandomCloud(grid, 100000, 1);
    vtkNew<vtkMatrixTreeProbeFilter> probe;
    probe->SetInputData(cloud);
    probe->SetSourceData(grid);
    probe->OutputCellIdsOn();
    probe->Update();
    vtkDataSet* out = probe->GetOutput();
    ASSERT_EQ(cloud->GetNumberOfPoints(), out->GetNumberOfPoints());
    vtkDataArray* f = out->GetPointData()->GetArray("linear");
    vtkDataArray* v = out->GetPointData()->GetArray("linearVector");
    vtkDataArray* mask = out->GetPointData()->GetArray("vtkValidPointMask");
    vtkDataArray* cellIds = out->GetPointData()->GetArray("vtkCellId");
    vtkDataArray* cellIndex = out->GetPointData()->GetArray("cellIndex");
    ASSERT_TRUE(f && v && mask && cellIds && cellIndex);
    EXPECT_TRUE(vtkCharArray::SafeDownCast(mask) != nullptr);
    EXPECT_TRUE(vtkIntArray::SafeDownCast(cellIndex) != nullptr) << "cell arrays keep their type";
    const mt::test::ExactPointReference reference(grid);
    // Scale of the field's values for the relative error (the far copy: values ~1e6).
    const double scale = std::abs(c) + std::abs(g[0]) * std::max(std::abs(b[0]), std::abs(b[1])) +
      std::abs(g[1]) * std::max(std::abs(b[2]), std::abs(b[3])) +
      std::abs(g[2]) * std::max(std::abs(b[4]), std::abs(b[5]));
    double worst = 0.0;
    vtkIdType inside = 0, wrongMask = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const double* x = cloud->GetPoint(i);
      const bool expectedInside = reference.Locate(x) >= 0;
      const bool valid = mask->GetComponent(i, 0) != 0;
      wrongMask += valid != expectedInside;
      if (!valid)
      {
        EXPECT_EQ(0.0, f->GetComponent(i, 0));
        EXPECT_EQ(-1, cellIds->GetComponent(i, 0));
        continue;
      }
      ++inside;
      const double exact = c + g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
      worst = std::max(worst, std::abs(f->GetComponent(i, 0) - exact) / scale);
      worst = std::max(worst, std::abs(v->GetComponent(i, 2) - 2.0 * exact) / (2.0 * scale));
      EXPECT_EQ(cellIds->GetComponent(i, 0), cellIndex->GetComponent(i, 0));
      EXPECT_TRUE(reference.Contains(static_cast<vtkIdType>(cellIds->GetComponent(i, 0)), x));
    }
    EXPECT_GT(inside, 80000);
    EXPECT_EQ(0, wrongMask) << (far ? "far" : "near");
    EXPECT_LT(worst, 1e-12) << (far ? "far" : "near");
    EXPECT_EQ(inside, probe->GetValidPoints()->GetNumberOfTuples());
    std::printf("[ figures  ] %s: %lld of 100000 inside, worst relative error %.3g\n",
      far ? "far" : "near", static_cast<long long>(inside), worst);
  }
}

TEST(ProbeFilter, AgreesWithVtkProbeFilterWhereItsCellHoldsThePoint)
{
  for (bool far : { false, true })
  {
    auto grid = Channel(30000, far);
    // vtkProbeFilter copies the source's cell data of the cell it interpolated in: this array
    // names that cell exactly.
    vtkNew<vtkIntArray> usedCell;
    usedCell->SetName("usedCell");
    for (vtkIdType k = 0; k < grid->GetNumberOfCells(); ++k)
    {
      usedCell->InsertNextValue(static_cast<int>(k));
    }
    grid->GetCellData()->AddArray(usedCell);
    const mt::test::ExactPointReference reference(grid);
    auto cloud = RandomCloud(grid, 40000, 2);
    vtkNew<vtkMatrixTreeProbeFilter> ours;
    ours->SetInputData(cloud);
    ours->SetSourceData(grid);
    ours->Update();
    // VTK's probe with a vtkStaticCellLocator prototype (its tolerance accepts cells up to ~1e-3
    // outside, parametrically).
    vtkNew<vtkStaticCellLocator> prototype;
    vtkNew<vtkProbeFilter> theirs;
    theirs->SetInputData(cloud);
    theirs->SetSourceData(grid);
    theirs->SetCellLocatorPrototype(prototype);
    theirs->Update();
    vtkDataArray* a = ours->GetOutput()->GetPointData()->GetArray("pressure");
    vtkDataArray* b = theirs->GetOutput()->GetPointData()->GetArray("pressure");
    vtkDataArray* ma = ours->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
    vtkDataArray* mb = theirs->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
    vtkDataArray* theirCells = theirs->GetOutput()->GetPointData()->GetArray("usedCell");
    ASSERT_TRUE(theirCells);
    ASSERT_TRUE(a && b && ma && mb);
    double range[2];
    grid->GetPointData()->GetArray("pressure")->GetRange(range);
    const double scale = std::max(std::abs(range[0]), std::abs(range[1]));
    vtkIdType compared = 0, disagree = 0, theirCellOutside = 0, theirMissed = 0;
    double worst = 0.0;
    for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
    {
      double x[3];
      cloud->GetPoint(i, x);
      if (!mb->GetComponent(i, 0))
      {
        theirMissed += ma->GetComponent(i, 0) != 0;
        continue;
      }
      const auto theirCell = static_cast<vtkIdType>(theirCells->GetComponent(i, 0));
      if (!reference.Contains(theirCell, x))
      {
        ++theirCellOutside; // interpolated in a cell that does not hold the point
        continue;
      }
      ASSERT_TRUE(ma->GetComponent(i, 0)) << "a point inside a cell that we call outside";
      ++compared;
      const double difference = std::abs(a->GetComponent(i, 0) - b->GetComponent(i, 0)) / scale;
      worst = std::max(worst, difference);
      disagree += difference > 1e-12;
    }
    EXPECT_GT(compared, 30000);
    EXPECT_EQ(0, disagree) << (far ? "far" : "near");
    std::printf(
      "[ figures  ] %s: %lld compared, worst relative difference %.3g; vtkProbeFilter used a "
      "cell not holding the point for %lld, missed %lld points we found\n",
      far ? "far" : "near", static_cast<long long>(compared), worst,
      static_cast<long long>(theirCellOutside), static_cast<long long>(theirMissed));
  }
}

TEST(ProbeFilter, ReproducesTheChannelsAnalyticFieldToInterpolationAccuracy)
{
  // The scene's velocity is the analytic field sampled at the points: probing reproduces it to
  // the linear interpolation error, which shrinks as the mesh is refined.
  double previous = VTK_DOUBLE_MAX;
  for (vtkIdType cells : { 20000, 160000 })
  {
    auto grid = Channel(cells);
    auto cloud = RandomCloud(grid, 50000, 3, 0.0);
    vtkNew<vtkMatrixTreeProbeFilter> probe;
    probe->SetInputData(cloud);
    probe->SetSourceData(grid);
    probe->Update();
    vtkDataArray* velocity = probe->GetOutput()->GetPointData()->GetArray("velocity");
    vtkDataArray* mask = probe->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
    ASSERT_TRUE(velocity && mask);
    double sum2 = 0.0;
    vtkIdType inside = 0;
    for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
    {
      if (!mask->GetComponent(i, 0))
      {
        continue;
      }
      ++inside;
      double x[3], exact[3];
      cloud->GetPoint(i, x);
      vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(x, exact);
      for (int a = 0; a < 3; ++a)
      {
        const double e = velocity->GetComponent(i, a) - exact[a];
        sum2 += e * e;
      }
    }
    const double rms = std::sqrt(sum2 / (3.0 * inside));
    std::printf("[ figures  ] %lld cells: RMS velocity error %.4g\n",
      static_cast<long long>(grid->GetNumberOfCells()), rms);
    EXPECT_LT(rms, 0.05);
    EXPECT_LT(rms, previous);
    previous = rms;
  }
}

TEST(ProbeFilter, ReproducesTheAnalyticFieldOnTheFarCopyAsNearTheOrigin)
{
  // The far copy is the near mesh scaled and translated (same points, same order): the same
  // probe points mapped there interpolate the same analytic field with the same error, up to
  // the rounding of coordinates near 1e6 (relative 1e-10 / 1e-3 = 1e-7 in the weights).
  auto nearGrid = Channel(20000);
  auto farGrid = Channel(20000, true);
  ASSERT_EQ(nearGrid->GetNumberOfPoints(), farGrid->GetNumberOfPoints());
  double nb[6], fb[6];
  nearGrid->GetBounds(nb);
  farGrid->GetBounds(fb);
  const double scale = (fb[1] - fb[0]) / (nb[1] - nb[0]);
  auto nearCloud = RandomCloud(nearGrid, 50000, 4, 0.0);
  vtkNew<vtkPoints> farPoints;
  farPoints->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < nearCloud->GetNumberOfPoints(); ++i)
  {
    const double* x = nearCloud->GetPoint(i);
    farPoints->InsertNextPoint(fb[0] + (x[0] - nb[0]) * scale, fb[2] + (x[1] - nb[2]) * scale,
      fb[4] + (x[2] - nb[4]) * scale);
  }
  vtkNew<vtkPolyData> farCloud;
  farCloud->SetPoints(farPoints);
  vtkNew<vtkMatrixTreeProbeFilter> nearProbe, farProbe;
  nearProbe->SetInputData(nearCloud);
  nearProbe->SetSourceData(nearGrid);
  nearProbe->Update();
  farProbe->SetInputData(farCloud);
  farProbe->SetSourceData(farGrid);
  farProbe->Update();
  vtkDataArray* nv = nearProbe->GetOutput()->GetPointData()->GetArray("velocity");
  vtkDataArray* fv = farProbe->GetOutput()->GetPointData()->GetArray("velocity");
  vtkDataArray* nm = nearProbe->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
  vtkDataArray* fm = farProbe->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
  ASSERT_TRUE(nv && fv && nm && fm);
  double nearSum2 = 0.0, farSum2 = 0.0;
  vtkIdType both = 0, onlyOne = 0;
  for (vtkIdType i = 0; i < nearCloud->GetNumberOfPoints(); ++i)
  {
    const bool inNear = nm->GetComponent(i, 0) != 0, inFar = fm->GetComponent(i, 0) != 0;
    onlyOne += inNear != inFar;
    if (!inNear || !inFar)
    {
      continue;
    }
    ++both;
    double exact[3];
    vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(nearCloud->GetPoint(i), exact);
    for (int a = 0; a < 3; ++a)
    {
      nearSum2 += std::pow(nv->GetComponent(i, a) - exact[a], 2);
      farSum2 += std::pow(fv->GetComponent(i, a) - exact[a], 2);
    }
  }
  const double nearRms = std::sqrt(nearSum2 / (3.0 * both));
  const double farRms = std::sqrt(farSum2 / (3.0 * both));
  std::printf("[ figures  ] RMS velocity error near %.6g, far %.6g over %lld points (%lld inside "
              "only one of the two, on the boundary)\n",
    nearRms, farRms, static_cast<long long>(both), static_cast<long long>(onlyOne));
  EXPECT_GT(both, 40000);
  EXPECT_LT(onlyOne, 50);
  EXPECT_LT(farRms, 0.05);
  EXPECT_NEAR(farRms, nearRms, 1e-3 * nearRms);
}

TEST(ProbeFilter, CompositeSourcesAndPassedArrays)
{
  // Two halves of the channel as blocks: every point finds the block that holds it.
  auto grid = Channel(20000);
  double b[6];
  grid->GetBounds(b);
  const double mid = 0.5 * (b[0] + b[1]);
  vtkNew<vtkUnstructuredGrid> left, right;
  for (vtkUnstructuredGrid* half : { left.Get(), right.Get() })
  {
    half->SetPoints(grid->GetPoints());
    half->GetPointData()->ShallowCopy(grid->GetPointData());
    half->Allocate(grid->GetNumberOfCells());
  }
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    double cb[6];
    grid->GetCellBounds(c, cb);
    vtkIdType n;
    const vtkIdType* pts;
    grid->GetCellPoints(c, n, pts);
    (0.5 * (cb[0] + cb[1]) < mid ? left.Get() : right.Get())->InsertNextCell(VTK_TETRA, n, pts);
  }
  auto cloud = RandomCloud(grid, 20000, 4);
  vtkNew<vtkFloatArray> own;
  own->SetName("own");
  own->SetNumberOfTuples(cloud->GetNumberOfPoints());
  own->Fill(7.0f);
  cloud->GetPointData()->AddArray(own);

  vtkNew<vtkMatrixTreeProbeFilter> whole;
  whole->SetInputData(cloud);
  whole->SetSourceData(grid);
  whole->Update();
  for (int kind = 0; kind < 2; ++kind)
  {
    vtkSmartPointer<vtkDataObject> composite;
    if (kind == 0)
    {
      auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
      mb->SetBlock(0, left);
      mb->SetBlock(1, right);
      composite = mb;
    }
    else
    {
      auto pds = vtkSmartPointer<vtkPartitionedDataSet>::New();
      pds->SetPartition(0, left);
      pds->SetPartition(1, right);
      composite = pds;
    }
    vtkNew<vtkMatrixTreeProbeFilter> probe;
    probe->SetInputData(cloud);
    probe->SetSourceData(composite);
    probe->PassPointArraysOn();
    probe->OutputCellIdsOn();
    probe->Update();
    vtkPointData* pd = probe->GetOutput()->GetPointData();
    ASSERT_TRUE(pd->GetArray("own")) << "the input's own array is passed";
    ASSERT_TRUE(pd->GetArray("vtkBlockId"));
    vtkDataArray* a = pd->GetArray("pressure");
    vtkDataArray* w = whole->GetOutput()->GetPointData()->GetArray("pressure");
    vtkDataArray* ma = pd->GetArray("vtkValidPointMask");
    vtkDataArray* mw = whole->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
    vtkIdType differ = 0, bothBlocks[2] = { 0, 0 };
    for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
    {
      differ += ma->GetComponent(i, 0) != mw->GetComponent(i, 0);
      if (ma->GetComponent(i, 0))
      {
        differ += std::abs(a->GetComponent(i, 0) - w->GetComponent(i, 0)) > 1e-12;
        ++bothBlocks[static_cast<int>(pd->GetArray("vtkBlockId")->GetComponent(i, 0))];
      }
    }
    EXPECT_EQ(0, differ) << (kind == 0 ? "multiblock" : "partitioned");
    EXPECT_GT(bothBlocks[0], 1000);
    EXPECT_GT(bothBlocks[1], 1000);
  }
}

TEST(ProbeFilter, PipelineReusesTheLocatorWhenOnlyTheInputChanges)
{
  auto grid = Channel(20000);
  vtkNew<vtkTrivialProducer> sourceProducer;
  sourceProducer->SetOutput(grid);
  auto cloud = RandomCloud(grid, 5000, 5);
  vtkNew<vtkTrivialProducer> inputProducer;
  inputProducer->SetOutput(cloud);
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  probe->SetInputConnection(inputProducer->GetOutputPort());
  probe->SetSourceConnection(sourceProducer->GetOutputPort());
  probe->Update();
  EXPECT_EQ(1, probe->GetNumberOfLocatorBuilds());
  // Move the probe points: the filter re-executes, the locator stays.
  vtkPoints* points = cloud->GetPoints();
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    x[0] += 0.01;
    points->SetPoint(i, x);
  }
  points->Modified();
  cloud->Modified();
  const vtkMTimeType before = probe->GetOutput()->GetMTime();
  probe->Update();
  EXPECT_GT(probe->GetOutput()->GetMTime(), before) << "the filter re-executed";
  EXPECT_EQ(1, probe->GetNumberOfLocatorBuilds());
  EXPECT_EQ(0.0, probe->GetLastBuildSeconds());
  // Change the source: the locator is rebuilt.
  grid->GetPoints()->Modified();
  grid->Modified();
  probe->Update();
  EXPECT_EQ(2, probe->GetNumberOfLocatorBuilds());
  // An image as the input (not a point set) works too.
  vtkNew<vtkImageData> image;
  double b[6];
  grid->GetBounds(b);
  image->SetDimensions(20, 10, 5);
  image->SetOrigin(b[0], b[2], b[4]);
  image->SetSpacing((b[1] - b[0]) / 19, (b[3] - b[2]) / 9, (b[5] - b[4]) / 4);
  probe->SetInputData(image);
  probe->Update();
  EXPECT_TRUE(vtkImageData::SafeDownCast(probe->GetOutput()) != nullptr);
  EXPECT_EQ(1000, probe->GetOutput()->GetNumberOfPoints());
  EXPECT_EQ(2, probe->GetNumberOfLocatorBuilds());
}

// The locators the filters build take the prototype's settings; a change of them is a change of
// the filter: it re-executes, and rebuilds only when the structure's settings changed.
TEST(ProbeFilter, LocatorPrototypeSettingsReachTheLocatorsItBuilds)
{
  auto grid = Channel(20000);
  auto cloud = RandomCloud(grid, 5000, 7);
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->OutputCellIdsOn();
  probe->Update();
  ASSERT_EQ(1, probe->GetNumberOfLocatorBuilds());
  vtkNew<vtkIdTypeArray> octreeIds;
  octreeIds->DeepCopy(probe->GetOutput()->GetPointData()->GetArray("vtkCellId"));
  // A query setting: re-executes, no rebuild.
  const vtkMTimeType before = probe->GetOutput()->GetMTime();
  probe->GetLocatorPrototype()->SetChunkSize(4096);
  probe->Update();
  EXPECT_GT(probe->GetOutput()->GetMTime(), before) << "the filter re-executed";
  EXPECT_EQ(1, probe->GetNumberOfLocatorBuilds());
  // A structure setting: rebuilt; the same answers (every tree gives the exact cells).
  probe->GetLocatorPrototype()->SetTreeTypeToGeneralKdTree();
  probe->GetLocatorPrototype()->SetLeafBudget(16);
  probe->Update();
  EXPECT_EQ(2, probe->GetNumberOfLocatorBuilds());
  vtkDataArray* ids = probe->GetOutput()->GetPointData()->GetArray("vtkCellId");
  vtkIdType differ = 0;
  for (vtkIdType i = 0; i < ids->GetNumberOfTuples(); ++i)
  {
    differ += ids->GetTuple1(i) != octreeIds->GetTuple1(i);
  }
  EXPECT_EQ(0, differ);
  // A prototype of one's own; null restores a default one.
  vtkNew<vtkMatrixTreeLocator> mine;
  mine->SetTreeTypeToKdTree();
  probe->SetLocatorPrototype(mine);
  EXPECT_EQ(mine.Get(), probe->GetLocatorPrototype());
  probe->Update();
  EXPECT_EQ(3, probe->GetNumberOfLocatorBuilds());
  probe->SetLocatorPrototype(nullptr);
  ASSERT_NE(nullptr, probe->GetLocatorPrototype());
  EXPECT_EQ(vtkMatrixTreeLocator::OCTREE, probe->GetLocatorPrototype()->GetTreeType());

  // The tree representation the same way.
  vtkNew<vtkMatrixTreeRepresentation> representation;
  representation->SetInputData(grid);
  representation->GetLocatorPrototype()->SetTreeTypeToKdTree();
  representation->GetLocatorPrototype()->SetMaxHeight(3);
  representation->Update();
  EXPECT_EQ(vtkMatrixTreeLocator::KD_TREE, representation->GetLocator()->GetTreeType());
  EXPECT_LE(representation->GetTreeHeight(), 3);
  EXPECT_STREQ("kd-tree", representation->GetLocator()->GetTreeTypeAsString());
}

TEST(ProbeFilter, LocationOnlyGivesCellIdsAndParametricCoordinates)
{
  auto grid = Channel(5000);
  auto cloud = RandomCloud(grid, 5000, 9);
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->ProbeArraysOff();
  probe->OutputCellIdsOn();
  probe->OutputParametricCoordinatesOn();
  probe->Update();
  vtkPointData* out = probe->GetOutput()->GetPointData();
  // No source array: the mask, the cell ids, the parametric coordinates.
  ASSERT_EQ(3, out->GetNumberOfArrays());
  auto* cells = vtkIdTypeArray::SafeDownCast(out->GetArray("vtkCellId"));
  auto* parametric = vtkDoubleArray::SafeDownCast(out->GetArray("vtkParametricCoordinates"));
  ASSERT_TRUE(cells && parametric && out->GetArray("vtkValidPointMask"));
  // The locator's own answers, to the bit.
  vtkNew<vtkMatrixTreeLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  vtkNew<vtkIdTypeArray> expectedCells;
  vtkNew<vtkDoubleArray> expectedParametric;
  locator->FindCellsForPoints(cloud->GetPoints()->GetData(), expectedCells, expectedParametric);
  vtkIdType inside = 0;
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(expectedCells->GetValue(i), cells->GetValue(i));
    if (cells->GetValue(i) < 0)
    {
      continue;
    }
    ++inside;
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_EQ(expectedParametric->GetComponent(i, c), parametric->GetComponent(i, c));
    }
  }
  EXPECT_GT(inside, 4000);
}

TEST(ProbeFilter, AFewDegenerateCellsWarnOnceAndTheRestAnswers)
{
  auto clean = Channel(20000);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->DeepCopy(clean);
  // Three flat tetrahedra (a repeated point; four coplanar points) appended to the mesh.
  vtkIdType n;
  const vtkIdType* pts;
  grid->GetCellPoints(10, n, pts);
  const vtkIdType repeated[4] = { pts[0], pts[0], pts[1], pts[2] };
  const vtkIdType twice[4] = { pts[1], pts[2], pts[3], pts[3] };
  grid->InsertNextCell(VTK_TETRA, 4, repeated);
  grid->InsertNextCell(VTK_TETRA, 4, twice);
  grid->InsertNextCell(VTK_TETRA, 4, repeated);
  auto cloud = RandomCloud(clean, 20000, 11);
  vtkNew<vtkStringOutputWindow> messages;
  vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
  vtkOutputWindow::SetInstance(messages);
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->OutputCellIdsOn();
  probe->Update();
  cloud->Modified(); // a second update reuses the locator: no second warning
  probe->Update();
  vtkOutputWindow::SetInstance(previous);
  const std::string text = messages->GetOutput();
  std::size_t warnings = 0;
  for (std::size_t at = text.find("Skipped 3 of"); at != std::string::npos;
       at = text.find("Skipped 3 of", at + 1))
  {
    ++warnings;
  }
  EXPECT_EQ(1u, warnings) << text;
  EXPECT_EQ(std::string::npos, text.find("ERROR")) << text;
  EXPECT_EQ(0u, probe->GetErrorCode());
  // The answers of the clean mesh, bit for bit: the flat cells are never returned.
  vtkNew<vtkMatrixTreeProbeFilter> reference;
  reference->SetInputData(cloud);
  reference->SetSourceData(clean);
  reference->OutputCellIdsOn();
  reference->Update();
  for (const char* name : { "vtkValidPointMask", "vtkCellId", "pressure", "velocity" })
  {
    vtkDataArray* a = probe->GetOutput()->GetPointData()->GetArray(name);
    vtkDataArray* b = reference->GetOutput()->GetPointData()->GetArray(name);
    ASSERT_TRUE(a && b) << name;
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    {
      ASSERT_EQ(a->GetComponent(i / a->GetNumberOfComponents(), i % a->GetNumberOfComponents()),
        b->GetComponent(i / b->GetNumberOfComponents(), i % b->GetNumberOfComponents()))
        << name << " " << i;
    }
  }
}

// The debug lines of the builds of every vtkMatrixTreeLocator while `run` runs (a clone of a
// prototype with Debug on says what it was built with).
template <typename Run>
std::string BuildMessages(Run run)
{
  vtkNew<vtkStringOutputWindow> messages;
  vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
  vtkOutputWindow::SetInstance(messages);
  run();
  vtkOutputWindow::SetInstance(previous);
  return messages->GetOutput();
}

TEST(LocatorPrototype, SettingsReachTheLocatorsThatVTKFiltersClone)
{
  auto grid = Channel(5000);
  auto cloud = RandomCloud(grid, 500, 3);
  vtkNew<vtkMatrixTreeLocator> prototype;
  prototype->SetTreeType(vtkMatrixTreeLocator::KD_TREE);
  prototype->SetPrecision(vtkMatrixTreeLocator::FLOAT64);
  prototype->SetBackend(vtkMatrixTreeLocator::HOST);
  prototype->SetLeafBudget(7);
  prototype->SetMaxHeight(9);
  prototype->DebugOn();
  const std::string built = "Built a kd-tree (precision float64, backend host, leaf budget 7, "
                            "max height 9)";

  // NewInstance: the settings, no data set, no structure.
  vtkSmartPointer<vtkAbstractCellLocator> clone =
    vtkSmartPointer<vtkAbstractCellLocator>::Take(prototype->NewInstance());
  auto* copy = vtkMatrixTreeLocator::SafeDownCast(clone);
  ASSERT_TRUE(copy);
  EXPECT_EQ(vtkMatrixTreeLocator::KD_TREE, copy->GetTreeType());
  EXPECT_EQ(vtkMatrixTreeLocator::FLOAT64, copy->GetPrecision());
  EXPECT_EQ(vtkMatrixTreeLocator::HOST, copy->GetBackend());
  EXPECT_EQ(7, copy->GetLeafBudget());
  EXPECT_EQ(9, copy->GetMaxHeight());
  EXPECT_EQ(nullptr, copy->GetDataSet());
  EXPECT_EQ(0, copy->GetNumberOfNodes());
  // New() still gives the defaults.
  vtkNew<vtkMatrixTreeLocator> fresh;
  EXPECT_EQ(vtkMatrixTreeLocator::OCTREE, fresh->GetTreeType());

  // vtkProbeFilter clones the prototype: the clone it builds has the prototype's settings.
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->SetCellLocatorPrototype(prototype);
  const std::string probed = BuildMessages([&] { probe->Update(); });
  EXPECT_NE(std::string::npos, probed.find(built)) << probed;
  EXPECT_EQ(0, prototype->GetNumberOfBuilds()) << "the prototype itself is not built";
  EXPECT_GT(probe->GetValidPoints()->GetNumberOfTuples(), 300);

  // vtkStreamTracer through vtkCellLocatorInterpolatedVelocityField: the same.
  vtkNew<vtkCellLocatorInterpolatedVelocityField> field;
  field->SetCellLocatorPrototype(prototype);
  vtkNew<vtkStreamTracer> tracer;
  tracer->SetInputData(grid);
  vtkNew<vtkPolyData> seeds;
  vtkNew<vtkPoints> seedPoints;
  seedPoints->InsertNextPoint(1.0, 4.0, 2.0);
  seedPoints->InsertNextPoint(1.0, 3.0, 2.0);
  seeds->SetPoints(seedPoints);
  tracer->SetSourceData(seeds);
  tracer->SetInterpolatorPrototype(field);
  tracer->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "velocity");
  tracer->SetMaximumPropagation(10.0);
  tracer->SetIntegrationDirectionToForward();
  const std::string traced = BuildMessages([&] { tracer->Update(); });
  EXPECT_NE(std::string::npos, traced.find(built)) << traced;
  EXPECT_GT(tracer->GetOutput()->GetNumberOfPoints(), 10);
}

TEST(ProbeFilter, ReportsProgressAndClearErrors)
{
  auto grid = Channel(5000);
  auto cloud = RandomCloud(grid, 1000, 6);
  vtkNew<vtkMatrixTreeProbeFilter> probe;
  std::vector<double> progress;
  vtkNew<mt::test::ErrorRecorder> errors;
  errors->Watch(probe);
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](vtkObject*, unsigned long, void* data, void* call)
    { static_cast<std::vector<double>*>(data)->push_back(*static_cast<double*>(call)); });
  probe->AddObserver(vtkCommand::ProgressEvent, onProgress);
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->Update();
  EXPECT_EQ(0, errors->GetNumberOfErrors());
  EXPECT_EQ(0u, probe->GetErrorCode());
  ASSERT_GE(progress.size(), 3u);
  EXPECT_DOUBLE_EQ(1.0, progress.back());
  // A source that is not tetrahedra: an error, no crash.
  vtkNew<vtkMatrixTreeSurfaceSceneSource> surface;
  surface->Update();
  vtkNew<vtkUnstructuredGrid> triangles;
  triangles->SetPoints(surface->GetOutput()->GetPoints());
  triangles->Allocate(10);
  vtkIdType tri[3] = { 0, 1, 2 };
  triangles->InsertNextCell(VTK_TRIANGLE, 3, tri);
  probe->SetSourceData(triangles);
  probe->Update();
  EXPECT_GE(errors->GetNumberOfErrors(), 1) << errors->GetLastError();
  EXPECT_NE(0u, probe->GetErrorCode()); // what a script or the CLI checks
  // Bad connectivity in the source: an error code each time, no crash; a good source clears it.
  for (const auto& bad : mt::test::BadTetrahedralMeshes())
  {
    probe->SetSourceData(bad.Data);
    probe->Update();
    EXPECT_NE(0u, probe->GetErrorCode()) << bad.Name;
  }
  probe->SetSourceData(grid);
  probe->Update();
  EXPECT_EQ(0u, probe->GetErrorCode());
  // An empty source.
  vtkNew<vtkUnstructuredGrid> empty;
  probe->SetSourceData(empty);
  const int before = errors->GetNumberOfErrors();
  probe->Update();
  EXPECT_GT(errors->GetNumberOfErrors(), before);
  EXPECT_NE(std::string::npos, errors->GetLastError().find("no cells")) << errors->GetLastError();
}

TEST(TreeRepresentation, BoxesAtALevelAndLeavesWithCounts)
{
  auto grid = Channel(20000);
  vtkNew<vtkMatrixTreeRepresentation> representation;
  representation->SetInputData(grid);
  representation->Update();
  vtkPolyData* leaves = representation->GetOutput();
  vtkMatrixTreeLocator* locator = representation->GetLocator();
  ASSERT_GT(locator->GetNumberOfLeaves(), 0);
  EXPECT_EQ(6 * locator->GetNumberOfLeaves(), leaves->GetNumberOfCells());
  vtkDataArray* counts = leaves->GetCellData()->GetArray("PrimitiveCount");
  vtkDataArray* isLeaf = leaves->GetCellData()->GetArray("IsLeaf");
  ASSERT_TRUE(counts && isLeaf && leaves->GetCellData()->GetArray("Level"));
  // Every tetrahedron is referenced by at least one leaf: the references sum to at least the
  // number of cells; every leaf is a leaf.
  double references = 0;
  for (vtkIdType q = 0; q < leaves->GetNumberOfCells(); q += 6)
  {
    references += counts->GetComponent(q, 0);
    EXPECT_EQ(1, isLeaf->GetComponent(q, 0));
  }
  EXPECT_GE(references, grid->GetNumberOfCells());
  // The root level: its boxes hold every reference in their subtrees.
  representation->SetLevel(0);
  representation->Update();
  vtkPolyData* roots = representation->GetOutput();
  counts = roots->GetCellData()->GetArray("PrimitiveCount");
  double rootReferences = 0;
  for (vtkIdType q = 0; q < roots->GetNumberOfCells(); q += 6)
  {
    rootReferences += counts->GetComponent(q, 0);
  }
  EXPECT_DOUBLE_EQ(references, rootReferences);
  // Boxes cover the mesh.
  double mb[6], rb[6];
  grid->GetBounds(mb);
  roots->GetBounds(rb);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_LE(rb[2 * a], mb[2 * a]);
    EXPECT_GE(rb[2 * a + 1], mb[2 * a + 1]);
  }
}
