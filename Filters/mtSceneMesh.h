/**
 * @file mtSceneMesh.h
 * @brief The flat mesh the scene generators build before handing it to VTK (internal).
 *
 * Points as xyz triples, cells as CellSize point ids each (3: triangles, 4: tetrahedra), plus
 * the FarFromOrigin transform both scene sources share.
 */
#ifndef mtSceneMesh_h
#define mtSceneMesh_h

#include "vtkCellArray.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <array>
#include <map>
#include <string>
#include <vector>

class vtkPolyData;
class vtkTetGenMesher;

/** Scale about a center, then move the center to (Target, Target, Target). */
struct mtFarTransform
{
  double Center[3] = { 0.0, 0.0, 0.0 };
  double Scale = 1.0;
  double Target = 1.0e6;

  /** Transforms `count` points stored as xyz triples, in place. */
  void Apply(double* xyz, vtkIdType count) const;
};

struct mtSceneMesh
{
  explicit mtSceneMesh(int cellSize)
    : CellSize(cellSize)
  {
  }

  int CellSize;
  std::vector<double> Points;
  std::vector<vtkIdType> Cells;

  vtkIdType GetNumberOfPoints() const { return static_cast<vtkIdType>(this->Points.size() / 3); }
  vtkIdType GetNumberOfCells() const
  {
    return static_cast<vtkIdType>(this->Cells.size() / this->CellSize);
  }
  double* GetPoint(vtkIdType i) { return this->Points.data() + 3 * i; }
  const double* GetPoint(vtkIdType i) const { return this->Points.data() + 3 * i; }
  const vtkIdType* GetCell(vtkIdType c) const { return this->Cells.data() + this->CellSize * c; }

  /**
   * The FarFromOrigin transform: about the center of the bounds, by the factor that makes the
   * mean edge length (over every edge of every cell) `meanEdgeLength`, to `target`.
   */
  mtFarTransform ComputeFarTransform(double meanEdgeLength, double target) const;

  /** The points as double vtkPoints, and the cells as a vtkCellArray of fixed size. */
  vtkSmartPointer<vtkPoints> NewPoints() const;
  vtkSmartPointer<vtkCellArray> NewCells() const;
};

//------------------------------------------------------------------------------
/** A triangle surface whose points are merged by exact coordinates (pieces that share points
 * computed from the same numbers then conform without a tolerance). */
class mtSurfaceBuilder
{
public:
  vtkIdType AddPoint(double x, double y, double z);
  vtkIdType AddPoint(const std::array<double, 3>& p) { return this->AddPoint(p[0], p[1], p[2]); }
  /** The triangle (a, b, c), wound so that its normal points along `outward`. */
  void AddTriangle(vtkIdType a, vtkIdType b, vtkIdType c, const double outward[3]);
  /** The quad (a, b, c, d), split along its shorter diagonal. */
  void AddQuad(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d, const double outward[3]);
  vtkIdType GetId(const std::array<double, 3>& p) const { return this->Ids.at(p); }
  vtkSmartPointer<vtkPolyData> GetPolyData() const;

private:
  std::map<std::array<double, 3>, vtkIdType> Ids;
  std::vector<double> Points;
  std::vector<vtkIdType> Triangles;
};

/** Runs `mesher` on `surface` (and the points `inserted`, or null) into `mesh` (tetrahedra);
 * on failure returns false and the mesher's error. */
bool mtRunTetGen(vtkTetGenMesher* mesher, vtkPolyData* surface, vtkPolyData* inserted,
  mtSceneMesh& mesh, std::string& error);

#endif
