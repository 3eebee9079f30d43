/**
 * @file mtShading.h
 * @brief Shading of ray-traced surface hits as VTK's OpenGL mapper shades fragments: the
 *        property's ambient, diffuse and specular terms (Phong reflection) under the
 *        renderer's lights, with scalar colors as the ambient and diffuse color.
 */
#ifndef mtShading_h
#define mtShading_h

#include "vtkType.h"

#include <vector>

class vtkDataArray;
class vtkProperty;
class vtkRenderer;
class vtkUnsignedCharArray;
struct mtCameraRays;

struct mtSurfaceMaterial
{
  double Ambient, Diffuse, Specular, SpecularPower;
  double AmbientColor[3], DiffuseColor[3], SpecularColor[3];
  bool Lighting;
  explicit mtSurfaceMaterial(vtkProperty* property);
};

struct mtLight
{
  double Color[3];     // diffuse color times intensity
  double Position[3];  // world
  double Direction[3]; // unit, the way the light travels (position to focal point)
  bool Positional = false;
  double CosCone = -1.0; // spot: cosine of the cone half-angle (positional lights)
  double Exponent = 1.0;
  double Attenuation[3] = { 1, 0, 0 };
};

/** The switched-on lights of the renderer, in world coordinates. */
std::vector<mtLight> mtCollectLights(vtkRenderer* renderer);

/** The vector from `point` toward the light: to its position, or `reach` long against its
 * direction for directional lights. */
void mtLightVector(const mtLight& light, const double point[3], double reach, double out[3]);

struct mtSurfaceHit
{
  vtkIdType Cell = -1;
  vtkIdType Points[3] = { 0, 0, 0 };
  double Weights[3] = { 0, 0, 0 }; // barycentric weights of the three points
  double Position[3] = { 0, 0, 0 };
  double Normal[3] = { 0, 0, 1 }; // unit, facing the incoming ray
  double View[3] = { 0, 0, 1 };   // unit, from the hit back along the ray
};

/** Fills a hit of the ray origin + t direction on triangle v: weights, position, and the
 * normal (interpolated point normals when given, else the face's), turned to the viewer. */
void mtInitializeHit(mtSurfaceHit& hit, vtkIdType cell, const double origin[3],
  const double direction[3], double t, const double v[3][3], vtkDataArray* pointNormals);

/** The scalar color of a hit (0..1): the cell's, or the points' interpolated. */
void mtHitColor(
  const mtSurfaceHit& hit, vtkUnsignedCharArray* colors, bool cellColors, double rgb[3]);

/** The shaded color: `scalar` (or null for the property's colors), the lights with `lit`
 * flags (null: all lit), and the ambient-occlusion visibility scaling ambient and diffuse. */
void mtShade(const mtSurfaceMaterial& material, const double* scalar,
  const std::vector<mtLight>& lights, const unsigned char* lit, double visibility,
  const mtSurfaceHit& hit, double rgb[3]);

/** A cosine-distributed direction about the unit normal from two uniform numbers. */
void mtCosineHemisphere(const double normal[3], double u1, double u2, double out[3]);

#endif
