// The scene generators: what each scene promises (volume, orientation, conformity, closedness,
// anisotropy, slivers, the analytic channel field, determinism, the far-from-origin transform),
// measured on the output with brute force and exact predicates, never taken from the generator.
#include "mtExactPredicates.h"
#include "mtTestSupport.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkMath.h"
#include "vtkMatrixTreeSurfaceSceneSource.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

namespace
{
using Tets = vtkMatrixTreeTetSceneSource;
using Surfaces = vtkMatrixTreeSurfaceSceneSource;

constexpr double Pi = 3.141592653589793238462643383279502884;

// The output of a scene source, with no error on the way.
template <typename Source>
auto MakeScene(int scene, vtkIdType target, int seed, bool far)
{
  vtkNew<mt::test::ErrorRecorder> errors;
  vtkNew<Source> source;
  errors->Watch(source);
  source->SetScene(scene);
  source->SetTargetNumberOfCells(target);
  source->SetSeed(seed);
  source->SetFarFromOrigin(far);
  source->Update();
  EXPECT_EQ(0, errors->GetNumberOfErrors()) << errors->GetLastError();
  return vtk::MakeSmartPointer(source->GetOutput());
}

vtkSmartPointer<vtkUnstructuredGrid> MakeTets(
  int scene, vtkIdType target, int seed = 1, bool far = false)
{
  return MakeScene<Tets>(scene, target, seed, far);
}

vtkSmartPointer<vtkPolyData> MakeSurface(
  int scene, vtkIdType target, int seed = 1, bool far = false)
{
  return MakeScene<Surfaces>(scene, target, seed, far);
}

std::string Name(vtkIdType target, int scene, bool tets)
{
  std::ostringstream name;
  name << (tets ? "tet" : "surface") << " scene " << scene << " at target " << target;
  return name.str();
}

//------------------------------------------------------------------------------
// Tetrahedra.
struct Tet
{
  double P[4][3];
};

Tet GetTet(vtkUnstructuredGrid* mesh, vtkIdType cell)
{
  Tet tet;
  vtkIdType n;
  const vtkIdType* ids;
  mesh->GetCellPoints(cell, n, ids);
  for (int k = 0; k < 4; ++k)
  {
    mesh->GetPoint(ids[k], tet.P[k]);
  }
  return tet;
}

// det[p1-p0, p2-p0, p3-p0] / 6 (the differences are exact near a far origin too).
double Volume(const Tet& t)
{
  double u[3], v[3], w[3], vxw[3];
  vtkMath::Subtract(t.P[1], t.P[0], u);
  vtkMath::Subtract(t.P[2], t.P[0], v);
  vtkMath::Subtract(t.P[3], t.P[0], w);
  vtkMath::Cross(v, w, vxw);
  return vtkMath::Dot(u, vxw) / 6.0;
}

long double TotalVolume(vtkUnstructuredGrid* mesh)
{
  long double sum = 0.0L;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    sum += Volume(GetTet(mesh, c));
  }
  return sum;
}

const int TetEdges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
const int TetFaces[4][3] = { { 1, 2, 3 }, { 0, 2, 3 }, { 0, 1, 3 }, { 0, 1, 2 } };

double Distance(const double a[3], const double b[3])
{
  return std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
}

double TriangleArea(const double a[3], const double b[3], const double c[3])
{
  double u[3], v[3], n[3];
  vtkMath::Subtract(b, a, u);
  vtkMath::Subtract(c, a, v);
  vtkMath::Cross(u, v, n);
  return 0.5 * vtkMath::Norm(n);
}

// Longest edge over shortest altitude (3 V / largest face area).
double AspectRatio(const Tet& t)
{
  double longest = 0.0;
  for (const auto& e : TetEdges)
  {
    longest = std::max(longest, Distance(t.P[e[0]], t.P[e[1]]));
  }
  double largestFace = 0.0;
  for (const auto& f : TetFaces)
  {
    largestFace = std::max(largestFace, TriangleArea(t.P[f[0]], t.P[f[1]], t.P[f[2]]));
  }
  return longest * largestFace / (3.0 * std::abs(Volume(t)));
}

// Smallest of the six dihedral angles, in degrees.
double MinDihedralAngle(const Tet& t)
{
  double smallest = 180.0;
  for (int a = 0; a < 4; ++a)
  {
    for (int b = a + 1; b < 4; ++b)
    {
      int others[2], n = 0;
      for (int k = 0; k < 4; ++k)
      {
        if (k != a && k != b)
        {
          others[n++] = k;
        }
      }
      double e[3], u[3], v[3];
      vtkMath::Subtract(t.P[b], t.P[a], e);
      vtkMath::Normalize(e);
      vtkMath::Subtract(t.P[others[0]], t.P[a], u);
      vtkMath::Subtract(t.P[others[1]], t.P[a], v);
      const double ue = vtkMath::Dot(u, e);
      const double ve = vtkMath::Dot(v, e);
      for (int k = 0; k < 3; ++k)
      {
        u[k] -= ue * e[k];
        v[k] -= ve * e[k];
      }
      double uxv[3];
      vtkMath::Cross(u, v, uxv);
      smallest = std::min(
        smallest, vtkMath::DegreesFromRadians(std::atan2(vtkMath::Norm(uxv), vtkMath::Dot(u, v))));
    }
  }
  return smallest;
}

