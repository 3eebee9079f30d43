#include "mtCameraRays.h"

#include "vtkCamera.h"
#include "vtkDoubleArray.h"
#include "vtkMatrix4x4.h"
#include "vtkRenderer.h"

#include <algorithm>

namespace
{
void Unproject(const double m[16], double x, double y, double z, double out[3])
{
  double h[4];
  for (int r = 0; r < 4; ++r)
  {
    h[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
  }
  out[0] = h[0] / h[3];
  out[1] = h[1] / h[3];
  out[2] = h[2] / h[3];
}
} // namespace

bool mtCameraRays::Setup(vtkRenderer* renderer)
{
  renderer->GetTiledSizeAndOrigin(&this->Width, &this->Height, &this->OriginX, &this->OriginY);
  if (this->Width <= 0 || this->Height <= 0)
  {
    return false;
  }
  vtkCamera* camera = renderer->GetActiveCamera();
  const double aspect = static_cast<double>(this->Width) / this->Height;
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  vtkMatrix4x4::DeepCopy(this->WorldToClip, m);
  vtkMatrix4x4::Invert(this->WorldToClip, this->ClipToWorld);
  camera->GetPosition(this->Eye);
  this->Parallel = camera->GetParallelProjection() != 0;
  return true;
}

void mtCameraRays::Ray(int i, int j, double origin[3], double direction[3]) const
{
  const double x = 2.0 * (i + 0.5) / this->Width - 1.0;
  const double y = 2.0 * (j + 0.5) / this->Height - 1.0;
  double end[3];
  Unproject(this->ClipToWorld, x, y, -1.0, origin);
  Unproject(this->ClipToWorld, x, y, 1.0, end);
  for (int a = 0; a < 3; ++a)
  {
    direction[a] = end[a] - origin[a];
  }
}

void mtCameraRays::AllRays(std::vector<double>& origins, std::vector<double>& directions) const
{
  const std::size_t n = static_cast<std::size_t>(this->Width) * this->Height;
  origins.resize(3 * n);
  directions.resize(3 * n);
  for (int j = 0; j < this->Height; ++j)
  {
    for (int i = 0; i < this->Width; ++i)
    {
      const std::size_t k = static_cast<std::size_t>(j) * this->Width + i;
      this->Ray(i, j, &origins[3 * k], &directions[3 * k]);
    }
  }
}

double mtCameraRays::Depth(const double world[3]) const
{
  const double* m = this->WorldToClip;
  const double z = m[8] * world[0] + m[9] * world[1] + m[10] * world[2] + m[11];
  const double w = m[12] * world[0] + m[13] * world[1] + m[14] * world[2] + m[15];
  return std::min(1.0, std::max(0.0, 0.5 * z / w + 0.5));
}

double mtCameraRays::ParameterOfDepth(int i, int j, double depth) const
{
  // Clip-space z is a projective function of t along the ray: unproject the point at that
  // depth and measure it along the ray.
  const double x = 2.0 * (i + 0.5) / this->Width - 1.0;
  const double y = 2.0 * (j + 0.5) / this->Height - 1.0;
  double origin[3], direction[3], at[3];
  this->Ray(i, j, origin, direction);
  Unproject(this->ClipToWorld, x, y, 2.0 * depth - 1.0, at);
  double num = 0, den = 0;
  for (int a = 0; a < 3; ++a)
  {
    num += (at[a] - origin[a]) * direction[a];
    den += direction[a] * direction[a];
  }
  return den > 0 ? num / den : 1.0;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDoubleArray> mtWrapTriples(std::vector<double>& values)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetNumberOfComponents(3);
  a->SetArray(values.data(), static_cast<vtkIdType>(values.size()), 1);
  return a;
}
