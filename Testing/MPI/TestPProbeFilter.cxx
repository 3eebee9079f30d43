// vtkMatrixTreePProbeFilter under mpirun (ctest runs this at 1, 2 and 4 ranks): bit for bit the
// serial vtkMatrixTreeProbeFilter on the whole mesh, for random points, mesh vertices on the
// pieces' boundaries and points outside, with pieces cut here or by vtkPDistributedDataFilter,
// an empty piece and a rank without points; vtkPProbeFilter agrees where its cell holds the
// point; bad input is an error on every rank and no rank waits forever.
//
// Every rank runs every test. A test must reach the filter's collectives on every rank, so
// checks before an Update are EXPECTs (an ASSERT would leave the other ranks waiting).
#include "mtExactReference.h"
#include "mtTestSupport.h"

#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkDummyController.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkMPIController.h"
#include "vtkMatrixTreePProbeFilter.h"
#include "vtkMatrixTreeProbeFilter.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPDistributedDataFilter.h"
#include "vtkPProbeFilter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <random>

namespace
{
vtkMultiProcessController* Controller()
{
  return vtkMultiProcessController::GetGlobalController();
}
int Ranks()
{
  return Controller()->GetNumberOfProcesses();
}
int Rank()
{
  return Controller()->GetLocalProcessId();
}

// The whole mesh, the same on every rank: the channel with its velocity and pressure, an
// integer and a float point array, a cell array and the global cell ids (the cell order).
vtkSmartPointer<vtkUnstructuredGrid> WholeMesh()
{
  static vtkSmartPointer<vtkUnstructuredGrid> mesh;
  if (mesh)
  {
    return mesh;
  }
  vtkNew<vtkMatrixTreeTetSceneSource> source;
  source->SetSceneToChannel();
  source->SetTargetNumberOfCells(12000);
  source->Update();
  mesh = source->GetOutput();
  vtkNew<vtkIntArray> tag;
  tag->SetName("tag");
  vtkNew<vtkFloatArray> height;
  height->SetName("height");
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p)
  {
    const double* x = mesh->GetPoint(p);
    tag->InsertNextValue(static_cast<int>(1000 * x[0]) - static_cast<int>(300 * x[2]));
    height->InsertNextValue(static_cast<float>(x[1] * x[1]));
  }
  mesh->GetPointData()->AddArray(tag);
  mesh->GetPointData()->AddArray(height);
  // Global point ids: vtkPDistributedDataFilter merges the points it receives by these (by a
  // distance tolerance otherwise, which collapses the boundary layer's thinnest cells).
  vtkNew<vtkIdTypeArray> pointIds;
  pointIds->SetName("GlobalPointIds");
  pointIds->SetNumberOfTuples(mesh->GetNumberOfPoints());
  std::iota(pointIds->Begin(), pointIds->End(), vtkIdType(0));
  mesh->GetPointData()->SetGlobalIds(pointIds);
  vtkNew<vtkIntArray> usedCell;
  usedCell->SetName("usedCell");
  vtkNew<vtkIdTypeArray> globalIds;
  globalIds->SetName("GlobalCellIds");
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    usedCell->InsertNextValue(static_cast<int>(c));
    globalIds->InsertNextValue(c);
  }
  mesh->GetCellData()->AddArray(usedCell);
  mesh->GetCellData()->SetGlobalIds(globalIds);
  return mesh;
}

