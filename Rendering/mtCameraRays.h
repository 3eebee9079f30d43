/**
 * @file mtCameraRays.h
 * @brief One ray per pixel of a renderer's viewport from its active camera, and the window
 *        depth of a world point: what both ray-cast mappers need from the camera.
 *
 * The rays run from the near plane to the far plane of the camera's composite projection
 * (perspective or parallel alike), so t in [0, 1] spans the view frustum and the depth of a
 * hit is the depth OpenGL would write for the same point.
 */
#ifndef mtCameraRays_h
#define mtCameraRays_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <vector>

class vtkDoubleArray;
class vtkRenderer;

/** An N x 3 vtkDoubleArray over a std::vector's storage (no copy; the vector must outlive it):
 * how the mappers hand their ray batches to vtkMatrixTreeLocator::IntersectRays. */
vtkSmartPointer<vtkDoubleArray> mtWrapTriples(std::vector<double>& values);

struct mtCameraRays
{
  int Width = 0, Height = 0;      // the viewport in pixels
  int OriginX = 0, OriginY = 0;   // its lower-left corner in the window
  double WorldToClip[16] = { 0 }; // row-major composite projection
  double ClipToWorld[16] = { 0 };
  double Eye[3] = { 0, 0, 0 };
  bool Parallel = false;

  /** Reads the renderer's viewport and active camera; false when the viewport is empty. */
  bool Setup(vtkRenderer* renderer);

  /** The ray of pixel (i, j) (j = 0 at the bottom): origin on the near plane, direction to
   * the far plane (t = 1). */
  void Ray(int i, int j, double origin[3], double direction[3]) const;

  /** All rays, row by row from the bottom, as N x 3 arrays. */
  void AllRays(std::vector<double>& origins, std::vector<double>& directions) const;

  /** Window depth in [0, 1] of a world point (glDepthRange 0..1). */
  double Depth(const double world[3]) const;

  /** The ray parameter of window depth `depth` along pixel (i, j)'s ray. */
  double ParameterOfDepth(int i, int j, double depth) const;
};

#endif