double MeanTetEdgeLength(vtkUnstructuredGrid* mesh)
{
  long double sum = 0.0L;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    const Tet t = GetTet(mesh, c);
    for (const auto& e : TetEdges)
    {
      sum += Distance(t.P[e[0]], t.P[e[1]]);
    }
  }
  return static_cast<double>(sum / (6.0L * mesh->GetNumberOfCells()));
}

// Every cell a tetrahedron; the number that are not positively oriented (exact).
vtkIdType CountNonPositiveTets(vtkUnstructuredGrid* mesh)
{
  vtkIdType bad = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(VTK_TETRA, mesh->GetCellType(c)) << "cell " << c;
    const Tet t = GetTet(mesh, c);
    bad += mtTetrahedronOrientation(t.P[0], t.P[1], t.P[2], t.P[3]) <= 0;
  }
  return bad;
}

// The number of cells sharing each triangular face (point ids sorted).
std::map<std::array<vtkIdType, 3>, int> FaceUses(vtkUnstructuredGrid* mesh)
{
  std::map<std::array<vtkIdType, 3>, int> faces;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    for (const auto& f : TetFaces)
    {
      std::array<vtkIdType, 3> key{ ids[f[0]], ids[f[1]], ids[f[2]] };
      std::sort(key.begin(), key.end());
      ++faces[key];
    }
  }
  return faces;
}

void ExpectBitIdentical(vtkDataSet* a, vtkDataSet* b, vtkCellArray* cellsA, vtkCellArray* cellsB)
{
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    ASSERT_EQ(0, std::memcmp(p, q, sizeof(p))) << "point " << i;
  }
  vtkIdType n, m;
  const vtkIdType *ids, *jds;
  cellsA->InitTraversal();
  cellsB->InitTraversal();
  while (cellsA->GetNextCell(n, ids))
  {
    ASSERT_TRUE(cellsB->GetNextCell(m, jds));
    ASSERT_EQ(n, m);
    ASSERT_TRUE(std::equal(ids, ids + n, jds));
  }
}

bool SamePoints(vtkDataSet* a, vtkDataSet* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    if (std::memcmp(p, q, sizeof(p)) != 0)
    {
      return false;
    }
  }
  return true;
}

// The bounds' center and the far transform's expectations.
void ExpectFarFromOrigin(vtkDataSet* data, double meanEdge)
{
  double b[6];
  data->GetBounds(b);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(1e6, 0.5 * (b[2 * k] + b[2 * k + 1]), 1e-6) << "axis " << k;
  }
  EXPECT_NEAR(1e-3, meanEdge, 1e-5);
}

//------------------------------------------------------------------------------
// The channel, measured on the mesh.
double Radius(const double p[3])
{
  return std::hypot(p[0] - 5.0, p[1] - 4.0);
}

// N_theta: the wall points (r = 0.5) on the face z = 0.
int CountWallPointsOnBottom(vtkUnstructuredGrid* mesh)
{
  int count = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    count += p[2] == 0.0 && std::abs(Radius(p) - 0.5) < 1e-9;
  }
  return count;
}

// The area of the regular polygon of n sides inscribed in the circle of radius r.
double PolygonArea(int n, double r)
{
  return 0.5 * n * r * r * std::sin(2.0 * Pi / n);
}

// The channel's field as the issue states it, written out again here.
void ReferenceVelocity(const double x[3], double u[3])
{
  const double R = 0.5;
  const double dx = x[0] - 5.0;
  const double dy = x[1] - 4.0;
  const double r = std::sqrt(dx * dx + dy * dy);
  const double r4 = r * r * r * r;
  const double f = 1.0 - std::exp(-(r - R) / 0.05);
  u[0] = f * (1.0 - R * R * (dx * dx - dy * dy) / r4);
  u[1] = f * (-2.0 * R * R * dx * dy / r4);
  u[2] = 0.0;
}

double ReferencePressure(const double x[3])
{
  const double R = 0.5;
  const double dx = x[0] - 5.0;
  const double dy = x[1] - 4.0;
  const double r = std::sqrt(dx * dx + dy * dy);
  const double r4 = r * r * r * r;
  const double u = 1.0 - R * R * (dx * dx - dy * dy) / r4;
  const double v = -2.0 * R * R * dx * dy / r4;
  return 0.5 * (1.0 - (u * u + v * v));
}

