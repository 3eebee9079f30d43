// The shared host/device headers (docs/design.md section 4) give the same answers on the host and in
// OpenCL, bit for bit, in float and in double; and the overlap tests are right (checked against
// an independent clipping oracle where the answer is clear).
#include "mtOpenCL.h"
#include "mtShared.h"
#include "mtSharedHeadersTestSource.h"
#include "mtTestSupport.h"

#include "vtkMatrixTreeOpenCLContext.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace
{
constexpr int NumberOfCases = 100000;

// The shared functions of one precision, so one test body serves both.
#define MT_SHARED_API(NAME, NS, REAL)                                                              \
  struct NAME                                                                                      \
  {                                                                                                \
    using Real = REAL;                                                                             \
    using Level = NS::mtLevel;                                                                     \
    using Bounds = NS::mtBounds;                                                                   \
    using TreeLevel = NS::mtTreeLevel;                                                             \
    using TreeShape = NS::mtTreeShape;                                                             \
    static constexpr bool IsDouble = sizeof(REAL) == 8;                                            \
    static constexpr auto CellIndex = &NS::mtLevelCellIndex;                                       \
    static constexpr auto NodeBounds = &NS::mtLevelNodeBounds;                                     \
    static constexpr auto NodeBoundsConservative = &NS::mtLevelNodeBoundsConservative;             \
    static constexpr auto ContainsIndex = &NS::mtLevelContainsIndex;                               \
    static constexpr auto LinearIndex = &NS::mtLevelLinearIndex;                                   \
    static constexpr auto AncestorIndex = &NS::mtLevelAncestorIndex;                               \
    static constexpr auto NumberOfChildren = &NS::mtLevelNumberOfChildren;                         \
    static constexpr auto ChildIndex = &NS::mtLevelChildIndex;                                     \
    static constexpr auto BoxTriangle = &NS::mtBoxTriangleOverlap;                                 \
    static constexpr auto BoxTetrahedron = &NS::mtBoxTetrahedronOverlap;                           \
    static constexpr auto Sub = &NS::mtSub;                                                        \
    static constexpr auto Cross = &NS::mtCross;                                                    \
  }
MT_SHARED_API(Float32, mt::f32, float);
MT_SHARED_API(Float64, mt::f64, double);
#undef MT_SHARED_API

mtOpenCLDevice& Device()
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (!context->IsUsable())
  {
    throw std::runtime_error("OpenCL is not usable: " + context->GetErrorMessage());
  }
  return *context->GetDevice();
}

template <typename Api>
cl::Program Program()
{
  return Device().GetSharedProgram("mtSharedHeadersTest", mtSharedHeadersTestSource, Api::IsDouble);
}

template <typename T>
cl::Buffer Upload(const std::vector<T>& data)
{
  return cl::Buffer(Device().Context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
    sizeof(T) * data.size(), const_cast<T*>(data.data()));
}

template <typename T>
cl::Buffer Output(std::size_t count)
{
  return cl::Buffer(Device().Context(), CL_MEM_WRITE_ONLY, sizeof(T) * count);
}

template <typename T>
std::vector<T> Download(const cl::Buffer& buffer, std::size_t count)
{
  std::vector<T> data(count);
  Device().Queue().enqueueReadBuffer(buffer, CL_TRUE, 0, sizeof(T) * count, data.data());
  return data;
}

// Bitwise equality, so that -0.0 vs 0.0 or different NaNs count as differences.
template <typename T>
std::size_t CountBitDifferences(const std::vector<T>& a, const std::vector<T>& b)
{
  std::size_t differences = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    differences += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
  }
  return differences;
}

//------------------------------------------------------------------------------
// Random levels of a tree: power-of-two root cells, 1-8 root cells per axis, octree-like or
// kd-like depths; a coarser (ancestor) level and the next finer level of the same tree.
template <typename Api>
struct LevelCases
{
  std::vector<typename Api::Level> Levels, Coarse, Fine;
  std::vector<typename Api::Real> Points;
  std::vector<int> Nodes, Which;
};