// The cells of `mesh` whose centroid's x falls in slab `slab` of `slabs` (equal widths), as a
// grid of their own points only, the cells in a scrambled order (the filter sorts them).
vtkSmartPointer<vtkUnstructuredGrid> Slab(vtkUnstructuredGrid* mesh, int slab, int slabs)
{
  double b[6];
  mesh->GetBounds(b);
  std::vector<vtkIdType> cells;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    double x = 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      x += mesh->GetPoint(ids[k])[0] / n;
    }
    const int s = std::min(slabs - 1, static_cast<int>((x - b[0]) / (b[1] - b[0]) * slabs));
    if (s == slab)
    {
      cells.push_back(c);
    }
  }
  std::mt19937 rng(17 + slab);
  std::shuffle(cells.begin(), cells.end(), rng);
  auto piece = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  piece->SetPoints(points);
  piece->GetPointData()->CopyAllOn(vtkDataSetAttributes::COPYTUPLE);
  piece->GetCellData()->CopyAllOn(vtkDataSetAttributes::COPYTUPLE);
  piece->GetPointData()->CopyAllocate(mesh->GetPointData());
  piece->GetCellData()->CopyAllocate(mesh->GetCellData());
  piece->Allocate(static_cast<vtkIdType>(cells.size()));
  std::map<vtkIdType, vtkIdType> local;
  for (vtkIdType c : cells)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    std::vector<vtkIdType> mine(n);
    for (vtkIdType k = 0; k < n; ++k)
    {
      auto it = local.find(ids[k]);
      if (it == local.end())
      {
        it = local.emplace(ids[k], points->InsertNextPoint(mesh->GetPoint(ids[k]))).first;
        piece->GetPointData()->CopyData(mesh->GetPointData(), ids[k], it->second);
      }
      mine[k] = it->second;
    }
    const vtkIdType added = piece->InsertNextCell(mesh->GetCellType(c), n, mine.data());
    piece->GetCellData()->CopyData(mesh->GetCellData(), c, added);
  }
  return piece;
}

// Probe points of this rank: random ones (some outside the mesh), every mesh vertex whose cells
// lie in more than one slab (on the pieces' boundaries, where ties between pieces are decided),
// other vertices, and points far outside or not numbers.
vtkSmartPointer<vtkPolyData> ProbePoints(vtkUnstructuredGrid* mesh, unsigned seed, int slabs)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  double b[6];
  mesh->GetBounds(b);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.03, 1.03);
  for (int i = 0; i < 3000; ++i)
  {
    points->InsertNextPoint(b[0] + unit(rng) * (b[1] - b[0]), b[2] + unit(rng) * (b[3] - b[2]),
      b[4] + unit(rng) * (b[5] - b[4]));
  }
  // Vertices shared by cells of different slabs.
  std::vector<int> slabOf(mesh->GetNumberOfPoints(), -1);
  std::vector<char> shared(mesh->GetNumberOfPoints(), 0);
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    double x = 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      x += mesh->GetPoint(ids[k])[0] / n;
    }
    const int s = std::min(slabs - 1, static_cast<int>((x - b[0]) / (b[1] - b[0]) * slabs));
    for (vtkIdType k = 0; k < n; ++k)
    {
      if (slabOf[ids[k]] >= 0 && slabOf[ids[k]] != s)
      {
        shared[ids[k]] = 1;
      }
      slabOf[ids[k]] = s;
    }
  }
  int boundary = 0;
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p)
  {
    if (shared[p] || (p + seed) % 21 == 0)
    {
      points->InsertNextPoint(mesh->GetPoint(p));
      boundary += shared[p];
    }
  }
  EXPECT_TRUE(slabs == 1 || boundary > 50) << "few points on the pieces' boundaries: " << boundary;
  points->InsertNextPoint(b[1] + 10, b[3], b[5]);
  points->InsertNextPoint(-1e300, 0, 0);
  points->InsertNextPoint(std::nan(""), 1, 1);
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}

bool SameBytes(vtkDataArray* x, vtkDataArray* y)
{
  const std::size_t bytes = static_cast<std::size_t>(x->GetNumberOfValues()) * x->GetDataTypeSize();
  return x->GetDataType() == y->GetDataType() && x->GetNumberOfValues() == y->GetNumberOfValues() &&
    (bytes == 0 || std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0), bytes) == 0);
}

