/**
 * @class   vtkMatrixTreeTetSceneSource
 * @brief   Deterministic tetrahedral test and benchmark scenes, from a few cells to millions.
 *
 * The output is a vtkUnstructuredGrid of VTK_TETRA cells only, every one positively oriented
 * (det[p1-p0, p2-p0, p3-p0] > 0, checked with the exact orient3d), with double precision
 * points. The same parameters give bit-identical output on every run. Three scenes:
 *
 *  - UNIT_CUBE: the cube [0,1]^3 meshed by vtkTetGenMesher with quality meshing; the total
 *    volume is 1 (TetGen keeps the boundary).
 *  - CHANNEL: a CFD-like channel around a cylinder, in units of the cylinder diameter: the box
 *    [0,20]x[0,8]x[0,4] minus a cylinder of radius 0.5 whose axis runs along z through
 *    (5, 4). The cylinder wall is a regular polygon of N_theta sides (a multiple of 4, at least
 *    8), with a vertex at the angle -45 degrees. Around it lies a structured, graded boundary
 *    layer of N_theta x M x N_z hexahedra between r = 0.5 and r = 0.65 (M from 6 layers for
 *    small targets to 16, thicknesses growing geometrically by a factor from about 5 down to
 *    about 2 at 1e6 cells), each split into 6 tetrahedra along its (theta, r, z) index
 *    diagonal (Kuhn), conforming across neighbours and around the periodic seam. The wall
 *    layer's thickness is 1e-4 times the larger of the tangential and axial spacings (1.1e-5
 *    at 1e6 cells), so the cells' aspect ratio reaches about 1e4 (longest edge over shortest
 *    altitude: measured 1.1e4 to 1.2e4). The rest of the channel is meshed by TetGen, with
 *    quality, over a surface that contains the boundary layer's outer triangles (split along
 *    the same diagonals) and that TetGen keeps as it is (PreserveSurface), so the two parts
 *    share those faces and their points exactly. Point data: "velocity" (3 components) and
 *    "pressure", from EvaluateChannelVelocity() and EvaluateChannelPressure() at each point in
 *    channel units.
 *  - SLIVERS: the Delaunay tetrahedralization (no quality refinement) of a lattice of points in
 *    [0,1]^3 whose interior points are jittered by a seeded uniform offset of up to 2% of the
 *    spacing per axis, so that its nearly cospherical groups of points give sliver tetrahedra:
 *    measured 13% to 16% of the cells with a dihedral angle below 5 degrees, about 5% below
 *    1 degree (UNIT_CUBE, a quality mesh, had none below 5 degrees up to 1e6 cells).
 *
 * TargetNumberOfCells sets the size. Measured ratios of the number of cells produced to the
 * target: UNIT_CUBE 0.73 to 1.08 for targets from 30 to 2e6 (22 cells for a target of 10);
 * SLIVERS 0.8 to 1.2 for targets from 10 to 2e6; CHANNEL 0.86 to 1.0 for targets from 500 to
 * 2e6 and 1.6 at 300 (below that the channel stays at its coarsest mesh of 400 to 460 cells).
 * The boundary layer holds about 20% of the channel's cells from 1e5 on, up to a third at 1000.
 *
 * FarFromOrigin gives "the same meshes translated to 1e6 with cells of 1e-3": after generating,
 * the mesh is scaled about the center of its bounds so that the mean edge length (over the six
 * edges of every cell) becomes 1e-3, and translated so that the center lands at
 * (1e6, 1e6, 1e6). Near 1e6 a double resolves about 1e-10, so cell shapes carry about seven
 * significant digits there. UNIT_CUBE and CHANNEL are transformed as they are (the exact
 * orientation of every cell is checked again after rounding). SLIVERS, whose flattest cells
 * could turn over when rounded, is tetrahedralized again from its transformed points, so it is
 * the Delaunay mesh of the far points (the same mesh up to ties among nearly cospherical
 * points). The CHANNEL point data keeps the values of the channel-unit coordinates.
 *
 * Seed drives all randomness; only SLIVERS uses any (UNIT_CUBE and CHANNEL ignore it).
 *
 * @sa vtkTetGenMesher vtkMatrixTreeSurfaceSceneSource
 */
#ifndef vtkMatrixTreeTetSceneSource_h
#define vtkMatrixTreeTetSceneSource_h

