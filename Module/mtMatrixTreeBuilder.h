/**
 * @file mtMatrixTreeBuilder.h
 * @brief Builds a matrix tree over triangles or tetrahedra, in OpenCL or on the host.
 *
 * The build is the poster's pipeline (docs/design.md section 3) run at a start level chosen from
 * the input's density and then level by level below it for adaptive depth; see
 * mtMatrixTreeBuilder.cxx for the passes. The same passes run as OpenCL kernels or as
 * vtkSMPTools loops on the host: both call the per-item functions of mtSharedBuild.h, so the
 * two backends build the same tree. Scans, compaction and the sort are mtOpenCLPrimitives on the
 * device and mtHostPrimitives on the host.
 *
 * A builder keeps its working arrays between builds: rebuilding the same topology with moved
 * points (a deforming mesh) reuses them and allocates nothing new unless the tree grows.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtMatrixTreeBuilder_h
#define mtMatrixTreeBuilder_h

#include "mtMatrixTree.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <memory>
#include <vector>

class mtOpenCLDevice;

class VTKMATRIXTREECORE_EXPORT mtMatrixTreeBuilder
{
public:
  enum class Backend
  {
    Host,  // vtkSMPTools over the host's cores, in double
    OpenCL // the device given to SetDevice, in double when it has fp64, else in float
  };

  mtMatrixTreeBuilder();
  ~mtMatrixTreeBuilder();
  mtMatrixTreeBuilder(const mtMatrixTreeBuilder&) = delete;
  mtMatrixTreeBuilder& operator=(const mtMatrixTreeBuilder&) = delete;

  /** The device for Backend::OpenCL (not owned; it outlives the builder). */
  void SetDevice(mtOpenCLDevice* device);

  /**
   * Builds `tree` over `numberOfPrimitives` primitives of `verticesPerPrimitive` (3 or 4)
   * points each, given as global coordinates (x, y, z per point, primitive after primitive).
   * Leaves list their primitives in increasing index order, or, given `leafRanks` (a
   * permutation: leafRanks[p] is the place of primitive p in the order leaves list them), in
   * that order: the geometry can then be stored spatially sorted while leaves keep the tie
   * order of the input. With `local`, the local coordinates the tree was built from (vertices
   * minus tree.Origin, in double) are left there for the caller's queries. Throws
   * std::invalid_argument for bad input (non-finite coordinates: the first offending primitive
   * is named; no primitives; ranks of another size),
   * std::runtime_error for resource limits, and mtOpenCLError for OpenCL failures.
   */
  void Build(const double* vertices, std::size_t numberOfPrimitives, int verticesPerPrimitive,
    const mtMatrixTreeSettings& settings, Backend backend, mtMatrixTree& tree,
    const std::vector<mt_u32>& leafRanks = std::vector<mt_u32>(),
    std::vector<double>* local = nullptr);

  /** Working arrays (host vectors or device buffers) allocated by the last Build(): zero when
   * a rebuild fits in what earlier builds allocated. */
  int GetNumberOfAllocations() const;

  /** The capacity an array kept from build to build gets when it must grow to n items (the
   * builder's working arrays, and the locator's): rebuilding a deforming mesh then reuses it. */
  static std::size_t GrownCapacity(std::size_t n);

  /** Sizes a working array to n items, growing it to GrownCapacity(n) when it must (returns
   * whether it did). Fresh memory is touched first by all threads (TouchInParallel), then
   * value-initialized. */
  template <typename T>
  static bool Fit(std::vector<T>& v, std::size_t n)
  {
    const bool grows = v.capacity() < n;
    if (grows)
    {
      v.reserve(GrownCapacity(n));
    }
    if (n > v.size())
    {
      TouchInParallel(v.data() + v.size(), (n - v.size()) * sizeof(T));
    }
    v.resize(n);
    return grows;
  }

  /** Writes zeros over the raw memory [data, data + bytes), its pages split among the threads
   * (nothing below a few MiB). A fresh array's first touch faults in every page of it, one
   * thread at a time in std::vector's own initialization: on a million triangles' vertices
   * (three arrays of 36-72 MB) those faults cost a fresh build as much as the build. */
  static void TouchInParallel(void* data, std::size_t bytes);

  /** Frees the working arrays. */
  void ReleaseWorkingMemory();

  /** The automatic leaf budget and height for an input (what 0 in the settings means). */
  static int AutomaticLeafBudget(int verticesPerPrimitive);
  static int AutomaticHeight(const double* vertices, std::size_t numberOfPrimitives,
    int verticesPerPrimitive, int kind, const double bounds[6]);

  /** Kd-trees over triangles: the root cells (a power of two per axis, at most 8 per axis over
   * the bounds) and the split axis of each level, chosen greedily by the surface area cost of a
   * uniform grid of the level's cells: the sum over primitives of the cells each meets times a
   * cell's area, estimated on a sample of the primitives' bounding boxes (the expected tests of
   * a ray through a uniform grid). Long thin triangles (needles) are then split across, never
   * along. With `height` 0 the height is the deeper of AutomaticHeight and the level where a
   * split stops lowering that cost by 10%; it comes out in `height`. Other trees: the default
   * shape (an empty one). */
  static mtMatrixTreeShape ChooseShape(const double* vertices, std::size_t numberOfPrimitives,
    int verticesPerPrimitive, int kind, const double bounds[6], int& height);

  /** Which nodes of a level list a primitive (mtMembership in mtSharedBuild.h): tetrahedra
   * those whose open box they reach into, the box's own axes compared exactly and the others
   * with a pad of a few ulps of the domain for the rounding of the tests (a float build instead
   * enlarges the closed box by its own rounding); triangles those whose closed box, enlarged by
   * Margin cells (settings.Margin, default 1/1024, plus the rounding of float rays when
   * settings.FloatQueries is on), they meet. */
  struct MembershipRule
  {
    double Margin = 0.0; // cells of the level every box is enlarged by
    double Pad = 0.0;    // absolute, on the axes other than the box's own
    bool Open = false;
  };
  static MembershipRule LevelMembership(
    const mtMatrixTree& tree, int level, const mtMatrixTreeSettings& s, bool floatBuild);

  /** The level the build starts from (the levels above it are the ancestors of its nodes): the
   * deepest whose cells the primitives' bounding boxes meet at most twice per primitive on
   * average, estimated on a sample; 0 for general kd-trees. `tree` holds the layout. */
  static int ChooseStartLevel(const double* vertices, std::size_t numberOfPrimitives,
    int verticesPerPrimitive, const mtMatrixTree& tree);

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
