/**
 * @class   vtkMatrixTreeSurfaceRayCastMapper
 * @brief   Ray traces a triangle surface through a matrix tree inside a VTK render window.
 *
 * A vtkPolyDataMapper: one primary ray per pixel from the renderer's active camera
 * (perspective or parallel), first hits by vtkMatrixTreeLocator::IntersectRays (OpenCL or the
 * host, as the Backend setting says), shaded with the actor's vtkProperty (ambient, diffuse,
 * specular with the specular power) under the renderer's lights (headlight, camera and scene
 * lights; directional and positional with cone and attenuation), point normals interpolated
 * when the input has them, colors through the mapper's lookup table (point or cell scalars, as
 * the scalar mode says). Optional shadows and ambient occlusion are more rays the same tree
 * answers. The image and its depth are drawn into the render window, so the result composites
 * with ordinary OpenGL actors in the same renderer.
 *
 * The tree is rebuilt only when the input changed (a deforming surface with the same
 * triangles rebuilds each frame); GetLastBuildSeconds and GetLastTraceSeconds report the
 * frame. Polygons that are not triangles are triangulated first; lines and vertices are not
 * drawn. Surfaces are opaque: the property's opacity is ignored.
 */
#ifndef vtkMatrixTreeSurfaceRayCastMapper_h
#define vtkMatrixTreeSurfaceRayCastMapper_h

#include "vtkMatrixTreeRenderingModule.h" // export
#include "vtkPolyDataMapper.h"
#include "vtkSmartPointer.h" // for LocatorPrototype

#include <memory>
#include <string>
#include <vector>

class vtkMatrixTreeLocator;
class vtkPolyData;

class VTKMATRIXTREERENDERING_EXPORT vtkMatrixTreeSurfaceRayCastMapper : public vtkPolyDataMapper
{
public:
  static vtkMatrixTreeSurfaceRayCastMapper* New();
  vtkTypeMacro(vtkMatrixTreeSurfaceRayCastMapper, vtkPolyDataMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The settings of the locator it traces rays with (where rays are traced: its Backend; under OPENCL without a
   * usable device the frame is not drawn and an error says why; builds (tree type, precision, backend, leaf budget, height,
   * chunk size; vtkMatrixTreeLocator::CopySettings): a prototype whose settings are copied, as
   * vtkProbeFilter takes a cell locator prototype. Never null: a default locator to begin with,
   * and setting null restores one. Changing the prototype's settings is a change of this mapper
   * (GetMTime). */
  void SetLocatorPrototype(vtkMatrixTreeLocator* prototype);
  vtkMatrixTreeLocator* GetLocatorPrototype();
  vtkMTimeType GetMTime() override;
  ///@}

  ///@{
  /** Shadows: a ray from each hit toward each light; a blocked light adds no diffuse or
   * specular term. Off by default. */
  vtkSetMacro(Shadows, bool);
  vtkGetMacro(Shadows, bool);
  vtkBooleanMacro(Shadows, bool);
  ///@}

  ///@{
  /** Ambient occlusion: AmbientOcclusionSamples cosine-distributed rays of length
   * AmbientOcclusionRadius (a fraction of the input's diagonal) per hit; the unoccluded
   * fraction scales the ambient and diffuse terms. Off by default. */
  vtkSetMacro(AmbientOcclusion, bool);
  vtkGetMacro(AmbientOcclusion, bool);
  vtkBooleanMacro(AmbientOcclusion, bool);
  vtkSetClampMacro(AmbientOcclusionSamples, int, 1, 256);
  vtkGetMacro(AmbientOcclusionSamples, int);
  vtkSetClampMacro(AmbientOcclusionRadius, double, 0.0, 10.0);
  vtkGetMacro(AmbientOcclusionRadius, double);
  ///@}

  /** The locator the mapper traces with (built on the triangulated input). */
  vtkMatrixTreeLocator* GetLocator();

  ///@{
  /** Figures of the last frame: seconds spent building the tree (0 when it was reused),
   * seconds tracing and shading, the number of builds so far, the backend that traced
   * ("OpenCL" or "host"), primary rays cast and rays that hit. */
  double GetLastBuildSeconds() const { return this->LastBuildSeconds; }
  double GetLastTraceSeconds() const { return this->LastTraceSeconds; }
  int GetNumberOfBuilds() const { return this->NumberOfBuilds; }
  const char* GetLastBackendUsed() const;
  vtkIdType GetLastNumberOfRays() const { return this->LastNumberOfRays; }
  vtkIdType GetLastNumberOfHits() const { return this->LastNumberOfHits; }
  ///@}

  /** Traces the frame into `rgba` (width x height x 4, row by row from the bottom) and
   * `depth` without drawing: for tests and the benchmark. Returns false with an error when it
   * cannot trace. */
  bool TraceImage(vtkRenderer* renderer, vtkActor* actor, std::vector<float>& rgba,
    std::vector<float>& depth, int& width, int& height);

  void RenderPiece(vtkRenderer* renderer, vtkActor* actor) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkMatrixTreeSurfaceRayCastMapper();
  ~vtkMatrixTreeSurfaceRayCastMapper() override;

  /** The input's bounds once mtCheckMesh has passed it (vtkPolyDataMapper's reads through the
   * connectivity); uninitialized bounds for an input it refuses. */
  void ComputeBounds() override;

  vtkSmartPointer<vtkMatrixTreeLocator> LocatorPrototype;
  bool Shadows = false;
  bool AmbientOcclusion = false;
  int AmbientOcclusionSamples = 8;
  double AmbientOcclusionRadius = 0.05;

  double LastBuildSeconds = 0.0;
  double LastTraceSeconds = 0.0;
  int NumberOfBuilds = 0;
  vtkIdType LastNumberOfRays = 0;
  vtkIdType LastNumberOfHits = 0;

private:
  vtkMatrixTreeSurfaceRayCastMapper(const vtkMatrixTreeSurfaceRayCastMapper&) = delete;
  void operator=(const vtkMatrixTreeSurfaceRayCastMapper&) = delete;

  bool UpdateTriangles();
  /** The input's problem (mtCheckMesh, again only when the input changed: reported then), or
   * empty; sets the error code when there is one. */
  const std::string& InputProblem(vtkPolyData* input);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