template <typename Api>
typename Api::Level MakeLevel(const int rootDims[3], int rootExponent, const int depth[3])
{
  typename Api::Level level;
  for (int a = 0; a < 3; ++a)
  {
    level.Depth[a] = depth[a];
    level.Dims[a] = rootDims[a] << depth[a];
    level.CellSize[a] = static_cast<typename Api::Real>(std::ldexp(1.0, rootExponent - depth[a]));
    level.InvCellSize[a] =
      static_cast<typename Api::Real>(std::ldexp(1.0, depth[a] - rootExponent));
  }
  return level;
}

template <typename Api>
LevelCases<Api> GenerateLevelCases(std::mt19937_64& rng)
{
  using Real = typename Api::Real;
  LevelCases<Api> cases;
  std::uniform_int_distribution<int> rootDim(1, 8), exponent(-8, 8), baseDepth(0, 10),
    jitter(-2, 2), which(0, 7), percent(0, 99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int c = 0; c < NumberOfCases; ++c)
  {
    int root[3], depth[3], coarse[3], fine[3];
    const int e = exponent(rng);
    const int base = baseDepth(rng);
    for (int a = 0; a < 3; ++a)
    {
      root[a] = rootDim(rng);
      depth[a] = std::max(0, base + jitter(rng));
      coarse[a] = depth[a] - std::uniform_int_distribution<int>(0, depth[a])(rng);
      fine[a] = depth[a];
    }
    if (percent(rng) < 50)
    {
      fine[0] += 1; // octree step
      fine[1] += 1;
      fine[2] += 1;
    }
    else
    {
      fine[std::uniform_int_distribution<int>(0, 2)(rng)] += 1; // kd step
    }
    const auto level = MakeLevel<Api>(root, e, depth);
    cases.Levels.push_back(level);
    cases.Coarse.push_back(MakeLevel<Api>(root, e, coarse));
    cases.Fine.push_back(MakeLevel<Api>(root, e, fine));

    const int kind = percent(rng);
    for (int a = 0; a < 3; ++a)
    {
      const double extent = std::ldexp(static_cast<double>(level.Dims[a]), e - depth[a]);
      double p = (unit(rng) * 1.1 - 0.05) * extent;
      if (kind < 25) // exactly on a grid plane, the far face included
      {
        const int i = std::uniform_int_distribution<int>(0, level.Dims[a])(rng);
        p = std::ldexp(static_cast<double>(i), e - depth[a]);
      }
      else if (kind < 26)
      {
        p = std::numeric_limits<double>::quiet_NaN();
      }
      cases.Points.push_back(static_cast<Real>(p));
      const int outside = percent(rng) < 3 ? (percent(rng) < 50 ? -1 : level.Dims[a]) : -2;
      cases.Nodes.push_back(
        outside != -2 ? outside : std::uniform_int_distribution<int>(0, level.Dims[a] - 1)(rng));
    }
    cases.Which.push_back(which(rng));
  }
  return cases;
}