vtkSmartPointer<vtkDataSet> SerialProbe(vtkDataSet* points, vtkUnstructuredGrid* mesh)
{
  vtkNew<vtkMatrixTreeProbeFilter> serial;
  serial->SetInputData(points);
  serial->SetSourceData(mesh);
  serial->OutputCellIdsOn();
  serial->Update();
  EXPECT_EQ(serial->GetErrorCode(), 0);
  return serial->GetOutput();
}

// Every array of the serial output in the distributed one, same type, same bytes.
void ExpectBitIdentical(vtkDataSet* serial, vtkDataSet* distributed, const char* what)
{
  ASSERT_TRUE(serial && distributed) << what;
  ASSERT_EQ(serial->GetNumberOfPoints(), distributed->GetNumberOfPoints()) << what;
  vtkPointData* a = serial->GetPointData();
  vtkPointData* b = distributed->GetPointData();
  EXPECT_EQ(a->GetNumberOfArrays(), b->GetNumberOfArrays()) << what;
  for (int k = 0; k < a->GetNumberOfArrays(); ++k)
  {
    vtkDataArray* x = a->GetArray(k);
    ASSERT_TRUE(x && x->GetName());
    vtkDataArray* y = b->GetArray(x->GetName());
    ASSERT_TRUE(y) << what << ": no array " << x->GetName();
    ASSERT_EQ(x->GetDataType(), y->GetDataType()) << x->GetName();
    ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << x->GetName();
    EXPECT_TRUE(SameBytes(x, y)) << what << ": array " << x->GetName() << " differs";
    int index = -1;
    b->GetAbstractArray(x->GetName(), index);
    EXPECT_EQ(a->IsArrayAnAttribute(k), b->IsArrayAnAttribute(index)) << x->GetName();
  }
}

vtkIdType Sum(vtkIdType mine)
{
  long long in = mine, out = 0;
  Controller()->GetCommunicator()->AllReduce(&in, &out, 1, vtkCommunicator::SUM_OP);
  return static_cast<vtkIdType>(out);
}
} // namespace

TEST(PProbeFilter, BitIdenticalToTheSerialFilterWithSlabPieces)
{
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto piece = Slab(mesh, Rank(), Ranks());
  auto points = ProbePoints(mesh, 100 + Rank(), Ranks());
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  probe->SetInputData(points);
  probe->SetSourceData(piece);
  probe->OutputCellIdsOn();
  probe->Update();
  EXPECT_EQ(probe->GetErrorCode(), 0);
  ExpectBitIdentical(SerialProbe(points, mesh), probe->GetOutput(), "slab pieces");
  // Every cell is in one piece: the pieces add up to the mesh, and each rank's tree is its
  // piece's.
  EXPECT_EQ(Sum(piece->GetNumberOfCells()), mesh->GetNumberOfCells());
  EXPECT_GT(probe->GetLocatorMemorySize(), 0);
  // Points in no piece are not sent anywhere; a point on a piece boundary may go to two.
  EXPECT_LT(probe->GetLastNumberOfRoutedPoints(), 2 * points->GetNumberOfPoints());
  EXPECT_EQ(Sum(probe->GetLastNumberOfRoutedPoints()), Sum(probe->GetLastNumberOfReceivedPoints()));
  // A second update with the same piece builds nothing.
  const int builds = probe->GetNumberOfLocatorBuilds();
  points->Modified();
  probe->Update();
  EXPECT_EQ(builds, probe->GetNumberOfLocatorBuilds());
  if (Ranks() > 1)
  {
    EXPECT_GT(probe->GetLastBytesSent(), 0);
  }
}

