#include "mtImageMeasures.h"

#include "vtkCamera.h"

#include <algorithm>
#include <cmath>

namespace mt
{
namespace test
{
double EyeDepth(vtkCamera* camera, double depth)
{
  double range[2];
  camera->GetClippingRange(range);
  if (camera->GetParallelProjection())
  {
    return range[0] + depth * (range[1] - range[0]);
  }
  const double z = 2.0 * depth - 1.0;
  return 2.0 * range[0] * range[1] / (range[1] + range[0] - z * (range[1] - range[0]));
}

DepthImageDifference CompareDepthImages(
  vtkCamera* camera, const std::vector<float>& a, const std::vector<float>& b, double tolerance)
{
  long long differ = 0, both = 0, far = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    differ += Covered(a[k]) != Covered(b[k]);
    if (Covered(a[k]) && Covered(b[k]))
    {
      ++both;
      far += std::abs(EyeDepth(camera, a[k]) - EyeDepth(camera, b[k])) > tolerance;
    }
  }
  DepthImageDifference d;
  d.Silhouette = a.empty() ? 0.0 : static_cast<double>(differ) / a.size();
  d.Depth = both ? static_cast<double>(far) / both : 0.0;
  d.BothCovered = both;
  return d;
}

double Rmse(const std::vector<float>& a, const std::vector<float>& b)
{
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    sum += (a[k] - b[k]) * (a[k] - b[k]);
  }
  return std::sqrt(sum / std::max<std::size_t>(1, a.size()));
}
} // namespace test
} // namespace mt