template <typename Api>
void CompareLevelArithmetic()
{
  using Real = typename Api::Real;
  std::mt19937_64 rng(Api::IsDouble ? 20261213 : 1213);
  const LevelCases<Api> cases = GenerateLevelCases<Api>(rng);
  const Real margin = static_cast<Real>(1.0 / 64.0);

  // Host.
  std::vector<int> index(4 * NumberOfCases), family(9 * NumberOfCases);
  std::vector<Real> bounds(12 * NumberOfCases);
  std::vector<cl_long> linear(NumberOfCases);
  int outside = 0;
  for (int c = 0; c < NumberOfCases; ++c)
  {
    const auto& level = cases.Levels[c];
    const Real* p = &cases.Points[3 * c];
    const int* node = &cases.Nodes[3 * c];
    index[4 * c + 3] = Api::CellIndex(&level, p, &index[4 * c]);
    outside += index[4 * c + 3] != MT_OK;
    typename Api::Bounds exact, conservative;
    Api::NodeBounds(&level, node, &exact);
    Api::NodeBoundsConservative(&level, node, margin, &conservative);
    for (int a = 0; a < 3; ++a)
    {
      bounds[12 * c + a] = exact.Min[a];
      bounds[12 * c + 3 + a] = exact.Max[a];
      bounds[12 * c + 6 + a] = conservative.Min[a];
      bounds[12 * c + 9 + a] = conservative.Max[a];
    }
    Api::AncestorIndex(&level, &cases.Coarse[c], node, &family[9 * c]);
    Api::ChildIndex(&level, &cases.Fine[c], node, cases.Which[c], &family[9 * c + 3]);
    family[9 * c + 6] = Api::NumberOfChildren(&level, &cases.Fine[c]);
    family[9 * c + 7] = Api::ContainsIndex(&level, node);
    family[9 * c + 8] = Api::ContainsIndex(&cases.Fine[c], &family[9 * c + 3]);
    linear[c] = Api::LinearIndex(&level, node);

    // What the arithmetic promises, checked on the host: a point inside the domain lies in the
    // closed box of its cell; the child lies inside its parent and has it as ancestor.
    if (index[4 * c + 3] == MT_OK)
    {
      typename Api::Bounds cell;
      Api::NodeBounds(&level, &index[4 * c], &cell);
      for (int a = 0; a < 3; ++a)
      {
        ASSERT_LE(cell.Min[a], p[a]) << "case " << c;
        ASSERT_LE(p[a], cell.Max[a]) << "case " << c;
      }
    }
    if (family[9 * c + 7])
    {
      ASSERT_TRUE(family[9 * c + 8]) << "case " << c;
      int back[3];
      Api::AncestorIndex(&cases.Fine[c], &level, &family[9 * c + 3], back);
      for (int a = 0; a < 3; ++a)
      {
        ASSERT_EQ(back[a], node[a]) << "case " << c;
      }
    }
  }
  EXPECT_GT(outside, NumberOfCases / 100); // the cases do exercise the outside branches
  EXPECT_LT(outside, NumberOfCases / 2);

  // Device.
  cl::Program program = Program<Api>();
  cl::Kernel kernel(program, "mtTestLevel");
  cl::Buffer levels = Upload(cases.Levels), coarse = Upload(cases.Coarse),
             fine = Upload(cases.Fine), points = Upload(cases.Points), nodes = Upload(cases.Nodes),
             which = Upload(cases.Which);
  cl::Buffer outIndex = Output<int>(index.size()), outBounds = Output<Real>(bounds.size()),
             outFamily = Output<int>(family.size()), outLinear = Output<cl_long>(linear.size());
  int arg = 0;
  for (cl::Buffer* buffer : { &levels, &coarse, &fine, &points, &nodes, &which })
  {
    kernel.setArg(arg++, *buffer);
  }
  kernel.setArg(arg++, margin);
  for (cl::Buffer* buffer : { &outIndex, &outBounds, &outFamily, &outLinear })
  {
    kernel.setArg(arg++, *buffer);
  }
  kernel.setArg(arg++, NumberOfCases);
  Device().Launch(kernel, NumberOfCases);

  EXPECT_EQ(0u, CountBitDifferences(index, Download<int>(outIndex, index.size())));
  EXPECT_EQ(0u, CountBitDifferences(bounds, Download<Real>(outBounds, bounds.size())));
  EXPECT_EQ(0u, CountBitDifferences(family, Download<int>(outFamily, family.size())));
  EXPECT_EQ(0u, CountBitDifferences(linear, Download<cl_long>(outLinear, linear.size())));
}

//------------------------------------------------------------------------------
// An independent oracle for the overlap tests: clip the triangle by the six planes of the box
// (Sutherland-Hodgman, closed half-spaces) in long double; a tetrahedron meets the box iff one of
// its faces does or the box lies inside it.
using LongPoint = std::array<long double, 3>;