TEST(PProbeFilter, BatchPointLocationWithParametricCoordinates)
{
  // Locate only: global cell ids and parametric coordinates, no arrays shipped.
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto piece = Slab(mesh, Rank(), Ranks());
  auto points = ProbePoints(mesh, 700 + Rank(), Ranks());
  vtkNew<vtkMatrixTreePProbeFilter> locate;
  locate->SetInputData(points);
  locate->SetSourceData(piece);
  locate->OutputCellIdsOn();
  locate->ProbeArraysOff();
  locate->OutputParametricCoordinatesOn();
  locate->Update();
  EXPECT_EQ(locate->GetErrorCode(), 0);
  vtkNew<vtkMatrixTreeProbeFilter> serial;
  serial->SetInputData(points);
  serial->SetSourceData(mesh);
  serial->OutputCellIdsOn();
  serial->ProbeArraysOff();
  serial->OutputParametricCoordinatesOn();
  serial->Update();
  ExpectBitIdentical(serial->GetOutput(), locate->GetOutput(), "location only");
  vtkPointData* out = locate->GetOutput()->GetPointData();
  EXPECT_EQ(3, out->GetNumberOfArrays());
  EXPECT_TRUE(out->GetArray("vtkParametricCoordinates") && out->GetArray("vtkCellId"));
  // Fewer bytes than probing every array.
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  probe->SetInputData(points);
  probe->SetSourceData(piece);
  probe->Update();
  EXPECT_LE(Sum(locate->GetLastBytesSent()), Sum(probe->GetLastBytesSent()));
  if (Ranks() > 1)
  {
    EXPECT_LT(Sum(locate->GetLastBytesSent()), Sum(probe->GetLastBytesSent()));
  }
}

TEST(PProbeFilter, TwistedHexahedraAcrossPiecesAreSplitAsInTheWholeMesh)
{
  // Hexahedra with jittered interior points (faces not planar), their points numbered at random:
  // a piece numbers its points its own way, yet splits every face as the whole mesh does (the
  // filter orders each piece's points by their global ids), so the answers stay the serial ones.
  const int n = 8;
  std::mt19937_64 rng(21);
  const vtkIdType numPoints = static_cast<vtkIdType>(n + 1) * (n + 1) * (n + 1);
  std::vector<vtkIdType> id(numPoints);
  std::iota(id.begin(), id.end(), 0);
  std::shuffle(id.begin(), id.end(), rng);
  auto lattice = [&](int i, int j, int k)
  { return (static_cast<vtkIdType>(k) * (n + 1) + j) * (n + 1) + i; };
  auto mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numPoints);
  std::uniform_int_distribution<int> step(-5, 5);
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        const bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
        const double d = interior ? 0.06 : 0.0;
        points->SetPoint(id[lattice(i, j, k)], 0.25 * (i + d * step(rng)),
          0.25 * (j + d * step(rng)), 0.25 * (k + d * step(rng)));
      }
    }
  }
  mesh->SetPoints(points);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType v[8] = { id[lattice(i, j, k)], id[lattice(i + 1, j, k)],
          id[lattice(i + 1, j + 1, k)], id[lattice(i, j + 1, k)], id[lattice(i, j, k + 1)],
          id[lattice(i + 1, j, k + 1)], id[lattice(i + 1, j + 1, k + 1)],
          id[lattice(i, j + 1, k + 1)] };
        mesh->InsertNextCell(VTK_HEXAHEDRON, 8, v);
      }
    }
  }
  vtkNew<vtkDoubleArray> field;
  field->SetName("field");
  vtkNew<vtkIdTypeArray> pointIds;
  pointIds->SetName("GlobalPointIds");
  for (vtkIdType p = 0; p < numPoints; ++p)
  {
    const double* x = mesh->GetPoint(p);
    field->InsertNextValue(x[0] * x[0] - 2.0 * x[1] + x[2] * x[0]);
    pointIds->InsertNextValue(p);
  }
  mesh->GetPointData()->AddArray(field);
  mesh->GetPointData()->SetGlobalIds(pointIds);
  vtkNew<vtkIdTypeArray> cellIds;
  cellIds->SetName("GlobalCellIds");
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    cellIds->InsertNextValue(c);
  }
  mesh->GetCellData()->SetGlobalIds(cellIds);
  auto piece = Slab(mesh, Rank(), Ranks());
  // Points everywhere inside, and every lattice point (on the pieces' boundaries too).
  vtkNew<vtkPoints> where;
  where->SetDataTypeToDouble();
  std::uniform_real_distribution<double> unit(1e-3, 0.25 * n - 1e-3);
  for (int r = 0; r < 3000; ++r)
  {
    where->InsertNextPoint(unit(rng), unit(rng), unit(rng));
  }
  for (vtkIdType p = Rank(); p < numPoints; p += Ranks())
  {
    where->InsertNextPoint(mesh->GetPoint(p));
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(where);
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(piece);
  probe->OutputCellIdsOn();
  probe->OutputParametricCoordinatesOn();
  probe->Update();
  EXPECT_EQ(probe->GetErrorCode(), 0);
  vtkNew<vtkMatrixTreeProbeFilter> serial;
  serial->SetInputData(cloud);
  serial->SetSourceData(mesh);
  serial->OutputCellIdsOn();
  serial->OutputParametricCoordinatesOn();
  serial->Update();
  ExpectBitIdentical(serial->GetOutput(), probe->GetOutput(), "twisted hexahedra");
  vtkDataArray* mask = probe->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
  ASSERT_TRUE(mask);
  vtkIdType misses = 0;
  for (vtkIdType i = 0; i < 3000; ++i)
  {
    misses += mask->GetComponent(i, 0) == 0;
  }
  EXPECT_EQ(0, misses) << "points inside the lattice found in no piece";
}

