#include "mtShading.h"

#include "mtCameraRays.h"

#include "vtkCollectionIterator.h"
#include "vtkDataArray.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkProperty.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>

mtSurfaceMaterial::mtSurfaceMaterial(vtkProperty* p)
{
  this->Ambient = p->GetAmbient();
  this->Diffuse = p->GetDiffuse();
  this->Specular = p->GetSpecular();
  this->SpecularPower = p->GetSpecularPower();
  p->GetAmbientColor(this->AmbientColor);
  p->GetDiffuseColor(this->DiffuseColor);
  p->GetSpecularColor(this->SpecularColor);
  this->Lighting = p->GetLighting();
}

std::vector<mtLight> mtCollectLights(vtkRenderer* renderer)
{
  std::vector<mtLight> lights;
  vtkLightCollection* collection = renderer->GetLights();
  vtkCollectionSimpleIterator it;
  collection->InitTraversal(it);
  while (vtkLight* light = collection->GetNextLight(it))
  {
    if (!light->GetSwitch() || light->GetIntensity() <= 0.0)
    {
      continue;
    }
    mtLight l;
    double color[3], focal[3];
    light->GetDiffuseColor(color);
    for (int a = 0; a < 3; ++a)
    {
      l.Color[a] = color[a] * light->GetIntensity();
    }
    light->GetTransformedPosition(l.Position);
    light->GetTransformedFocalPoint(focal);
    for (int a = 0; a < 3; ++a)
    {
      l.Direction[a] = focal[a] - l.Position[a];
    }
    if (vtkMath::Normalize(l.Direction) == 0.0)
    {
      l.Direction[2] = -1.0;
    }
    l.Positional = light->GetPositional() != 0;
    if (l.Positional && light->GetConeAngle() < 90.0)
    {
      l.CosCone = std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle()));
      l.Exponent = light->GetExponent();
    }
    light->GetAttenuationValues(l.Attenuation);
    lights.push_back(l);
  }
  return lights;
}

void mtLightVector(const mtLight& light, const double point[3], double reach, double out[3])
{
  for (int a = 0; a < 3; ++a)
  {
    out[a] = light.Positional ? light.Position[a] - point[a] : -reach * light.Direction[a];
  }
}

void mtInitializeHit(mtSurfaceHit& hit, vtkIdType cell, const double origin[3],
  const double direction[3], double t, const double v[3][3], vtkDataArray* pointNormals)
{
  hit.Cell = cell;
  for (int a = 0; a < 3; ++a)
  {
    hit.Position[a] = origin[a] + t * direction[a];
    hit.View[a] = -direction[a];
  }
  vtkMath::Normalize(hit.View);
  double e1[3], e2[3], n[3];
  for (int a = 0; a < 3; ++a)
  {
    e1[a] = v[1][a] - v[0][a];
    e2[a] = v[2][a] - v[0][a];
  }
  vtkMath::Cross(e1, e2, n);
  const double nn = vtkMath::Dot(n, n);
  if (nn > 0.0)
  {
    // Barycentric weights from the sub-triangle areas (signed, in the triangle's plane).
    for (int c = 0; c < 3; ++c)
    {
      const double* p = v[(c + 1) % 3];
      const double* q = v[(c + 2) % 3];
      double pq[3], ph[3], cr[3];
      for (int a = 0; a < 3; ++a)
      {
        pq[a] = q[a] - p[a];
        ph[a] = hit.Position[a] - p[a];
      }
      vtkMath::Cross(pq, ph, cr);
      hit.Weights[c] = vtkMath::Dot(cr, n) / nn;
    }
  }
  else
  {
    hit.Weights[0] = hit.Weights[1] = hit.Weights[2] = 1.0 / 3.0;
  }
  if (pointNormals)
  {
    double sum[3] = { 0, 0, 0 }, pn[3];
    for (int c = 0; c < 3; ++c)
    {
      pointNormals->GetTuple(hit.Points[c], pn);
      for (int a = 0; a < 3; ++a)
      {
        sum[a] += hit.Weights[c] * pn[a];
      }
    }
    if (vtkMath::Normalize(sum) > 0.0)
    {
      std::copy(sum, sum + 3, n);
    }
  }
  vtkMath::Normalize(n);
  // Two-sided lighting, as VTK's default: the normal faces the viewer.
  if (vtkMath::Dot(n, hit.View) < 0.0)
  {
    for (double& c : n)
    {
      c = -c;
    }
  }
  std::copy(n, n + 3, hit.Normal);
}