#include "vtkMatrixTreeFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class VTKMATRIXTREEFILTERS_EXPORT vtkMatrixTreeTetSceneSource : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkMatrixTreeTetSceneSource* New();
  vtkTypeMacro(vtkMatrixTreeTetSceneSource, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SceneType
  {
    UNIT_CUBE = 0,
    CHANNEL = 1,
    SLIVERS = 2
  };

  ///@{
  /** The scene to generate (see the class comment). Default UNIT_CUBE. */
  vtkSetClampMacro(Scene, int, UNIT_CUBE, SLIVERS);
  vtkGetMacro(Scene, int);
  void SetSceneToUnitCube() { this->SetScene(UNIT_CUBE); }
  void SetSceneToChannel() { this->SetScene(CHANNEL); }
  void SetSceneToSlivers() { this->SetScene(SLIVERS); }
  const char* GetSceneAsString();
  ///@}

  ///@{
  /**
   * About how many tetrahedra to generate (see the class comment for the ratios achieved).
   * Default 10000, clamped to [6, 4000000].
   */
  vtkSetClampMacro(TargetNumberOfCells, vtkIdType, 6, 4000000);
  vtkGetMacro(TargetNumberOfCells, vtkIdType);
  ///@}

  ///@{
  /** Seed of all randomness (SLIVERS' jitter). Default 1. */
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /**
   * Scale the mesh to a mean edge length of 1e-3 and center it at (1e6, 1e6, 1e6) (see the
   * class comment). Default off.
   */
  vtkSetMacro(FarFromOrigin, bool);
  vtkGetMacro(FarFromOrigin, bool);
  vtkBooleanMacro(FarFromOrigin, bool);
  ///@}

  ///@{
  /**
   * CHANNEL only: the boundary layer as a hybrid CFD mesh has it, in place of its Kuhn
   * tetrahedra. Each hexahedron of every layer but the outermost becomes 2 prisms (VTK_WEDGE,
   * their triangles on the cylinder-parallel surfaces, split along the same diagonal as the
   * layer's outer surface, extruded outward), so the prisms' side faces along that diagonal are
   * twisted (not planar). Each hexahedron of the outermost layer becomes 4 pyramids on its four
   * planar side faces and 4 tetrahedra on its triangulated inner and outer faces, all around a
   * point added at its center, so that the prisms below and TetGen's tetrahedra outside meet
   * triangles. Cells: TetGen's tetrahedra first, then the boundary layer's cells layer by
   * layer. Default off (every cell a tetrahedron).
   */
  vtkSetMacro(HybridBoundaryLayer, bool);
  vtkGetMacro(HybridBoundaryLayer, bool);
  vtkBooleanMacro(HybridBoundaryLayer, bool);
  ///@}

  ///@{
  /**
   * The analytic CHANNEL field at x, in channel units (before any FarFromOrigin transform).
   * With x' = x - 5, y' = y - 4, r = |(x', y')|, R = 0.5 and free stream U = 1 along +x, the
   * velocity is the potential flow around the cylinder,
   * u = U (1 - R^2 (x'^2 - y'^2) / r^4), v = -2 U R^2 x' y' / r^4, w = 0,
   * times the no-slip factor f(r) = 1 - exp(-(r - R) / 0.05), which is zero on the wall. The
   * pressure is Bernoulli's on the potential flow, p = (U^2 - |u_potential|^2) / 2, without
   * the factor. Inside the cylinder (r < R, not part of the mesh) the velocity is zero and the
   * pressure is the wall pressure at the same angle (the value at theta = 0 on the axis).
   */
  static void EvaluateChannelVelocity(const double x[3], double u[3]);
  static double EvaluateChannelPressure(const double x[3]);
  ///@}

  ///@{
  /**
   * The CHANNEL geometry in channel units: the box bounds (0, 20, 0, 8, 0, 4), the center of
   * the cylinder (5, 4, 2) (its axis runs along z through it) and its radius 0.5.
   */
  static void GetChannelBounds(double bounds[6]);
  static void GetCylinderCenter(double center[3]);
  static double GetCylinderRadius();
  ///@}

protected:
  vtkMatrixTreeTetSceneSource();
  ~vtkMatrixTreeTetSceneSource() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Scene = UNIT_CUBE;
  vtkIdType TargetNumberOfCells = 10000;
  int Seed = 1;
  bool FarFromOrigin = false;
  bool HybridBoundaryLayer = false;

private:
  vtkMatrixTreeTetSceneSource(const vtkMatrixTreeTetSceneSource&) = delete;
  void operator=(const vtkMatrixTreeTetSceneSource&) = delete;
};

#endif