TEST(PProbeFilter, AnEmptyPieceAndARankWithoutPoints)
{
  vtkUnstructuredGrid* mesh = WholeMesh();
  // The last rank's piece is empty (the others share the mesh); rank 0 probes nothing.
  const int slabs = std::max(1, Ranks() - 1);
  auto piece =
    Rank() < slabs ? Slab(mesh, Rank(), slabs) : vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto points = Rank() == 0 && Ranks() > 1 ? vtkSmartPointer<vtkPolyData>::New()
                                           : ProbePoints(mesh, 200 + Rank(), slabs);
  if (!points->GetPoints())
  {
    vtkNew<vtkPoints> none;
    points->SetPoints(none);
  }
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  probe->SetInputData(points);
  probe->SetSourceData(piece);
  probe->OutputCellIdsOn();
  probe->PassPointArraysOn();
  probe->Update();
  EXPECT_EQ(probe->GetErrorCode(), 0);
  ExpectBitIdentical(SerialProbe(points, mesh), probe->GetOutput(), "empty piece");
  if (piece->GetNumberOfCells() == 0)
  {
    EXPECT_EQ(0, probe->GetLastNumberOfReceivedPoints());
    EXPECT_EQ(0, probe->GetLocatorMemorySize());
  }
}

TEST(PProbeFilter, PiecesFromvtkPDistributedDataFilter)
{
  // The mesh read on rank 0 only, partitioned by VTK's distributed data filter (its k-d tree).
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto mine = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (Rank() == 0)
  {
    mine->ShallowCopy(mesh);
  }
  vtkNew<vtkPDistributedDataFilter> distribute;
  distribute->SetController(Controller());
  distribute->SetInputData(mine);
  distribute->SetBoundaryModeToAssignToOneRegion();
  distribute->Update();
  auto* piece = vtkUnstructuredGrid::SafeDownCast(distribute->GetOutput());
  ASSERT_TRUE(piece);
  EXPECT_EQ(Sum(piece->GetNumberOfCells()), mesh->GetNumberOfCells());
  EXPECT_TRUE(piece->GetCellData()->GetGlobalIds()) << "the global cell ids survived";
  auto points = ProbePoints(mesh, 300 + Rank(), 1);
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  probe->SetInputData(points);
  probe->SetSourceData(piece);
  probe->OutputCellIdsOn();
  probe->Update();
  EXPECT_EQ(probe->GetErrorCode(), 0);
  // Each rank holds the tree of its piece only: vtkPDistributedDataFilter balances the cells,
  // so the memory per rank shrinks about as 1/ranks.
  vtkNew<vtkMatrixTreeProbeFilter> whole;
  whole->SetInputData(points);
  whole->SetSourceData(mesh);
  whole->Update();
  const double share =
    static_cast<double>(probe->GetLocatorMemorySize()) / whole->GetLocatorMemorySize();
  EXPECT_LT(share, 1.3 / Ranks()) << "memory of this rank's tree over the whole mesh's";
  EXPECT_GT(share, 0.0);
  // vtkPDistributedDataFilter adds arrays of its own (ghost levels, point ids): compare the
  // serial filter's arrays, on a mesh carrying the same extra arrays, by building the serial
  // reference from the arrays both have.
  vtkDataSet* distributed = probe->GetOutput();
  auto serial = SerialProbe(points, mesh);
  for (int k = 0; k < serial->GetPointData()->GetNumberOfArrays(); ++k)
  {
    vtkDataArray* x = serial->GetPointData()->GetArray(k);
    vtkDataArray* y = distributed->GetPointData()->GetArray(x->GetName());
    ASSERT_TRUE(y) << x->GetName();
    ASSERT_EQ(x->GetDataType(), y->GetDataType());
    EXPECT_TRUE(SameBytes(x, y)) << x->GetName();
  }
}

