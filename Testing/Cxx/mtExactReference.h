/**
 * @file mtExactReference.h
 * @brief Independent references for tests and benchmarks: exact point location by brute force
 * over a uniform binning (no matrix tree involved), and first ray hits by a uniform grid walk
 * with the double watertight test.
 */
#ifndef mtExactReference_h
#define mtExactReference_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <array>
#include <vector>

class vtkPolyData;
class vtkUnstructuredGrid;

namespace mt
{
namespace test
{
/** The smallest id of the cells whose closed region holds a point, by exact predicates. A
 * tetrahedron's region is itself; another linear volume cell's is the union of the closed
 * tetrahedra of its conforming split (mtSplitCell, the rule that defines a cell with twisted
 * faces); cells of lower dimension have none. */
class ExactPointReference
{
public:
  explicit ExactPointReference(vtkUnstructuredGrid* mesh);
  /** The cell (smallest id) whose closed region holds p, or -1. */
  vtkIdType Locate(const double p[3]) const;
  /** Whether the closed region of cell c holds p, exactly. */
  bool Contains(vtkIdType c, const double p[3]) const;

private:
  void Range(const double p[3], int b[3]) const;
  bool TetContains(vtkIdType tet, const double p[3]) const;
  std::vector<std::array<std::array<double, 3>, 4>> Tets;
  std::vector<vtkIdType> CellOf;   // the cell of each tetrahedron
  std::vector<vtkIdType> FirstTet; // cell c's tetrahedra: FirstTet[c] to FirstTet[c + 1]
  int Grid = 1;
  double Lo[3], Size[3];
  std::vector<std::vector<vtkIdType>> Bins;
};

/** The same by brute force in exact rationals (GMP), sharing no code with the library's
 * predicates: the referee for scales where floating-point expansions over- or underflow. */
class RationalPointReference
{
public:
  explicit RationalPointReference(vtkUnstructuredGrid* mesh);
  /** The cell (smallest id) whose closed tetrahedron holds p, or -1. */
  vtkIdType Locate(const double p[3]) const;

private:
  std::vector<std::array<std::array<double, 3>, 4>> Tets;
};

/** First hits of rays on a triangle surface: a uniform grid of triangle references walked cell
 * by cell (Amanatides and Woo), the double watertight test on every triangle of a cell. */
class RayReference
{
public:
  explicit RayReference(vtkPolyData* surface);
  /** The cell first hit by org + t dir, t in [0, tMax] (ties: smallest id), or -1; and t. */
  vtkIdType FirstHit(const double org[3], const double dir[3], double tMax, double& t) const;

private:
  std::vector<std::array<double, 9>> Triangles;
  std::vector<vtkIdType> CellOf;
  int Dims[3];
  double Lo[3], Size[3];
  std::vector<std::vector<int>> Bins;
};
/** Whether the ray org + t dir, t in (0, tMax), crosses the open triangle (a, b, c), decided
 * in exact rationals (GMP) from the doubles as given, with no tolerance: the referee for rays
 * whose crossing lies a few ulps from an edge. */
bool RationalRayCrossesTriangleInterior(const double org[3], const double dir[3], const double a[3],
  const double b[3], const double c[3], double tMax);
} // namespace test
} // namespace mt

#endif