// Conforming (no face in more than two cells, the boundary layer meeting TetGen's cells face to
// face) and bounded by exactly the box, less its holes, and the cylinder wall.
void ExpectConformingChannel(vtkUnstructuredGrid* mesh)
{
  const int nTheta = CountWallPointsOnBottom(mesh);
  double bounds[6];
  Tets::GetChannelBounds(bounds);
  long double wallArea = 0.0L;
  long double boxArea = 0.0L;
  vtkIdType interface = 0; // faces on the boundary layer's outer surface, r = 0.65
  vtkIdType unshared = 0;  // such faces with a cell on one side only
  vtkIdType stray = 0;
  for (const auto& face : FaceUses(mesh))
  {
    ASSERT_LE(face.second, 2) << "a face shared by more than two cells";
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      mesh->GetPoint(face.first[k], p[k]);
    }
    const bool onOuterLayer = std::abs(Radius(p[0]) - 0.65) < 1e-12 &&
      std::abs(Radius(p[1]) - 0.65) < 1e-12 && std::abs(Radius(p[2]) - 0.65) < 1e-12 &&
      !(p[0][2] == p[1][2] && p[1][2] == p[2][2]);
    if (onOuterLayer)
    {
      ++interface;
      unshared += face.second != 2;
    }
    if (face.second == 2)
    {
      continue;
    }
    bool onBox = false;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (int side = 0; side < 2; ++side)
      {
        const double v = bounds[2 * axis + side];
        onBox |= p[0][axis] == v && p[1][axis] == v && p[2][axis] == v;
      }
    }
    const bool onWall = std::abs(Radius(p[0]) - 0.5) < 1e-12 &&
      std::abs(Radius(p[1]) - 0.5) < 1e-12 && std::abs(Radius(p[2]) - 0.5) < 1e-12;
    const double area = TriangleArea(p[0], p[1], p[2]);
    if (onBox)
    {
      boxArea += area;
    }
    else if (onWall)
    {
      wallArea += area;
    }
    else
    {
      ++stray;
    }
  }
  EXPECT_EQ(0, unshared) << "the boundary layer's and TetGen's cells do not meet face to face";
  EXPECT_EQ(0, stray) << "boundary faces neither on the box nor on the cylinder";
  EXPECT_GE(interface, 2 * nTheta);
  // The boundary covers the box (less the two holes) and the whole wall.
  const double hole = PolygonArea(nTheta, 0.5);
  const double box = 2.0 * (20.0 * 8.0 - hole) + 2.0 * (20.0 * 4.0) + 2.0 * (8.0 * 4.0);
  const double wall = nTheta * 2.0 * 0.5 * std::sin(Pi / nTheta) * 4.0;
  EXPECT_NEAR(box, static_cast<double>(boxArea), 1e-10 * box);
  EXPECT_NEAR(wall, static_cast<double>(wallArea), 1e-10 * wall);
}

//------------------------------------------------------------------------------
// Triangles.
struct TriangleStats
{
  vtkIdType NonTriangles = 0;
  vtkIdType BoundaryEdges = 0;     // used by one triangle
  vtkIdType NonManifoldEdges = 0;  // used by more than two
  vtkIdType InconsistentEdges = 0; // used twice in the same direction
  vtkIdType DuplicatePoints = 0;   // points with the same coordinates as another
  vtkIdType UnusedPoints = 0;
  double SignedVolume = 0.0; // divergence theorem, relative to the bounds' center
  double MeanEdge = 0.0;
};

TriangleStats Measure(vtkPolyData* mesh)
{
  TriangleStats stats;
  stats.NonTriangles =
    mesh->GetNumberOfVerts() + mesh->GetNumberOfLines() + mesh->GetNumberOfStrips();
  double b[6];
  mesh->GetBounds(b);
  const double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  std::map<std::pair<vtkIdType, vtkIdType>, int> directed;
  std::vector<char> used(mesh->GetNumberOfPoints(), 0);
  long double volume = 0.0L;
  long double edgeSum = 0.0L;
  vtkIdType numTriangles = 0;
  vtkIdType n;
  const vtkIdType* ids;
  vtkCellArray* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    if (n != 3)
    {
      ++stats.NonTriangles;
      continue;
    }
    ++numTriangles;
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      used[ids[k]] = 1;
      mesh->GetPoint(ids[k], p[k]);
      vtkMath::Subtract(p[k], center, p[k]);
      ++directed[{ ids[k], ids[(k + 1) % 3] }];
    }
    for (int k = 0; k < 3; ++k)
    {
      edgeSum += Distance(p[k], p[(k + 1) % 3]);
    }
    double cross[3];
    vtkMath::Cross(p[1], p[2], cross);
    volume += vtkMath::Dot(p[0], cross) / 6.0;
  }
  for (const auto& edge : directed)
  {
    if (edge.second > 1)
    {
      ++stats.InconsistentEdges;
    }
    const auto reverse = directed.find({ edge.first.second, edge.first.first });
    const int uses = edge.second + (reverse == directed.end() ? 0 : reverse->second);
    stats.BoundaryEdges += uses == 1;
    stats.NonManifoldEdges += uses > 2;
  }
  std::vector<std::array<double, 3>> points(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    mesh->GetPoint(i, points[i].data());
    stats.UnusedPoints += !used[i];
  }
  std::sort(points.begin(), points.end());
  stats.DuplicatePoints = points.end() - std::unique(points.begin(), points.end());
  stats.SignedVolume = static_cast<double>(volume);
  stats.MeanEdge = static_cast<double>(edgeSum / (3.0L * numTriangles));
  return stats;
}

