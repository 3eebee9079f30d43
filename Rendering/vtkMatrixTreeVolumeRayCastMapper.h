/**
 * @class   vtkMatrixTreeVolumeRayCastMapper
 * @brief   Ray casts tetrahedral meshes through a matrix tree inside a VTK render window.
 *
 * A vtkUnstructuredGridVolumeMapper for linear volume cells (tetrahedra; pyramids, wedges,
 * hexahedra and voxels split into tetrahedra by the locator's conforming rule, cells of lower
 * dimension left out) with point or cell scalars (the scalar mode and array selection of
 * vtkAbstractVolumeMapper). Point scalars are interpolated linearly in each tetrahedron. One ray per pixel from the
 * active camera finds its entry into the mesh as the first hit on the mesh's boundary
 * triangles (vtkMatrixTreeLocator::IntersectRays, OpenCL or host as Backend says), then walks
 * the tetrahedra by face adjacency (re-entering through the tree where a non-convex mesh is
 * left and entered again). The color and scalar-opacity transfer functions of the
 * vtkVolumeProperty (component 0, with its scalar opacity unit distance) give the emission and
 * the attenuation per unit length (opacity / unit distance, as VTK's
 * vtkUnstructuredGridLinearRayIntegrator reads them).
 *
 * Two integration modes:
 * - EXACT_SEGMENTS (default): each tetrahedron's exact segment, the scalar linear along it,
 *   split where it crosses a node of the tabulated transfer functions, each piece integrated
 *   with Gauss-Legendre quadrature of the emission-absorption integral (the optical depth of a
 *   piece is analytic).
 * - FIXED_STEP: samples every StepSize world units along the ray (0: 1/500 of the diagonal),
 *   each a slab of opacity 1 - exp(-tau * step): the step is a speed-against-error knob and
 *   converges to the exact mode as it shrinks.
 *
 * Composite and maximum-intensity blending (BlendMode, vtkVolumeMapper's values). Rays stop
 * at the depth of opaque geometry already drawn, so the volume composites correctly with
 * opaque actors. The tree and the adjacency are rebuilt only when the input changed; a mesh
 * whose points move with the same cells rebuilds the tree but keeps the adjacency.
 */
#ifndef vtkMatrixTreeVolumeRayCastMapper_h
#define vtkMatrixTreeVolumeRayCastMapper_h

#include "vtkMatrixTreeRenderingModule.h" // export
#include "vtkSmartPointer.h"              // for LocatorPrototype
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory>
#include <vector>

class vtkMatrixTreeLocator;

class VTKMATRIXTREERENDERING_EXPORT vtkMatrixTreeVolumeRayCastMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkMatrixTreeVolumeRayCastMapper* New();
  vtkTypeMacro(vtkMatrixTreeVolumeRayCastMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum IntegrationModes
  {
    EXACT_SEGMENTS = 0,
    FIXED_STEP = 1
  };

  ///@{
  /** EXACT_SEGMENTS (default) or FIXED_STEP. */
  vtkSetClampMacro(IntegrationMode, int, EXACT_SEGMENTS, FIXED_STEP);
  vtkGetMacro(IntegrationMode, int);
  void SetIntegrationModeToExactSegments() { this->SetIntegrationMode(EXACT_SEGMENTS); }
  void SetIntegrationModeToFixedStep() { this->SetIntegrationMode(FIXED_STEP); }
  ///@}

  ///@{
  /** The FIXED_STEP sample spacing in world units (0: 1/500 of the input's diagonal). */
  vtkSetClampMacro(StepSize, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(StepSize, double);
  ///@}

  ///@{
  /** vtkVolumeMapper::COMPOSITE_BLEND (default) or MAXIMUM_INTENSITY_BLEND. */
  vtkSetClampMacro(BlendMode, int, 0, 1);
  vtkGetMacro(BlendMode, int);
  void SetBlendModeToComposite() { this->SetBlendMode(0); }
  void SetBlendModeToMaximumIntensity() { this->SetBlendMode(1); }
  ///@}

  ///@{
  /** The settings of the locator over the boundary triangles (the first hits run where its Backend says; under
   * OPENCL without a usable device the frame is not drawn and an error says why; builds (tree type, precision, backend, leaf budget, height,
   * chunk size; vtkMatrixTreeLocator::CopySettings): a prototype whose settings are copied, as
   * vtkProbeFilter takes a cell locator prototype. Never null: a default locator to begin with,
   * and setting null restores one. Changing the prototype's settings is a change of this mapper
   * (GetMTime). */
  void SetLocatorPrototype(vtkMatrixTreeLocator* prototype);
  vtkMatrixTreeLocator* GetLocatorPrototype();
  vtkMTimeType GetMTime() override;
  ///@}

  /** The locator over the boundary triangles. */
  vtkMatrixTreeLocator* GetLocator();

  ///@{
  /** Figures of the last frame: seconds building (tree and, when the cells changed, the
   * adjacency; 0 when reused), seconds tracing, builds of the tree and of the adjacency so
   * far, tetrahedron segments integrated, and rays the walk lost (degenerate crossings). */
  double GetLastBuildSeconds() const { return this->LastBuildSeconds; }
  double GetLastTraceSeconds() const { return this->LastTraceSeconds; }
  int GetNumberOfBuilds() const { return this->NumberOfBuilds; }
  int GetNumberOfTopologyBuilds() const { return this->NumberOfTopologyBuilds; }
  vtkIdType GetLastNumberOfSegments() const { return this->LastNumberOfSegments; }
  vtkIdType GetLastNumberOfLostRays() const { return this->LastNumberOfLostRays; }
  ///@}

  /** Traces the frame into premultiplied `rgba` (width x height x 4, rows from the bottom)
   * without drawing, the rays ending at the depths in `depth` (window depths, or empty for
   * none): for tests and the benchmark. False with an error when it cannot trace. */
  bool TraceImage(vtkRenderer* renderer, vtkVolume* volume, const std::vector<float>& depth,
    std::vector<float>& rgba, int& width, int& height);

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkMatrixTreeVolumeRayCastMapper();
  ~vtkMatrixTreeVolumeRayCastMapper() override;

  int IntegrationMode = EXACT_SEGMENTS;
  double StepSize = 0.0;
  int BlendMode = 0;
  vtkSmartPointer<vtkMatrixTreeLocator> LocatorPrototype;

  double LastBuildSeconds = 0.0;
  double LastTraceSeconds = 0.0;
  int NumberOfBuilds = 0;
  int NumberOfTopologyBuilds = 0;
  vtkIdType LastNumberOfSegments = 0;
  vtkIdType LastNumberOfLostRays = 0;

private:
  vtkMatrixTreeVolumeRayCastMapper(const vtkMatrixTreeVolumeRayCastMapper&) = delete;
  void operator=(const vtkMatrixTreeVolumeRayCastMapper&) = delete;

  bool UpdateStructure();

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
