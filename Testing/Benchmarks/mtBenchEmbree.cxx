#include "mtBenchEmbree.h"

#include "mtBenchFormat.h"

#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#ifdef MATRIXTREE_WITH_EMBREE
#include <embree3/rtcore.h>
#endif

using mt::bench::Clock;
using mt::bench::Since;

#ifdef MATRIXTREE_WITH_EMBREE
struct mtEmbreeScene::Internals
{
  Quality BuildQuality = MEDIUM;
  RTCDevice Device = nullptr;
  RTCScene Scene = nullptr;
  RTCGeometry Geometry = nullptr;
  float* Vertices = nullptr;
  long long Points = -1, Triangles = -1;

  ~Internals()
  {
    if (this->Scene)
    {
      rtcReleaseScene(this->Scene);
    }
    if (this->Device)
    {
      rtcReleaseDevice(this->Device);
    }
  }
};

namespace
{
// An Embree ray over [0, tMax] from one of our double rays.
void SetRay(const double org[3], const double dir[3], double tMax, RTCRay& ray)
{
  ray.org_x = static_cast<float>(org[0]);
  ray.org_y = static_cast<float>(org[1]);
  ray.org_z = static_cast<float>(org[2]);
  ray.dir_x = static_cast<float>(dir[0]);
  ray.dir_y = static_cast<float>(dir[1]);
  ray.dir_z = static_cast<float>(dir[2]);
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(tMax);
  ray.mask = ~0u;
  ray.flags = 0;
  ray.time = 0.0f;
}

// Calls ray(context, i) for i in [0, n) over all cores, one intersect context per chunk;
// returns seconds.
template <typename RayFunction>
double ForEachRay(std::size_t n, RayFunction&& ray)
{
  const auto start = Clock::now();
  vtkSMPTools::For(0, static_cast<vtkIdType>(n),
    [&](vtkIdType b, vtkIdType e)
    {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (vtkIdType i = b; i < e; ++i)
      {
        ray(context, i);
      }
    });
  return Since(start);
}
} // namespace

bool mtEmbreeScene::Available()
{
  return true;
}

double mtEmbreeScene::Build(vtkPolyData* triangles)
{
  auto& in = *this->Impl;
  const auto start = Clock::now();
  const vtkIdType np = triangles->GetNumberOfPoints();
  const vtkIdType nt = triangles->GetNumberOfCells();
  const bool again = in.Scene && np == in.Points && nt == in.Triangles;
  if (!again)
  {
    if (in.Scene)
    {
      rtcReleaseScene(in.Scene);
    }
    if (!in.Device)
    {
      in.Device = rtcNewDevice(nullptr);
    }
    in.Scene = rtcNewScene(in.Device);
    in.Geometry = rtcNewGeometry(in.Device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const RTCBuildQuality quality = in.BuildQuality == LOW ? RTC_BUILD_QUALITY_LOW
      : in.BuildQuality == HIGH                            ? RTC_BUILD_QUALITY_HIGH
                                                           : RTC_BUILD_QUALITY_MEDIUM;
    rtcSetSceneBuildQuality(in.Scene, quality);
    rtcSetGeometryBuildQuality(in.Geometry, quality);
    if (in.BuildQuality == LOW)
    {
      rtcSetSceneFlags(in.Scene, RTC_SCENE_FLAG_DYNAMIC);
    }
    in.Vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      in.Geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), np));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      in.Geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < nt; ++c)
    {
      triangles->GetCellPoints(c, ids);
      for (int k = 0; k < 3; ++k)
      {
        indices[3 * c + k] = static_cast<unsigned>(ids->GetId(k));
      }
    }
    in.Points = np;
    in.Triangles = nt;
  }
  vtkSMPTools::For(0, np,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType p = b; p < e; ++p)
      {
        double x[3];
        triangles->GetPoint(p, x);
        for (int a = 0; a < 3; ++a)
        {
          in.Vertices[3 * p + a] = static_cast<float>(x[a]);
        }
      }
    });
  if (again)
  {
    rtcUpdateGeometryBuffer(in.Geometry, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(in.Geometry);
  }
  else
  {
    rtcCommitGeometry(in.Geometry);
    rtcAttachGeometry(in.Scene, in.Geometry);
    rtcReleaseGeometry(in.Geometry); // the scene holds it
  }
  rtcCommitScene(in.Scene);
  return Since(start);
}

double mtEmbreeScene::Trace(const double* org, const double* dir, std::size_t n, double tMax,
  std::vector<long long>& cells, std::vector<float>& t)
{
  cells.assign(n, -1);
  t.assign(n, static_cast<float>(tMax));
  if (!this->Impl->Scene)
  {
    return 0.0;
  }
  RTCScene scene = this->Impl->Scene;
  return ForEachRay(n,
    [&](RTCIntersectContext& context, vtkIdType i)
    {
      RTCRayHit rh;
      SetRay(org + 3 * i, dir + 3 * i, tMax, rh.ray);
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
      {
        cells[i] = rh.hit.primID;
        t[i] = rh.ray.tfar;
      }
    });
}

double mtEmbreeScene::Occluded(
  const double* org, const double* dir, std::size_t n, double tMax, std::vector<char>& occluded)
{
  occluded.assign(n, 0);
  if (!this->Impl->Scene)
  {
    return 0.0;
  }
  RTCScene scene = this->Impl->Scene;
  return ForEachRay(n,
    [&](RTCIntersectContext& context, vtkIdType i)
    {
      RTCRay ray;
      SetRay(org + 3 * i, dir + 3 * i, tMax, ray);
      rtcOccluded1(scene, &context, &ray);
      occluded[i] = ray.tfar < 0.0f; // rtcOccluded1 sets tfar to -inf on a hit
    });
}
#else
struct mtEmbreeScene::Internals
{
  Quality BuildQuality = MEDIUM;
};

bool mtEmbreeScene::Available()
{
  return false;
}

double mtEmbreeScene::Build(vtkPolyData*)
{
  return 0.0;
}

double mtEmbreeScene::Trace(const double*, const double*, std::size_t n, double tMax,
  std::vector<long long>& cells, std::vector<float>& t)
{
  cells.assign(n, -1);
  t.assign(n, static_cast<float>(tMax));
  return 0.0;
}

double mtEmbreeScene::Occluded(
  const double*, const double*, std::size_t n, double, std::vector<char>& occluded)
{
  occluded.assign(n, 0);
  return 0.0;
}
#endif

mtEmbreeScene::mtEmbreeScene(Quality quality)
  : Impl(new Internals)
{
  this->Impl->BuildQuality = quality;
}

const char* mtEmbreeScene::QualityName(Quality quality)
{
  return quality == LOW ? "LOW" : quality == HIGH ? "HIGH" : "MEDIUM";
}

mtEmbreeScene::~mtEmbreeScene() = default;
