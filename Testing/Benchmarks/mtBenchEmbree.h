/**
 * @file mtBenchEmbree.h
 * @brief Embree 3 over a triangle surface: the ray-tracing peer of the report (when
 * libembree-dev is present; otherwise Available() is false and nothing is traced).
 */
#ifndef mtBenchEmbree_h
#define mtBenchEmbree_h

#include <cstddef>
#include <memory>
#include <vector>

class vtkPolyData;

class mtEmbreeScene
{
public:
  /** Whether the benchmark was built with Embree. */
  static bool Available();

  /** Embree's BVH build qualities (RTC_BUILD_QUALITY_LOW, _MEDIUM, _HIGH). LOW also marks the
   * scene dynamic (RTC_SCENE_FLAG_DYNAMIC), as Embree advises for a mesh rebuilt every frame;
   * MEDIUM is Embree's default. */
  enum Quality
  {
    LOW,
    MEDIUM,
    HIGH
  };
  explicit mtEmbreeScene(Quality quality = MEDIUM);
  /** "LOW", "MEDIUM" or "HIGH". */
  static const char* QualityName(Quality quality);
  ~mtEmbreeScene();
  mtEmbreeScene(const mtEmbreeScene&) = delete;
  mtEmbreeScene& operator=(const mtEmbreeScene&) = delete;

  /** Builds Embree's BVH over the triangles (float vertices). Called again for the same
   * triangles with moved points, it writes the points into the existing vertex buffer and
   * commits the scene again, which is how Embree rebuilds a deforming mesh. Returns seconds. */
  double Build(vtkPolyData* triangles);

  /** First hits of n rays (org, dir: 3 n doubles each, t in [0, tMax]) over all cores
   * (rtcIntersect1 per ray, vtkSMPTools): the cell hit or -1, and t. Returns seconds. */
  double Trace(const double* org, const double* dir, std::size_t n, double tMax,
    std::vector<long long>& cells, std::vector<float>& t);

  /** Whether each of n rays hits anything in [0, tMax] (rtcOccluded1 per ray, over all cores).
   * Returns seconds. */
  double Occluded(
    const double* org, const double* dir, std::size_t n, double tMax, std::vector<char>& occluded);

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
