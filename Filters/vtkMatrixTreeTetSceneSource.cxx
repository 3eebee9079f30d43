// The tetrahedral scenes, each built the same way:
//
//  1. Build the input of TetGen: a closed triangle (or quad) surface, and for SLIVERS a jittered
//     lattice of points to insert. Points that several pieces share (the channel's box edges,
//     the circle where the boundary layer meets the box) are computed once from the same
//     breakpoint arrays and merged by exact coordinates, so the pieces conform without any
//     tolerance.
//  2. Mesh it with vtkTetGenMesher. Its errors are observed and become this source's error.
//  3. CHANNEL only: add the structured boundary layer. Its outer surface is part of TetGen's input
//     and TetGen keeps it (PreserveSurface, TetGen's -Y); TetGen's output starts with its input
//     points in input order, so the boundary layer's outer points are found by their input ids.
//  4. FarFromOrigin: scale and translate in double (SLIVERS: tetrahedralize the moved points
//     again), then check the exact orientation of every cell once more.
//
// The sizes are calibrated. Under quality meshing (radius-edge ratio 2) and a maximum volume a,
// TetGen made about 1.88 V / a + 0.75 S / a^(2/3) cells in cubes of volume V and surface area S
// (fitted to targets from 1e3 to 3e5), and 1.84 V / a in the channel's far field, whose surface
// is refined beforehand to the spacing that a implies. The Delaunay mesh of the jittered lattice
// has about 6.9 cells per lattice cube.
#include "vtkMatrixTreeTetSceneSource.h"

#include "mtSceneMesh.h"

#include "mtCellSplit.h"
#include "mtExactPredicates.h"
#include "vtkTetGenMesher.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreeTetSceneSource);

//==============================================================================
namespace
{
// The channel, in units of the cylinder diameter.
constexpr double ChannelBounds[6] = { 0.0, 20.0, 0.0, 8.0, 0.0, 4.0 };
constexpr double CylinderX = 5.0;
constexpr double CylinderY = 4.0;
constexpr double CylinderRadius = 0.5;
constexpr double LayerThickness = 0.15; // the boundary layer spans r in [0.5, 0.65]
constexpr double OGridHalfWidth = 1.5;  // half width of the square the z faces' O-grid ends on
constexpr double FreeStreamVelocity = 1.0;
constexpr double NoSlipLength = 0.05;      // f(r) = 1 - exp(-(r - R) / NoSlipLength)
constexpr double LayerAspectRatio = 1.0e4; // wall cells' longest spacing / their thickness
constexpr double LayerShare = 0.2;         // share of the channel's cells in the boundary layer

// Calibration of the cell counts (measured, see the top of the file). With quality meshing and
// a maximum volume a, TetGen makes about VolumeCells V / a + AreaCells S / a^(2/3) cells in a
// domain of volume V whose boundary (area S) it may refine itself.
constexpr double VolumeCells = 1.88;
constexpr double AreaCells = 0.75;
constexpr double ChannelVolumeCells = 1.84; // the channel's surface is refined beforehand
constexpr double SliverCellsPerCube = 6.9;  // Delaunay cells per jittered lattice cube
constexpr double SliverJitter = 0.02;       // lattice jitter, in lattice spacings

// FarFromOrigin.
constexpr double FarCenter = 1.0e6;
constexpr double FarMeanEdgeLength = 1.0e-3;

//------------------------------------------------------------------------------
// Points and tetrahedra (4 ids each, positively oriented) in flat arrays.
struct TetMesh : mtSceneMesh
{
  TetMesh()
    : mtSceneMesh(4)
  {
  }
};

// Cells of any linear type in VTK's flat layout (the hybrid boundary layer).
struct MixedCells
{
  std::vector<unsigned char> Types;
  std::vector<vtkIdType> Offsets{ 0 };
  std::vector<vtkIdType> Connectivity;

