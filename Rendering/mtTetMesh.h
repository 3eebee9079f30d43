/**
 * @file mtTetMesh.h
 * @brief A tetrahedral mesh prepared for ray walking: face adjacency, the boundary triangles
 *        (for the matrix tree's first hits) and the walk of a ray through the tetrahedra.
 *
 * Linear volume cells other than tetrahedra are split by the locator's conforming rule
 * (mtCellSplit.h); cells of lower dimension are left out. Face f of a tetrahedron is the face
 * opposite its vertex f. The walk enters a tetrahedron
 * through a face, leaves through the face whose plane the ray crosses first, and follows the
 * neighbor across it: exact per-tetrahedron segments, each with the barycentric weights of
 * its end points.
 */
#ifndef mtTetMesh_h
#define mtTetMesh_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>
#include <vector>

class vtkPolyData;
class vtkUnstructuredGrid;

class mtTetMesh
{
public:
  /** Topology (adjacency and boundary) from the grid's cells, and its points. False with an
   * error when a volume cell is not linear (or not one mtCellSplit takes) or the grid has no
   * volume cells. */
  bool Build(vtkUnstructuredGrid* grid, std::string& error);

  /** Points only (same cells): the deforming-mesh path. */
  void UpdatePoints(vtkUnstructuredGrid* grid);

  vtkIdType GetNumberOfTets() const { return static_cast<vtkIdType>(this->Tets.size() / 4); }

  /** The boundary faces as triangles over the grid's points; BoundaryFace(k) is tet * 4 + face
   * of triangle k. */
  vtkPolyData* GetBoundary() const { return this->Boundary; }
  vtkIdType BoundaryFace(vtkIdType triangle) const { return this->BoundaryFaces[triangle]; }

  /** One tetrahedron's piece of a ray. */
  struct Segment
  {
    vtkIdType Tet;
    double T0, T1;       // ray parameters of entry and exit
    double W0[4], W1[4]; // barycentric weights of the entry and exit points
  };

  /**
   * Walks the ray origin + t direction from t0 in tetrahedron `tet`, entered through face
   * `face` (-1: unknown), calling `visit(segment)` for each segment until t reaches tMax,
   * visit returns false, or the ray leaves the mesh. Returns the parameter where it stopped
   * (>= tMax when it reached it) and sets `left` when it left through a boundary face.
   */
  template <typename Visit>
  double Walk(const double origin[3], const double direction[3], double t0, double tMax,
    vtkIdType tet, int face, bool& left, Visit&& visit) const;

  const double* Point(vtkIdType p) const { return &this->Points[3 * p]; }
  const vtkIdType* Tet(vtkIdType t) const { return &this->Tets[4 * t]; }
  /** The grid's cell that tetrahedron t is part of (cells other than tetrahedra are split). */
  vtkIdType CellOfTet(vtkIdType t) const { return this->TetCells[t]; }

private:
  std::vector<double> Points;
  std::vector<vtkIdType> Tets;
  std::vector<vtkIdType> TetCells;
  std::vector<vtkIdType> Neighbors; // tet * 4 + face -> neighbor tet, -1 on the boundary
  std::vector<vtkIdType> BoundaryFaces;
  vtkSmartPointer<vtkPolyData> Boundary;
  vtkIdType PointCount = 0;
};

//------------------------------------------------------------------------------
template <typename Visit>
double mtTetMesh::Walk(const double origin[3], const double direction[3], double t0, double tMax,
  vtkIdType tet, int face, bool& left, Visit&& visit) const
{
  left = false;
  double t = t0;
  double wIn[4] = { 0, 0, 0, 0 };
  bool haveIn = false;
  const vtkIdType guard = 4 * this->GetNumberOfTets() + 16;
  for (vtkIdType step = 0; step < guard && tet >= 0; ++step)
  {
    const vtkIdType* v = this->Tet(tet);
    // Barycentric weight f of a point x: n_f . (x - a_f) / n_f . (v_f - a_f), with n_f the
    // normal of face f (opposite vertex f) and a_f one of its vertices. Along the ray it is
    // linear in t: w_f(t) = (c_f + t g_f).
    double c[4], g[4];
    for (int f = 0; f < 4; ++f)
    {
      const double* a = this->Point(v[(f + 1) % 4]);
      const double* b = this->Point(v[(f + 2) % 4]);
      const double* e = this->Point(v[(f + 3) % 4]);
      const double* opposite = this->Point(v[f]);
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { e[0] - a[0], e[1] - a[1], e[2] - a[2] };
      const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      const double h =
        n[0] * (opposite[0] - a[0]) + n[1] * (opposite[1] - a[1]) + n[2] * (opposite[2] - a[2]);
      if (h == 0.0)
      {
        c[f] = 0.25;
        g[f] = 0.0;
        continue;
      }
      c[f] =
        (n[0] * (origin[0] - a[0]) + n[1] * (origin[1] - a[1]) + n[2] * (origin[2] - a[2])) / h;
      g[f] = (n[0] * direction[0] + n[1] * direction[1] + n[2] * direction[2]) / h;
    }
    // A boundary face the ray leaves through (its origin is inside the mesh, or rounding
    // found the face it just left) is no entry: report it as left, the caller searches on.
    if (!haveIn && face >= 0 && g[face] <= 0.0)
    {
      left = true;
      return t;
    }
    // The exit: the face whose weight reaches zero first after t (weights decreasing along
    // the ray), other than the entry face.
    int exitFace = -1;
    double tExit = 0.0;
    for (int f = 0; f < 4; ++f)
    {
      if (f == face || g[f] >= 0.0)
      {
        continue;
      }
      const double tf = -c[f] / g[f];
      if (exitFace < 0 || tf < tExit)
      {
        exitFace = f;
        tExit = tf;
      }
    }
    if (exitFace < 0)
    {
      return t; // degenerate (the ray runs along a face): stop this walk
    }
    tExit = tExit > t ? tExit : t;
    Segment s;
    s.Tet = tet;
    s.T0 = t;
    s.T1 = tExit < tMax ? tExit : tMax;
    for (int f = 0; f < 4; ++f)
    {
      s.W0[f] = haveIn ? wIn[f] : c[f] + t * g[f];
      s.W1[f] = c[f] + s.T1 * g[f];
    }
    if (s.T1 > s.T0 && !visit(s))
    {
      return s.T1;
    }
    if (tExit >= tMax)
    {
      return tMax;
    }
    const vtkIdType next = this->Neighbors[4 * tet + exitFace];
    if (next < 0)
    {
      left = true;
      return tExit;
    }
    // The entry face of the neighbor is the one across from this tetrahedron.
    int entry = -1;
    for (int f = 0; f < 4; ++f)
    {
      if (this->Neighbors[4 * next + f] == tet)
      {
        entry = f;
        break;
      }
    }
    // Carry the exit weights into the neighbor's vertex order.
    const vtkIdType* nv = this->Tet(next);
    for (int f = 0; f < 4; ++f)
    {
      wIn[f] = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        if (nv[f] == v[k])
        {
          wIn[f] = k == exitFace ? 0.0 : s.W1[k];
        }
      }
    }
    haveIn = true;
    tet = next;
    face = entry;
    t = tExit;
  }
  return t;
}

#endif