// Longest edge over the altitude onto it (the shortest altitude).
std::vector<double> TriangleAspectRatios(vtkPolyData* mesh)
{
  std::vector<double> ratios;
  vtkIdType n;
  const vtkIdType* ids;
  vtkCellArray* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    double p[3][3];
    for (int k = 0; k < 3; ++k)
    {
      mesh->GetPoint(ids[k], p[k]);
    }
    const double longest =
      std::max({ Distance(p[0], p[1]), Distance(p[1], p[2]), Distance(p[2], p[0]) });
    ratios.push_back(longest * longest / (2.0 * TriangleArea(p[0], p[1], p[2])));
  }
  return ratios;
}

// Generalized winding number of the closed surface around x (1 inside, 0 outside).
double WindingNumber(vtkPolyData* mesh, const double x[3])
{
  long double total = 0.0L;
  vtkIdType n;
  const vtkIdType* ids;
  vtkCellArray* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    double p[3][3], len[3];
    for (int k = 0; k < 3; ++k)
    {
      mesh->GetPoint(ids[k], p[k]);
      vtkMath::Subtract(p[k], x, p[k]);
      len[k] = vtkMath::Norm(p[k]);
    }
    double cross[3];
    vtkMath::Cross(p[1], p[2], cross);
    const double numerator = vtkMath::Dot(p[0], cross);
    const double denominator = len[0] * len[1] * len[2] + vtkMath::Dot(p[0], p[1]) * len[2] +
      vtkMath::Dot(p[1], p[2]) * len[0] + vtkMath::Dot(p[2], p[0]) * len[1];
    total += 2.0 * std::atan2(numerator, denominator); // Van Oosterom and Strackee
  }
  return static_cast<double>(total / (4.0L * Pi));
}
} // namespace

//==============================================================================
// Tetrahedral scenes.
TEST(TetSceneSource, CellCountsStayWithinAFactorOfTwoOfTheTarget)
{
  // The smallest targets each scene meets (see the class comment), up to a medium size.
  const std::map<int, std::vector<vtkIdType>> targets = {
    { Tets::UNIT_CUBE, { 30, 300, 3000, 30000, 100000 } },
    { Tets::SLIVERS, { 10, 100, 1000, 10000, 100000 } },
    { Tets::CHANNEL, { 500, 2000, 20000, 100000 } },
  };
  for (const auto& sizes : targets)
  {
    const int scene = sizes.first;
    for (vtkIdType target : sizes.second)
    {
      auto mesh = MakeTets(scene, target);
      const double ratio = static_cast<double>(mesh->GetNumberOfCells()) / target;
      EXPECT_GE(ratio, 0.5) << Name(target, scene, true);
      EXPECT_LE(ratio, 2.0) << Name(target, scene, true);
      EXPECT_EQ(0, CountNonPositiveTets(mesh)) << Name(target, scene, true);
      EXPECT_EQ(VTK_DOUBLE, mesh->GetPoints()->GetDataType());
    }
  }
}

TEST(TetSceneSource, UnitCubeHasVolumeOneAndPositiveTets)
{
  for (vtkIdType target : { 1000, 100000 })
  {
    auto mesh = MakeTets(Tets::UNIT_CUBE, target);
    ASSERT_GT(mesh->GetNumberOfCells(), target / 2);
    EXPECT_LT(mesh->GetNumberOfCells(), target * 2);
    EXPECT_EQ(0, CountNonPositiveTets(mesh));
    EXPECT_NEAR(1.0, static_cast<double>(TotalVolume(mesh)), 1e-12);
    // Conforming, and bounded by the cube's faces only.
    vtkIdType boundary = 0;
    for (const auto& face : FaceUses(mesh))
    {
      ASSERT_LE(face.second, 2);
      if (face.second == 1)
      {
        ++boundary;
        double p[3][3];
        for (int k = 0; k < 3; ++k)
        {
          mesh->GetPoint(face.first[k], p[k]);
        }
        bool onFace = false;
        for (int axis = 0; axis < 3; ++axis)
        {
          for (double side : { 0.0, 1.0 })
          {
            onFace |= std::abs(p[0][axis] - side) < 1e-14 && std::abs(p[1][axis] - side) < 1e-14 &&
              std::abs(p[2][axis] - side) < 1e-14;
          }
        }
        EXPECT_TRUE(onFace) << "a boundary face inside the cube";
      }
    }
    EXPECT_GT(boundary, 12);
  }
}

TEST(TetSceneSource, ChannelVolumeIsTheBoxMinusThePolygonalCylinder)
{
  for (vtkIdType target : { 5000, 100000 })
  {
    auto mesh = MakeTets(Tets::CHANNEL, target);
    EXPECT_EQ(0, CountNonPositiveTets(mesh));
    const int nTheta = CountWallPointsOnBottom(mesh);
    ASSERT_GE(nTheta, 8);
    const double expected = 20.0 * 8.0 * 4.0 - 4.0 * PolygonArea(nTheta, 0.5);
    EXPECT_NEAR(expected, static_cast<double>(TotalVolume(mesh)), 1e-12 * expected)
      << "N_theta " << nTheta;
  }
}

