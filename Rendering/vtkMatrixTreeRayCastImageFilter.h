/**
 * @class   vtkMatrixTreeRayCastImageFilter
 * @brief   Ray casts a data set with the matrix-tree mappers into an image: the mappers as a
 *          filter, for pipelines (ParaView's included) whose views do not use our mappers.
 *
 * The output is a vtkImageData of ImageSize pixels (one slice, z = 0, pixel (i, j) at (i, j, 0),
 * rows from the bottom), with the point arrays "RGBA" (unsigned char, 4 components, the active
 * scalars: show it with MapScalars off) and, in SURFACE mode, "Depth" (float, the window depth
 * of the first hit in [0, 1], 1 where the ray hits nothing).
 *
 * - SURFACE: the input's surface (a vtkPolyData as it is, any other data set through
 *   vtkDataSetSurfaceFilter) traced by vtkMatrixTreeSurfaceRayCastMapper under one headlight,
 *   colored by the point or cell array ColorArrayName (its magnitude when it has several
 *   components) through a blue-to-red lookup table over ScalarRange, or white without one.
 *   Pixels the surface does not cover are transparent.
 * - VOLUME: an unstructured grid of linear volume cells traced by
 *   vtkMatrixTreeVolumeRayCastMapper (exact segments per cell), the point array
 *   ColorArrayName through a diverging transfer function over ScalarRange whose opacity grows
 *   toward both ends; RGBA is premultiplied by alpha, over black.
 *
 * The camera: with AutomaticCamera (the default) it looks from the direction of CameraPosition
 * seen from CameraFocalPoint at the center of the input's bounds and is placed so that they fit
 * (as vtkRenderer::ResetCamera does); without it, CameraPosition, CameraFocalPoint, CameraViewUp
 * and ViewAngle are used as given. Nothing is drawn on a screen and no OpenGL context is made:
 * it runs where no display is.
 *
 * @sa vtkMatrixTreeSurfaceRayCastMapper vtkMatrixTreeVolumeRayCastMapper
 */
#ifndef vtkMatrixTreeRayCastImageFilter_h
#define vtkMatrixTreeRayCastImageFilter_h

#include "vtkImageAlgorithm.h"
#include "vtkMatrixTreeRenderingModule.h" // for export macro
#include "vtkSmartPointer.h"              // for the locator prototype

class vtkMatrixTreeLocator;

class VTKMATRIXTREERENDERING_EXPORT vtkMatrixTreeRayCastImageFilter : public vtkImageAlgorithm
{
public:
  static vtkMatrixTreeRayCastImageFilter* New();
  vtkTypeMacro(vtkMatrixTreeRayCastImageFilter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModeType
  {
    SURFACE = 0,
    VOLUME = 1
  };

  ///@{
  /** SURFACE or VOLUME (see the class comment). Default SURFACE. */
  vtkSetClampMacro(Mode, int, SURFACE, VOLUME);
  vtkGetMacro(Mode, int);
  void SetModeToSurface() { this->SetMode(SURFACE); }
  void SetModeToVolume() { this->SetMode(VOLUME); }
  const char* GetModeAsString();
  ///@}

  ///@{
  /** The image's width and height in pixels, each clamped to [1, 16384]. Default 800 x 600. */
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /** The camera (see the class comment). Defaults: position (1, -1, 1), focal point (0, 0, 0),
   * view up (0, 0, 1), view angle 30 degrees (clamped to [1, 179]), AutomaticCamera on. */
  vtkSetVector3Macro(CameraPosition, double);
  vtkGetVector3Macro(CameraPosition, double);
  vtkSetVector3Macro(CameraFocalPoint, double);
  vtkGetVector3Macro(CameraFocalPoint, double);
  vtkSetVector3Macro(CameraViewUp, double);
  vtkGetVector3Macro(CameraViewUp, double);
  vtkSetClampMacro(ViewAngle, double, 1.0, 179.0);
  vtkGetMacro(ViewAngle, double);
  vtkSetMacro(AutomaticCamera, bool);
  vtkGetMacro(AutomaticCamera, bool);
  vtkBooleanMacro(AutomaticCamera, bool);
  ///@}

  ///@{
  /** The array that colors the picture (point data, or cell data in SURFACE mode); none: a
   * white surface (SURFACE) or an error (VOLUME). ScalarRange maps it unless
   * AutomaticScalarRange (the default), which takes the array's range. */
  vtkSetStringMacro(ColorArrayName);
  vtkGetStringMacro(ColorArrayName);
  vtkSetVector2Macro(ScalarRange, double);
  vtkGetVector2Macro(ScalarRange, double);
  vtkSetMacro(AutomaticScalarRange, bool);
  vtkGetMacro(AutomaticScalarRange, bool);
  vtkBooleanMacro(AutomaticScalarRange, bool);
  ///@}

  ///@{
  /** The settings of the mappers' locators (tree type, precision, backend, ...), copied from
   * this prototype; a default locator when none is set. */
  void SetLocatorPrototype(vtkMatrixTreeLocator* prototype);
  vtkMatrixTreeLocator* GetLocatorPrototype();
  vtkMTimeType GetMTime() override;
  ///@}

  /** Seconds of the last trace (the mapper's, locator build included). */
  double GetLastTraceSeconds() const { return this->LastTraceSeconds; }

protected:
  vtkMatrixTreeRayCastImageFilter();
  ~vtkMatrixTreeRayCastImageFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Mode = SURFACE;
  int ImageSize[2] = { 800, 600 };
  double CameraPosition[3] = { 1.0, -1.0, 1.0 };
  double CameraFocalPoint[3] = { 0.0, 0.0, 0.0 };
  double CameraViewUp[3] = { 0.0, 0.0, 1.0 };
  double ViewAngle = 30.0;
  bool AutomaticCamera = true;
  char* ColorArrayName = nullptr;
  double ScalarRange[2] = { 0.0, 1.0 };
  bool AutomaticScalarRange = true;
  vtkSmartPointer<vtkMatrixTreeLocator> LocatorPrototype;
  double LastTraceSeconds = 0.0;

private:
  vtkMatrixTreeRayCastImageFilter(const vtkMatrixTreeRayCastImageFilter&) = delete;
  void operator=(const vtkMatrixTreeRayCastImageFilter&) = delete;
};

#endif