TEST(PProbeFilter, vtkPProbeFilterAgreesWhereItsCellHoldsThePoint)
{
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto piece = Slab(mesh, Rank(), Ranks());
  // vtkPProbeFilter probes the same points on every rank and gathers them on rank 0.
  auto points = ProbePoints(mesh, 400, Ranks());
  vtkNew<vtkMatrixTreePProbeFilter> ours;
  ours->SetInputData(points);
  ours->SetSourceData(piece);
  ours->Update();
  vtkNew<vtkStaticCellLocator> prototype;
  vtkNew<vtkPProbeFilter> theirs;
  theirs->SetController(Controller());
  theirs->SetInputData(points);
  theirs->SetSourceData(piece);
  theirs->SetCellLocatorPrototype(prototype);
  theirs->Update();
  if (Rank() != 0)
  {
    return; // its output is on rank 0
  }
  const mt::test::ExactPointReference reference(mesh);
  vtkPointData* a = ours->GetOutput()->GetPointData();
  vtkPointData* b = theirs->GetOutput()->GetPointData();
  vtkDataArray* ma = a->GetArray("vtkValidPointMask");
  vtkDataArray* mb = b->GetArray("vtkValidPointMask");
  vtkDataArray* theirCells = b->GetArray("usedCell");
  ASSERT_TRUE(ma && mb && theirCells);
  double range[2];
  mesh->GetPointData()->GetArray("pressure")->GetRange(range);
  const double scale = std::max(std::abs(range[0]), std::abs(range[1]));
  vtkIdType compared = 0, disagree = 0;
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    if (!mb->GetComponent(i, 0) ||
      !reference.Contains(static_cast<vtkIdType>(theirCells->GetComponent(i, 0)), x))
    {
      continue;
    }
    ASSERT_TRUE(ma->GetComponent(i, 0)) << "a point inside their cell that we call outside";
    ++compared;
    disagree += std::abs(a->GetArray("pressure")->GetComponent(i, 0) -
                  b->GetArray("pressure")->GetComponent(i, 0)) > 1e-12 * scale;
  }
  EXPECT_GT(compared, 1000);
  EXPECT_EQ(0, disagree);
}

