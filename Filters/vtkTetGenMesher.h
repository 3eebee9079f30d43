/**
 * @class   vtkTetGenMesher
 * @brief   Meshes the inside of a closed triangle surface into tetrahedra with TetGen.
 *
 * Input port 0: a closed, manifold vtkPolyData surface whose polygons (triangles, planar
 * polygons or triangle strips) bound one or more volumes. Optional input port 1: a vtkPointSet
 * whose points are inserted into the mesh as well (TetGen's `-i`): with quality meshing off
 * this gives Delaunay meshes of a given point cloud, sliver tetrahedra included.
 *
 * The output is a vtkUnstructuredGrid of VTK_TETRA cells, every one positively oriented
 * (det[p1-p0, p2-p0, p3-p0] > 0, decided with Shewchuk's exact orient3d). Input points come
 * first in the output, in input order (TetGen keeps them), followed by the Steiner points.
 *
 * Bad input never reaches TetGen: an empty surface, NaN or infinite coordinates, cells that are
 * not polygons, degenerate polygons, and surfaces that are not closed (an edge not shared by
 * exactly two polygons) each get an error that names the first offending cell, point or edge.
 * TetGen's own failures (a self-intersecting surface, features below its tolerance) become
 * VTK errors with TetGen's code; TetGen never terminates the process.
 *
 * @warning TetGen's switches are `p` (piecewise linear complex), `z` (zero-based), `Q` (quiet),
 * `q` (quality, from RadiusEdgeRatio and MinDihedralAngle), `a` (MaximumVolume), `Y`
 * (PreserveSurface) and `i` (inserted points); ExtraSwitches are appended verbatim.
 */
#ifndef vtkTetGenMesher_h
#define vtkTetGenMesher_h

#include "vtkMatrixTreeFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <string> // for std::string

class VTKMATRIXTREEFILTERS_EXPORT vtkTetGenMesher : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetGenMesher* New();
  vtkTypeMacro(vtkTetGenMesher, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Refine for quality (TetGen's `-q`). Default on. */
  vtkSetMacro(QualityMeshing, bool);
  vtkGetMacro(QualityMeshing, bool);
  vtkBooleanMacro(QualityMeshing, bool);
  ///@}

  ///@{
  /** Largest allowed radius-edge ratio under quality meshing (TetGen's default 2.0), at least
   * 1.2: below it TetGen may never finish (measured: 1.05 on a 24 x 24 vtkSphereSource ran past
   * 30 s; 1.1 made 188k tetrahedra of its 1k triangles; TetGen's manual warns below 1.0). */
  vtkSetClampMacro(RadiusEdgeRatio, double, 1.2, VTK_DOUBLE_MAX);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /** Smallest allowed dihedral angle in degrees under quality meshing (0: TetGen's default), at
   * most 18: above it TetGen may never finish (measured: 25 on a 24 x 24 vtkSphereSource ran
   * past 20 s, 18 took 0.05 s; 60-70 on a cube never finished). */
  vtkSetClampMacro(MinDihedralAngle, double, 0.0, 18.0);
  vtkGetMacro(MinDihedralAngle, double);
  ///@}

  ///@{
  /** Largest allowed tetrahedron volume (TetGen's `-a`); 0 (default) means no limit. */
  vtkSetClampMacro(MaximumVolume, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaximumVolume, double);
  ///@}

  ///@{
  /** Keep the input surface mesh unchanged, no Steiner points on it (TetGen's `-Y`). */
  vtkSetMacro(PreserveSurface, bool);
  vtkGetMacro(PreserveSurface, bool);
  vtkBooleanMacro(PreserveSurface, bool);
  ///@}

  ///@{
  /** Further TetGen switches, appended verbatim (for experts; default empty). */
  vtkSetStdStringFromCharMacro(ExtraSwitches);
  vtkGetCharFromStdStringMacro(ExtraSwitches);
  ///@}

  /** The switches the last run passed to TetGen. */
  const char* GetLastSwitches() const { return this->LastSwitches.c_str(); }

  /** Points to insert into the mesh (optional input port 1). */
  void SetInsertedPointsConnection(vtkAlgorithmOutput* output);
  void SetInsertedPointsData(vtkDataObject* points);

protected:
  vtkTetGenMesher();
  ~vtkTetGenMesher() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool QualityMeshing = true;
  double RadiusEdgeRatio = 2.0;
  double MinDihedralAngle = 0.0;
  double MaximumVolume = 0.0;
  bool PreserveSurface = false;
  std::string ExtraSwitches;
  std::string LastSwitches;

private:
  vtkTetGenMesher(const vtkTetGenMesher&) = delete;
  void operator=(const vtkTetGenMesher&) = delete;
};

#endif