bool TriangleMeetsBox(const LongPoint tri[3], const long double lo[3], const long double hi[3])
{
  std::vector<LongPoint> polygon(tri, tri + 3), next;
  for (int a = 0; a < 3 && !polygon.empty(); ++a)
  {
    for (int side = 0; side < 2 && !polygon.empty(); ++side)
    {
      // Inside: x_a >= lo (side 0) or x_a <= hi (side 1).
      auto distance = [&](const LongPoint& p) { return side == 0 ? p[a] - lo[a] : hi[a] - p[a]; };
      next.clear();
      for (std::size_t k = 0; k < polygon.size(); ++k)
      {
        const LongPoint& p = polygon[k];
        const LongPoint& q = polygon[(k + 1) % polygon.size()];
        const long double dp = distance(p), dq = distance(q);
        if (dp >= 0)
        {
          next.push_back(p);
        }
        if ((dp >= 0) != (dq >= 0))
        {
          const long double t = dp / (dp - dq);
          LongPoint r;
          for (int b = 0; b < 3; ++b)
          {
            r[b] = p[b] + t * (q[b] - p[b]);
          }
          r[a] = side == 0 ? lo[a] : hi[a];
          next.push_back(r);
        }
      }
      polygon.swap(next);
    }
  }
  return !polygon.empty();
}

bool TetrahedronMeetsBox(const LongPoint tet[4], const long double lo[3], const long double hi[3])
{
  static const int faces[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } };
  for (const auto& face : faces)
  {
    const LongPoint tri[3] = { tet[face[0]], tet[face[1]], tet[face[2]] };
    if (TriangleMeetsBox(tri, lo, hi))
    {
      return true;
    }
  }
  LongPoint center;
  for (int a = 0; a < 3; ++a)
  {
    center[a] = (lo[a] + hi[a]) / 2;
  }
  auto volume = [](const LongPoint& p, const LongPoint& q, const LongPoint& r, const LongPoint& s)
  {
    const long double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
    const long double v[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
    const long double w[3] = { s[0] - p[0], s[1] - p[1], s[2] - p[2] };
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
      u[2] * (v[0] * w[1] - v[1] * w[0]);
  };
  const long double whole = volume(tet[0], tet[1], tet[2], tet[3]);
  const long double parts[4] = { volume(center, tet[1], tet[2], tet[3]),
    volume(tet[0], center, tet[2], tet[3]), volume(tet[0], tet[1], center, tet[3]),
    volume(tet[0], tet[1], tet[2], center) };
  for (long double part : parts)
  {
    if ((whole > 0 && part < 0) || (whole < 0 && part > 0) || whole == 0)
    {
      return false;
    }
  }
  return true;
}

// -1: the oracle says disjoint even for the box enlarged by `eps` of its size; +1: it says they
// meet even for the box shrunk by `eps`; 0: too close to call.
template <typename Real>
int OracleClass(const Real box[6], const Real* vertices, int n, double eps)
{
  LongPoint v[4];
  for (int k = 0; k < n; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      v[k][a] = vertices[3 * k + a];
    }
  }
  long double shrunkLo[3], shrunkHi[3], grownLo[3], grownHi[3];
  for (int a = 0; a < 3; ++a)
  {
    const long double pad = eps * (static_cast<long double>(box[3 + a]) - box[a]);
    shrunkLo[a] = box[a] + pad;
    shrunkHi[a] = box[3 + a] - pad;
    grownLo[a] = box[a] - pad;
    grownHi[a] = box[3 + a] + pad;
  }
  auto meets = [&](const long double* lo, const long double* hi)
  { return n == 3 ? TriangleMeetsBox(v, lo, hi) : TetrahedronMeetsBox(v, lo, hi); };
  if (meets(shrunkLo, shrunkHi))
  {
    return 1;
  }
  if (!meets(grownLo, grownHi))
  {
    return -1;
  }
  return 0;
}