  void Add(int type, std::initializer_list<vtkIdType> ids)
  {
    this->Types.push_back(static_cast<unsigned char>(type));
    this->Connectivity.insert(this->Connectivity.end(), ids);
    this->Offsets.push_back(static_cast<vtkIdType>(this->Connectivity.size()));
  }
  vtkIdType GetNumberOfCells() const { return static_cast<vtkIdType>(this->Types.size()); }
};

// The exact orientation (-1, 0, 1) of every tetrahedron the locator splits these cells into
// (mtSplitCell), in order: a cell turned over or flattened changes one of them.
std::vector<signed char> SplitOrientations(const mtSceneMesh& mesh, const MixedCells& cells)
{
  std::vector<signed char> signs;
  vtkIdType tets[4 * 6];
  for (vtkIdType c = 0; c < cells.GetNumberOfCells(); ++c)
  {
    const int type = cells.Types[c];
    mtSplitCell(type, cells.Connectivity.data() + cells.Offsets[c], tets);
    for (int t = 0; t < mtTetrahedraPerCell(type); ++t)
    {
      const vtkIdType* ids = tets + 4 * t;
      signs.push_back(static_cast<signed char>(mtTetrahedronOrientation(mesh.GetPoint(ids[0]),
        mesh.GetPoint(ids[1]), mesh.GetPoint(ids[2]), mesh.GetPoint(ids[3]))));
    }
  }
  return signs;
}

//------------------------------------------------------------------------------
// `count` equal segments from a to b, both ends exact.
void AppendSegments(std::vector<double>& axis, double a, double b, int count)
{
  if (axis.empty())
  {
    axis.push_back(a);
  }
  for (int i = 1; i < count; ++i)
  {
    axis.push_back(a + (b - a) * i / count);
  }
  axis.push_back(b);
}

int SegmentCount(double length, double spacing)
{
  return std::max(1, static_cast<int>(std::lround(length / spacing)));
}

//------------------------------------------------------------------------------
// The maximum volume a that gives about `cells` cells: VolumeCells V / a + AreaCells S / a^(2/3)
// = cells, solved for y = a^(-1/3) by bisection (the left side grows with y).
double MaximumVolumeForCells(double cells, double volume, double area)
{
  double lo = 0.0;
  double hi = std::cbrt(cells / (VolumeCells * volume)) + 1.0;
  for (int iteration = 0; iteration < 200; ++iteration)
  {
    const double y = 0.5 * (lo + hi);
    (VolumeCells * volume * y * y * y + AreaCells * area * y * y < cells ? lo : hi) = y;
  }
  const double y = 0.5 * (lo + hi);
  return 1.0 / (y * y * y);
}

//------------------------------------------------------------------------------
// The surface of [0,1]^3 as six outward quads.
vtkSmartPointer<vtkPolyData> UnitCubeSurface()
{
  mtSurfaceBuilder cube;
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 2; ++i)
      {
        cube.AddPoint(i, j, k); // id i + 2 j + 4 k
      }
    }
  }
  vtkSmartPointer<vtkPolyData> surface = cube.GetPolyData();
  const vtkIdType quads[6][4] = { { 0, 4, 6, 2 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 2, 3, 1 }, { 4, 5, 7, 6 } };
  vtkNew<vtkCellArray> polys;
  for (const auto& quad : quads)
  {
    polys->InsertNextCell(4, quad);
  }
  surface->SetPolys(polys);
  return surface;
}

//------------------------------------------------------------------------------
// The surface of [0,1]^3 as the triangulated faces of an n^3 lattice, and the lattice's interior
// points, each moved by a seeded uniform offset of up to SliverJitter lattice spacings per axis.
void SliverInput(const int n[3], int seed, vtkSmartPointer<vtkPolyData>& surface,
  vtkSmartPointer<vtkPolyData>& inserted)
{
  mtSurfaceBuilder boundary;
  auto coordinate = [n](int axis, int i) { return static_cast<double>(i) / n[axis]; };
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int side = 0; side < 2; ++side)
    {
      double outward[3] = { 0.0, 0.0, 0.0 };
      outward[axis] = side ? 1.0 : -1.0;
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      auto id = [&](int a, int b)
      {
        std::array<double, 3> p;
        p[axis] = side;
        p[u] = coordinate(u, a);
        p[v] = coordinate(v, b);
        return boundary.AddPoint(p);
      };
      for (int b = 0; b < n[v]; ++b)
      {
        for (int a = 0; a < n[u]; ++a)
        {
          boundary.AddQuad(id(a, b), id(a + 1, b), id(a + 1, b + 1), id(a, b + 1), outward);
        }
      }
    }
  }
  surface = boundary.GetPolyData();

  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 1; k < n[2]; ++k)
  {
    for (int j = 1; j < n[1]; ++j)
    {
      for (int i = 1; i < n[0]; ++i)
      {
        double p[3] = { coordinate(0, i), coordinate(1, j), coordinate(2, k) };
        for (int axis = 0; axis < 3; ++axis)
        {
          const double h = 1.0 / n[axis];
          p[axis] += random->GetNextRangeValue(-SliverJitter * h, SliverJitter * h);
        }
        points->InsertNextPoint(p);
      }
    }
  }
  inserted = vtkSmartPointer<vtkPolyData>::New();
  inserted->SetPoints(points);
}

//------------------------------------------------------------------------------
// The channel's resolution for a target number of cells.
struct ChannelResolution
{
  int NTheta;        // angular segments (a multiple of 4)
  int NZ;            // axial segments of the boundary layer
  int Layers;        // boundary layer layers
  double FirstLayer; // thickness of the layer on the wall
  double Growth;     // ratio of consecutive layer thicknesses
  double FarSpacing; // edge length on the box faces
  double MaximumVolume;
  int OGridRings;
};

