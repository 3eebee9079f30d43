/**
 * @file mtImageBlit.h
 * @brief Draws a ray-cast image into the current renderer's viewport: colors and, for opaque
 *        images, per-pixel depth, so ray-traced pixels composite with OpenGL actors.
 *
 * Two textures (RGBA float colors, one float depth per pixel) and a full-screen quad whose
 * fragment shader writes gl_FragDepth. Opaque mode depth-tests and writes depth (pixels with
 * depth 1 are discarded: the background and other actors show through); blend mode composites
 * premultiplied colors over what is drawn (a volume after the opaque pass) without touching
 * depth.
 */
#ifndef mtImageBlit_h
#define mtImageBlit_h

#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <memory>

class vtkOpenGLQuadHelper;
class vtkRenderer;
class vtkTextureObject;
class vtkWindow;

class mtImageBlit
{
public:
  mtImageBlit();
  ~mtImageBlit();

  /** rgba: width x height x 4 floats (premultiplied when blending), row by row from the
   * bottom; depth: width x height floats in [0, 1] (ignored when blending). */
  void Draw(vtkRenderer* renderer, int width, int height, const float* rgba, const float* depth,
    bool blend);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkSmartPointer<vtkTextureObject> Color, Depth;
};

#endif