template <typename Api>
void CompareOverlapTests()
{
  using Real = typename Api::Real;
  std::mt19937_64 rng(Api::IsDouble ? 7 : 11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> percent(0, 99);
  std::vector<Real> boxes(6 * NumberOfCases), triangles(9 * NumberOfCases),
    tets(12 * NumberOfCases);
  for (int c = 0; c < NumberOfCases; ++c)
  {
    const double size = std::ldexp(1.0, std::uniform_int_distribution<int>(-6, 6)(rng));
    double center[3], half[3];
    for (int a = 0; a < 3; ++a)
    {
      center[a] = 100.0 * size * unit(rng);
      half[a] = 0.5 * size * (1.0 + 0.5 * unit(rng));
      boxes[6 * c + a] = static_cast<Real>(center[a] - half[a]);
      boxes[6 * c + 3 + a] = static_cast<Real>(center[a] + half[a]);
    }
    // Mostly primitives about the box's size around it; some much larger; some with a vertex
    // exactly on a box face (touching a closed box counts).
    const int kind = percent(rng);
    const double spread = kind < 15 ? 20.0 : 3.0;
    for (int k = 0; k < 4; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        const Real value = static_cast<Real>(center[a] + spread * half[a] * unit(rng));
        if (k < 3)
        {
          triangles[9 * c + 3 * k + a] = value;
        }
        tets[12 * c + 3 * k + a] = value;
      }
    }
    if (kind >= 90)
    {
      const int a = percent(rng) % 3;
      triangles[9 * c + a] = boxes[6 * c + 3 + a]; // vertex 0 on the max face
      tets[12 * c + a] = boxes[6 * c + a];         // vertex 0 on the min face
    }
  }

  // Host, and correctness against the oracle where the answer is clear.
  std::vector<int> host(2 * NumberOfCases);
  std::vector<Real> hostCross(3 * NumberOfCases);
  int triangleOverlaps = 0, tetOverlaps = 0, ambiguous = 0, wrong = 0;
  for (int c = 0; c < NumberOfCases; ++c)
  {
    typename Api::Bounds box;
    for (int a = 0; a < 3; ++a)
    {
      box.Min[a] = boxes[6 * c + a];
      box.Max[a] = boxes[6 * c + 3 + a];
    }
    const Real* t = &triangles[9 * c];
    const Real* q = &tets[12 * c];
    host[2 * c] = Api::BoxTriangle(&box, t, t + 3, t + 6);
    host[2 * c + 1] = Api::BoxTetrahedron(&box, q, q + 3, q + 6, q + 9);
    Real e0[3], e1[3];
    Api::Sub(t + 3, t, e0);
    Api::Sub(t + 6, t, e1);
    Api::Cross(e0, e1, &hostCross[3 * c]);
    triangleOverlaps += host[2 * c];
    tetOverlaps += host[2 * c + 1];
    for (int which = 0; which < 2; ++which)
    {
      const int expected = which == 0 ? OracleClass(&boxes[6 * c], t, 3, 1e-4)
                                      : OracleClass(&boxes[6 * c], q, 4, 1e-4);
      if (expected == 0)
      {
        ++ambiguous;
      }
      else if ((expected > 0) != (host[2 * c + which] != 0))
      {
        ++wrong;
        ADD_FAILURE() << (which == 0 ? "triangle" : "tetrahedron") << " case " << c
                      << ": oracle says " << (expected > 0 ? "overlap" : "disjoint");
        if (wrong > 10)
        {
          return;
        }
      }
    }
  }
  EXPECT_EQ(0, wrong);
  // The distribution exercises both answers and only rarely lands too close to call.
  EXPECT_GT(triangleOverlaps, NumberOfCases / 5);
  EXPECT_LT(triangleOverlaps, NumberOfCases * 4 / 5);
  EXPECT_GT(tetOverlaps, NumberOfCases / 5);
  EXPECT_LT(tetOverlaps, NumberOfCases * 4 / 5);
  EXPECT_LT(ambiguous, NumberOfCases / 50);

  // Device.
  cl::Program program = Program<Api>();
  cl::Kernel kernel(program, "mtTestOverlap");
  cl::Buffer b = Upload(boxes), t = Upload(triangles), q = Upload(tets);
  cl::Buffer out = Output<int>(host.size());
  cl::Buffer cross = Output<Real>(hostCross.size());
  kernel.setArg(0, b);
  kernel.setArg(1, t);
  kernel.setArg(2, q);
  kernel.setArg(3, out);
  kernel.setArg(4, cross);
  kernel.setArg(5, NumberOfCases);
  Device().Launch(kernel, NumberOfCases);
  EXPECT_EQ(0u, CountBitDifferences(host, Download<int>(out, host.size())));
  EXPECT_EQ(0u, CountBitDifferences(hostCross, Download<Real>(cross, hostCross.size())));
}