ChannelResolution ChooseChannelResolution(vtkIdType target)
{
  ChannelResolution res;
  const double n = static_cast<double>(target);
  res.Layers = std::min(16, std::max(6, static_cast<int>(std::lround(3.0 * std::log10(n) - 3.0))));
  // Boundary layer cells: 6 NTheta NZ Layers, aiming at an axial spacing twice the tangential one
  const double cellsPerLayer = std::max(1.0, LayerShare * n / (6.0 * res.Layers));
  const double spacing = std::sqrt(2.0 * vtkMath::Pi() / cellsPerLayer);
  res.NTheta = std::max(8, 4 * static_cast<int>(std::lround(vtkMath::Pi() / spacing / 4.0)));
  // (with NTheta rounded up to at least 8, NZ keeps to the budget).
  res.NZ = std::max(1, static_cast<int>(std::lround(cellsPerLayer / res.NTheta)));
  const double tangential = 2.0 * vtkMath::Pi() * CylinderRadius / res.NTheta;
  const double axial = (ChannelBounds[5] - ChannelBounds[4]) / res.NZ;
  res.FirstLayer = std::max(tangential, axial) / LayerAspectRatio;
  // Growth g: FirstLayer (g^Layers - 1) / (g - 1) = LayerThickness, by bisection.
  double lo = 1.0 + 1e-12;
  double hi = 1.0e3;
  for (int iteration = 0; iteration < 200; ++iteration)
  {
    const double g = 0.5 * (lo + hi);
    const double total = res.FirstLayer * (std::pow(g, res.Layers) - 1.0) / (g - 1.0);
    (total < LayerThickness ? lo : hi) = g;
  }
  res.Growth = 0.5 * (lo + hi);

  // TetGen's part: the rest of the cells over the rest of the volume.
  const double boundaryLayerCells = 6.0 * res.NTheta * res.NZ * res.Layers;
  const double farCells = std::max(0.5 * n, n - boundaryLayerCells);
  const double outer = CylinderRadius + LayerThickness;
  const double volume = (ChannelBounds[1] - ChannelBounds[0]) *
      (ChannelBounds[3] - ChannelBounds[2]) * (ChannelBounds[5] - ChannelBounds[4]) -
    vtkMath::Pi() * outer * outer * (ChannelBounds[5] - ChannelBounds[4]);
  const double meanVolume = volume / std::max(1.0, farCells);
  res.MaximumVolume = ChannelVolumeCells * meanVolume;
  res.FarSpacing = std::cbrt(6.0 * std::sqrt(2.0) * meanVolume); // regular tetrahedron's edge
  const double circleSpacing = 2.0 * vtkMath::Pi() * outer / res.NTheta;
  const double squareSpacing = 8.0 * OGridHalfWidth / res.NTheta;
  res.OGridRings = SegmentCount(OGridHalfWidth - outer, 0.5 * (circleSpacing + squareSpacing));
  return res;
}