TEST(TetSceneSource, ChannelIsConformingAndBoundedByTheBoxAndTheWall)
{
  for (vtkIdType target : { 5000, 100000 })
  {
    SCOPED_TRACE(target);
    ExpectConformingChannel(MakeTets(Tets::CHANNEL, target));
  }
}

TEST(TetSceneSource, ChannelBoundaryLayerIsStronglyAnisotropic)
{
  for (vtkIdType target : { 5000, 100000 })
  {
    auto mesh = MakeTets(Tets::CHANNEL, target);
    double largest = 0.0;
    double largestOutside = 0.0;
    vtkIdType layerCells = 0;
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      const Tet t = GetTet(mesh, c);
      bool inLayer = true;
      for (const auto& p : t.P)
      {
        inLayer &= Radius(p) < 0.65 + 1e-12;
      }
      const double ratio = AspectRatio(t);
      if (inLayer)
      {
        ++layerCells;
        largest = std::max(largest, ratio);
      }
      else
      {
        largestOutside = std::max(largestOutside, ratio);
      }
    }
    const double share = static_cast<double>(layerCells) / mesh->GetNumberOfCells();
    std::cout << "[ channel  ] target " << target << ": " << mesh->GetNumberOfCells()
              << " cells, boundary layer " << layerCells << " (" << 100.0 * share
              << "%), largest aspect ratio there " << largest << ", elsewhere " << largestOutside
              << "\n";
    EXPECT_GE(largest, 1e3);
    EXPECT_GT(share, 0.1);
    EXPECT_LT(share, 0.35);
    EXPECT_LT(largestOutside, 100.0); // TetGen's quality cells
  }
}

TEST(TetSceneSource, ChannelFieldIsTheAnalyticFlowAndVanishesOnTheWall)
{
  auto mesh = MakeTets(Tets::CHANNEL, 20000);
  auto* velocity = vtkDoubleArray::SafeDownCast(mesh->GetPointData()->GetArray("velocity"));
  auto* pressure = vtkDoubleArray::SafeDownCast(mesh->GetPointData()->GetArray("pressure"));
  ASSERT_NE(nullptr, velocity);
  ASSERT_NE(nullptr, pressure);
  ASSERT_EQ(3, velocity->GetNumberOfComponents());
  ASSERT_EQ(1, pressure->GetNumberOfComponents());
  ASSERT_EQ(mesh->GetNumberOfPoints(), velocity->GetNumberOfTuples());
  int wallPoints = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3], u[3], reference[3];
    mesh->GetPoint(i, x);
    velocity->GetTypedTuple(i, u);
    // The array holds the static function's values...
    double expected[3];
    Tets::EvaluateChannelVelocity(x, expected);
    ASSERT_EQ(0, std::memcmp(u, expected, sizeof(u))) << "point " << i;
    ASSERT_EQ(Tets::EvaluateChannelPressure(x), pressure->GetValue(i)) << "point " << i;
    // ...which are the formulas (written out independently above).
    if (Radius(x) > 0.5 + 1e-9)
    {
      ReferenceVelocity(x, reference);
      for (int k = 0; k < 3; ++k)
      {
        ASSERT_NEAR(reference[k], u[k], 1e-13) << "point " << i;
      }
      ASSERT_NEAR(ReferencePressure(x), pressure->GetValue(i), 1e-13) << "point " << i;
    }
    else
    {
      ++wallPoints;
      EXPECT_LE(vtkMath::Norm(u), 1e-12) << "no slip at wall point " << i;
      // Bernoulli on the wall: p = (1 - 4 sin^2 theta) / 2.
      const double s = (x[1] - 4.0) / Radius(x);
      EXPECT_NEAR(0.5 * (1.0 - 4.0 * s * s), pressure->GetValue(i), 1e-12);
    }
  }
  EXPECT_GE(wallPoints, 16);
  // Far upstream the flow is close to the free stream.
  const double upstream[3] = { 0.0, 4.0, 2.0 };
  double u[3];
  Tets::EvaluateChannelVelocity(upstream, u);
  EXPECT_NEAR(1.0, u[0], 0.02);
  EXPECT_NEAR(0.0, Tets::EvaluateChannelPressure(upstream), 0.02);
  // The stagnation point in front of the cylinder: p = U^2 / 2.
  const double front[3] = { 4.5, 4.0, 1.0 };
  EXPECT_DOUBLE_EQ(0.5, Tets::EvaluateChannelPressure(front));
}

TEST(TetSceneSource, SliversAreASubstantialShareOfTheSliverScene)
{
  auto slivers = MakeTets(Tets::SLIVERS, 20000);
  auto cube = MakeTets(Tets::UNIT_CUBE, 20000);
  auto share = [](vtkUnstructuredGrid* mesh)
  {
    vtkIdType count = 0;
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      count += MinDihedralAngle(GetTet(mesh, c)) < 5.0;
    }
    return static_cast<double>(count) / mesh->GetNumberOfCells();
  };
  const double sliverShare = share(slivers);
  const double cubeShare = share(cube);
  std::cout << "[ slivers  ] cells with a dihedral angle below 5 degrees: SLIVERS "
            << 100.0 * sliverShare << "%, UNIT_CUBE " << 100.0 * cubeShare << "%\n";
  EXPECT_GT(sliverShare, 0.1);
  EXPECT_LT(cubeShare, 0.02);
  EXPECT_EQ(0, CountNonPositiveTets(slivers));
  EXPECT_NEAR(1.0, static_cast<double>(TotalVolume(slivers)), 1e-12);
  for (const auto& face : FaceUses(slivers))
  {
    ASSERT_LE(face.second, 2);
  }
}