template <typename Api>
void CompareStructLayouts()
{
  cl::Kernel kernel(Program<Api>(), "mtTestStructSizes");
  cl::Buffer out = Output<int>(5);
  kernel.setArg(0, out);
  Device().Queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(1));
  const std::vector<int> sizes = Download<int>(out, 5);
  EXPECT_EQ(static_cast<int>(sizeof(typename Api::Level)), sizes[0]);
  EXPECT_EQ(static_cast<int>(sizeof(typename Api::Bounds)), sizes[1]);
  EXPECT_EQ(static_cast<int>(sizeof(typename Api::Real)), sizes[2]);
  // Passed to kernels as they are: the level table (a buffer) and the shape (an argument).
  EXPECT_EQ(static_cast<int>(sizeof(typename Api::TreeLevel)), sizes[3]);
  EXPECT_EQ(static_cast<int>(sizeof(typename Api::TreeShape)), sizes[4]);
}
} // namespace

//------------------------------------------------------------------------------
TEST(SharedHeaders, StructLayoutsAgreeBetweenHostAndDeviceInFloat)
{
  CompareStructLayouts<Float32>();
}

TEST(SharedHeaders, StructLayoutsAgreeBetweenHostAndDeviceInDouble)
{
  CompareStructLayouts<Float64>();
}

TEST(SharedHeaders, LevelArithmeticIsBitIdenticalOnHostAndDeviceInFloat)
{
  CompareLevelArithmetic<Float32>();
}

TEST(SharedHeaders, LevelArithmeticIsBitIdenticalOnHostAndDeviceInDouble)
{
  CompareLevelArithmetic<Float64>();
}

TEST(SharedHeaders, OverlapTestsAreRightAndBitIdenticalOnHostAndDeviceInFloat)
{
  CompareOverlapTests<Float32>();
}

TEST(SharedHeaders, OverlapTestsAreRightAndBitIdenticalOnHostAndDeviceInDouble)
{
  CompareOverlapTests<Float64>();
}

TEST(SharedHeaders, ConservativeBoxCoversTheCell)
{
  // The margin widens the exact box symmetrically by margin * CellSize.
  const int root[3] = { 3, 1, 2 }, depth[3] = { 4, 5, 4 };
  const auto level = MakeLevel<Float64>(root, -1, depth);
  const int node[3] = { 7, 0, 31 };
  mt::f64::mtBounds exact, wide;
  mt::f64::mtLevelNodeBounds(&level, node, &exact);
  mt::f64::mtLevelNodeBoundsConservative(&level, node, 0.25, &wide);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_DOUBLE_EQ(exact.Min[a], node[a] * level.CellSize[a]);
    EXPECT_DOUBLE_EQ(exact.Max[a] - exact.Min[a], level.CellSize[a]);
    EXPECT_DOUBLE_EQ(exact.Min[a] - wide.Min[a], 0.25 * level.CellSize[a]);
    EXPECT_DOUBLE_EQ(wide.Max[a] - exact.Max[a], 0.25 * level.CellSize[a]);
  }
}

