/**
 * @file mtImageMeasures.h
 * @brief How two renderings of the same view differ: coverage and depth from depth buffers, RMSE
 * of color images. Shared by the mapper tests and the benchmark's rendering section.
 */
#ifndef mtImageMeasures_h
#define mtImageMeasures_h

#include <vector>

class vtkCamera;

namespace mt
{
namespace test
{
/** A window depth [0, 1] below the far plane: a surface covers the pixel. */
inline bool Covered(float depth)
{
  return depth < 1.0f;
}

/** Linear eye-space depth of a window depth under the camera (perspective or parallel). */
double EyeDepth(vtkCamera* camera, double depth);

struct DepthImageDifference
{
  double Silhouette = 0; // share of all pixels where coverage differs
  double Depth = 0;      // share of pixels covered in both whose eye depths differ by > tolerance
  long long BothCovered = 0;
};

/** Compares two depth buffers of one view. */
DepthImageDifference CompareDepthImages(
  vtkCamera* camera, const std::vector<float>& a, const std::vector<float>& b, double tolerance);

/** Root mean square difference of two images of the same size (any components). */
double Rmse(const std::vector<float>& a, const std::vector<float>& b);
} // namespace test
} // namespace mt

#endif