TEST(TetSceneSource, SameParametersAreBitIdenticalAndAnotherSeedDiffers)
{
  for (int scene : { Tets::UNIT_CUBE, Tets::CHANNEL, Tets::SLIVERS })
  {
    auto a = MakeTets(scene, 5000);
    auto b = MakeTets(scene, 5000);
    ExpectBitIdentical(a, b, a->GetCells(), b->GetCells());
  }
  auto seeded = MakeTets(Tets::SLIVERS, 5000, 1);
  auto other = MakeTets(Tets::SLIVERS, 5000, 2);
  EXPECT_FALSE(SamePoints(seeded, other)) << "the seed changes nothing";
  // The channel's field is part of the output too.
  auto a = MakeTets(Tets::CHANNEL, 5000);
  auto b = MakeTets(Tets::CHANNEL, 5000);
  auto* va = vtkDoubleArray::SafeDownCast(a->GetPointData()->GetArray("velocity"));
  auto* vb = vtkDoubleArray::SafeDownCast(b->GetPointData()->GetArray("velocity"));
  ASSERT_TRUE(va && vb);
  EXPECT_EQ(0,
    std::memcmp(
      va->GetPointer(0), vb->GetPointer(0), sizeof(double) * 3 * va->GetNumberOfTuples()));
}

TEST(TetSceneSource, FarFromOriginIsCenteredAtOneMillionWithMeanEdgeOneThousandth)
{
  for (int scene : { Tets::UNIT_CUBE, Tets::CHANNEL, Tets::SLIVERS })
  {
    auto near = MakeTets(scene, 5000);
    auto far = MakeTets(scene, 5000, 1, true);
    EXPECT_EQ(0, CountNonPositiveTets(far)) << Name(5000, scene, true);
    EXPECT_EQ(VTK_DOUBLE, far->GetPoints()->GetDataType());
    ExpectFarFromOrigin(far, MeanTetEdgeLength(far));
    // The same mesh, scaled: the volume scales with the cube of the edge ratio.
    const double scale = MeanTetEdgeLength(far) / MeanTetEdgeLength(near);
    EXPECT_NEAR(static_cast<double>(TotalVolume(near)) * scale * scale * scale,
      static_cast<double>(TotalVolume(far)), 1e-4 * static_cast<double>(TotalVolume(far)));
    if (scene != Tets::SLIVERS) // transformed as is; SLIVERS is tetrahedralized again
    {
      ASSERT_EQ(near->GetNumberOfCells(), far->GetNumberOfCells());
      ASSERT_EQ(near->GetNumberOfPoints(), far->GetNumberOfPoints());
    }
    else
    {
      EXPECT_NEAR(
        near->GetNumberOfCells(), far->GetNumberOfCells(), 0.01 * near->GetNumberOfCells());
    }
  }
  // The channel's field keeps its channel-unit values.
  auto near = MakeTets(Tets::CHANNEL, 5000);
  auto far = MakeTets(Tets::CHANNEL, 5000, 1, true);
  auto* pa = vtkDoubleArray::SafeDownCast(near->GetPointData()->GetArray("pressure"));
  auto* pb = vtkDoubleArray::SafeDownCast(far->GetPointData()->GetArray("pressure"));
  ASSERT_TRUE(pa && pb);
  EXPECT_EQ(
    0, std::memcmp(pa->GetPointer(0), pb->GetPointer(0), sizeof(double) * pa->GetNumberOfTuples()));
}

TEST(TetSceneSource, ParametersClampAndPrint)
{
  vtkNew<Tets> source;
  EXPECT_EQ(Tets::UNIT_CUBE, source->GetScene());
  EXPECT_EQ(10000, source->GetTargetNumberOfCells());
  EXPECT_EQ(1, source->GetSeed());
  EXPECT_FALSE(source->GetFarFromOrigin());
  source->SetTargetNumberOfCells(1);
  EXPECT_EQ(6, source->GetTargetNumberOfCells());
  source->SetTargetNumberOfCells(100000000);
  EXPECT_EQ(4000000, source->GetTargetNumberOfCells());
  source->SetScene(99);
  EXPECT_EQ(Tets::SLIVERS, source->GetScene());
  EXPECT_STREQ("Slivers", source->GetSceneAsString());
  source->SetSceneToChannel();
  EXPECT_STREQ("Channel", source->GetSceneAsString());
  const vtkMTimeType before = source->GetMTime();
  source->SetSceneToChannel();
  EXPECT_EQ(before, source->GetMTime()) << "setting the same value must not modify";
  source->FarFromOriginOn();
  EXPECT_GT(source->GetMTime(), before);
  std::ostringstream printed;
  source->Print(printed);
  EXPECT_NE(std::string::npos, printed.str().find("Scene: Channel"));
  EXPECT_NE(std::string::npos, printed.str().find("Far From Origin: On"));
  double bounds[6], center[3];
  Tets::GetChannelBounds(bounds);
  Tets::GetCylinderCenter(center);
  EXPECT_EQ(20.0, bounds[1]);
  EXPECT_EQ(8.0, bounds[3]);
  EXPECT_EQ(4.0, bounds[5]);
  EXPECT_EQ(5.0, center[0]);
  EXPECT_EQ(4.0, center[1]);
  EXPECT_EQ(0.5, Tets::GetCylinderRadius());
}