TEST(PProbeFilter, BadInputIsAnErrorOnEveryRank)
{
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto points = ProbePoints(mesh, 500 + Rank(), Ranks());
  struct Case
  {
    std::string Name;
    vtkSmartPointer<vtkUnstructuredGrid> Piece;
    std::string Says; // in the error of every rank
  };
  std::vector<Case> cases;
  // Mismatched arrays: the last rank's piece lacks "pressure".
  {
    auto piece = Slab(mesh, Rank(), Ranks());
    if (Rank() == Ranks() - 1)
    {
      piece->GetPointData()->RemoveArray("pressure");
    }
    cases.push_back({ "mismatched arrays", piece,
      Ranks() > 1 ? "every piece must carry the same point and cell arrays" : "" });
  }
  // A quadratic tetrahedron (a cell the locator does not take) in rank 0's piece.
  {
    auto piece = Slab(mesh, Rank(), Ranks());
    if (Rank() == 0)
    {
      const vtkIdType ids[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
      piece->InsertNextCell(VTK_QUADRATIC_TETRA, 10, ids);
      auto* gids = vtkIdTypeArray::SafeDownCast(piece->GetCellData()->GetGlobalIds());
      for (int a = 0; a < piece->GetCellData()->GetNumberOfArrays(); ++a)
      {
        vtkDataArray* array = piece->GetCellData()->GetArray(a);
        array->InsertNextTuple(array->GetTuple(0));
      }
      gids->SetValue(gids->GetNumberOfTuples() - 1, mesh->GetNumberOfCells() + 5);
    }
    cases.push_back({ "a quadratic tetrahedron", piece, "rank 0: no matrix tree" });
  }
  // No global cell ids on more than one rank.
  if (Ranks() > 1)
  {
    auto piece = Slab(mesh, Rank(), Ranks());
    piece->GetCellData()->SetGlobalIds(nullptr);
    cases.push_back({ "no global ids", piece, "no global cell ids" });
  }
  // A point id out of range on the last rank.
  {
    auto piece = Slab(mesh, Rank(), Ranks());
    if (Rank() == Ranks() - 1)
    {
      const vtkIdType ids[4] = { 0, 1, 2, piece->GetNumberOfPoints() + 7 };
      piece->ReplaceCell(0, 4, ids);
    }
    cases.push_back({ "a point id out of range", piece, "names point" });
  }
  for (const Case& c : cases)
  {
    vtkNew<mt::test::ErrorRecorder> errors;
    vtkNew<vtkMatrixTreePProbeFilter> probe;
    errors->Watch(probe);
    probe->SetInputData(points);
    probe->SetSourceData(c.Piece);
    probe->Update();
    if (c.Says.empty())
    {
      EXPECT_EQ(0, errors->GetNumberOfErrors()) << c.Name;
      continue;
    }
    EXPECT_NE(0, probe->GetErrorCode()) << c.Name << " on rank " << Rank();
    EXPECT_EQ(1, errors->GetNumberOfErrors()) << c.Name;
    EXPECT_NE(std::string::npos, errors->GetLastError().find(c.Says))
      << c.Name << " on rank " << Rank() << ": " << errors->GetLastError();
  }
}

TEST(PProbeFilter, AControllerThatIsNotMPIUnderMpirunIsAnError)
{
  vtkUnstructuredGrid* mesh = WholeMesh();
  auto points = ProbePoints(mesh, 600 + Rank(), Ranks());
  vtkNew<vtkDummyController> dummy;
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<vtkMatrixTreePProbeFilter> probe;
  errors->Watch(probe);
  probe->SetController(dummy);
  probe->OutputCellIdsOn();
  probe->SetInputData(points);
  probe->SetSourceData(Slab(mesh, Rank(), Ranks()));
  probe->Update();
  if (Ranks() == 1)
  {
    // One process: the dummy controller is right, and the answers are the serial ones.
    EXPECT_EQ(0, errors->GetNumberOfErrors());
    ExpectBitIdentical(SerialProbe(points, mesh), probe->GetOutput(), "dummy controller");
    return;
  }
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, errors->GetLastError().find("has one process"))
    << errors->GetLastError();
}

// MPI first (vtkMPIController), then GoogleTest on every rank; the exit status is nonzero on
// every rank when a test failed on any.
int main(int argc, char** argv)
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  ::testing::InitGoogleTest(&argc, argv);
  int failed = RUN_ALL_TESTS() != 0;
  int anyFailed = 0;
  controller->AllReduce(&failed, &anyFailed, 1, vtkCommunicator::MAX_OP);
  controller->Finalize();
  return anyFailed;
}