//------------------------------------------------------------------------------
// The hybrid boundary layer (vtkMatrixTreeTetSceneSource::HybridBoundaryLayer) over the layer
// points: id(i, j, k) = layerIds[j * ringSize + k * nTheta + i % nTheta], angle i, radius j
// (0 the wall, layers the outer surface that TetGen kept), height k. A hexahedron's faces of
// constant radius split along the diagonal (i, k)-(i + 1, k + 1), as TetGen's surface is.
bool AddHybridLayer(TetMesh& mesh, const std::vector<vtkIdType>& layerIds, std::size_t ringSize,
  int nTheta, int nZ, int layers, MixedCells& cells, std::string& error)
{
  auto id = [&](int i, int j, int k) { return layerIds[j * ringSize + k * nTheta + i % nTheta]; };
  auto point = [&](vtkIdType p) { return mesh.GetPoint(p); };
  // The exact sign of (b - a) x (c - a) . (d - a): positive when d lies on the side the triangle
  // abc faces (the sign of a positively oriented VTK tetrahedron a, b, c, d).
  auto facing = [&](vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d)
  { return mtTetrahedronOrientation(point(a), point(b), point(c), point(d)); };
  for (int j = 0; j < layers; ++j)
  {
    for (int k = 0; k < nZ; ++k)
    {
      for (int i = 0; i < nTheta; ++i)
      {
        // Corners on the inner (r_j) and outer (r_j+1) faces: a (i, k), b (i+1, k),
        // c (i+1, k+1), d (i, k+1).
        const vtkIdType a = id(i, j, k), b = id(i + 1, j, k), c = id(i + 1, j, k + 1),
                        d = id(i, j, k + 1);
        const vtkIdType A = id(i, j + 1, k), B = id(i + 1, j + 1, k), C = id(i + 1, j + 1, k + 1),
                        D = id(i, j + 1, k + 1);
        if (j + 1 < layers)
        {
          // Two prisms: VTK's wedge has its first triangle facing away from the second.
          for (const auto& w : { std::array<vtkIdType, 6>{ a, b, c, A, B, C },
                 std::array<vtkIdType, 6>{ a, c, d, A, C, D } })
          {
            if (facing(w[0], w[1], w[2], w[3]) < 0)
            {
              cells.Add(VTK_WEDGE, { w[0], w[1], w[2], w[3], w[4], w[5] });
            }
            else
            {
              cells.Add(VTK_WEDGE, { w[0], w[2], w[1], w[3], w[5], w[4] });
            }
          }
          continue;
        }
        // The outermost layer: its center, 4 pyramids on the side faces, 4 tetrahedra.
        double center[3] = { 0, 0, 0 };
        for (vtkIdType corner : { a, b, c, d, A, B, C, D })
        {
          for (int x = 0; x < 3; ++x)
          {
            center[x] += 0.125 * point(corner)[x];
          }
        }
        const vtkIdType m = mesh.GetNumberOfPoints();
        mesh.Points.insert(mesh.Points.end(), center, center + 3);
        // VTK's pyramid has its base facing its apex.
        for (const auto& q :
          { std::array<vtkIdType, 4>{ a, b, B, A }, std::array<vtkIdType, 4>{ d, c, C, D },
            std::array<vtkIdType, 4>{ a, d, D, A }, std::array<vtkIdType, 4>{ b, c, C, B } })
        {
          if (facing(q[0], q[1], q[2], m) > 0)
          {
            cells.Add(VTK_PYRAMID, { q[0], q[1], q[2], q[3], m });
          }
          else
          {
            cells.Add(VTK_PYRAMID, { q[0], q[3], q[2], q[1], m });
          }
        }
        for (const auto& t :
          { std::array<vtkIdType, 3>{ a, b, c }, std::array<vtkIdType, 3>{ a, c, d },
            std::array<vtkIdType, 3>{ A, B, C }, std::array<vtkIdType, 3>{ A, C, D } })
        {
          std::array<vtkIdType, 4> ids = { t[0], t[1], t[2], m };
          const int orientation =
            mtTetrahedronOrientation(point(ids[0]), point(ids[1]), point(ids[2]), point(ids[3]));
          if (orientation == 0)
          {
            error = "a boundary layer tetrahedron is flat.";
            return false;
          }
          if (orientation < 0)
          {
            std::swap(ids[0], ids[1]);
          }
          cells.Add(VTK_TETRA, { ids[0], ids[1], ids[2], ids[3] });
        }
      }
    }
  }
  for (signed char sign : SplitOrientations(mesh, cells))
  {
    if (sign == 0)
    {
      error = "a boundary layer cell has a flat part.";
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
// The channel: TetGen's surface, then TetGen, then the boundary layer.
bool BuildChannel(vtkIdType target, bool hybrid, vtkTetGenMesher* mesher, TetMesh& mesh,
  MixedCells& layerCells, std::string& error)
{
  const ChannelResolution res = ChooseChannelResolution(target);
  const int nTheta = res.NTheta;
  const double outer = CylinderRadius + LayerThickness;

  // Angles -45 deg + 360 deg i / NTheta, so that point 0 faces the O-grid square's corner.
  std::vector<double> cosTheta(nTheta);
  std::vector<double> sinTheta(nTheta);
  for (int i = 0; i < nTheta; ++i)
  {
    const double theta = vtkMath::Pi() * (-0.25 + 2.0 * i / nTheta);
    cosTheta[i] = std::cos(theta);
    sinTheta[i] = std::sin(theta);
  }
  auto cylinderPoint = [&](int i, double r, double z)
  {
    i %= nTheta;
    return std::array<double, 3>{ CylinderX + r * cosTheta[i], CylinderY + r * sinTheta[i], z };
  };
  std::vector<double> zc;
  AppendSegments(zc, ChannelBounds[4], ChannelBounds[5], res.NZ);

  // Breakpoints of the box faces: the O-grid square's sides carry NTheta / 4 segments each.
  const int quarter = nTheta / 4;
  const double h = res.FarSpacing;
  const double x0 = CylinderX - OGridHalfWidth;
  const double x1 = CylinderX + OGridHalfWidth;
  const double y0 = CylinderY - OGridHalfWidth;
  const double y1 = CylinderY + OGridHalfWidth;
  std::vector<double> xs;
  AppendSegments(xs, ChannelBounds[0], x0, SegmentCount(x0 - ChannelBounds[0], h));
  const int ix0 = static_cast<int>(xs.size()) - 1;
  AppendSegments(xs, x0, x1, quarter);
  const int ix1 = static_cast<int>(xs.size()) - 1;
  AppendSegments(xs, x1, ChannelBounds[1], SegmentCount(ChannelBounds[1] - x1, h));
  std::vector<double> ys;
  AppendSegments(ys, ChannelBounds[2], y0, SegmentCount(y0 - ChannelBounds[2], h));
  const int iy0 = static_cast<int>(ys.size()) - 1;
  AppendSegments(ys, y0, y1, quarter);
  const int iy1 = static_cast<int>(ys.size()) - 1;
  AppendSegments(ys, y1, ChannelBounds[3], SegmentCount(ChannelBounds[3] - y1, h));
  std::vector<double> zs;
  AppendSegments(
    zs, ChannelBounds[4], ChannelBounds[5], SegmentCount(ChannelBounds[5] - ChannelBounds[4], h));

  mtSurfaceBuilder plc;
  // 1. The boundary layer's outer surface, split like the Kuhn tetrahedra split their faces:
  //    along the diagonal from (i, k) to (i + 1, k + 1). TetGen's domain lies outside.
  std::vector<vtkIdType> cylinderIds(static_cast<std::size_t>(nTheta) * (res.NZ + 1));
  for (int k = 0; k <= res.NZ; ++k)
  {
    for (int i = 0; i < nTheta; ++i)
    {
      cylinderIds[k * nTheta + i] = plc.AddPoint(cylinderPoint(i, outer, zc[k]));
    }
  }
  for (int k = 0; k < res.NZ; ++k)
  {
    for (int i = 0; i < nTheta; ++i)
    {
      const int next = (i + 1) % nTheta;
      const double inward[3] = { -std::cos(vtkMath::Pi() * (-0.25 + (2.0 * i + 1.0) / nTheta)),
        -std::sin(vtkMath::Pi() * (-0.25 + (2.0 * i + 1.0) / nTheta)), 0.0 };
      const vtkIdType a = cylinderIds[k * nTheta + i];
      const vtkIdType b = cylinderIds[k * nTheta + next];
      const vtkIdType c = cylinderIds[(k + 1) * nTheta + next];
      const vtkIdType d = cylinderIds[(k + 1) * nTheta + i];
      plc.AddTriangle(a, b, c, inward);
      plc.AddTriangle(a, c, d, inward);
    }
  }

  // 2. The faces z = 0 and z = 4: a tensor grid with the square around the cylinder left out,
  //    and an O-grid from the circle out to that square.
  auto squarePoint = [&](int i, double z)
  {
    const int side = (i % nTheta) / quarter;
    const int j = (i % nTheta) % quarter;
    switch (side)
    {
      case 0:
        return std::array<double, 3>{ xs[ix1], ys[iy0 + j], z };
      case 1:
        return std::array<double, 3>{ xs[ix1 - j], ys[iy1], z };
      case 2:
        return std::array<double, 3>{ xs[ix0], ys[iy1 - j], z };
      default:
        return std::array<double, 3>{ xs[ix0 + j], ys[iy0], z };
    }
  };
  for (int side = 0; side < 2; ++side)
  {
    const double z = ChannelBounds[4 + side];
    const double outward[3] = { 0.0, 0.0, side ? 1.0 : -1.0 };
    for (std::size_t b = 0; b + 1 < ys.size(); ++b)
    {
      for (std::size_t a = 0; a + 1 < xs.size(); ++a)
      {
        if (static_cast<int>(a) >= ix0 && static_cast<int>(a) < ix1 && static_cast<int>(b) >= iy0 &&
          static_cast<int>(b) < iy1)
        {
          continue;
        }
        plc.AddQuad(plc.AddPoint(xs[a], ys[b], z), plc.AddPoint(xs[a + 1], ys[b], z),
          plc.AddPoint(xs[a + 1], ys[b + 1], z), plc.AddPoint(xs[a], ys[b + 1], z), outward);
      }
    }
    auto ring = [&](int k, int i)
    {
      if (k == 0)
      {
        return plc.AddPoint(cylinderPoint(i, outer, z));
      }
      if (k == res.OGridRings)
      {
        return plc.AddPoint(squarePoint(i, z));
      }
      const std::array<double, 3> c = cylinderPoint(i, outer, z);
      const std::array<double, 3> s = squarePoint(i, z);
      const double t = static_cast<double>(k) / res.OGridRings;
      return plc.AddPoint(c[0] + (s[0] - c[0]) * t, c[1] + (s[1] - c[1]) * t, z);
    };
    for (int k = 0; k < res.OGridRings; ++k)
    {
      for (int i = 0; i < nTheta; ++i)
      {
        plc.AddQuad(ring(k, i), ring(k, i + 1), ring(k + 1, i + 1), ring(k + 1, i), outward);
      }
    }
  }

  // 3. The faces x = 0, x = 20 (over ys, zs) and y = 0, y = 8 (over xs, zs).
  for (int side = 0; side < 2; ++side)
  {
    const double x = ChannelBounds[side];
    const double outward[3] = { side ? 1.0 : -1.0, 0.0, 0.0 };
    for (std::size_t c = 0; c + 1 < zs.size(); ++c)
    {
      for (std::size_t b = 0; b + 1 < ys.size(); ++b)
      {
        plc.AddQuad(plc.AddPoint(x, ys[b], zs[c]), plc.AddPoint(x, ys[b + 1], zs[c]),
          plc.AddPoint(x, ys[b + 1], zs[c + 1]), plc.AddPoint(x, ys[b], zs[c + 1]), outward);
      }
    }
  }
  for (int side = 0; side < 2; ++side)
  {
    const double y = ChannelBounds[2 + side];
    const double outward[3] = { 0.0, side ? 1.0 : -1.0, 0.0 };
    for (std::size_t c = 0; c + 1 < zs.size(); ++c)
    {
      for (std::size_t a = 0; a + 1 < xs.size(); ++a)
      {
        plc.AddQuad(plc.AddPoint(xs[a], y, zs[c]), plc.AddPoint(xs[a + 1], y, zs[c]),
          plc.AddPoint(xs[a + 1], y, zs[c + 1]), plc.AddPoint(xs[a], y, zs[c + 1]), outward);
      }
    }
  }

  // 4. TetGen fills the box outside the boundary layer, keeping the surface as it is.
  mesher->SetQualityMeshing(true);
  mesher->SetMaximumVolume(res.MaximumVolume);
  mesher->SetPreserveSurface(true);
  if (!mtRunTetGen(mesher, plc.GetPolyData(), nullptr, mesh, error))
  {
    return false;
  }

  // 5. The boundary layer: layer radii r_0 = R < r_1 < ... < r_Layers = R + thickness, graded
  //    geometrically; the outermost ring of points is TetGen's input, found by input id.
  std::vector<double> radii(res.Layers + 1);
  for (int j = 0; j < res.Layers; ++j)
  {
    radii[j] =
      CylinderRadius + res.FirstLayer * (std::pow(res.Growth, j) - 1.0) / (res.Growth - 1.0);
  }
  radii[res.Layers] = outer;
  const std::size_t ringSize = static_cast<std::size_t>(nTheta) * (res.NZ + 1);
  std::vector<vtkIdType> layerIds(ringSize * (res.Layers + 1));
  for (int j = 0; j <= res.Layers; ++j)
  {
    for (int k = 0; k <= res.NZ; ++k)
    {
      for (int i = 0; i < nTheta; ++i)
      {
        vtkIdType& id = layerIds[j * ringSize + k * nTheta + i];
        if (j == res.Layers)
        {
          id = cylinderIds[k * nTheta + i];
          continue;
        }
        const std::array<double, 3> p = cylinderPoint(i, radii[j], zc[k]);
        id = mesh.GetNumberOfPoints();
        mesh.Points.insert(mesh.Points.end(), p.begin(), p.end());
      }
    }
  }
  if (hybrid)
  {
    return AddHybridLayer(mesh, layerIds, ringSize, nTheta, res.NZ, res.Layers, layerCells, error);
  }
  // Kuhn's split of each hexahedron (index offsets in theta, r, z): one tetrahedron per order of
  // the three axes, walking from corner (0,0,0) to (1,1,1); neighbours split shared faces alike.
  static const int orders[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int j = 0; j < res.Layers; ++j)
  {
    for (int k = 0; k < res.NZ; ++k)
    {
      for (int i = 0; i < nTheta; ++i)
      {
        for (const auto& order : orders)
        {
          int offset[3] = { 0, 0, 0 };
          vtkIdType ids[4];
          for (int v = 0; v < 4; ++v)
          {
            if (v > 0)
            {
              offset[order[v - 1]] = 1;
            }
            ids[v] = layerIds[(j + offset[1]) * ringSize + (k + offset[2]) * nTheta +
              (i + offset[0]) % nTheta];
          }
          const int orientation = mtTetrahedronOrientation(mesh.GetPoint(ids[0]),
            mesh.GetPoint(ids[1]), mesh.GetPoint(ids[2]), mesh.GetPoint(ids[3]));
          if (orientation == 0)
          {
            error = "a boundary layer tetrahedron is flat.";
            return false;
          }
          if (orientation < 0)
          {
            std::swap(ids[0], ids[1]);
          }
          mesh.Cells.insert(mesh.Cells.end(), ids, ids + 4);
        }
      }
    }
  }
  return true;
}

//------------------------------------------------------------------------------
// Applies the FarFromOrigin transform to the points of `data`.
void ApplyFarTransform(vtkPolyData* data, const mtFarTransform& transform)
{
  mtSceneMesh moved(1);
  moved.Points.resize(3 * data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    data->GetPoint(i, moved.GetPoint(i));
  }
  transform.Apply(moved.Points.data(), moved.GetNumberOfPoints());
  data->SetPoints(moved.NewPoints());
}
} // namespace

//==============================================================================
vtkMatrixTreeTetSceneSource::vtkMatrixTreeTetSceneSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
const char* vtkMatrixTreeTetSceneSource::GetSceneAsString()
{
  switch (this->Scene)
  {
    case UNIT_CUBE:
      return "UnitCube";
    case CHANNEL:
      return "Channel";
    case SLIVERS:
      return "Slivers";
    default:
      return "Unknown";
  }
}

//------------------------------------------------------------------------------
void vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(const double x[3], double u[3])
{
  const double dx = x[0] - CylinderX;
  const double dy = x[1] - CylinderY;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  u[0] = u[1] = u[2] = 0.0;
  if (!(r > CylinderRadius))
  {
    return;
  }
  const double a2 = CylinderRadius * CylinderRadius;
  const double r4 = r2 * r2;
  const double noSlip = -std::expm1(-(r - CylinderRadius) / NoSlipLength);
  u[0] = noSlip * FreeStreamVelocity * (1.0 - a2 * (dx * dx - dy * dy) / r4);
  u[1] = noSlip * (-2.0 * FreeStreamVelocity * a2 * dx * dy / r4);
}

//------------------------------------------------------------------------------
double vtkMatrixTreeTetSceneSource::EvaluateChannelPressure(const double x[3])
{
  const double dx = x[0] - CylinderX;
  const double dy = x[1] - CylinderY;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  const double u2 = FreeStreamVelocity * FreeStreamVelocity;
  if (!(r > CylinderRadius))
  {
    const double sinTheta = r > 0.0 ? dy / r : 0.0; // the wall value: |u|^2 = 4 U^2 sin^2
    return 0.5 * u2 * (1.0 - 4.0 * sinTheta * sinTheta);
  }
  const double a2 = CylinderRadius * CylinderRadius;
  const double r4 = r2 * r2;
  const double u = FreeStreamVelocity * (1.0 - a2 * (dx * dx - dy * dy) / r4);
  const double v = -2.0 * FreeStreamVelocity * a2 * dx * dy / r4;
  return 0.5 * (u2 - (u * u + v * v));
}

//------------------------------------------------------------------------------
void vtkMatrixTreeTetSceneSource::GetChannelBounds(double bounds[6])
{
  std::copy(ChannelBounds, ChannelBounds + 6, bounds);
}

void vtkMatrixTreeTetSceneSource::GetCylinderCenter(double center[3])
{
  center[0] = CylinderX;
  center[1] = CylinderY;
  center[2] = 0.5 * (ChannelBounds[4] + ChannelBounds[5]);
}

double vtkMatrixTreeTetSceneSource::GetCylinderRadius()
{
  return CylinderRadius;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeTetSceneSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  output->Initialize();
  this->UpdateProgress(0.0);

  const vtkIdType target = this->TargetNumberOfCells;
  vtkNew<vtkTetGenMesher> mesher;
  TetMesh mesh;
  MixedCells layerCells; // the hybrid boundary layer, after the tetrahedra of `mesh`
  std::string error;
  bool ok = true;
  vtkSmartPointer<vtkPolyData> sliverSurface;
  vtkSmartPointer<vtkPolyData> sliverPoints;
  switch (this->Scene)
  {
    case UNIT_CUBE:
      mesher->SetQualityMeshing(true);
      mesher->SetMaximumVolume(MaximumVolumeForCells(static_cast<double>(target), 1.0, 6.0));
      ok = mtRunTetGen(mesher, UnitCubeSurface(), nullptr, mesh, error);
      break;
    case CHANNEL:
      ok = BuildChannel(target, this->HybridBoundaryLayer, mesher, mesh, layerCells, error);
      break;
    case SLIVERS:
    default:
    {
      // n^3, (n+1) n^2, (n+1)^2 n or (n+1)^3 lattice cubes, whichever is closest to the target.
      const double cubes = static_cast<double>(target) / SliverCellsPerCube;
      const int base = std::max(1, static_cast<int>(std::floor(std::cbrt(cubes))));
      int n[3] = { base, base, base };
      double best = VTK_DOUBLE_MAX;
      for (int extra = 0; extra <= 3; ++extra)
      {
        const int candidate[3] = { base + (extra > 0), base + (extra > 1), base + (extra > 2) };
        const double count = static_cast<double>(candidate[0]) * candidate[1] * candidate[2];
        if (std::abs(std::log(count / cubes)) < best)
        {
          best = std::abs(std::log(count / cubes));
          std::copy(candidate, candidate + 3, n);
        }
      }
      SliverInput(n, this->Seed, sliverSurface, sliverPoints);
      mesher->SetQualityMeshing(false);
      ok = mtRunTetGen(mesher, sliverSurface, sliverPoints, mesh, error);
      break;
    }
  }
  if (!ok)
  {
    vtkErrorMacro("Generating the " << this->GetSceneAsString() << " scene with " << target
                                    << " target cells failed: " << error);
    return 0;
  }
  this->UpdateProgress(0.8);

  // Point data of the channel, in channel units.
  vtkNew<vtkDoubleArray> velocity;
  vtkNew<vtkDoubleArray> pressure;
  if (this->Scene == CHANNEL)
  {
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    velocity->SetNumberOfTuples(mesh.GetNumberOfPoints());
    pressure->SetName("pressure");
    pressure->SetNumberOfTuples(mesh.GetNumberOfPoints());
    for (vtkIdType i = 0; i < mesh.GetNumberOfPoints(); ++i)
    {
      double u[3];
      vtkMatrixTreeTetSceneSource::EvaluateChannelVelocity(mesh.GetPoint(i), u);
      velocity->SetTypedTuple(i, u);
      pressure->SetValue(i, vtkMatrixTreeTetSceneSource::EvaluateChannelPressure(mesh.GetPoint(i)));
    }
  }

  if (this->FarFromOrigin)
  {
    const mtFarTransform transform = mesh.ComputeFarTransform(FarMeanEdgeLength, FarCenter);
    if (this->Scene == SLIVERS)
    {
      // Rounding near 1e6 could turn the flattest slivers over: tetrahedralize the moved points.
      ApplyFarTransform(sliverSurface, transform);
      ApplyFarTransform(sliverPoints, transform);
      TetMesh far;
      if (!mtRunTetGen(mesher, sliverSurface, sliverPoints, far, error))
      {
        vtkErrorMacro(
          "Generating the far " << this->GetSceneAsString() << " scene failed: " << error);
        return 0;
      }
      mesh = std::move(far);
    }
    else
    {
      const std::vector<signed char> layerSigns = SplitOrientations(mesh, layerCells);
      transform.Apply(mesh.Points.data(), mesh.GetNumberOfPoints());
      if (SplitOrientations(mesh, layerCells) != layerSigns)
      {
        vtkErrorMacro("A boundary layer cell of the "
          << this->GetSceneAsString()
          << " scene turned over or flattened when moved to 1e6; refusing the mesh.");
        return 0;
      }
      for (vtkIdType t = 0; t < mesh.GetNumberOfCells(); ++t)
      {
        const vtkIdType* ids = mesh.Cells.data() + 4 * t;
        if (mtTetrahedronOrientation(mesh.GetPoint(ids[0]), mesh.GetPoint(ids[1]),
              mesh.GetPoint(ids[2]), mesh.GetPoint(ids[3])) <= 0)
        {
          vtkErrorMacro("Cell " << t << " of the " << this->GetSceneAsString()
                                << " scene is no longer positively oriented after moving it "
                                   "to 1e6; refusing the mesh.");
          return 0;
        }
      }
    }
  }
  this->UpdateProgress(0.9);

  // Copy out.
  output->SetPoints(mesh.NewPoints());
  if (layerCells.GetNumberOfCells() == 0)
  {
    output->SetCells(VTK_TETRA, mesh.NewCells());
  }
  else
  {
    // TetGen's tetrahedra, then the boundary layer's cells.
    const vtkIdType tets = mesh.GetNumberOfCells();
    const vtkIdType total = tets + layerCells.GetNumberOfCells();
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(total);
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues(total + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues(
      static_cast<vtkIdType>(mesh.Cells.size() + layerCells.Connectivity.size()));
    std::copy(mesh.Cells.begin(), mesh.Cells.end(), connectivity->GetPointer(0));
    std::copy(layerCells.Connectivity.begin(), layerCells.Connectivity.end(),
      connectivity->GetPointer(0) + mesh.Cells.size());
    for (vtkIdType c = 0; c < tets; ++c)
    {
      types->SetValue(c, VTK_TETRA);
      offsets->SetValue(c, 4 * c);
    }
    for (vtkIdType c = 0; c <= layerCells.GetNumberOfCells(); ++c)
    {
      if (c < layerCells.GetNumberOfCells())
      {
        types->SetValue(tets + c, layerCells.Types[c]);
      }
      offsets->SetValue(tets + c, 4 * tets + layerCells.Offsets[c]);
    }
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    output->SetCells(types, cells);
  }
  if (this->Scene == CHANNEL)
  {
    output->GetPointData()->AddArray(velocity);
    output->GetPointData()->AddArray(pressure);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeTetSceneSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->GetSceneAsString() << "\n";
  os << indent << "Target Number Of Cells: " << this->TargetNumberOfCells << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "Far From Origin: " << (this->FarFromOrigin ? "On" : "Off") << "\n";
  os << indent << "Hybrid Boundary Layer: " << (this->HybridBoundaryLayer ? "On" : "Off") << "\n";
}