//==============================================================================
// Triangle scenes.
TEST(SurfaceSceneSource, OutputsCleanTrianglesNearTheTargetCount)
{
  for (int scene : { Surfaces::SPHERE, Surfaces::NON_CONVEX, Surfaces::PLANE, Surfaces::NEEDLES })
  {
    for (vtkIdType target : { 8, 100, 10000, 100000 })
    {
      auto mesh = MakeSurface(scene, target);
      const TriangleStats stats = Measure(mesh);
      EXPECT_EQ(0, stats.NonTriangles) << Name(target, scene, false);
      EXPECT_EQ(0, stats.DuplicatePoints) << Name(target, scene, false);
      EXPECT_EQ(0, stats.UnusedPoints) << Name(target, scene, false);
      EXPECT_EQ(0, stats.InconsistentEdges) << Name(target, scene, false);
      EXPECT_EQ(0, stats.NonManifoldEdges) << Name(target, scene, false);
      EXPECT_EQ(VTK_DOUBLE, mesh->GetPoints()->GetDataType());
      EXPECT_EQ(0, mesh->GetPointData()->GetNumberOfArrays());
      const double ratio = static_cast<double>(mesh->GetNumberOfCells()) / target;
      EXPECT_GE(ratio, target >= 100 ? 0.95 : 0.5) << Name(target, scene, false);
      EXPECT_LE(ratio, target >= 100 ? 1.05 : 2.5) << Name(target, scene, false);
    }
  }
}

TEST(SurfaceSceneSource, ClosedScenesAreClosedManifoldAndFaceOutward)
{
  for (int scene : { Surfaces::SPHERE, Surfaces::NON_CONVEX, Surfaces::NEEDLES })
  {
    for (vtkIdType target : { 8, 1000, 50000 })
    {
      for (bool far : { false, true })
      {
        auto mesh = MakeSurface(scene, target, 1, far);
        const TriangleStats stats = Measure(mesh);
        EXPECT_EQ(0, stats.BoundaryEdges) << Name(target, scene, false);
        EXPECT_EQ(0, stats.NonManifoldEdges) << Name(target, scene, false);
        EXPECT_EQ(0, stats.InconsistentEdges) << Name(target, scene, false);
        EXPECT_GT(stats.SignedVolume, 0.0) << Name(target, scene, false) << " faces inward";
      }
    }
  }
  // Volumes: the sphere's tends to 4 pi / 3; the needle's is its prism's exactly.
  EXPECT_NEAR(4.0 * Pi / 3.0, Measure(MakeSurface(Surfaces::SPHERE, 50000)).SignedVolume, 2e-3);
  const int k = 50000 / 4;
  EXPECT_NEAR(
    100.0 * PolygonArea(k, 1.0), Measure(MakeSurface(Surfaces::NEEDLES, 50000)).SignedVolume, 1e-9);
}