void mtHitColor(
  const mtSurfaceHit& hit, vtkUnsignedCharArray* colors, bool cellColors, double rgb[3])
{
  const int components = colors->GetNumberOfComponents();
  if (cellColors)
  {
    const unsigned char* c = colors->GetPointer(components * hit.Cell);
    for (int a = 0; a < 3; ++a)
    {
      rgb[a] = c[std::min(a, components - 1)] / 255.0;
    }
    return;
  }
  rgb[0] = rgb[1] = rgb[2] = 0.0;
  for (int p = 0; p < 3; ++p)
  {
    const unsigned char* c = colors->GetPointer(components * hit.Points[p]);
    for (int a = 0; a < 3; ++a)
    {
      rgb[a] += hit.Weights[p] * c[std::min(a, components - 1)] / 255.0;
    }
  }
}

void mtShade(const mtSurfaceMaterial& m, const double* scalar, const std::vector<mtLight>& lights,
  const unsigned char* lit, double visibility, const mtSurfaceHit& hit, double rgb[3])
{
  const double* ambientColor = scalar ? scalar : m.AmbientColor;
  const double* diffuseColor = scalar ? scalar : m.DiffuseColor;
  if (!m.Lighting)
  {
    for (int a = 0; a < 3; ++a)
    {
      rgb[a] = diffuseColor[a];
    }
    return;
  }
  double diffuse[3] = { 0, 0, 0 }, specular[3] = { 0, 0, 0 };
  for (std::size_t l = 0; l < lights.size(); ++l)
  {
    if (lit && !lit[l])
    {
      continue;
    }
    const mtLight& light = lights[l];
    double toward[3]; // unit, from the hit to the light
    double factor = 1.0;
    if (light.Positional)
    {
      for (int a = 0; a < 3; ++a)
      {
        toward[a] = light.Position[a] - hit.Position[a];
      }
      const double distance = vtkMath::Normalize(toward);
      const double* k = light.Attenuation;
      const double attenuation = k[0] + k[1] * distance + k[2] * distance * distance;
      factor = attenuation > 0.0 ? 1.0 / attenuation : 1.0;
      if (light.CosCone > -1.0)
      {
        const double cosAngle = -vtkMath::Dot(toward, light.Direction);
        factor *=
          cosAngle >= light.CosCone ? std::pow(std::max(0.0, cosAngle), light.Exponent) : 0.0;
      }
    }
    else
    {
      for (int a = 0; a < 3; ++a)
      {
        toward[a] = -light.Direction[a];
      }
    }
    const double nl = vtkMath::Dot(hit.Normal, toward);
    if (nl <= 0.0 || factor <= 0.0)
    {
      continue;
    }
    double reflected[3];
    for (int a = 0; a < 3; ++a)
    {
      reflected[a] = 2.0 * nl * hit.Normal[a] - toward[a];
    }
    const double rv = std::max(0.0, vtkMath::Dot(reflected, hit.View));
    const double sf = m.Specular > 0.0 ? std::pow(rv, m.SpecularPower) : 0.0;
    for (int a = 0; a < 3; ++a)
    {
      diffuse[a] += factor * nl * light.Color[a];
      specular[a] += factor * sf * light.Color[a];
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    rgb[a] = visibility * (m.Ambient * ambientColor[a] + m.Diffuse * diffuseColor[a] * diffuse[a]) +
      m.Specular * m.SpecularColor[a] * specular[a];
  }
}

void mtCosineHemisphere(const double normal[3], double u1, double u2, double out[3])
{
  // An orthonormal frame about the normal (Frisvad / Duff et al.).
  const double sign = normal[2] >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sign + normal[2]);
  const double b = normal[0] * normal[1] * a;
  const double t[3] = { 1.0 + sign * normal[0] * normal[0] * a, sign * b, -sign * normal[0] };
  const double s[3] = { b, sign + normal[1] * normal[1] * a, -normal[1] };
  const double r = std::sqrt(u1);
  const double phi = 2.0 * vtkMath::Pi() * u2;
  const double x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0, 1.0 - u1));
  for (int k = 0; k < 3; ++k)
  {
    out[k] = x * t[k] + y * s[k] + z * normal[k];
  }
}
