/**
 * @class   vtkMatrixTreeSurfaceSceneSource
 * @brief   Deterministic triangle-mesh test and benchmark scenes, from a few cells to millions.
 *
 * The output is a vtkPolyData of triangles only (no vertices, lines, strips or other polygons),
 * with double precision points, no duplicate or unused points, and no point or cell data. The
 * closed scenes are closed, manifold and consistently oriented with outward normals; PLANE is
 * wound counterclockwise seen from +z. The same parameters give bit-identical output on every
 * run. Four scenes:
 *
 *  - SPHERE: the unit sphere centered at the origin (vtkSphereSource), every point on it to
 *    rounding.
 *  - NON_CONVEX: a torus (ring radius 1, tube radius 0.35, around the z axis) whose tube radius
 *    carries a seeded bumpy perturbation of up to about +-20%: closed, manifold, non-convex.
 *  - PLANE: the square [0,1]^2 at z = 0 exactly (zero z extent) as a triangulated grid whose
 *    interior points are moved in x and y by a seeded offset of up to 0.2 grid spacings.
 *  - NEEDLES: a closed cylinder of radius 1 along z from -50 to 50 with K angular segments and a
 *    single axial segment, its ends fanned to the axis points (0, 0, +-50): 4K triangles. The
 *    sides' triangles have an aspect ratio (longest edge over the altitude onto it) of about
 *    100 K / (2 pi), the caps' about K / (2 pi): every triangle has one of 50 or more from
 *    TargetNumberOfCells of about 1300 on, of 100 or more from about 2600 on.
 *
 * TargetNumberOfCells sets the size: the number of triangles produced is within a few percent
 * of it from about 100 triangles on (the coarsest meshes: SPHERE 8, NON_CONVEX 18, PLANE 8,
 * NEEDLES 12 triangles).
 *
 * FarFromOrigin scales the mesh about the center of its bounds so that the mean edge length
 * (over the three edges of every triangle) becomes 1e-3, and translates it so that the center
 * lands at (1e6, 1e6, 1e6), in double. PLANE keeps a zero z extent (at z = 1e6).
 *
 * Seed drives all randomness: NON_CONVEX's bumps and PLANE's jitter (SPHERE and NEEDLES
 * ignore it).
 *
 * @sa vtkMatrixTreeTetSceneSource
 */
#ifndef vtkMatrixTreeSurfaceSceneSource_h
#define vtkMatrixTreeSurfaceSceneSource_h

#include "vtkMatrixTreeFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class VTKMATRIXTREEFILTERS_EXPORT vtkMatrixTreeSurfaceSceneSource : public vtkPolyDataAlgorithm
{
public:
  static vtkMatrixTreeSurfaceSceneSource* New();
  vtkTypeMacro(vtkMatrixTreeSurfaceSceneSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SceneType
  {
    SPHERE = 0,
    NON_CONVEX = 1,
    PLANE = 2,
    NEEDLES = 3
  };

  ///@{
  /** The scene to generate (see the class comment). Default SPHERE. */
  vtkSetClampMacro(Scene, int, SPHERE, NEEDLES);
  vtkGetMacro(Scene, int);
  void SetSceneToSphere() { this->SetScene(SPHERE); }
  void SetSceneToNonConvex() { this->SetScene(NON_CONVEX); }
  void SetSceneToPlane() { this->SetScene(PLANE); }
  void SetSceneToNeedles() { this->SetScene(NEEDLES); }
  const char* GetSceneAsString();
  ///@}

  ///@{
  /** About how many triangles to generate. Default 10000, clamped to [8, 4000000]. */
  vtkSetClampMacro(TargetNumberOfCells, vtkIdType, 8, 4000000);
  vtkGetMacro(TargetNumberOfCells, vtkIdType);
  ///@}

  ///@{
  /** Seed of all randomness (NON_CONVEX's bumps, PLANE's jitter). Default 1. */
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

protected:
  vtkMatrixTreeSurfaceSceneSource();
  ~vtkMatrixTreeSurfaceSceneSource() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Scene = SPHERE;
  vtkIdType TargetNumberOfCells = 10000;
  int Seed = 1;
  bool FarFromOrigin = false;

private:
  vtkMatrixTreeSurfaceSceneSource(const vtkMatrixTreeSurfaceSceneSource&) = delete;
  void operator=(const vtkMatrixTreeSurfaceSceneSource&) = delete;
};

#endif