TEST(SurfaceSceneSource, SpherePointsLieOnTheUnitSphere)
{
  auto mesh = MakeSurface(Surfaces::SPHERE, 20000);
  double worst = 0.0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    worst = std::max(worst, std::abs(vtkMath::Norm(p) - 1.0));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(SurfaceSceneSource, NonConvexSurfaceEnclosesItsTubeButNotItsHole)
{
  for (int seed : { 1, 2 })
  {
    auto mesh = MakeSurface(Surfaces::NON_CONVEX, 5000, seed);
    // The origin is the midpoint of two surface points' segment, (+-1, 0, 0) lie in the tube.
    const double hole[3] = { 0.0, 0.0, 0.0 };
    const double tube[3] = { 1.0, 0.0, 0.0 };
    const double otherSide[3] = { -1.0, 0.0, 0.0 };
    EXPECT_NEAR(0.0, WindingNumber(mesh, hole), 1e-9);
    EXPECT_NEAR(1.0, WindingNumber(mesh, tube), 1e-9);
    EXPECT_NEAR(1.0, WindingNumber(mesh, otherSide), 1e-9);
    // Bumpy: the distance from the tube's center line varies by more than the mesh's
    // discretization would make it.
    double lo = VTK_DOUBLE_MAX, hi = 0.0;
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    {
      double p[3];
      mesh->GetPoint(i, p);
      const double d = std::hypot(std::hypot(p[0], p[1]) - 1.0, p[2]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    EXPECT_GT(hi / lo, 1.2);
  }
}

TEST(SurfaceSceneSource, PlaneHasZeroZExtentAndCounterclockwiseTriangles)
{
  for (bool far : { false, true })
  {
    auto mesh = MakeSurface(Surfaces::PLANE, 20000, 1, far);
    double b[6];
    mesh->GetBounds(b);
    EXPECT_EQ(b[4], b[5]) << "z extent";
    if (!far)
    {
      EXPECT_EQ(0.0, b[4]);
      EXPECT_EQ(0.0, b[0]);
      EXPECT_EQ(1.0, b[1]);
      EXPECT_EQ(0.0, b[2]);
      EXPECT_EQ(1.0, b[3]);
    }
    vtkIdType clockwise = 0;
    long double area = 0.0L;
    vtkIdType n;
    const vtkIdType* ids;
    vtkCellArray* polys = mesh->GetPolys();
    for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
    {
      double p[3][3];
      for (int k = 0; k < 3; ++k)
      {
        mesh->GetPoint(ids[k], p[k]);
      }
      const double a[2] = { p[0][0], p[0][1] }, c[2] = { p[1][0], p[1][1] },
                   d[2] = { p[2][0], p[2][1] };
      clockwise += mtOrient2d(a, c, d) <= 0.0;
      area += TriangleArea(p[0], p[1], p[2]);
    }
    EXPECT_EQ(0, clockwise);
    const double side = b[1] - b[0];
    EXPECT_NEAR(side * side, static_cast<double>(area), 1e-9 * side * side);
    const TriangleStats stats = Measure(mesh);
    EXPECT_GT(stats.BoundaryEdges, 4); // open: the square's border
    EXPECT_EQ(0, stats.NonManifoldEdges);
    EXPECT_EQ(0, stats.InconsistentEdges);
  }
}

TEST(SurfaceSceneSource, NeedlesHaveAMedianAspectRatioAboveFifty)
{
  for (vtkIdType target : { 2000, 40000 })
  {
    std::vector<double> ratios = TriangleAspectRatios(MakeSurface(Surfaces::NEEDLES, target));
    std::sort(ratios.begin(), ratios.end());
    const double median = ratios[ratios.size() / 2];
    std::cout << "[ needles  ] target " << target << ": aspect ratios from " << ratios.front()
              << " to " << ratios.back() << ", median " << median << "\n";
    EXPECT_GE(ratios[(ratios.size() - 1) / 2], 50.0);
    EXPECT_GE(ratios.front(), 50.0);
  }
}

TEST(SurfaceSceneSource, SameSeedIsBitIdenticalAndAnotherSeedDiffers)
{
  for (int scene : { Surfaces::SPHERE, Surfaces::NON_CONVEX, Surfaces::PLANE, Surfaces::NEEDLES })
  {
    auto a = MakeSurface(scene, 5000, 7);
    auto b = MakeSurface(scene, 5000, 7);
    ExpectBitIdentical(a, b, a->GetPolys(), b->GetPolys());
  }
  for (int scene : { Surfaces::NON_CONVEX, Surfaces::PLANE })
  {
    EXPECT_FALSE(SamePoints(MakeSurface(scene, 5000, 1), MakeSurface(scene, 5000, 2)))
      << "the seed changes nothing in scene " << scene;
  }
}

TEST(SurfaceSceneSource, FarFromOriginIsCenteredAtOneMillionWithMeanEdgeOneThousandth)
{
  for (int scene : { Surfaces::SPHERE, Surfaces::NON_CONVEX, Surfaces::PLANE, Surfaces::NEEDLES })
  {
    auto near = MakeSurface(scene, 5000);
    auto far = MakeSurface(scene, 5000, 1, true);
    const TriangleStats stats = Measure(far);
    ExpectFarFromOrigin(far, stats.MeanEdge);
    EXPECT_EQ(0, stats.DuplicatePoints);
    ASSERT_EQ(near->GetNumberOfCells(), far->GetNumberOfCells());
    // The same mesh, scaled: volumes scale with the cube, and connectivity is unchanged.
    if (scene != Surfaces::PLANE)
    {
      const double scale = stats.MeanEdge / Measure(near).MeanEdge;
      EXPECT_NEAR(Measure(near).SignedVolume * scale * scale * scale, stats.SignedVolume,
        1e-5 * stats.SignedVolume);
    }
  }
}

TEST(SurfaceSceneSource, ParametersClampAndPrint)
{
  vtkNew<Surfaces> source;
  EXPECT_EQ(Surfaces::SPHERE, source->GetScene());
  EXPECT_EQ(10000, source->GetTargetNumberOfCells());
  source->SetTargetNumberOfCells(0);
  EXPECT_EQ(8, source->GetTargetNumberOfCells());
  source->SetScene(-3);
  EXPECT_EQ(Surfaces::SPHERE, source->GetScene());
  source->SetSceneToNeedles();
  EXPECT_STREQ("Needles", source->GetSceneAsString());
  source->SetSceneToNonConvex();
  EXPECT_STREQ("NonConvex", source->GetSceneAsString());
  std::ostringstream printed;
  source->Print(printed);
  EXPECT_NE(std::string::npos, printed.str().find("Target Number Of Cells: 8"));
}