// mtWatertightClearMiss lets a certified cast skip the certified test of a triangle: it must
// say so only of triangles that test finds missed and not nearly missed. Rays aimed a hair off
// a random triangle's edges and vertices (the near misses) and rays at random (most of them
// clear misses), in both precisions.
template <typename Real, typename Ray, typename Setup, typename InputScale, typename Relative,
  typename ClearMiss, typename Lane>
void CheckClearMisses(
  Setup setup, InputScale inputScale, Relative relative, ClearMiss clearMiss, Lane lane)
{
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int clear = 0, certifiedNear = 0, misses = 0;
  for (int n = 0; n < NumberOfCases; ++n)
  {
    Real v[3][3], org[3], dir[3];
    const double size = std::pow(10.0, -3.0 * unit(random)); // triangles of 1 to 1e-3
    for (int k = 0; k < 3; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        v[k][a] = static_cast<Real>(0.5 + size * (unit(random) - 0.5));
      }
    }
    // The target: a point on an edge or a vertex, moved off it by 1e-16 to 1e-2 of the size, or
    // anywhere in the unit box.
    double target[3];
    const double w1 = unit(random), offset = size * std::pow(10.0, -2.0 - 14.0 * unit(random));
    const int edge = n % 4;
    for (int a = 0; a < 3; ++a)
    {
      target[a] = edge == 3
        ? unit(random)
        : (1.0 - w1) * v[edge][a] + w1 * v[(edge + 1) % 3][a] + offset * (unit(random) - 0.5);
    }
    double length = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      org[a] = static_cast<Real>(unit(random) * 2.0 - 0.5);
      dir[a] = static_cast<Real>(target[a] - org[a]);
      length = std::max(length, std::fabs(static_cast<double>(dir[a])));
    }
    if (length == 0.0)
    {
      continue;
    }
    Ray ray;
    setup(org, dir, &ray);
    inputScale(&ray, static_cast<Real>(2.0));
    Real x[3][3];
    for (int k = 0; k < 3; ++k)
    {
      relative(&ray, v[k], &x[k][0], &x[k][1], &x[k][2]);
    }
    Real t, u, w, det, tError;
    mt_i32 nearMiss = 0;
    const int hit = lane(&ray, x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2], x[2][0],
      x[2][1], x[2][2], Real(0), Real(10), 1, &t, &u, &w, &det, &tError, &nearMiss);
    const int isClear = clearMiss(
      &ray, x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2], x[2][0], x[2][1], x[2][2]);
    misses += !hit;
    certifiedNear += nearMiss != 0;
    clear += isClear;
    if (isClear)
    {
      ASSERT_FALSE(hit) << "case " << n;
      ASSERT_EQ(0, nearMiss) << "case " << n;
    }
  }
  std::printf("%d cases: %d missed, %d nearly missed, %d clear misses\n", NumberOfCases, misses,
    certifiedNear, clear);
  // Not vacuous: near misses occur, and the bound is nearly as tight as the certified test's (it
  // finds most of the misses that test finds clear).
  EXPECT_GT(certifiedNear, 100);
  EXPECT_GT(clear, 0.9 * (misses - certifiedNear));
}

TEST(SharedHeaders, ClearMissesAreMissedAndNotNearlyMissedByTheCertifiedTest)
{
  CheckClearMisses<float, mt::f32::mtWatertightRay>(&mt::f32::mtWatertightSetup,
    &mt::f32::mtWatertightSetInputScale, &mt::f32::mtWatertightRelative,
    &mt::f32::mtWatertightClearMiss, &mt::f32::mtWatertightLane);
  CheckClearMisses<double, mt::f64::mtWatertightRay>(&mt::f64::mtWatertightSetup,
    &mt::f64::mtWatertightSetInputScale, &mt::f64::mtWatertightRelative,
    &mt::f64::mtWatertightClearMiss, &mt::f64::mtWatertightLane);
}
